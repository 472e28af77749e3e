"""Ctrl-C stops a render: SIGINT to a python running a long render raises KeyboardInterrupt in
it within a few seconds (the render's cancel flag, src/python/interrupt.cpp)."""
import os
import signal
import subprocess
import sys
import time

from conftest import SOURCE_DIR

CHILD = f"""
import sys, time
import zeroset
scene = zeroset.load({os.path.join(SOURCE_DIR, 'examples', 'kummer.toml')!r})
print("rendering", flush=True)
start = time.monotonic()
try:
    # Minutes of work on two cores: only an interrupt ends it within the test's time.
    scene.render(width=1600, height=1600, samples=64, strategy="march-bisect", threads=2)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted after %.2f s" % (time.monotonic() - start), flush=True)
    sys.exit(3)
"""


def test_sigint_raises_keyboard_interrupt_promptly():
    child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline().strip() == "rendering"
        time.sleep(1.0)  # well into the pixel loop
        assert child.poll() is None, "the render ended before the signal"
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=20)
        stopped = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 3, (out, err)
    assert out.startswith("interrupted after"), out
    assert stopped < 3, f"{stopped:.2f} s from SIGINT to exit"
