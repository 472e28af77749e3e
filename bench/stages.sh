#!/usr/bin/env bash
# bench/stages.sh: where one frame's CPU time goes, stage by stage — the figure issue 16 asks
# for beside the floor (zs_bench_floor). It renders SCENE on one thread under `perf record`,
# sums the self time of each function into the pipeline stage it belongs to (the patterns
# below, first match wins), and prints each stage's share, CPU ms and ns per ray, with the
# render's own CPU seconds and ray count from --stats.
#
#   bench/stages.sh [SCENE.toml] [ZEROSET]     (default bench/scenes/kummer.toml, build/release/zeroset)
#   env: FREQ (perf's sampling rate, 4000), ARGS (more render arguments, e.g. "--strategy sturm")
#
# One thread, the whole process: start-up, the PNG and the exit are stages too (the kernel's
# page faults and the libraries' start-up among them). perf's cpu-clock samples carry their
# period in nanoseconds, so the shares are shares of the process's CPU time. The stages are a
# function's own time, not its callees'; the patterns decide where each function belongs (zlib's
# and libpng's unnamed functions by their library). A PNG render's sRGB codes are made in the
# pixel loop (write_pixel, srgb8 inlined), so they count in the tile loop's stage.
# Needs `perf` (Debian: linux-perf).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${1:-$root/bench/scenes/kummer.toml}
zeroset=${2:-$root/build/release/zeroset}
freq=${FREQ:-4000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# shellcheck disable=SC2086
perf record -q -o "$work/perf.data" -F "$freq" "$zeroset" render "$scene" -o "$work/out.png" \
  --threads 1 --stats ${ARGS:-} > "$work/stats.json" 2> "$work/stderr" || {
  cat "$work/stderr" >&2
  exit 1
}
cpu=$(grep -o '"cpu_seconds": [0-9.]*' "$work/stats.json" | head -1 | awk '{print $2}')
rays=$(grep -o '"rays": [0-9]*' "$work/stats.json" | head -1 | awk '{print $2}')
# By library and symbol: zlib's and libpng's functions have no symbols in Debian's builds, so
# their samples are told by the library.
perf report -q -i "$work/perf.data" --no-children --sort dso,symbol --stdio 2> /dev/null > "$work/report"
# cpu-clock's period is in nanoseconds: the event count is the process's CPU time.
events=$(perf report -i "$work/perf.data" --stdio 2> /dev/null | awk '/Event count/ && !seen { print $NF; seen = 1 }')

awk -v cpu="$cpu" -v rays="$rays" -v events="$events" '
BEGIN {
  n = 0
  stage[++n] = "restriction (coherent rows and pixels, pencils, trimming)"
  pattern[n] = "CoherentRestriction|LinePencil|fit_sum|trim_restriction|row_sums|restrict_row|Tile::sources|Pixel::restrict|shift_and_scale|CoherentShadow|chebyshev|restrict_to_ray|jet_coefficients|Jet<|Pixel::found|PencilSum|shifted_restriction|RowSums|PixelSums"
  stage[++n] = "isolation and refinement (certificates, Sturm, Illinois, march)"
  pattern[n] = "isolate|halve<|first_chunk|bernstein|certain_|Sturm|illinois|solve_chunk|any_chunk|fill_lanes|roots_restricted|hinted|RayPolynomial|Descartes|refine|with_fixed_degree|nearly_vanishes|horner|March|march|multisect|Bracket|Batch|batch|Eval|ray_batch|ToMS|toms|bisect|newton|UniformBrackets|expr::.*Frame|EvalD|EvalF"
  stage[++n] = "clip and traversal (bounds, packets, object list)"
  pattern[n] = "ClipRays|local_quer|first_hits|occluded_many|intersect_wide|occluded_wide|intersect_implicits|occluded_packet|intersect_packet|EmbreeScene|ObjectList|first_in|occluded_in|first_hit|occluded|accepted_t|Bounds|search|BrickSpans|for_each_run|prepare_wide"
  stage[++n] = "camera rays and the tile loop"
  pattern[n] = "Camera::ray|CameraPacket|render_tile|write_pixel|add_sample|Film|PixelSum|tbb|Tile::Tile|^zs::render$"
  stage[++n] = "normals and shading (gradients, lights, shadow rays made)"
  pattern[n] = "PacketShader|lit_point|surface|Gradient|implicit_point|light_ray|[Pp]hong|shade|normal|offset_distance|pow|exp|Shading|Material|environment|add_light|is_finite"
  stage[++n] = "image output (sRGB, PNG)"
  pattern[n] = "srgb|png|deflate|zlib|crc|adler|Png|write_image"
  stage[++n] = "kernel (page faults, scheduling)"
  pattern[n] = "^\\[k\\]"
  stage[++n] = "start-up, libraries, other"
  pattern[n] = "."
}
{
  share = $1; sub(/%/, "", share)
  symbol = $0; sub(/^ *[0-9.]+% +/, "", symbol)
  dso = symbol; sub(/ .*/, "", dso); sub(/^[^ ]+ +/, "", symbol)
  if (dso ~ /^(libz|libpng)/) symbol = "zlib " symbol
  kernel = symbol ~ /^\[k\]/
  sub(/^\[[.k]\] +/, "", symbol)
  sub(/[ \t]+-[ \t]+-[ \t]*$/, "", symbol)  # the empty columns perf prints after the name
  for (i = 1; i <= n; ++i) {
    if ((i == n - 1 && kernel) || (i != n - 1 && !kernel && symbol ~ pattern[i]) || i == n) {
      total[i] += share
      break
    }
  }
  all += share
}
END {
  process = 1e-9 * events
  printf "%s: %d rays; render CPU %.3f s (--stats, one thread), process CPU %.3f s (perf)\n", FILENAME == "" ? "" : "frame", rays, cpu, process
  printf "| stage | share of the process | CPU ms | ns per ray |\n|---|---:|---:|---:|\n"
  for (i = 1; i <= n; ++i) {
    ms = 1e3 * process * total[i] / all
    printf "| %s | %.1f %% | %.1f | %.1f |\n", stage[i], 100 * total[i] / all, ms, 1e6 * ms / rays
  }
  printf "| whole process | 100 %% | %.1f | %.1f |\n", 1e3 * process, 1e9 * process / rays
}' "$work/report"
