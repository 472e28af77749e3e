"""zeroset.strategies() against `zeroset strategies`, zeroset.catalogue() against surfaces/."""
import glob
import os
import re

from conftest import SOURCE_DIR, run_zeroset


def test_strategies_are_the_command_lines_table(zeroset):
    rows = [line for line in run_zeroset("strategies").splitlines() if line.startswith("| `")]
    names = [re.match(r"\| `([^`]+)`", row).group(1) for row in rows]
    listed = zeroset.strategies()
    assert [s["name"] for s in listed] == names
    assert len(names) == 12  # the README counts them
    for s, row in zip(listed, rows):
        # Cells are split by " | ": a description's |g|/|g'| has no spaces around its bars.
        _, serves, _, options = row.strip("| ").split(" | ")
        # Each option with its default as the table prints it: `name` (default[ × bounds diagonal])
        printed = re.findall(r"`(\w+)` \(([^)×]+?)( × bounds diagonal)?\)", options)
        assert [o["name"] for o in s["options"]] == [name for name, _, _ in printed], s["name"]
        for o, (_, default, scaled) in zip(s["options"], printed):
            assert float(default) == float(f"{o['default']:g}"), (s["name"], o["name"])
            assert (o["scale"] == "bounds") == bool(scaled), (s["name"], o["name"])
            assert o["min"] <= o["default"] <= o["max"] or o["scale"] == "bounds"
        polynomial = serves.startswith("polynomials")
        assert s["polynomial_only"] == polynomial, s["name"]
    sturm = next(s for s in listed if s["name"] == "sturm")
    assert sturm["max_degree"] == 16


def test_catalogue_is_the_surfaces_directory(zeroset):
    entries = zeroset.catalogue()
    ids = sorted(os.path.splitext(os.path.basename(p))[0]
                 for p in glob.glob(os.path.join(SOURCE_DIR, "surfaces", "*.toml")))
    assert [e["id"] for e in entries] == ids
    kummer = next(e for e in entries if e["id"] == "kummer")
    # surfaces/kummer.toml: mu = { default = 1.3, min = 0.6, max = 1.7 }, degree 4.
    assert kummer["params"] == {"mu": {"default": 1.3, "min": 0.6, "max": 1.7}}
    assert kummer["degree"] == 4 and kummer["name"] == "Kummer quartic" and kummer["clipped"]
    assert kummer["equation"].startswith("(x^2 + y^2 + z^2 - mu^2)^2")
    assert any(e["degree"] is None for e in entries)  # the SDF shapes
