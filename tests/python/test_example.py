"""examples/python/kummer_sweep.py runs, small, and its figures are the command line's."""
import csv
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from conftest import SOURCE_DIR, run_zeroset

EXAMPLE = os.path.join(SOURCE_DIR, "examples", "python", "kummer_sweep.py")
STRATEGIES = ["march-bisect", "sturm", "interval"]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    subprocess.run([sys.executable, EXAMPLE, "-o", str(out), "--size", "32", "--values", "4",
                    "--threads", "2"], check=True, capture_output=True, text=True)
    with open(out / "kummer_sweep.csv") as f:
        rows = list(csv.DictReader(f))
    return out, rows


def test_the_sweep_covers_each_strategy_over_mus_range(sweep):
    _, rows = sweep
    assert [r["strategy"] for r in rows] == [s for s in STRATEGIES for _ in range(4)]
    # μ across the catalogue's range for Kummer (surfaces/kummer.toml: 0.6 … 1.7).
    assert [float(r["mu"]) for r in rows[:4]] == pytest.approx([0.6, 0.6 + 1.1 / 3, 0.6 + 2.2 / 3, 1.7])
    for r in rows:
        assert float(r["evaluations_per_ray"]) == pytest.approx(
            float(r["evaluations"]) / float(r["rays"]), abs=5e-4)
        assert int(r["hits"]) > 0


def test_a_row_is_what_zeroset_render_reports(sweep, tmp_path):
    _, rows = sweep
    row = next(r for r in rows if r["strategy"] == "march-bisect" and abs(float(r["mu"]) - 1.7) < 1e-9)
    scene = tmp_path / "kummer.toml"
    scene.write_text('[render]\nsamples = 1\n\n[[object]]\nsurface = "kummer"\n')
    stats = json.loads(run_zeroset("render", scene, "-o", tmp_path / "k.png", "--stats",
                                   "--width", 32, "--height", 32, "--strategy", "march-bisect",
                                   "--param", "mu=1.7:1.7:1", "--threads", 2))
    for key in ("evaluations", "rays", "hits", "steps"):
        assert int(row[key]) == stats[key], key
    assert float(row["evaluations_per_ray"]) == stats["evaluations_per_ray"]


def test_the_plot_has_a_line_per_strategy(sweep):
    out, rows = sweep
    svg = ET.parse(out / "kummer_sweep.svg").getroot()
    lines = svg.findall("{http://www.w3.org/2000/svg}polyline")
    assert [line.get("data-strategy") for line in lines] == STRATEGIES
    for line in lines:
        points = [tuple(map(float, p.split(","))) for p in line.get("points").split()]
        assert len(points) == 4
        xs = [x for x, _ in points]
        assert xs == sorted(xs) and xs[0] < xs[-1]  # μ from left to right
    # Log axis: sturm (the fewest evaluations per ray) is drawn lowest, i.e. largest y.
    mean_y = {line.get("data-strategy"): sum(float(p.split(",")[1]) for p in line.get("points").split())
              for line in lines}
    per_ray = {s: sum(float(r["evaluations_per_ray"]) for r in rows if r["strategy"] == s)
               for s in STRATEGIES}
    assert max(mean_y, key=mean_y.get) == min(per_ray, key=per_ray.get)
