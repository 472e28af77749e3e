#!/usr/bin/env bash
# bench/scaling.sh — how zeroset's render time grows with degree and with pixels (sturm, shading
# and shadow rays included), and a plot of both (gnuplot, Debian gnuplot-nox).
#
#   bench/scaling.sh [ZEROSET_BINARY] [OUT_PNG]     (defaults build/release/zeroset, bench/scaling.png)
#
# Degree: one catalogue surface per degree 2…12 (there is no undecic), SIZE² pixels (512), time
# per traced ray (primary + shadow) of the pixel loop. Pixels: Kummer at 256² … 1448², pixel-loop
# seconds (PLOT_ONLY=1 redraws the PNG from the data files). Both are CPU time (render --stats cpu_seconds): on a loaded machine wall time measures
# the queue for a core. Medians of REPEAT (3) runs on THREADS (2) threads; data files beside the PNG.
# NOTE adds a remark to the plot's title (e.g. NOTE="loaded machine").
set -euo pipefail
ZS=${1:-build/release/zeroset}
PNG=${2:-bench/scaling.png}
SIZE=${SIZE:-512}
THREADS=${THREADS:-2}
REPEAT=${REPEAT:-3}
OUT=${OUT:-$(mktemp -d)}
export ZS_EMBREE_CONFIG=${ZS_EMBREE_CONFIG:-isa=avx2}
mkdir -p "$OUT"
command -v gnuplot >/dev/null || apt-get install -y -qq gnuplot-nox >/dev/null

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
scene() {  # scene SURFACE SIZE FILE
  printf '[render]\nwidth = %s\nheight = %s\nsamples = 1\nstrategy = "sturm"\n[[light]]\nposition = [6, 8, 7]\n[[object]]\nsurface = "%s"\n' "$2" "$2" "$1" >"$3"
}
run() {  # run SCENE → "seconds rays"
  for _ in $(seq "$REPEAT"); do
    "$ZS" render "$1" -o "$OUT/frame.png" --threads "$THREADS" --stats --no-progress |
      tr -d '\n' | sed -n 's/.*"rays": \([0-9]*\),.*"cpu_seconds": \([0-9.e-]*\),.*/\2 \1/p'
    echo
  done | sort -g | awk '{ t[NR] = $1; r[NR] = $2 } END { m = int((NR + 1) / 2); print t[m], r[m] }'
}

dat_degree="${PNG%.png}_degree.dat"
dat_pixels="${PNG%.png}_pixels.dat"
if [ -z "${PLOT_ONLY:-}" ]; then  # PLOT_ONLY=1: redraw the PNG from the data files
echo "# degree surface cpu_seconds rays cpu_ns_per_ray  ($SIZE² pixels, $THREADS threads, sturm)" >"$dat_degree"
for entry in 2:sphere 3:cayley_cubic 4:kummer 5:togliatti 6:barth_sextic 7:labs_septic 8:barth_octic 9:vielesing 10:barth_decic 12:sarti_dodecic; do
  d=${entry%%:*} s=${entry#*:}
  scene "$s" "$SIZE" "$OUT/$s.toml"
  read -r t r < <(run "$OUT/$s.toml")
  awk -v d="$d" -v s="$s" -v t="$t" -v r="$r" 'BEGIN { printf "%d %s %.4f %d %.1f\n", d, s, t, r, t / r * 1e9 }' >>"$dat_degree"
done
echo "# pixels cpu_seconds  (kummer, $THREADS threads, sturm)" >"$dat_pixels"
for n in 256 362 512 724 1024 1448; do
  scene kummer "$n" "$OUT/kummer_$n.toml"
  read -r t _ < <(run "$OUT/kummer_$n.toml")
  echo "$((n * n)) $t" >>"$dat_pixels"
done
fi
cat "$dat_degree" "$dat_pixels"
gnuplot <<GP
set terminal pngcairo size 1100,450 font ",10" noenhanced
set output "$PNG"
set fit quiet
set fit logfile "$OUT/fit.log"
set multiplot layout 1,2 title "zeroset, sturm, shading + shadows, $THREADS threads, CPU time${NOTE:+ ($NOTE)}"
set title "CPU time per traced ray vs degree ($SIZE² pixels)"
set xlabel "degree"; set ylabel "CPU ns per ray"; set grid
set xrange [1.5:12.5]
f(x) = a*x*x + b*x + c
fit f(x) "$dat_degree" using 1:5 via a, b, c
plot "$dat_degree" using 1:5 with linespoints pt 7 title "measured", f(x) title "quadratic fit", \
     "$dat_degree" using 1:5:2 with labels offset 0,1 font ",8" notitle
set title "pixel-loop CPU time vs pixels (Kummer)"
set xlabel "pixels (millions)"; set ylabel "CPU seconds"; set xrange [*:*]
g(x) = k*x
fit g(x) "$dat_pixels" using (\$1/1e6):2 via k
plot "$dat_pixels" using (\$1/1e6):2 with linespoints pt 7 title "measured", g(x) title "linear fit"
unset multiplot
GP
echo "wrote $PNG" >&2
