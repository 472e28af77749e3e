#!/usr/bin/env python3
"""The expected roots of PolynomialStrategies.SignsOverruleRoundedSturmCounts, derived again.

tests/roots/polynomial_test.cpp restricts Endrass's octic to two camera rays (the catalogue
camera, 256 x 256, pixels (99, 89) and (183, 177)) on s in [0, 1] and states, from mpmath at 50
digits, that the first has the roots 0.38712735839456054 and 0.41127351760412477 there and the
second none (its clear minimum |P| >= 0.49). This script reads the very coefficients from the
test (ascending powers, as RayPolynomial::c holds them), finds every root with mpmath.polyroots
at 50 significant digits — of the decimal coefficients as written, and of the doubles they round
to — and checks the test's statements; it exits 1 if one is wrong.

    python3 tests/roots/endrass_roots.py [tests/roots/polynomial_test.cpp]

python3-mpmath is a Debian package (scripts/setup installs it); ctest runs this as
`endrass_roots` (label roots).
"""
import re
import sys
from pathlib import Path

import mpmath

mpmath.mp.dps = 50

source = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).with_name("polynomial_test.cpp"))
text = source.read_text()


def coefficients(name, as_double=False):
    m = re.search(r"const RayPolynomial " + name + r" = ray\(\{([^}]*)\}\);", text)
    if not m:
        sys.exit(f"endrass_roots: no RayPolynomial '{name}' in {source}")
    # The decimal strings as written (the stated roots are theirs), or the doubles the C++
    # compiler rounds them to (what the strategies see).
    return [mpmath.mpf(float(c) if as_double else c.strip()) for c in m.group(1).split(",")]


def real_roots_in_unit_interval(c):
    # polyroots wants the highest power first.
    roots = mpmath.polyroots(list(reversed(c)), maxsteps=500, extraprec=500)
    return sorted(mpmath.re(r) for r in roots if abs(mpmath.im(r)) < mpmath.mpf(10) ** -30 and 0 <= mpmath.re(r) <= 1)


def value(c, s):
    return mpmath.polyval(list(reversed(c)), s)


failures = 0


def check(ok, what):
    global failures
    print(("ok    " if ok else "WRONG ") + what)
    if not ok:
        failures += 1


pair = coefficients("pair")
roots = real_roots_in_unit_interval(pair)
print("pair: roots in [0, 1]:", [mpmath.nstr(r, 20) for r in roots])
stated = [mpmath.mpf("0.38712735839456054"), mpmath.mpf("0.41127351760412477")]
check(len(roots) == 2, "the first ray has two roots in [0, 1]")
for r, s in zip(roots, stated):
    check(abs(r - s) < mpmath.mpf("1e-16"), f"root {mpmath.nstr(r, 20)} is the stated {mpmath.nstr(s, 17)}")
# The strategies see the coefficients rounded to double, which moves this close pair's roots
# by ~5e-15: far inside the 1e-10 the test asks of the first one.
rounded = real_roots_in_unit_interval(coefficients("pair", as_double=True))
print("pair, coefficients as doubles: roots in [0, 1]:", [mpmath.nstr(r, 20) for r in rounded])
check(len(rounded) == 2 and all(abs(r - s) < mpmath.mpf("1e-12") for r, s in zip(rounded, stated)),
      "with the coefficients as doubles the roots move by less than 1e-12")
in_test = re.search(r"EXPECT_NEAR\(r->t, ([0-9.]+), 1e-10\)", text)
check(in_test is not None and abs(mpmath.mpf(in_test.group(1)) - roots[0]) < mpmath.mpf("1e-16"),
      "the test's EXPECT_NEAR value is the first root")

phantom = coefficients("phantom")
roots = real_roots_in_unit_interval(phantom)
print("phantom: roots in [0, 1]:", [mpmath.nstr(r, 20) for r in roots])
check(not roots, "the second ray has no root in [0, 1]")
# Its minimum over [0, 1]: on a fine grid, then refined where the derivative vanishes.
grid = [mpmath.mpf(k) / 4096 for k in range(4097)]
lowest = min(grid, key=lambda s: abs(value(phantom, s)))
d = lambda s: mpmath.diff(lambda t: value(phantom, t), s)
try:
    lowest = mpmath.findroot(d, lowest)
except (ValueError, ZeroDivisionError):
    pass
print("phantom: min |P| on [0, 1] =", mpmath.nstr(abs(value(phantom, lowest)), 10), "at s =", mpmath.nstr(lowest, 10))
check(abs(value(phantom, lowest)) >= mpmath.mpf("0.49"), "|P| >= 0.49 at its clear minimum")

sys.exit(1 if failures else 0)
