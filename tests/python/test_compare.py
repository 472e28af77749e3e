"""zeroset.compare against `zeroset compare`'s report.json for the same pixels, and its arrays
against its own figures."""
import json

import numpy as np
import pytest

from conftest import SOURCE_DIR, run_zeroset

STRATEGIES = ["march-bisect", "sphere-trace", "sturm"]
TIMES = {"seconds", "median_seconds", "min_seconds", "max_seconds", "mrays_per_second"}


@pytest.fixture(scope="module")
def kummer(tmp_path_factory):
    """The command line's report and the module's for Kummer's quartic at 28×20 pixels."""
    import zeroset
    scene = f"{SOURCE_DIR}/examples/kummer.toml"
    out = tmp_path_factory.mktemp("compare")
    run_zeroset("compare", scene, "--strategies", ",".join(STRATEGIES), "--width", 28,
                "--height", 20, "--repeat", 1, "--threads", 2, "-o", out)
    cli = json.loads((out / "report.json").read_text())
    py = zeroset.compare(zeroset.load(scene), strategies=STRATEGIES, width=28, height=20,
                         repeat=1, threads=2)
    return cli, py


def test_figures_equal_the_command_lines_report(kummer):
    cli, py = kummer
    for key, value in cli.items():
        if key != "runs":
            assert py[key] == value, key
    assert [r["run"] for r in py["runs"]] == STRATEGIES
    assert py["reference"].startswith("sturm")
    for c, p in zip(cli["runs"], py["runs"]):
        for key, value in c.items():
            if key not in TIMES:
                assert p[key] == value, (c["run"], key)
        assert len(p["seconds"]) == 1 and p["median_seconds"] > 0
    # The figures say something: the surface covers part of the image, the runs did work.
    for r in py["runs"]:
        assert 50 < r["reference_hits"] < 28 * 20 / 2 and r["evaluations"] > 0


def test_arrays_agree_with_the_figures(kummer):
    _, py = kummer
    codes = py["agreement_codes"]
    reference = py["reference_pixels"]
    for r in py["runs"]:
        pixels = r["pixels"]
        agreement, depth_error = pixels["agreement"], pixels["depth_error"]
        assert agreement.shape == depth_error.shape == pixels["depth"].shape == (20, 28)
        assert (agreement == codes["false_miss"]).sum() == r["false_misses"]
        assert (agreement == codes["false_hit"]).sum() == r["false_hits"]
        both = agreement == codes["both_hit"]
        hits = np.isfinite(reference["depth"])
        assert both.sum() + r["false_misses"] == (hits & (agreement != codes["tangent"])).sum()
        # depth_error is |Δt| where both hit: its maximum is the report's, to float rounding.
        assert np.isnan(depth_error[~both]).all()
        assert np.nanmax(depth_error) == pytest.approx(r["depth_error_max"], rel=1e-6, abs=1e-12)
        # Per-pixel evaluations add up to the run's (one render: repeat=1), but for what a
        # polynomial strategy spends once per image (coherent restrictions, shadow pencils).
        spent = pixels["evaluations"].sum(dtype=np.float64)
        assert spent == r["evaluations"] if r["run"] != "sturm" else 0 < spent < r["evaluations"]
        np.testing.assert_allclose(np.abs(pixels["depth"][both] - reference["depth"][both]),
                                   depth_error[both], rtol=1e-6, atol=1e-6)


def test_a_run_that_cannot_serve_the_scene_says_why(zeroset):
    scene = zeroset.load('[[object]]\nequation = "sin(x) + y^2 + z^2 - 1"\nbounds = { sphere = 2 }\n')
    report = zeroset.compare(scene, strategies=["march-bisect", "sturm"], width=12, height=8,
                             repeat=1)
    assert report["reference"].startswith("interval")
    ok, refused = report["runs"]
    assert ok["error"] == "" and "pixels" in ok
    assert "polynomial" in refused["error"] and "pixels" not in refused


def test_a_sweep_runs_each_value_where_the_option_exists(zeroset):
    scene = zeroset.load(f"{SOURCE_DIR}/examples/kummer.toml")
    report = zeroset.compare(scene, strategies=["march-bisect", "sturm"], sweep="step=0.05,0.02",
                             width=16, height=12, repeat=1)
    assert [r["run"] for r in report["runs"]] == ["march-bisect step=0.05", "march-bisect step=0.02",
                                                  "sturm"]
    coarse, fine, _ = report["runs"]
    # A finer step costs more evaluations along each ray.
    assert fine["evaluations_per_ray"] > 1.5 * coarse["evaluations_per_ray"]
    assert "step=0.05" in coarse["strategy"] and "step=0.02" in fine["strategy"]
