#!/usr/bin/env python3
"""Kummer's quartic swept over μ: field evaluations per ray for three root-finding strategies.

A notebook-style example of the Python module (docs/python.md). From the source tree, after
`cmake --build build/release`:

    PYTHONPATH=build/release/python python3 examples/python/kummer_sweep.py -o out/kummer_sweep

writes kummer_sweep.csv (one row per strategy and μ, the --stats figures) and kummer_sweep.svg
(evaluations per ray against μ, one line per strategy), and kummer_sweep.png too when matplotlib
is installed (Debian python3-matplotlib; not needed). tests/python/test_example.py runs it small.

sturm's camera rays take their polynomial from the image's coherent restriction (one Jet
evaluation per (n+1)² rays, docs/architecture.md §7), hence well under one evaluation per ray;
`--tune coherent=off` restricts every ray by its own Jet instead.
"""
# %% Setup
import argparse
import csv
import os
import xml.sax.saxutils

import numpy as np
import zeroset

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("-o", "--output", default="kummer_sweep", help="directory of the outputs")
parser.add_argument("--size", type=int, default=160, help="image width and height in pixels")
parser.add_argument("--values", type=int, default=12, help="values of μ across its range")
parser.add_argument("--strategies", default="march-bisect,sturm,interval")
parser.add_argument("--threads", type=int, default=None)
parser.add_argument("--tune", default=None,
                    help="speed switches as zeroset render --tune takes them, e.g. coherent=off")
args = parser.parse_args()
os.makedirs(args.output, exist_ok=True)

# %% The surface: the catalogue's entry (surfaces/kummer.toml), whose λ follows μ, with one
# sample per pixel so that every ray is a camera ray through a pixel centre or a shadow ray.
scene = zeroset.load("""
[render]
samples = 1

[[object]]
surface = "kummer"
""")
entry = next(e for e in zeroset.catalogue() if e["id"] == "kummer")
mu_range = entry["params"]["mu"]
mus = np.linspace(mu_range["min"], mu_range["max"], args.values)
strategies = args.strategies.split(",")

# %% The sweep: one render per strategy and μ; the figures are `zeroset render --stats`'s.
rows = []
for strategy in strategies:
    for mu in mus:
        r = scene.render(width=args.size, height=args.size, strategy=strategy,
                         params={"mu": float(mu)}, threads=args.threads, tune=args.tune)
        s = r.stats
        rows.append({
            "strategy": strategy, "mu": float(mu), "evaluations_per_ray": s["evaluations_per_ray"],
            "evaluations": s["evaluations"], "rays": s["rays"], "hits": s["hits"],
            "steps": s["steps"], "time_seconds": s["time_seconds"],
            # Where the work goes: the costliest pixel against the median hit pixel.
            "max_pixel_evaluations": float(r.evaluations.max()),
            "median_hit_pixel_evaluations": float(np.median(r.evaluations[r.alpha > 0]))
            if (r.alpha > 0).any() else 0.0,
        })
        print(f"{strategy:>14} mu={mu:.3f}: {s['evaluations_per_ray']:8.2f} evaluations per ray")

csv_path = os.path.join(args.output, "kummer_sweep.csv")
with open(csv_path, "w", newline="") as f:
    writer = csv.DictWriter(f, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)


# %% The plot, as SVG written by hand (no plotting library needed): evaluations per ray on a
# logarithmic axis, since the marching strategies spend tens of times what sturm does.
def svg_plot(rows, strategies, mus):
    width, height, left, right, top, bottom = 640, 400, 70, 150, 30, 50
    ys = np.array([r["evaluations_per_ray"] for r in rows])
    lo, hi = np.log10(max(ys.min(), 1e-3)), np.log10(ys.max())
    lo, hi = np.floor(lo), np.ceil(hi) if np.ceil(hi) > np.floor(lo) else np.floor(lo) + 1

    def x_of(mu):
        return left + (mu - mus[0]) / (mus[-1] - mus[0]) * (width - left - right)

    def y_of(v):
        return top + (hi - np.log10(max(v, 1e-3))) / (hi - lo) * (height - top - bottom)

    colours = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{width / 2}" y="18" text-anchor="middle">Kummer quartic: evaluations per ray '
           f'against μ</text>']
    for e in range(int(lo), int(hi) + 1):
        y = y_of(10.0 ** e)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{width - right}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{10.0 ** e:g}</text>')
    for mu in np.linspace(mus[0], mus[-1], 5):
        out.append(f'<text x="{x_of(mu):.1f}" y="{height - bottom + 18}" text-anchor="middle">{mu:.2f}</text>')
    out.append(f'<text x="{(left + width - right) / 2}" y="{height - 10}" text-anchor="middle">μ</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{width - left - right}" '
               f'height="{height - top - bottom}" fill="none" stroke="black"/>')
    for k, strategy in enumerate(strategies):
        colour = colours[k % len(colours)]
        points = " ".join(f"{x_of(r['mu']):.1f},{y_of(r['evaluations_per_ray']):.1f}"
                          for r in rows if r["strategy"] == strategy)
        out.append(f'<polyline class="strategy" data-strategy="{xml.sax.saxutils.escape(strategy)}" '
                   f'points="{points}" fill="none" stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{width - right + 10}" y="{top + 16 + 18 * k}" fill="{colour}">'
                   f'{xml.sax.saxutils.escape(strategy)}</text>')
    return "\n".join(out + ["</svg>", ""])


svg_path = os.path.join(args.output, "kummer_sweep.svg")
with open(svg_path, "w") as f:
    f.write(svg_plot(rows, strategies, mus))
print(f"wrote {csv_path} and {svg_path}")

# %% The same as PNG when matplotlib is there (optional).
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots(figsize=(6.4, 4))
    for strategy in strategies:
        ax.plot(mus, [r["evaluations_per_ray"] for r in rows if r["strategy"] == strategy],
                marker="o", label=strategy)
    ax.set_yscale("log")
    ax.set_xlabel("μ")
    ax.set_ylabel("evaluations per ray")
    ax.set_title("Kummer quartic")
    ax.legend()
    fig.savefig(os.path.join(args.output, "kummer_sweep.png"), dpi=100)
