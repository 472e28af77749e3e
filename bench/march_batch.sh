#!/usr/bin/env bash
# The batched march (bench/HISTORY.md, "SIMD tape"): renders each scene with an old and a new
# zeroset binary, interleaved (old, new, new, old, …), REPEAT times, and prints the median CPU
# seconds of the pixel loop (--stats cpu_seconds) of each and their ratio. It also checks that
# both binaries write the same pixels (idiff -fail 0 on the EXR: colour, depth and normal AOVs;
# the files differ in their DateTime) and report the same work (evaluations, steps, refinement
# iterations, brackets, hits: the same samples, brackets and refinements).
#
#   bench/march_batch.sh OLD_ZEROSET NEW_ZEROSET [REPEAT]     (default REPEAT=3)
#   SCENES="bench/scenes/march_gyroid.toml …" STRATEGY=march-illinois bench/march_batch.sh …
set -euo pipefail
old=${1:?old zeroset binary}
new=${2:?new zeroset binary}
repeat=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
scenes=${SCENES:-"$here/scenes/march_gyroid.toml $here/scenes/march_schwarz_p.toml
  $here/scenes/march_smooth_union.toml $here/scenes/march_rounded_box.toml
  $here/scenes/march_kummer.toml"}
extra=()
if [[ -n "${STRATEGY:-}" ]]; then extra+=(--strategy "$STRATEGY"); fi
if [[ -n "${PRECISION:-}" ]]; then extra+=(--precision "$PRECISION"); fi
export ZS_EMBREE_CONFIG=${ZS_EMBREE_CONFIG:-isa=avx2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cpu() {  # binary scene output → cpu_seconds (the stats JSON kept in output.json)
  "$1" render "$2" -o "$3" --stats --no-progress "${extra[@]}" > "$3.json"
  sed -n 's/.*"cpu_seconds": \([0-9.e+-]*\).*/\1/p' "$3.json"
}
work_counts() {  # stats JSON → the counters that say which samples and brackets were used
  grep -o '"\(evaluations\|steps\|refine_iterations\|brackets\|hits\|misses\)": [0-9]*' "$1" | head -6
}
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

printf '| scene | old cpu s | new cpu s | new/old | same pixels | same work |\n|---|---:|---:|---:|---|---|\n'
for scene in $scenes; do
  name=$(basename "$scene" .toml)
  old_t="" new_t=""
  for ((r = 0; r < repeat; ++r)); do
    if ((r % 2 == 0)); then
      old_t+=" $(cpu "$old" "$scene" "$work/old.exr")"
      new_t+=" $(cpu "$new" "$scene" "$work/new.exr")"
    else
      new_t+=" $(cpu "$new" "$scene" "$work/new.exr")"
      old_t+=" $(cpu "$old" "$scene" "$work/old.exr")"
    fi
  done
  same=no counts=no
  idiff -fail 0 -warn 0 -a "$work/old.exr" "$work/new.exr" > /dev/null 2>&1 && same=yes
  [[ "$(work_counts "$work/old.exr.json")" == "$(work_counts "$work/new.exr.json")" ]] && counts=yes
  o=$(echo "$old_t" | median)
  n=$(echo "$new_t" | median)
  printf '| %s | %s | %s | %.3f | %s | %s |\n' "$name" "$o" "$n" "$(echo "$n / $o" | bc -l)" "$same" "$counts"
done
