"""Runs pytest on the files given, for ctest (tests/CMakeLists.txt, label "python").

Exit 77 is a skip for ctest: pytest or numpy missing, or a test that skipped because a tool was
absent (conftest.py). Under ZS_NO_SKIPS=1 (scripts/test --no-skips, CI) each of those is a failure
instead, as tests/support/require.h makes it for the gtest suites.
"""
import importlib.util
import os
import sys

missing = [m for m in ("pytest", "numpy") if importlib.util.find_spec(m) is None]
if missing:
    why = "%s lacks %s (Debian: python3-pytest, python3-numpy; scripts/setup installs them)" % (
        sys.executable, ", ".join(missing))
    if os.environ.get("ZS_NO_SKIPS") == "1":
        print(why + " (ZS_NO_SKIPS=1: not a skip)")
        sys.exit(1)
    print("skipped: " + why)
    sys.exit(77)

import pytest  # noqa: E402  (only once it is known to be there)

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-rs", *sys.argv[1:]]))
