// app/view/page/view.js: zeroset view's page. The camera arithmetic (trackball, pan, zoom) is the
// server's (app/view/view_camera): a gesture is sent with the camera it started from, and the
// server's answer becomes the new camera when the gesture ends. At most one frame request is in
// flight; a newer one aborts it (and the server cancels its render). While input goes on, frames
// are coarse (a quarter of the size, one sample); when it stops, the same view is refined.
"use strict";
(() => {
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
  };
  // What the browser test reads: frames drawn, the last figures, whether a request is out.
  const stats = (window.zsView = { frames: 0, figures: null, busy: false, errors: 0, lastError: "" });
  let inflight = null;    // AbortController of the frame request out
  let refineTimer = 0;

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
    q.set("width", coarse ? Math.max(1, Math.round(w / 4)) : w);
    q.set("height", coarse ? Math.max(1, Math.round(h / 4)) : h);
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

  async function frame(coarse) {
    if (inflight) inflight.abort();
    const controller = (inflight = new AbortController());
    stats.busy = true;
    const started = performance.now();
    try {
      const response = await api("/frame", viewQuery({ coarse }), { signal: controller.signal });
      if (response.status === 409) return;  // superseded by a newer frame
      if (!response.ok) throw new Error(await response.text());
      const bytes = await response.arrayBuffer();
      if (controller !== inflight) return;
      const h = response.headers;
      draw(bytes, +h.get("X-Width"), +h.get("X-Height"));
      stats.frames++;
      stats.figures = { ms: +h.get("X-Ms"), mrays: +h.get("X-Mrays"), evals: +h.get("X-Evals-Per-Ray"),
                        width: +h.get("X-Width"), height: +h.get("X-Height"),
                        roundtrip: performance.now() - started };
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
      if (controller === inflight) {
        inflight = null;
        stats.busy = false;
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
    frame(true);
  });
  window.addEventListener("mouseup", async () => {
    if (!state.gesture) return;
    canvas.classList.remove("dragging");
    const q = viewQuery({ coarse: true });
    state.gesture = null;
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
      slider.addEventListener("input", () => {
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
