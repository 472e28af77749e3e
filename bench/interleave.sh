#!/usr/bin/env bash
# bench/interleave.sh — CPU seconds of `zeroset render` under several configurations, run in
# turn (A B C A B C …) so that a loaded machine's drift falls on all of them alike; prints the
# median of REPEAT runs per configuration, with every run's figure.
#
#   bench/interleave.sh SCENE.toml "BINARY [VAR=VALUE …]" "BINARY [VAR=VALUE …]" …
#
# e.g. an old binary against the new one with and without bricks (geom/bricks):
#   bench/interleave.sh scene.toml "/tmp/old/zeroset" "build/release/zeroset" \
#       "build/release/zeroset ZS_BRICKS=0"
# Environment: REPEAT (3), THREADS (2), EXTRA (more render options, e.g. "--width 512").
# The CPU figure is --stats cpu_seconds (the pixel loop, all threads). Embree's ISA is pinned.
set -euo pipefail
REPEAT=${REPEAT:-3}
THREADS=${THREADS:-2}
export ZS_EMBREE_CONFIG=${ZS_EMBREE_CONFIG:-isa=avx2}
scene=$1
shift
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A runs
for _ in $(seq "$REPEAT"); do
  i=0
  for cfg in "$@"; do
    read -r -a words <<<"$cfg"
    # shellcheck disable=SC2086
    c=$(env "${words[@]:1}" "${words[0]}" render "$scene" -o "$out/$i.png" --threads "$THREADS" \
          --stats --no-progress ${EXTRA:-} 2>/dev/null | tr -d '\n' |
        sed -n 's/.*"cpu_seconds": \([0-9.e-]*\).*/\1/p')
    runs[$i]+="$c "
    i=$((i + 1))
  done
done
i=0
for cfg in "$@"; do
  # shellcheck disable=SC2086
  median=$(printf '%s\n' ${runs[$i]} | sort -g |
           awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }')
  echo "$(basename "$scene" .toml) | $cfg | $median | ${runs[$i]}"
  i=$((i + 1))
done
