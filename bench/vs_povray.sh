#!/usr/bin/env bash
# bench/vs_povray.sh — zeroset against POV-Ray 3.7 on catalogue surfaces, same scene both sides.
#
#   bench/vs_povray.sh [ZEROSET_BINARY]        (default build/release/zeroset)
#
# For every surface: a scene with the catalogue entry's camera and material, one point light,
# SIZE×SIZE pixels, 1 sample; `zeroset povray` writes the POV-Ray side (`polynomial` + `sturm`,
# clipped by the same bounds). POV-Ray renders it with +WT$THREADS -D -A and its own "Trace Time"
# is read from its statistics; zeroset renders it with --threads $THREADS and its setup + pixel
# loop time is read from --stats (medians of $REPEAT runs each); the CPU columns are POV-Ray's
# "CPU-seconds total" of the trace and zeroset's cpu_seconds of the pixel loop, the fairer
# figures on a loaded machine (wall time there measures the queue for a core). The last column is zeroset's
# hit/miss disagreement with the $REFERENCE (zeroset compare: false misses + false hits,
# tangent-contact mismatches in parentheses) at CHECK_SIZE². The default reference, long-double,
# is the extremes suite's tracer: every camera ray again in long double, independent of the
# renderer's rays, Embree and root finders (dense sampling with dip search, bisection to the last
# bit); it is slow, hence its smaller image.
#
# Environment: SIZE (1024), THREADS (2), REPEAT (3), POV_REPEAT (1), STRATEGY (sturm),
# REFERENCE (long-double, or a strategy: compare then renders its reference with one Jet
# restriction per ray), CHECK_SIZE (256 for long-double, else SIZE), SURFACES (the list below),
# OUT (a temporary directory).
# FLOOR=path/to/zs_bench_floor (cmake --preset bench) adds two columns: the 10× bar (POV-Ray's
# CPU s / 10) and the floor, the CPU s of the same rays with no root finding, normals or shading
# (median of $REPEAT): FLOOR_MODE=--wide (the default) makes them by 8×1 packets and clips each
# packet's camera rays, and each light's shadow rays of it, as one vector pass, today's design;
# FLOOR_MODE=--direct makes and clips every ray alone in double, the design before it;
# FLOOR_MODE=--packets sends them through Embree user geometry by packets of 8, the one before.
# STAGES=1 adds a second table: where zeroset's CPU time goes on each scene, stage by stage
# (bench/stages.sh: one thread under perf, CPU ms of the whole process), beside the 10× bar
# and, with FLOOR, the floor — what a target the root finding alone cannot meet is made of.
# Installs POV-Ray (Debian package povray) when it is missing.
set -euo pipefail

ZS=${1:-build/release/zeroset}
SIZE=${SIZE:-1024}
THREADS=${THREADS:-2}
REPEAT=${REPEAT:-3}
POV_REPEAT=${POV_REPEAT:-1}
STRATEGY=${STRATEGY:-sturm}
REFERENCE=${REFERENCE:-long-double}
if [ "$REFERENCE" = long-double ]; then CHECK_SIZE=${CHECK_SIZE:-256}; else CHECK_SIZE=${CHECK_SIZE:-$SIZE}; fi
SURFACES=${SURFACES:-"sphere ellipsoid cayley_cubic clebsch_cubic torus kummer tanglecube dupin_cyclide togliatti quintic_15_cusps barth_sextic heart labs_septic barth_octic chmutov_octic endrass_octic"}
OUT=${OUT:-$(mktemp -d)}
export ZS_EMBREE_CONFIG=${ZS_EMBREE_CONFIG:-isa=avx2}

if ! command -v povray >/dev/null; then
  echo "vs_povray: installing povray" >&2
  apt-get install -y -qq povray >/dev/null
fi
mkdir -p "$OUT"

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

if [ -n "${FLOOR:-}" ]; then
  echo "| surface | degree | POV-Ray trace s | zeroset render s | ratio | POV-Ray CPU s | zeroset CPU s | CPU ratio | zeroset mismatches vs $REFERENCE ($CHECK_SIZE²) | 10× bar CPU s | floor CPU s |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
else
  echo "| surface | degree | POV-Ray trace s | zeroset render s | ratio | POV-Ray CPU s | zeroset CPU s | CPU ratio | zeroset mismatches vs $REFERENCE ($CHECK_SIZE²) |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
fi
stage_rows=""
for s in $SURFACES; do
  scene="$OUT/$s.toml"
  cat >"$scene" <<TOML
[render]
width = $SIZE
height = $SIZE
samples = 1
strategy = "$STRATEGY"

[[light]]
position = [6, 8, 7]

[[object]]
surface = "$s"
TOML
  degree=$("$ZS" info "$scene" | sed -n 's/.*degree \([0-9]*\).*/\1/p' | head -1)
  "$ZS" povray "$scene" -o "$OUT/$s.pov"
  pov_times="" pov_cpus=""
  for _ in $(seq "$POV_REPEAT"); do
    log=$(cd "$OUT" && povray +I"$s.pov" +O"${s}_pov.png" +W"$SIZE" +H"$SIZE" +WT"$THREADS" -D -A +FN 2>&1)
    pov_times+="$(printf '%s\n' "$log" | sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p')"$'\n'
    # "Trace Time: … \n using 2 thread(s) with 0.343 CPU-seconds total"
    pov_cpus+="$(printf '%s\n' "$log" | grep -A1 'Trace Time' | sed -n 's/.*with \([0-9.]*\) CPU-seconds.*/\1/p')"$'\n'
  done
  pov=$(printf '%s' "$pov_times" | median)
  pov_cpu=$(printf '%s' "$pov_cpus" | median)
  zs_times="" zs_cpus=""
  for _ in $(seq "$REPEAT"); do
    stats=$("$ZS" render "$scene" -o "$OUT/$s.png" --threads "$THREADS" --stats --no-progress | tr -d '\n')
    # wall: setup (Embree build, coherent restriction) + pixel loop; CPU: the pixel loop's
    zs_times+="$(printf '%s' "$stats" | sed -n 's/.*"setup_seconds": \([0-9.e-]*\), "time_seconds": \([0-9.e-]*\).*/\1 \2/p' | awk '{ print $1 + $2 }')"$'\n'
    zs_cpus+="$(printf '%s' "$stats" | sed -n 's/.*"cpu_seconds": \([0-9.e-]*\).*/\1/p')"$'\n'
  done
  zs=$(printf '%s' "$zs_times" | median)
  zs_cpu=$(printf '%s' "$zs_cpus" | median)
  mismatch="—"
  if "$ZS" compare "$scene" --strategies "$STRATEGY" --reference "$REFERENCE" --repeat 1 \
       --width "$CHECK_SIZE" --height "$CHECK_SIZE" --threads "$THREADS" -o "$OUT/compare_$s" >/dev/null 2>"$OUT/compare_$s.log"; then
    mismatch=$(awk -F, 'NR == 2 { printf "%d (%d)", $10 + $11, $12 }' "$OUT/compare_$s/report.csv")
  fi
  ratio=$(awk -v p="$pov" -v z="$zs" 'BEGIN { printf "%.1f", p / z }')
  cpu_ratio=$(awk -v p="$pov_cpu" -v z="$zs_cpu" 'BEGIN { printf "%.1f", p / z }')
  row=$(printf '| %s | %s | %.3f | %.3f | %s | %.3f | %.3f | %s | %s |' "$s" "$degree" "$pov" "$zs" \
    "$ratio" "$pov_cpu" "$zs_cpu" "$cpu_ratio" "$mismatch")
  if [ -n "${FLOOR:-}" ]; then
    floor=$("$FLOOR" "$scene" "${FLOOR_MODE:---wide}" --repeat "$REPEAT" --threads "$THREADS" |
            sed -n 's/^floor *median *\([0-9.]*\) CPU-ms.*/\1/p')
    row+=$(awk -v p="$pov_cpu" -v f="$floor" 'BEGIN { printf " %.3f | %.3f |", p / 10, f / 1000 }')
  fi
  echo "$row"
  if [ -n "${STAGES:-}" ]; then
    # The stages' CPU ms, in stages.sh's order, after the 10× bar and the floor (CPU ms).
    stage_ms=$("$(dirname "$0")/stages.sh" "$scene" "$ZS" | awk -F'|' '/^\| / && $4 ~ /[0-9]/ { printf " %.0f |", $4 }')
    bar_ms=$(awk -v p="$pov_cpu" 'BEGIN { printf "%.0f", 1000 * p / 10 }')
    stage_rows+="| $s | $bar_ms | ${floor:-—} |$stage_ms"$'\n'
  fi
done
if [ -n "${STAGES:-}" ]; then
  echo
  echo "| surface | 10× bar CPU ms | floor CPU ms | restriction | isolation, refinement | clip, traversal | camera, tile loop | normals, shading | image output | kernel | start-up, other | whole process |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  printf '%s' "$stage_rows"
fi
echo "(images and scenes in $OUT)" >&2
