"""zeroset.load and Scene.render: the arrays against closed forms, against each other and the
--stats figures against the command line's (docs/python.md)."""
import gc
import json
import threading
import time

import numpy as np
import pytest

from conftest import run_zeroset
from scenes import SPHERE, SPHERE_CENTRE, sphere_depth

# Rays closer than this to grazing (b² − c, unit directions) are left out of the closed-form
# checks: there a root finder's tolerance becomes a depth error of its square root.
GRAZING = 1e-3


@pytest.mark.parametrize("strategy", ["sturm", "march-bisect", "interval"])
def test_sphere_depth_is_the_closed_form(zeroset, strategy):
    result = zeroset.load(SPHERE).render(strategy=strategy, threads=2)
    t, disc, _, _ = sphere_depth(1.0)
    assert result.depth.shape == (30, 40)
    clear = np.abs(disc) > GRAZING
    hit = disc > 0
    assert 200 < (hit & clear).sum() < 1000  # the sphere fills part of the image
    np.testing.assert_array_equal(np.isfinite(result.depth)[clear], hit[clear])
    # float32 storage of a distance near 5: a few ulps of 5e-7; the strategies' tolerances are
    # far below that away from grazing.
    np.testing.assert_allclose(result.depth[hit & clear], t[hit & clear], rtol=0, atol=2e-5)
    np.testing.assert_array_equal(result.alpha[clear], hit[clear].astype(np.float32))


def test_sphere_normal_is_the_radius_direction(zeroset):
    result = zeroset.load(SPHERE).render(strategy="sturm", threads=2)
    t, disc, d, eye = sphere_depth(1.0)
    hit = disc > GRAZING
    p = eye + t[..., None] * d
    expected = (p - SPHERE_CENTRE)  # radius 1: already unit length
    assert result.normal.shape == (30, 40, 3)
    np.testing.assert_allclose(result.normal[hit], expected[hit], rtol=0, atol=1e-4)
    np.testing.assert_array_equal(result.normal[disc < -GRAZING], 0)


def test_params_change_the_equation(zeroset):
    result = zeroset.load(SPHERE).render(strategy="sturm", threads=2, params={"r": 0.7})
    t, disc, _, _ = sphere_depth(0.7)
    hit = disc > GRAZING
    np.testing.assert_allclose(result.depth[hit], t[hit], rtol=0, atol=2e-5)
    with pytest.raises(zeroset.InputError, match="params: error: no object of the scene has a parameter 'q'"):
        zeroset.load(SPHERE).render(params={"q": 1})


def test_size_overrides_follow_width_then_height(zeroset):
    result = zeroset.load(SPHERE).render(width=24, height=10, threads=2)
    assert (result.width, result.height) == (24, 10)
    for name in ("depth", "alpha", "evaluations", "steps", "unresolved"):
        assert getattr(result, name).shape == (10, 24), name
    for name in ("rgb", "normal"):
        assert getattr(result, name).shape == (10, 24, 3), name
    t, disc, _, _ = sphere_depth(1.0, width=24, height=10)
    hit = disc > GRAZING
    np.testing.assert_allclose(result.depth[hit], t[hit], rtol=0, atol=2e-5)


def test_arrays_are_views_of_the_film(zeroset):
    result = zeroset.load(SPHERE).render(threads=2)
    for name in ("rgb", "alpha", "depth", "normal", "evaluations", "steps"):
        a = getattr(result, name)
        assert a.base is not None, name
        assert not a.flags["OWNDATA"], name
        assert not a.flags["WRITEABLE"], name
        assert a.dtype == np.float32, name
    # Colour and alpha are the one RGBA plane, interleaved: no copy was made of it.
    address = lambda a: a.__array_interface__["data"][0]  # noqa: E731
    assert address(result.alpha) - address(result.rgb) == 12
    assert np.may_share_memory(result.rgb, result.alpha)
    assert result.rgb.strides == (40 * 16, 16, 4)
    # A view outlives the result: its capsule holds the film.
    depth = result.depth
    expected = depth.copy()
    del result
    gc.collect()
    np.testing.assert_array_equal(depth, expected)


def test_work_arrays_add_up_to_the_stats(zeroset):
    result = zeroset.load(SPHERE).render(samples=2, threads=2, strategy="march-bisect")
    assert result.evaluations.sum(dtype=np.float64) == result.stats["evaluations"]
    assert result.steps.sum(dtype=np.float64) == result.stats["steps"]
    assert result.steps.max() > 0
    # A ray that misses the bounds costs nothing; one that hits the sphere costs something.
    _, disc, _, _ = sphere_depth(1.0)
    assert (result.evaluations[disc > GRAZING] > 0).all()


def test_same_arrays_for_any_thread_count(zeroset):
    scene = zeroset.load(SPHERE)
    one, two = scene.render(threads=1, samples=4), scene.render(threads=2, samples=4)
    for name in ("rgb", "alpha", "depth", "normal", "evaluations", "steps"):
        np.testing.assert_array_equal(getattr(one, name), getattr(two, name), err_msg=name)


def test_stats_equal_the_command_line(zeroset, tmp_path):
    scene_file = tmp_path / "sphere.toml"
    scene_file.write_text(SPHERE)
    cli = json.loads(run_zeroset("render", scene_file, "-o", tmp_path / "sphere.png", "--stats",
                                 "--samples", 2, "--threads", 2, "--strategy", "sturm",
                                 "--tune", "bricks=4"))
    py = zeroset.load(str(scene_file)).render(samples=2, threads=2, strategy="sturm",
                                               tune="bricks=4").stats
    assert py.keys() == cli.keys()
    timings = {"load_seconds", "setup_seconds", "time_seconds", "phases", "cpu_seconds", "output"}
    for key in cli.keys() - timings:
        assert py[key] == cli[key], key
    assert py["tuning"]["bricks"] == 4
    assert py["hits"] > 0 and py["evaluations"] > 0


def test_tune_as_a_dict(zeroset):
    scene = zeroset.load(SPHERE)
    off = scene.render(tune={"packets": "off", "coherent": False}).stats["tuning"]
    assert off["packets"] == "off" and off["coherent"] == "off"
    with pytest.raises(zeroset.InputError, match="--tune: error: unknown"):
        scene.render(tune="no_such_switch=1")


def test_the_gil_is_released_while_rendering(zeroset):
    scene = zeroset.load(SPHERE)
    finished = threading.Event()
    worker = threading.Thread(
        target=lambda: (scene.render(width=400, height=300, samples=16, threads=1), finished.set()))
    ticks = 0
    start = time.monotonic()
    worker.start()
    while not finished.is_set():
        ticks += 1
        time.sleep(0.002)
    worker.join()
    elapsed = time.monotonic() - start
    # With the GIL held by the render this thread would tick once or twice in all that time.
    assert elapsed > 0.1, "the render was too short to tell"
    assert ticks > elapsed / 0.002 / 4
