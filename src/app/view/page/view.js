// app/view/page/view.js: zeroset view's page. The camera arithmetic (trackball, pan, zoom) is the
// server's (app/view/view_camera): a gesture is sent with the camera it started from, and the
// server's answer becomes the new camera when the gesture ends. At most one frame request is in
// flight: input while a coarse frame is out asks for the newest view when that one is drawn, and
// any other newer request aborts it (the server cancels its render). While input goes on, frames
// are coarse (one sample, sized by coarseSide to come at 30 fps); when it stops, the same view is
// refined.
"use strict";
(() => {
  /// A coarse frame's round trip aimed at (ms) and the budget over which the size shrinks: 30 fps
  /// is 33 ms, and an input waits for the frame out and then for its own (about 1.7 round trips,
  /// measured: bench/view_latency.py), so 25 keeps the median input-to-frame latency under 50.
  const coarseTargetMs = 25, coarseBudgetMs = 30;

  /// The longer side of the next coarse frame after one of `side` took `roundtripMs` from request
  /// to draw, in [min, max]. Pixels ∝ time: the side the target allows is side·√(target/measured).
  /// Over the budget it shrinks at once to that side; under the target it grows a quarter of the
  /// way there, at least 8 and never past it; between the two it holds, so that noise (and the
  /// fixed cost of a request, which the model leaves out) does not make it oscillate. Rounded
  /// down to a multiple of 8, then clamped.
  function coarseSide(side, roundtripMs, min, max) {
    const ideal = side * Math.sqrt(coarseTargetMs / Math.max(roundtripMs, 1e-3));
    const down8 = (x) => Math.floor(x / 8) * 8;
    let next = side;
    if (roundtripMs > coarseBudgetMs) next = down8(ideal);
    else if (down8(ideal) > side) next = Math.min(down8(ideal), Math.ceil((side + Math.max(8, (ideal - side) / 4)) / 8) * 8);
    return Math.min(max, Math.max(min, next));
  }

  /// A coarse frame's [width, height] for a longer side of `side` and a canvas of width × height:
  /// the canvas's aspect, each at least 1.
  const coarseDims = (side, width, height) =>
    [width, height].map((n) => Math.max(1, Math.round((n * side) / Math.max(width, height))));

  const token = new URLSearchParams(location.search).get("token") || "";
  const canvas = document.getElementById("frame");
  const context = canvas.getContext("2d");
  const $ = (id) => document.getElementById(id);
  const state = {
    scene: null,          // GET /scene
    camera: null,         // {eye, target, up}: the committed camera
    gesture: null,        // {kind: "turn"|"pan", a: [x, y], b: [x, y]}
    params: {},           // name → value
    strategy: "", shadows: true, heat: "none",
    loads: 0,             // scenes loaded (a catalogue switch is a new one)
  };
  // What the browser test and bench/view_latency.py read: frames drawn, the last figures, whether
  // a request is out, errors; `inputs`, the view-changing input events so far (drag
  // moves, wheel, sliders). `trace`, null unless a client sets it to {inputs: [], frames: []}:
  // then each such input's event.timeStamp is pushed to trace.inputs and each frame asked for
  // after it and drawn to trace.frames as {inputs (how many of trace.inputs its request
  // included), requestedAt, drawnAt, width, height, coarse, serverMs (X-Setup-Ms + X-Ms)}
  // (performance.now() milliseconds, the clock of event.timeStamp).
  const stats = (window.zsView = { frames: 0, figures: null, busy: false, errors: 0, lastError: "", inputs: 0,
                                   trace: null, coarseSide, coarseDims });
  let inflight = null;    // {controller, coarse} of the frame request out
  let pending = false;    // input came while a coarse frame was out: ask again when it is drawn
  let refineTimer = 0;
  // The coarse frames' longer side, adapted to their round trip for one surface and setting.
  const coarseScale = { key: "", side: 0 };

  const api = (path, query, options = {}) =>
    fetch(`${path}?${query.toString()}`, { ...options, headers: { "X-Token": token } });

  function status(text, error = false) {
    $("status").textContent = text;
    $("status").className = error ? "error" : "";
  }

  function cameraQuery(query, camera) {
    query.set("eye", camera.eye.join(","));
    query.set("target", camera.target.join(","));
    query.set("up", camera.up.join(","));
  }

  /// What a coarse frame's cost depends on besides its size and the view.
  const coarseKey = () => [state.loads, state.strategy, state.shadows, state.heat].join("|");

  /// The coarse frames' [width, height]: coarseScale.side on the canvas's longer side, its aspect,
  /// from a quarter of the canvas up to it, restarting at a quarter when coarseKey() changes.
  function coarseSize() {
    const long = Math.max(canvas.width, canvas.height);
    if (coarseScale.key !== coarseKey()) Object.assign(coarseScale, { key: coarseKey(), side: Math.max(1, Math.round(long / 4)) });
    return coarseDims(coarseScale.side, canvas.width, canvas.height);
  }

  /// The request for the current view: the committed camera plus the gesture under way.
  function viewQuery({ coarse, full = false }) {
    const q = new URLSearchParams();
    cameraQuery(q, state.camera);
    if (state.gesture) {
      const g = state.gesture;
      if (g.kind === "turn") q.set("turn", [...g.a, ...g.b].join(","));
      else q.set("pan", [g.b[0] - g.a[0], g.b[1] - g.a[1]].join(","));
    }
    const s = state.scene;
    const w = full ? s.width : canvas.width, h = full ? s.height : canvas.height;
    const [cw, ch] = coarse ? coarseSize() : [w, h];
    q.set("width", cw);
    q.set("height", ch);
    q.set("samples", coarse ? 1 : full ? s.samples : Math.min(s.samples, 4));
    if (coarse) q.set("coarse", 1);
    q.set("shadows", state.shadows ? 1 : 0);
    if (state.strategy) q.set("strategy", state.strategy);
    if (!full) q.set("heat", state.heat);
    for (const [name, value] of Object.entries(state.params)) q.set(`p.${name}`, value);
    return q;
  }

  const offscreen = document.createElement("canvas");
  function draw(bytes, w, h) {
    offscreen.width = w;
    offscreen.height = h;
    offscreen.getContext("2d").putImageData(new ImageData(new Uint8ClampedArray(bytes), w, h), 0, 0);
    context.imageSmoothingEnabled = w < canvas.width;
    context.drawImage(offscreen, 0, 0, canvas.width, canvas.height);
  }

  /// A view-changing input event (for stats.inputs and the trace).
  function input(event) {
    stats.inputs++;
    if (stats.trace) stats.trace.inputs.push(event.timeStamp);
  }

  /// Asks for the current view. A coarse frame while a coarse one is out waits for it (so that
  /// input faster than the frames does not cancel every one of them); anything else aborts the
  /// request out.
  async function frame(coarse) {
    if (inflight && inflight.coarse && coarse) {
      pending = true;
      return;
    }
    if (inflight) inflight.controller.abort();
    pending = false;
    const mine = (inflight = { controller: new AbortController(), coarse });
    stats.busy = true;
    const key = coarseKey(), trace = stats.trace, traced = trace && trace.inputs.length;
    const started = performance.now();
    try {
      const response = await api("/frame", viewQuery({ coarse }), { signal: mine.controller.signal });
      if (response.status === 409) return;  // superseded by a newer frame
      if (!response.ok) throw new Error(await response.text());
      const bytes = await response.arrayBuffer();
      if (mine !== inflight) return;
      const h = response.headers;
      const width = +h.get("X-Width"), height = +h.get("X-Height");
      draw(bytes, width, height);
      const drawn = performance.now();
      stats.frames++;
      if (trace && trace === stats.trace) {
        trace.frames.push({ inputs: traced, requestedAt: started, drawnAt: drawn, width, height, coarse,
                            serverMs: +h.get("X-Setup-Ms") + +h.get("X-Ms") });
      }
      if (coarse && key === coarseKey() && coarseScale.key === key) {
        const long = Math.max(canvas.width, canvas.height);
        coarseScale.side = coarseSide(coarseScale.side, drawn - started, Math.max(1, Math.round(long / 4)), long);
      }
      stats.figures = { ms: +h.get("X-Ms"), mrays: +h.get("X-Mrays"), evals: +h.get("X-Evals-Per-Ray"),
                        width, height, roundtrip: drawn - started };
      $("fig-ms").textContent = `${stats.figures.ms.toFixed(1)} ms/frame`;
      $("fig-mrays").textContent = `${stats.figures.mrays.toFixed(2)} Mrays/s`;
      $("fig-evals").textContent = `${stats.figures.evals.toFixed(1)} evals/ray`;
      $("fig-size").textContent = `${stats.figures.width}×${stats.figures.height}` +
                                  ` (${stats.figures.roundtrip.toFixed(0)} ms round trip)`;
      status("");
    } catch (e) {
      if (e.name === "AbortError") return;
      stats.errors++;
      stats.lastError = String(e.message || e);
      status(stats.lastError, true);
    } finally {
      if (mine === inflight) {
        inflight = null;
        stats.busy = false;
        if (pending) frame(true);
      }
    }
  }

  /// A coarse frame now, the refined one when input has been still for a moment.
  function changed() {
    frame(true);
    clearTimeout(refineTimer);
    refineTimer = setTimeout(() => { if (!state.gesture) frame(false); }, 150);
  }

  /// Ends a gesture: the server's camera for it becomes the committed camera.
  async function commit(query) {
    const response = await api("/camera", query);
    if (!response.ok) { status(await response.text(), true); return; }
    state.camera = await response.json();
  }

  function screen(event) {
    const r = canvas.getBoundingClientRect();
    const s = Math.min(r.width, r.height);
    return [(2 * (event.clientX - r.left) - r.width) / s, (r.height - 2 * (event.clientY - r.top)) / s];
  }

  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("mousedown", (e) => {
    if (!state.camera) return;
    const kind = e.button === 2 || e.shiftKey ? "pan" : e.button === 0 ? "turn" : null;
    if (!kind) return;
    e.preventDefault();
    const p = screen(e);
    state.gesture = { kind, a: p, b: p };
    canvas.classList.add("dragging");
  });
  window.addEventListener("mousemove", (e) => {
    if (!state.gesture) return;
    state.gesture.b = screen(e);
    input(e);
    frame(true);
  });
  window.addEventListener("mouseup", async () => {
    if (!state.gesture) return;
    canvas.classList.remove("dragging");
    const q = viewQuery({ coarse: true });
    state.gesture = null;
    // A coarse frame still out must not ask again while the camera is being committed: that
    // request would carry the camera from before the drag and no gesture.
    pending = false;
    await commit(q);
    changed();
  });
  canvas.addEventListener("wheel", async (e) => {
    if (!state.camera) return;
    e.preventDefault();
    const q = new URLSearchParams();
    cameraQuery(q, state.camera);
    q.set("zoom", Math.exp(Math.max(-1, Math.min(1, e.deltaY * 0.002))));
    await commit(q);
    input(e);  // only now in the view a frame asks for
    changed();
  }, { passive: false });

  function buildControls() {
    const s = state.scene;
    $("label").textContent = s.label;
    const strategies = $("strategy");
    strategies.replaceChildren(...s.strategies.map((x) => new Option(x.name, x.name)));
    strategies.value = state.strategy = s.strategy;
    $("shadows").checked = state.shadows = s.shadows;
    const catalogue = $("catalogue");
    catalogue.replaceChildren(new Option("(this scene)", ""), ...s.catalogue.map((id) => new Option(id, id)));
    catalogue.value = s.catalogue.includes(s.label) ? s.label : "";
    state.params = {};
    const box = $("params");
    box.replaceChildren();
    for (const p of s.params) {
      state.params[p.name] = p.value;
      const row = document.createElement("label");
      row.className = "param";
      const name = document.createElement("span");
      name.textContent = p.name;
      const slider = document.createElement("input");
      Object.assign(slider, { type: "range", min: p.min, max: p.max, step: (p.max - p.min) / 1000, value: p.value });
      slider.dataset.param = p.name;
      const out = document.createElement("output");
      out.textContent = p.value.toFixed(3);
      slider.addEventListener("input", (e) => {
        input(e);
        state.params[p.name] = +slider.value;
        out.textContent = (+slider.value).toFixed(3);
        changed();
      });
      row.append(name, slider, out);
      box.append(row);
    }
    // The canvas keeps the scene's aspect, at most 512 on its longer side.
    const scale = 512 / Math.max(s.width, s.height);
    canvas.width = Math.max(16, Math.round(s.width * scale));
    canvas.height = Math.max(16, Math.round(s.height * scale));
  }

  async function load(response) {
    if (!response.ok) { status(await response.text(), true); return; }
    state.scene = await response.json();
    state.camera = state.scene.camera;
    state.loads++;
    // The old surface's frame out is not drawn on the new canvas.
    if (inflight) {
      inflight.controller.abort();
      inflight = null;
    }
    pending = false;
    buildControls();
    changed();
  }

  $("strategy").addEventListener("change", (e) => { state.strategy = e.target.value; changed(); });
  $("shadows").addEventListener("change", (e) => { state.shadows = e.target.checked; changed(); });
  $("heat").addEventListener("change", (e) => { state.heat = e.target.value; changed(); });
  $("reset").addEventListener("click", () => { state.camera = state.scene.camera; changed(); });
  $("catalogue").addEventListener("change", (e) => {
    if (e.target.value) api("/open", new URLSearchParams({ id: e.target.value }), { method: "POST" }).then(load);
  });
  async function post(path, what) {
    status(`${what}…`);
    const response = await api(path, viewQuery({ coarse: false, full: path === "/render" }), { method: "POST" });
    if (!response.ok) { status(await response.text(), true); return; }
    status(`${what}: ${(await response.json()).path}`);
  }
  $("save").addEventListener("click", () => post("/save", "saved"));
  $("render").addEventListener("click", () => post("/render", "rendered"));

  api("/scene", new URLSearchParams()).then(load);
})();
