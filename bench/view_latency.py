#!/usr/bin/env python3
"""bench/view_latency.py — `zeroset view` in a real browser: frames drawn per second while the
canvas is dragged, the input-to-frame latency and the coarse size the frames settle at, per
catalogue surface (app/view; docs/view.md).

    /usr/bin/python3 bench/view_latency.py [ZEROSET]        (default build/release/zeroset)

Starts `zeroset view --no-open --port 0` and Debian's headless /usr/bin/chromium, driven over
the DevTools protocol (python3-websocket, tests/app/view_cdp.py), on the page. For each surface:
opens it from the catalogue menu (and picks STRATEGY from the strategy menu), waits for the
refined frame, then holds the left button and moves the mouse every 16 ms for DRAG seconds
(Input.dispatchMouseEvent; each call returns when the page has handled the event), releases it.
The page's trace (window.zsView.trace, docs/view.md) gives each move's event.timeStamp and each
frame's draw time and the number of moves its request included. Per surface:
- moves/s: the moves the page handled per second (16 ms apart is 62.5; fewer when the browser
  or the machine is slow);
- frames/s: coarse frames drawn between the first move and the last;
- latency: from a move's timeStamp to the draw of the first frame whose request included it,
  median and max over the moves;
- round trip: request to draw of the drag's coarse frames, median; server ms: of that, the
  render's setup and pixel loop (X-Setup-Ms + X-Ms), median;
- coarse side: the last coarse frame of the drag (the size it settled at), with the range.
Environment: SURFACES (space-separated ids; default every catalogue id), STRATEGY (default the
entry's own; e.g. `sturm`, which the non-polynomial entries refuse: a row says so), DRAG
(seconds, 2), THREADS (zeroset's --threads; default all cores). A Markdown table on stdout,
progress on stderr. A benchmark: nothing is asserted."""
import json
import math
import os
import shutil
import signal
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "app"))
try:
    import view_cdp  # needs python3-websocket: run with Debian's /usr/bin/python3
except ImportError:
    sys.exit("view_latency.py: python3-websocket is missing (scripts/setup; run /usr/bin/python3)")

MOVE_S = 0.016


def log(*what):
    print(*what, file=sys.stderr, flush=True)


def label(cdp):
    return cdp.evaluate("document.getElementById('label').textContent")


def drag(cdp, seconds):
    """Left button down left of the canvas's centre, a move every 16 ms along a sweeping path
    (the trackball's second point keeps moving, so each frame is a new view), released at the
    last point. Returns the page's trace."""
    cdp.evaluate("zsView.trace = {inputs: [], frames: []}")
    rect = view_cdp.canvas_rect(cdp)
    w, h = rect["width"], rect["height"]
    x0, y0 = rect["x"] + 0.3 * w, rect["y"] + 0.5 * h
    cdp.call("Input.dispatchMouseEvent", type="mousePressed", x=x0, y=y0, button="left", clickCount=1)
    start = time.perf_counter()
    x, y = x0, y0
    k = 0
    while True:
        t = k * MOVE_S
        if t > seconds:
            break
        wait = start + t - time.perf_counter()
        if wait > 0:
            time.sleep(wait)
        x = x0 + 0.4 * w * t / seconds + 0.05 * w * math.sin(2 * math.pi * t / 0.5)
        y = y0 + 0.15 * h * math.sin(2 * math.pi * t / 0.7)
        cdp.call("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y, button="left")
        k += 1
        # Behind schedule (a slow dispatch): the next move is the next one due, not a burst.
        k = max(k, math.ceil((time.perf_counter() - start) / MOVE_S))
    trace = cdp.evaluate("JSON.stringify(zsView.trace)")
    cdp.call("Input.dispatchMouseEvent", type="mouseReleased", x=x, y=y, button="left", clickCount=1)
    return json.loads(trace)


def figures(trace):
    """The row's figures from the page's trace of one drag (times in ms, the page's clock)."""
    moves, frames = trace["inputs"], trace["frames"]
    if len(moves) < 2:
        return None
    first, last = moves[0], moves[-1]
    during = [f for f in frames if f["coarse"] and first < f["drawnAt"] <= last]
    latencies = []
    for i, at in enumerate(moves):
        drawn = next((f["drawnAt"] for f in frames if f["inputs"] > i), None)
        if drawn is not None:
            latencies.append(drawn - at)
    sides = [f["width"] for f in during]
    return {
        "moves": len(moves) / ((last - first) / 1e3) if last > first else 0,
        "fps": len(during) / ((last - first) / 1e3) if last > first else 0,
        "latency": (statistics.median(latencies), max(latencies)) if latencies else None,
        "roundtrip": statistics.median(f["drawnAt"] - f["requestedAt"] for f in during) if during else None,
        "server": statistics.median(f["serverMs"] for f in during) if during else None,
        "side": (during[-1]["width"], during[-1]["height"], min(sides), max(sides)) if during else None,
    }


def main():
    zeroset = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/release/zeroset"))
    chromium = view_cdp.find_chromium()
    if not chromium:
        sys.exit("view_latency.py: /usr/bin/chromium is missing (scripts/setup)")
    strategy = os.environ.get("STRATEGY", "")
    seconds = float(os.environ.get("DRAG", "2"))
    extra = ["--threads", os.environ["THREADS"]] if os.environ.get("THREADS") else []
    work = tempfile.mkdtemp(prefix="zeroset_view_latency_")
    server, banner, url = view_cdp.start_view(zeroset, "sphere", work, extra)
    browser = None
    try:
        if not url:
            sys.exit(f"view_latency.py: no URL line from zeroset view: {banner!r}")
        browser, cdp = view_cdp.start_chromium(chromium, os.path.join(work, "profile"))
        if cdp is None:
            sys.exit("view_latency.py: chromium's DevTools did not answer")
        cdp.call("Page.navigate", url=url)
        state = view_cdp.settled(cdp, 0, seconds=120)
        catalogue = cdp.evaluate("[...document.getElementById('catalogue').options].map((o) => o.value)"
                                 ".filter((v) => v)")
        surfaces = os.environ.get("SURFACES", "").split() or catalogue
        print("| surface | moves/s | frames/s | latency median / max ms | round trip ms | server ms | coarse side (range) |")
        print("|---|---|---|---|---|---|---|", flush=True)
        for surface in surfaces:
            if surface not in catalogue:
                sys.exit(f"view_latency.py: {surface!r} is not a catalogue id")
            if label(cdp) != surface:
                view_cdp.choose(cdp, "catalogue", surface)
                deadline = time.time() + 60
                while label(cdp) != surface and time.time() < deadline:
                    time.sleep(0.05)
                state = view_cdp.settled(cdp, state["f"], seconds=120, after_errors=state["e"])
            if strategy and cdp.evaluate("document.getElementById('strategy').value") != strategy:
                errors = state["e"]
                view_cdp.choose(cdp, "strategy", strategy)
                state = view_cdp.settled(cdp, state["f"], seconds=120, after_errors=errors)
                if state["e"] > errors:
                    print(f"| {surface} | (refused: {strategy}) |", flush=True)
                    time.sleep(0.5)  # the refined frame's refusal too, before the next surface
                    state = view_cdp.page_state(cdp)
                    continue
            errors = state["e"]
            log(f"{surface}: dragging for {seconds:g} s")
            trace = drag(cdp, seconds)
            state = view_cdp.settled(cdp, state["f"], seconds=120, after_errors=errors)
            row = figures(trace)
            if state["e"] > errors or row is None:
                print(f"| {surface} | (failed: {state['m'] if state['e'] > errors else 'no moves'}) |", flush=True)
                continue
            latency = f"{row['latency'][0]:.0f} / {row['latency'][1]:.0f}" if row["latency"] else "–"
            roundtrip = f"{row['roundtrip']:.0f} | {row['server']:.0f}" if row["roundtrip"] is not None else "– | –"
            side = (f"{row['side'][0]}×{row['side'][1]} ({row['side'][2]}–{row['side'][3]})"
                    if row["side"] else "–")
            print(f"| {surface} | {row['moves']:.1f} | {row['fps']:.1f} | {latency} | {roundtrip} | {side} |",
                  flush=True)
    finally:
        if browser:
            browser.kill()
            browser.wait()
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=60)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
