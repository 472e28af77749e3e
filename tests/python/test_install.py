"""`cmake --install` puts the module in the prefix's Python site directory, where it imports and
finds its image module (lib/zeroset/zeroset-oiio.so) without the build tree."""
import os
import subprocess
import sys

from conftest import write_textured_scene

CHILD = """
import sys
import zeroset
assert zeroset.__file__.startswith(sys.argv[1]), zeroset.__file__
r = zeroset.load(sys.argv[2]).render(threads=2)
print(float(r.rgb[r.alpha > 0].mean()))
"""


def test_the_installed_module_renders_a_textured_scene(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run([os.environ["ZS_CMAKE"], "--install", os.environ["ZS_BUILD_DIR"], "--prefix",
                    str(prefix)], check=True, capture_output=True)
    modules = [os.path.join(d, f) for d, _, files in os.walk(prefix) for f in files
               if f.startswith("zeroset.") and f.endswith(".so")]
    assert len(modules) == 1, modules
    site = os.path.dirname(modules[0])
    assert os.path.isfile(prefix / "lib" / "zeroset" / "zeroset-oiio.so")
    scene = write_textured_scene(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "ZEROSET_IMAGE_MODULE"}
    env["PYTHONPATH"] = site  # the installed module only, not the build tree's
    done = subprocess.run([sys.executable, "-c", CHILD, str(prefix), str(scene)], env=env,
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) > 0
