#!/usr/bin/env bash
# bench/view_fps.sh — `zeroset view`'s frame rate and input-to-frame latency, measured over HTTP
# as the page asks for frames (app/view; docs/view.md).
#
#   bench/view_fps.sh [ZEROSET_BINARY]        (default build/release/zeroset)
#
# Starts `zeroset view` on a free loopback port and, for every catalogue surface (POST /open),
# asks for FRAMES coarse frames (coarse=1: the page's previews) of SIZE² pixels at 1 sample with
# the scene's strategy (or STRATEGY), each with another trackball drag from the entry's camera
# (so each is a new view of the scene built once), one request at a time as the page sends them,
# over one kept-alive connection as the page's fetch. Per surface: fps = frames / wall time, and the
# latency from sending the request to the last byte of the frame (median and max): what a drag
# waits for. Also the same at SIZE/4 (for 512, the page's smallest coarse frames; docs/view.md).
# The server's pixel-loop time (X-Ms) and the render's setup before it (X-Setup-Ms) are shown
# beside the wall time.
# Environment: SIZE (512), FRAMES (10), THREADS (all cores), SURFACES (every catalogue id),
# STRATEGY (the scene's own; `sturm` for the issue's "default exact strategy": the strategy
# menu's choice, which non-polynomial entries refuse with a 400 and are then skipped),
# SHADOWS (the scene's own; 0 or 1: the page's shadows toggle).
set -euo pipefail
ZS=${1:-build/release/zeroset}
SIZE=${SIZE:-512}
FRAMES=${FRAMES:-10}
THREAD_FLAG=()
[ -n "${THREADS:-}" ] && THREAD_FLAG=(--threads "$THREADS")
OUT=$(mktemp -d)
"$ZS" view sphere --no-open --port 0 "${THREAD_FLAG[@]}" >"$OUT/url" 2>"$OUT/log" &
PID=$!
trap 'kill -TERM $PID 2>/dev/null; wait $PID 2>/dev/null; rm -rf "$OUT"' EXIT
for _ in $(seq 100); do [ -s "$OUT/url" ] && break; sleep 0.1; done
URL=$(sed 's/^zeroset view: //' "$OUT/url") SIZE=$SIZE FRAMES=$FRAMES SURFACES=${SURFACES:-} \
  STRATEGY=${STRATEGY:-} SHADOWS=${SHADOWS:-} python3 - <<'PY'
import http.client, json, os, statistics, time, urllib.parse
url = urllib.parse.urlparse(os.environ["URL"])
token = urllib.parse.parse_qs(url.query)["token"][0]
size, frames = int(os.environ["SIZE"]), int(os.environ["FRAMES"])
# What every frame asks for beyond the scene's own: the strategy, the shadows toggle.
asked = {key.lower(): os.environ[key] for key in ("STRATEGY", "SHADOWS") if os.environ.get(key)}
# One connection kept alive, as the page's fetch keeps one.
connection = http.client.HTTPConnection(url.hostname, url.port, timeout=600)

class Refused(Exception):
    pass

def call(path, query, method="GET"):
    query = dict(query, token=token)
    start = time.perf_counter()
    connection.request(method, f"{path}?{urllib.parse.urlencode(query)}",
                       body=b"" if method == "POST" else None)
    r = connection.getresponse()
    body = r.read()
    if r.status != 200:
        raise Refused(f"{r.status}: {body[:200]!r}")
    return time.perf_counter() - start, r.headers, body

scene = json.loads(call("/scene", {})[2])
surfaces = os.environ.get("SURFACES", "").split() or scene["catalogue"]
print(f"| surface | {size}² fps | latency median / max ms | pixel loop ms | setup ms | {size // 4}² fps | latency median ms |")
print("|---|---|---|---|---|---|---|")
for surface in surfaces:
    call("/open", {"id": surface}, "POST")
    row = [surface]
    for side in (size, size // 4):
        coarse = {"coarse": 1, **asked}
        try:
            call("/frame", {"width": side, "height": side, "samples": 1, **asked})  # builds the scene once
        except Refused:
            row = None
            break
        walls, loops, setups = [], [], []
        for k in range(frames):
            drag = f"0,0,{0.02 * (k + 1)},{0.01 * (k + 1)}"
            wall, headers, _ = call("/frame", {"width": side, "height": side, "samples": 1, "turn": drag, **coarse})
            walls.append(wall)
            loops.append(float(headers["X-Ms"]))
            setups.append(float(headers["X-Setup-Ms"]))
        fps = frames / sum(walls)
        if side == size:
            row += [f"{fps:.1f}", f"{1e3 * statistics.median(walls):.0f} / {1e3 * max(walls):.0f}",
                    f"{statistics.median(loops):.0f}", f"{statistics.median(setups):.0f}"]
        else:
            row += [f"{fps:.1f}", f"{1e3 * statistics.median(walls):.0f}"]
    if row is None:
        print(f"| {surface} | (refused: {asked.get('strategy')}) |", flush=True)
        continue
    print("| " + " | ".join(row) + " |", flush=True)
PY
