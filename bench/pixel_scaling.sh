#!/bin/sh
# Render time against pixel count (issue 8: cost linear in pixels). For each scene and size,
# the median of REPEAT runs of `zeroset render --stats`'s pixel-loop time (time_seconds), 2
# threads, Embree pinned to AVX2; prints a Markdown table with ns per pixel.
#   bench/pixel_scaling.sh [ZEROSET] [REPEAT]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
zeroset=${1:-$here/../build/release/zeroset}
repeat=${2:-3}
export ZS_EMBREE_CONFIG=${ZS_EMBREE_CONFIG:-isa=avx2}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| scene | pixels | median pixel-loop s | ns / pixel | rays |"
echo "|---|---:|---:|---:|---:|"
for scene in kummer bunny; do
  for size in 256 512 1024 2048; do
    times=""
    for k in $(seq "$repeat"); do
      "$zeroset" render "$here/scenes/$scene.toml" -o "$out/x.png" --width "$size" --height "$size" \
        --threads 2 --stats --no-progress >"$out/s.json"
      times="$times $(sed -n 's/.*"time_seconds": \([0-9.]*\).*/\1/p' "$out/s.json")"
    done
    rays=$(sed -n 's/^ *"rays": \([0-9]*\),.*/\1/p' "$out/s.json")
    median=$(echo "$times" | tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}')
    awk -v s="$scene" -v n="$size" -v m="$median" -v r="$rays" \
      'BEGIN{printf "| %s | %d² | %.4f | %.0f | %d |\n", s, n, m, m*1e9/(n*n), r}'
  done
done
