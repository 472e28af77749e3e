"""Shared fixtures of the Python module's tests (docs/python.md): the module, the zeroset binary
the results are checked against, and skips that fail under ZS_NO_SKIPS=1."""
import os
import shutil
import subprocess

import pytest

SOURCE_DIR = os.environ.get("ZS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("ZS_BINARY", os.path.join(SOURCE_DIR, "build", "release", "zeroset"))

_skipped = []


def require(condition, why):
    """Skips the test saying why, or fails it under ZS_NO_SKIPS=1 (CI must show it ran)."""
    if condition:
        return
    if os.environ.get("ZS_NO_SKIPS") == "1":
        pytest.fail(why + " (ZS_NO_SKIPS=1: not a skip)")
    pytest.skip(why)


def pytest_runtest_logreport(report):
    if report.skipped:
        _skipped.append(report.nodeid)


def pytest_sessionfinish(session, exitstatus):
    # A run that passed only by skipping is a skip for ctest (run_pytest.py: exit 77).
    if exitstatus == 0 and _skipped:
        session.exitstatus = 77


@pytest.fixture(scope="session")
def zeroset():
    import zeroset as module
    return module


def run_zeroset(*args, cwd=None):
    """Runs the zeroset binary; returns its stdout, failing the test on a non-zero exit."""
    done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert done.returncode == 0, f"zeroset {' '.join(map(str, args))}: {done.stderr}"
    return done.stdout


def write_textured_scene(directory):
    """The textured sphere of scenes.py in `directory`, its texture (any image will do) the plain
    sphere rendered by zeroset; returns the scene file's path."""
    from scenes import SPHERE, textured_sphere
    plain = directory / "plain.toml"
    plain.write_text(SPHERE)
    texture = directory / "texture.png"
    run_zeroset("render", plain, "-o", texture, "--width", 16, "--height", 16)
    scene = directory / "textured.toml"
    scene.write_text(textured_sphere(texture))
    return scene


def oiiotool():
    """OpenImageIO's oiiotool (Debian openimageio-tools, which scripts/setup installs)."""
    return shutil.which("oiiotool")
