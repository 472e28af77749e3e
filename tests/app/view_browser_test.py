#!/usr/bin/env python3
"""`zeroset view` in a real browser: Debian's headless Chromium driven over the DevTools
protocol (python3-websocket; no npm, CI has no network but Debian's archive). Loads the page,
drags across the canvas, moves a slider, switches strategy and turns a heat map on, and asserts
after each that the frame (the canvas pixels) and the live figures changed; then Save scene and
Render write their files, and the catalogue menu switches surfaces. Keeps a screenshot in
OUTPUT_DIR; tests/app/view_cdp.py drives the browser. Usage: view_browser_test.py ZEROSET
OUTPUT_DIR. Exit 77 (skip) when chromium or python3-websocket is absent, unless ZS_NO_SKIPS=1
(then 1)."""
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

        def pixels():
            return cdp.evaluate("document.getElementById('frame').toDataURL('image/png')")

        state = settled(0)
        first = pixels()
        check(state["g"]["ms"] > 0 and state["g"]["mrays"] > 0 and state["g"]["evals"] > 0,
              f"live figures after loading: {state['g']}")

        # Drag across the canvas with the left button: the trackball turns the surface.
        rect = view_cdp.canvas_rect(cdp)
        x0, y0 = rect["x"] + rect["width"] * 0.35, rect["y"] + rect["height"] * 0.5
        cdp.call("Input.dispatchMouseEvent", type="mousePressed", x=x0, y=y0, button="left", clickCount=1)
        for k in range(1, 11):
            cdp.call("Input.dispatchMouseEvent", type="mouseMoved", x=x0 + 12 * k, y=y0 - 4 * k, button="left")
            time.sleep(0.03)
        cdp.call("Input.dispatchMouseEvent", type="mouseReleased", x=x0 + 120, y=y0 - 40, button="left", clickCount=1)
        state = settled(state["f"])
        turned = pixels()
        check(turned != first, "the drag changed the frame")

        # The mu slider: the nodes open.
        cdp.evaluate("(() => { const s = document.querySelector('input[data-param=mu]'); s.value = 0.9;"
                     " s.dispatchEvent(new Event('input')); })()")
        before = state
        state = settled(state["f"])
        moved = pixels()
        check(moved != turned, "moving the mu slider changed the frame")
        check(state["g"] != before["g"], "moving the slider changed the figures")

        # march-bisect → sturm: another cost per ray.
        cdp.evaluate("(() => { const s = document.getElementById('strategy'); s.value = 'sturm';"
                     " s.dispatchEvent(new Event('change')); })()")
        before = state
        state = settled(state["f"])
        check(abs(state["g"]["evals"] - before["g"]["evals"]) > 0.1,
              f"switching to sturm changed evals/ray: {before['g']['evals']} → {state['g']['evals']}")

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
