"""Scene.render's arrays against the EXR `zeroset render` writes for the same scene: the same
film, channel by channel (R G B A, Z, N.x N.y N.z; README "Using it")."""
import re
import subprocess

import numpy as np

from conftest import oiiotool, require, run_zeroset, write_textured_scene
from scenes import SPHERE


def read_exr(path):
    """The EXR's eight channels as an H×W×8 array, through oiiotool --dumpdata (OpenImageIO's
    own reader, nine decimals per value)."""
    out = subprocess.run([oiiotool(), "--dumpdata", str(path)], capture_output=True, text=True,
                         check=True).stdout
    header = re.search(r":\s+(\d+) x\s+(\d+), (\d+) channel", out)
    width, height, channels = map(int, header.groups())
    assert channels == 8
    image = np.full((height, width, channels), np.nan)
    for x, y, values in re.findall(r"Pixel \((\d+), (\d+)\): ([^\n]+)", out):
        image[int(y), int(x)] = [float(v) for v in values.split()]
    assert not np.isnan(image).any(), "a pixel was not printed"
    return image


def test_arrays_equal_the_command_lines_exr(zeroset, tmp_path):
    require(oiiotool(), "oiiotool is not installed (Debian openimageio-tools: scripts/setup)")
    scene_file = tmp_path / "sphere.toml"
    scene_file.write_text(SPHERE)
    exr = tmp_path / "sphere.exr"
    run_zeroset("render", scene_file, "-o", exr, "--width", 36, "--height", 20, "--samples", 4,
                "--threads", 2)
    result = zeroset.load(str(scene_file)).render(width=36, height=20, samples=4, threads=2)
    image = read_exr(exr)
    assert image.shape[:2] == result.depth.shape == (20, 36)
    # oiiotool prints nine decimals: values agree to its rounding, 5e-10.
    close = dict(rtol=0, atol=6e-10)
    np.testing.assert_allclose(result.rgb, image[..., 0:3], **close)
    np.testing.assert_allclose(result.alpha, image[..., 3], **close)
    np.testing.assert_allclose(result.depth, image[..., 4], **close)  # inf == inf on a miss
    np.testing.assert_allclose(result.normal, image[..., 5:8], **close)
    assert np.isinf(result.depth).any() and np.isfinite(result.depth).any()
    assert 0 < result.alpha.mean() < 1


def test_a_textured_scene_loads_the_image_module(zeroset, tmp_path):
    require(oiiotool(), "oiiotool is not installed (Debian openimageio-tools: scripts/setup)")
    scene_file = write_textured_scene(tmp_path)
    exr = tmp_path / "textured.exr"
    run_zeroset("render", scene_file, "-o", exr, "--threads", 2)
    result = zeroset.load(str(scene_file)).render(threads=2)
    image = read_exr(exr)
    np.testing.assert_allclose(result.rgb, image[..., 0:3], rtol=0, atol=6e-10)
    hit = result.alpha > 0
    # The texture shows: the lit sphere's colour varies more than an untextured one's would.
    plain = zeroset.load(SPHERE).render(threads=2)
    assert np.abs(result.rgb[hit] - plain.rgb[hit]).max() > 0.05
