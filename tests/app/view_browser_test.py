#!/usr/bin/env python3
"""`zeroset view` in a real browser: Debian's headless Chromium driven over the DevTools
protocol (python3-websocket; no npm, CI has no network but Debian's archive). Loads the page,
drags across the canvas, moves a slider, switches strategy and turns a heat map on, and asserts
after each that the frame (the canvas pixels) and the live figures changed; then Save scene and
Render write their files, and the catalogue menu switches surfaces. The coarse frames' size
(zsView.coarseSide) is checked with fixed inputs, and the drag's coarse frames against its
bounds; nothing is timed. Keeps a screenshot in OUTPUT_DIR (tests/app/view_cdp.py drives the
browser). Usage: view_browser_test.py ZEROSET OUTPUT_DIR. Exit 77 (skip) when chromium or
python3-websocket is absent, unless ZS_NO_SKIPS=1 (then 1)."""
import base64
import json
import os
import shutil
import signal
import sys
import tempfile
import time


def skip(why):
    print(f"SKIP: {why}")
    sys.exit(1 if os.environ.get("ZS_NO_SKIPS") == "1" else 77)


try:
    import view_cdp  # beside this file; needs python3-websocket
except ImportError:
    skip("python3-websocket is not installed (scripts/setup installs it)")

CHROMIUM = view_cdp.find_chromium()
if not CHROMIUM:
    skip("chromium is not installed (scripts/setup installs it)")


def check_coarse_side(check, coarse_side, cdp):
    """zsView.coarseSide (the coarse frames' longer side, docs/view.md) with fixed inputs for the
    512² canvas: from `side` after a frame of `ms`, the side 25 ms allows is side·√(25/ms)."""
    # Fast: a quarter of the way to that side (128·√(25/7) = 242), rounded up to 8; at least 8.
    check(coarse_side(128, 7) == 160, f"7 ms at 128 grows a quarter of the way to 242: {coarse_side(128, 7)}")
    check(coarse_side(256, 22) == 264, f"22 ms at 256 (273 allowed) grows by 8: {coarse_side(256, 22)}")
    # Slow: at once to that side, rounded down to 8 (512·√(25/100) = 256, 512·√(25/31) = 459.8).
    check(coarse_side(512, 100) == 256, f"100 ms at 512 shrinks at once to 256: {coarse_side(512, 100)}")
    check(coarse_side(512, 31) == 456, f"31 ms at 512 shrinks at once to 456: {coarse_side(512, 31)}")
    # Between the target (25 ms) and the budget (30 ms), and growth under 8 px: held.
    held = [coarse_side(256, ms) for ms in (24, 25, 27, 30)]
    check(held == [256] * 4, f"24, 25, 27, 30 ms at 256 hold it: {held}")
    # Clamped at both ends.
    ends = [coarse_side(128, 1000), coarse_side(200, 1000), coarse_side(512, 1), coarse_side(504, 5),
            coarse_side(4, 1, 4, 16), coarse_side(16, 1000, 4, 16)]
    check(ends == [128, 128, 512, 512, 16, 4], f"clamped to [128, 512] and [4, 16]: {ends}")
    # Over a grid: multiples of 8 in range, growing only under 25 ms and shrinking only over 30.
    grid = json.loads(cdp.evaluate(
        "JSON.stringify([...Array(49).keys()].flatMap((k) => [1, 5, 10, 20, 27, 30, 40, 80, 200]"
        ".map((ms) => [128 + 8 * k, ms, zsView.coarseSide(128 + 8 * k, ms, 128, 512)])))"))
    bad = [(side, ms, r) for side, ms, r in grid
           if r % 8 or not 128 <= r <= 512 or (ms < 25 and r < side) or (ms > 30 and r > side)
           or (25 <= ms <= 30 and r != side) or (ms > 30 and side > 128 and r >= side)]
    check(not bad, f"multiples of 8 in [128, 512], the right way from side, ms: {bad[:5]}")
    # Frames costing 3 ms plus 120 ms per 512² (so 25 ms at 219²) from the start at 128: the side
    # rises and then stays, below 30 ms; three times the cost per pixel, it shrinks at once and stays.
    walk = json.loads(cdp.evaluate(
        "JSON.stringify((() => { const out = []; let side = 128;"
        " for (let k = 0; k < 60; k++) { const per = k < 30 ? 120 : 360; out.push(side);"
        " side = zsView.coarseSide(side, 3 + per * (side / 512) ** 2, 128, 512); } return out; })())"))
    rising, steady, slower = walk[:30], walk[20:30], walk[31:]
    cost = lambda side, per: 3 + per * (side / 512) ** 2
    check(all(a <= b for a, b in zip(rising, rising[1:])) and len(set(steady)) == 1 and
          21 <= cost(steady[0], 120) <= 30, f"settles without oscillating near 25 ms: {rising}")
    check(len(set(slower)) == 1 and slower[0] < steady[0] and cost(slower[0], 360) <= 30 and
          walk[30] == steady[0], f"three times slower: shrinks at once and stays: {walk[30:]}")
    # The side is the longer one; the other keeps the canvas's aspect (512 × 341: 3:2).
    dims = json.loads(cdp.evaluate("JSON.stringify([zsView.coarseDims(256, 512, 256), zsView.coarseDims(128, 512, 341),"
                                   " zsView.coarseDims(200, 300, 512), zsView.coarseDims(8, 512, 16)])"))
    check(dims == [[256, 128], [128, 85], [117, 200], [8, 1]], f"coarse frames keep the canvas's aspect: {dims}")


def main():
    zeroset, output = os.path.abspath(sys.argv[1]), sys.argv[2]
    os.makedirs(output, exist_ok=True)
    work = tempfile.mkdtemp(prefix="zeroset_view_browser_")
    server, banner, url = view_cdp.start_view(zeroset, "kummer", work)
    browser = None
    failures = []

    def check(condition, what):
        print(("ok   " if condition else "FAIL ") + what)
        if not condition:
            failures.append(what)

    try:
        check(url is not None, f"one URL line: {banner!r}")
        if not url:
            return 1
        browser, cdp = view_cdp.start_chromium(CHROMIUM, os.path.join(work, "profile"))
        check(cdp is not None, "chromium's DevTools endpoint")
        if cdp is None:
            return 1
        cdp.call("Page.navigate", url=url)

        def settled(after_frames):
            """Waits for a refined frame drawn after `after_frames` and nothing in flight."""
            return view_cdp.settled(cdp, after_frames)

        def coarse_side(side, roundtrip_ms, low=128, high=512):
            return cdp.evaluate(f"zsView.coarseSide({side}, {roundtrip_ms}, {low}, {high})")

        def pixels():
            return cdp.evaluate("document.getElementById('frame').toDataURL('image/png')")

        state = settled(0)
        first = pixels()
        check(state["g"]["ms"] > 0 and state["g"]["mrays"] > 0 and state["g"]["evals"] > 0,
              f"live figures after loading: {state['g']}")

        check_coarse_side(check, coarse_side, cdp)

        # Drag across the canvas with the left button: the trackball turns the surface.
        cdp.evaluate("zsView.trace = {inputs: [], frames: []}")
        rect = view_cdp.canvas_rect(cdp)
        x0, y0 = rect["x"] + rect["width"] * 0.35, rect["y"] + rect["height"] * 0.5
        cdp.call("Input.dispatchMouseEvent", type="mousePressed", x=x0, y=y0, button="left", clickCount=1)
        for k in range(1, 11):
            cdp.call("Input.dispatchMouseEvent", type="mouseMoved", x=x0 + 12 * k, y=y0 - 4 * k, button="left")
            time.sleep(0.03)
        # Then moves back to back, faster than frames come: those that come while a coarse frame
        # is out wait for it, and the newest is drawn next (none is lost, none cancels the rest).
        for k in range(1, 11):
            cdp.call("Input.dispatchMouseEvent", type="mouseMoved", x=x0 + 120 - 3 * k, y=y0 - 40, button="left")
        deadline = time.time() + 90
        while cdp.evaluate("zsView.busy") and time.time() < deadline:
            time.sleep(0.05)
        trace = json.loads(cdp.evaluate("JSON.stringify(zsView.trace)"))
        check(trace["inputs"] and max(f["inputs"] for f in trace["frames"]) == len(trace["inputs"]),
              f"the drag's last move was drawn before the button was released: {len(trace['inputs'])} moves, "
              f"frames with {[f['inputs'] for f in trace['frames']]}")
        cdp.call("Input.dispatchMouseEvent", type="mouseReleased", x=x0 + 90, y=y0 - 40, button="left", clickCount=1)
        state = settled(state["f"])
        turned = pixels()
        check(turned != first, "the drag changed the frame")
        trace = json.loads(cdp.evaluate("JSON.stringify(zsView.trace)"))
        cdp.evaluate("zsView.trace = null")
        sizes = [(f["width"], f["height"]) for f in trace["frames"] if f["coarse"]]
        check(sizes and all(128 <= w <= 512 and w == h and w % 8 == 0 for w, h in sizes),
              f"the drag's coarse frames are square, multiples of 8 in [128, 512]: {sizes}")

        # The mu slider: the nodes open.
        cdp.evaluate("(() => { const s = document.querySelector('input[data-param=mu]'); s.value = 0.9;"
                     " s.dispatchEvent(new Event('input')); })()")
        before = state
        state = settled(state["f"])
        moved = pixels()
        check(moved != turned, "moving the mu slider changed the frame")
        check(state["g"] != before["g"], "moving the slider changed the figures")

        # sturm (a polynomial entry's default) → march-bisect: another cost per ray.
        check(cdp.evaluate("document.getElementById('strategy').value") == "sturm",
              "kummer opens with sturm")
        cdp.evaluate("(() => { const s = document.getElementById('strategy'); s.value = 'march-bisect';"
                     " s.dispatchEvent(new Event('change')); })()")
        before = state
        state = settled(state["f"])
        check(abs(state["g"]["evals"] - before["g"]["evals"]) > 0.1,
              f"switching to march-bisect changed evals/ray: {before['g']['evals']} → {state['g']['evals']}")

        def screenshot(name):
            path = os.path.join(output, name)
            with open(path, "wb") as f:
                f.write(base64.b64decode(cdp.call("Page.captureScreenshot", format="png")["data"]))
            print(f"screenshot: {path}")

        screenshot("view_browser.png")

        # The heat map of evaluations per pixel.
        cdp.evaluate("(() => { const s = document.getElementById('heat'); s.value = 'evals';"
                     " s.dispatchEvent(new Event('change')); })()")
        state = settled(state["f"])
        heat = pixels()
        check(heat != moved, "the heat map changed the frame")

        screenshot("view_browser_heat.png")

        def wait_status(prefix, seconds=300):
            deadline = time.time() + seconds
            while time.time() < deadline:
                text = cdp.evaluate("document.getElementById('status').textContent")
                if text.startswith(prefix):
                    return text
                time.sleep(0.2)
            return cdp.evaluate("document.getElementById('status').textContent")

        # Save scene and Render write their files beside the server (its working directory).
        cdp.evaluate("document.getElementById('save').click()")
        text = wait_status("saved: ")
        check(text == "saved: " + os.path.join(work, "kummer_view.toml") and
              os.path.exists(os.path.join(work, "kummer_view.toml")), f"Save scene wrote the TOML: {text!r}")
        cdp.evaluate("document.getElementById('render').click()")
        text = wait_status("rendered: ")
        check(text == "rendered: " + os.path.join(work, "kummer_view.png") and
              os.path.exists(os.path.join(work, "kummer_view.png")), f"Render wrote the image: {text!r}")

        # The catalogue browser switches surfaces.
        cdp.evaluate("(() => { const s = document.getElementById('catalogue'); s.value = 'torus';"
                     " s.dispatchEvent(new Event('change')); })()")
        deadline = time.time() + 60
        while time.time() < deadline and cdp.evaluate("document.getElementById('label').textContent") != "torus":
            time.sleep(0.1)
        state = settled(state["f"])
        check(cdp.evaluate("document.getElementById('label').textContent") == "torus" and pixels() != heat,
              "the catalogue menu switched to the torus and its frame")
        exceptions = [e for e in cdp.events if e.get("method") == "Runtime.exceptionThrown"]
        check(not exceptions, f"no uncaught exceptions on the page: {exceptions[:1]}")
    finally:
        if browser:
            browser.kill()
            browser.wait()
        server.send_signal(signal.SIGTERM)
        code = server.wait(timeout=60)
        check(code == 0, f"zeroset view stopped cleanly on SIGTERM (exit {code})")
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
