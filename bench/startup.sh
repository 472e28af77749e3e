#!/usr/bin/env bash
# Process start-up of zeroset (issue 8): wall time of whole commands, for one binary or two
# (before/after) interleaved round by round, since the machine is shared. Prints the median
# of ROUNDS × RUNS runs of each command per binary.
#   bench/startup.sh build/release/zeroset [OTHER_BINARY] [ROUNDS] [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
command -v hyperfine >/dev/null || { echo "startup.sh: needs hyperfine (apt-get install hyperfine)" >&2; exit 2; }
a=$1; b=${2:-}; rounds=${3:-3}; runs=${4:-10}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
commands=(
  "--version"
  "info bench/scenes/kummer.toml"
  "povray bench/scenes/kummer.toml -o $out/k.pov"
  "render tests/scenes/tiny.toml -o $out/tiny.png --no-progress"
  "render tests/scenes/tiny.toml -o $out/tiny.exr --no-progress"
  "render bench/scenes/kummer.toml -o $out/k.png --no-progress"
)
binaries=("$a"); [[ -n "$b" ]] && binaries+=("$b")
for ((r = 0; r < rounds; ++r)); do
  for c in "${!commands[@]}"; do
    for i in "${!binaries[@]}"; do
      # -i: `--version` is not an option of zeroset (exit 2): it measures the start alone.
      hyperfine -N -i -w 1 -r "$runs" --export-json "$out/$r-$c-$i.json" \
        "${binaries[$i]} ${commands[$c]}" >/dev/null 2>&1
    done
  done
done
python3 - "$out" "$rounds" "${#binaries[@]}" "${binaries[@]}" -- "${commands[@]}" <<'PY'
import json, statistics, sys
out, rounds, nb = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
binaries = sys.argv[4:4 + nb]
commands = sys.argv[4 + nb + 1:]
head = "| command | " + " | ".join(f"{b} median ms" for b in binaries)
head += " | ratio |" if nb == 2 else " |"
print(head)
print("|---" * (len(binaries) + 1 + (nb == 2)) + "|")
for c, cmd in enumerate(commands):
    med = []
    for i in range(nb):
        times = []
        for r in range(rounds):
            times += json.load(open(f"{out}/{r}-{c}-{i}.json"))["results"][0]["times"]
        med.append(statistics.median(times) * 1000)
    shown = cmd.replace(out + "/", "")
    row = f"| `{shown}` | " + " | ".join(f"{m:.0f}" for m in med)
    row += f" | {med[0] / med[1]:.1f}× |" if nb == 2 else " |"
    print(row)
PY
