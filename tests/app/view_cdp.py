"""`zeroset view` driven in Debian's headless Chromium over the DevTools protocol: what the
browser test (tests/app/view_browser_test.py) and the latency benchmark (bench/view_latency.py)
share. Needs python3-websocket (Debian's /usr/bin/python3; importing this module raises
ImportError without it) and /usr/bin/chromium (find_chromium() is None without it)."""
import json
import os
import re
import subprocess
import time
import urllib.request

import websocket  # python3-websocket


def find_chromium():
    """Debian's chromium, or None."""
    return next((c for c in ("/usr/bin/chromium", "/usr/bin/chromium-browser") if os.access(c, os.X_OK)), None)


class Cdp:
    """One page target's DevTools connection: commands by id, events kept."""

    def __init__(self, url):
        self.ws = websocket.create_connection(url, timeout=60)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")


def start_view(zeroset, surface, cwd, extra=()):
    """Starts `zeroset view SURFACE --no-open --port 0` in cwd: (the process, its URL line, the
    URL or None when the line is not the one URL line docs/view.md promises)."""
    server = subprocess.Popen([zeroset, "view", surface, "--no-open", "--port", "0", *extra], cwd=cwd,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    banner = server.stdout.readline().strip()
    match = re.match(r"zeroset view: (http://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})$", banner)
    return server, banner, match.group(1) if match else None


def start_chromium(chromium, profile):
    """Headless Chromium with a fresh profile in `profile`: (the process, a Cdp of its page, with
    the Runtime and Page domains enabled) or (the process, None) when DevTools did not answer in
    60 s. --no-sandbox: tests may run as root; the rest keep Chromium off the network."""
    browser = subprocess.Popen(
        [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--remote-debugging-port=0", "--window-size=900,700",
         f"--user-data-dir={profile}", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    devtools = None
    deadline = time.time() + 60
    while time.time() < deadline and devtools is None:
        line = browser.stderr.readline()
        if not line and browser.poll() is not None:
            break
        m = re.search(r"DevTools listening on (ws://[^\s]+)", line)
        if m:
            devtools = m.group(1)
    if devtools is None:
        return browser, None
    port = re.match(r"ws://[^:]+:(\d+)/", devtools).group(1)
    targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=30))
    page = next(t for t in targets if t["type"] == "page")
    cdp = Cdp(page["webSocketDebuggerUrl"])
    cdp.call("Runtime.enable")
    cdp.call("Page.enable")
    return browser, cdp


def page_state(cdp):
    """The page's zsView figures as a dict (frames, busy, figures, errors, lastError, the canvas
    width), or None before the page's script ran."""
    s = cdp.evaluate("window.zsView ? JSON.stringify({f: zsView.frames, b: zsView.busy, "
                     "g: zsView.figures, e: zsView.errors, m: zsView.lastError, "
                     "w: document.getElementById('frame').width}) : null")
    return json.loads(s) if s else None


def settled(cdp, after_frames, seconds=90, after_errors=None):
    """Waits for a refined frame (the canvas's width) drawn after `after_frames` with nothing in
    flight for 0.3 s and returns page_state(). A page error raises; with after_errors (the
    page's error count before), an error past it returns the state instead, once the request
    settled (a strategy the surface refuses)."""
    deadline = time.time() + seconds
    while time.time() < deadline:
        s = page_state(cdp)
        if s:
            if after_errors is None and s["e"]:
                raise RuntimeError(f"the page reported an error: {s['m']}")
            if after_errors is not None and s["e"] > after_errors and not s["b"]:
                return s
            if s["f"] > after_frames and not s["b"] and s["g"] and s["g"]["width"] == s["w"]:
                time.sleep(0.3)  # a refine timer may still be pending
                again = json.loads(cdp.evaluate("JSON.stringify({f: zsView.frames, b: zsView.busy})"))
                if not again["b"] and again["f"] == s["f"]:
                    return s
        time.sleep(0.1)
    raise RuntimeError(f"no refined frame within {seconds} s")


def canvas_rect(cdp):
    """The canvas's bounding client rectangle (x, y, width, height, …)."""
    return json.loads(cdp.evaluate("JSON.stringify(document.getElementById('frame').getBoundingClientRect())"))


def choose(cdp, element, value):
    """Sets a <select>'s value and fires its change event, as a user's choice does."""
    cdp.evaluate(f"(() => {{ const s = document.getElementById({json.dumps(element)}); s.value = {json.dumps(value)};"
                 " s.dispatchEvent(new Event('change')); })()")
