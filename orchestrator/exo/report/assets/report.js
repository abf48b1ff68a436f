// exocosim report: the 3D replay (plotly mesh3d boxes posed per frame), the timeline and
// the linked plots. Data: the JSON of #report-data (orchestrator/exo/report/walker.py).
(function () {
  "use strict";
  const R = JSON.parse(document.getElementById("report-data").textContent);
  const W = R.walkers;
  const COL = R.colours;
  const JOINTS = ["1 right ankle roll", "2 right ankle pitch", "3 right knee",
    "4 right hip pitch", "5 right hip roll", "6 left hip roll", "7 left hip pitch",
    "8 left knee", "9 left ankle pitch", "10 left ankle roll"];
  const QUADS = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
  const $ = (id) => document.getElementById(id);

  // ---------------------------------------------------------------- the timeline's frames
  let master = W[0].frames;  // the longest run gives the timeline
  W.forEach((w) => { if (w.frames.t.length > master.t.length) master = w.frames; });
  const times = master.t;
  function frameAt(t, ts) {  // last frame of ts at or before t (clamped)
    let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return 0;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (ts[m] <= t + 1e-9) lo = m; else hi = m; }
    return lo;
  }
  function nearest(t) {
    const i = frameAt(t, times);
    return (i + 1 < times.length && times[i + 1] - t < t - times[i]) ? i + 1 : i;
  }

  // ---------------------------------------------------------------- geometry
  function boxCorners(size, m) {  // m: 3x4 row-major pose of the box centre in its frame
    const out = [];
    for (let ix = 0; ix < 2; ix++) for (let iy = 0; iy < 2; iy++) for (let iz = 0; iz < 2; iz++) {
      const c = [(ix - 0.5) * size[0], (iy - 0.5) * size[1], (iz - 0.5) * size[2]];
      out.push([0, 1, 2].map((r) => m[4 * r] * c[0] + m[4 * r + 1] * c[1] + m[4 * r + 2] * c[2] + m[4 * r + 3]));
    }
    return out;
  }
  function triangles(nBoxes) {
    const I = [], J = [], K = [];
    for (let b = 0; b < nBoxes; b++) QUADS.forEach((q) => {
      const o = 8 * b;
      I.push(o + q[0], o + q[0]); J.push(o + q[1], o + q[2]); K.push(o + q[2], o + q[3]);
    });
    return { i: I, j: J, k: K };
  }
  W.forEach((w) => {  // the box corners in their body's frame, once
    w.local = w.frames.boxes.map((b) => ({ body: b.body, corners: boxCorners(b.size, b.offset) }));
  });
  function vertices(w, f) {  // world corners of every box at frame f (pose: R row-major, p)
    const P = w.frames.poses[f], x = [], y = [], z = [];
    w.local.forEach((b) => {
      const o = 12 * b.body;
      b.corners.forEach((c) => {
        x.push(P[o] * c[0] + P[o + 1] * c[1] + P[o + 2] * c[2] + P[o + 9]);
        y.push(P[o + 3] * c[0] + P[o + 4] * c[1] + P[o + 5] * c[2] + P[o + 10]);
        z.push(P[o + 6] * c[0] + P[o + 7] * c[1] + P[o + 8] * c[2] + P[o + 11]);
      });
    });
    return { x: x, y: y, z: z };
  }
  const EDGES = [];  // the 12 edges of a box: corner pairs one coordinate apart
  for (let a = 0; a < 8; a++) [4, 2, 1].forEach((bit) => { if (!(a & bit)) EDGES.push([a, a | bit]); });
  function edges(v) {  // box edges of vertices(...) as one line trace (null between edges)
    const x = [], y = [], z = [];
    for (let o = 0; o < v.x.length; o += 8) EDGES.forEach((e) => {
      x.push(v.x[o + e[0]], v.x[o + e[1]], null); y.push(v.y[o + e[0]], v.y[o + e[1]], null);
      z.push(v.z[o + e[0]], v.z[o + e[1]], null);
    });
    return { x: x, y: y, z: z };
  }
  function pelvis(w, f) {
    const o = 12 * w.frames.bodies.indexOf("pelvis"), P = w.frames.poses[f];
    return [P[o + 9], P[o + 10], P[o + 11]];
  }

  // ---------------------------------------------------------------- the scene's extent
  // x: a window of VIEW_X metres that follows the first run's pelvis (the whole walk when
  // shorter); y: every body at every frame; z: the terrain up to 1.5 m above it.
  const VIEW_X = 2.4;
  let X0 = Infinity, X1 = -Infinity, Y0 = -0.5, Y1 = 0.5;
  W.forEach((w) => w.frames.poses.forEach((P) => {
    for (let o = 0; o < P.length; o += 12) {
      X0 = Math.min(X0, P[o + 9]); X1 = Math.max(X1, P[o + 9]);
      Y0 = Math.min(Y0, P[o + 10] - 0.3); Y1 = Math.max(Y1, P[o + 10] + 0.3);
    }
  }));
  X0 -= 0.5; X1 += 0.5;
  const x0 = X0, x1 = X1;
  const viewX = Math.min(VIEW_X, X1 - X0);
  function windowAt(k) {  // the x range shown at frame k
    const w = W[0], p = pelvis(w, frameAt(times[k], w.frames.t));
    const c = Math.min(Math.max(p[0], X0 + viewX / 2), X1 - viewX / 2);
    return [c - viewX / 2, c + viewX / 2];
  }
  const terrain = W[0].frames.terrain.map((b) => {  // axis-aligned boxes clipped to the view
    const c = [b.offset[3], b.offset[7], b.offset[11]];
    return { lo: [Math.max(c[0] - b.size[0] / 2, x0), Math.max(c[1] - b.size[1] / 2, Y0), c[2] - b.size[2] / 2],
      hi: [Math.min(c[0] + b.size[0] / 2, x1), Math.min(c[1] + b.size[1] / 2, Y1), c[2] + b.size[2] / 2] };
  }).filter((b) => b.lo[0] < b.hi[0]);
  function groundZ(x, y) {
    let z = -Infinity;
    terrain.forEach((b) => {
      if (x >= b.lo[0] && x <= b.hi[0] && y >= b.lo[1] && y <= b.hi[1]) z = Math.max(z, b.hi[2]);
    });
    return isFinite(z) ? z : 0;
  }
  const zLow = Math.min(...terrain.map((b) => b.hi[2]), 0) - 0.05;
  const zHigh = Math.max(...terrain.map((b) => b.hi[2]), 0) + 1.5;

  // ---------------------------------------------------------------- the scene's traces
  const traces = [];
  const tv = { x: [], y: [], z: [] };
  terrain.forEach((b) => {
    const size = [0, 1, 2].map((a) => b.hi[a] - b.lo[a]);
    const m = [1, 0, 0, (b.lo[0] + b.hi[0]) / 2, 0, 1, 0, (b.lo[1] + b.hi[1]) / 2, 0, 0, 1, (b.lo[2] + b.hi[2]) / 2];
    boxCorners(size, m).forEach((c) => { tv.x.push(c[0]); tv.y.push(c[1]); tv.z.push(c[2]); });
  });
  traces.push(Object.assign({ type: "mesh3d", name: "terrain", color: "#c8c3b8", opacity: 1,
    flatshading: true, hoverinfo: "skip", showlegend: false }, tv, triangles(terrain.length)));
  const fp = { x: [], y: [], z: [] }, sole = W[0].sole;
  (W[0].footsteps || []).forEach((s) => {
    const cy = Math.cos(s.yaw || 0), sy = Math.sin(s.yaw || 0);
    const zf = s.z - sole.height + 0.003;
    [[sole.front, sole.width / 2], [sole.front, -sole.width / 2], [-sole.back, -sole.width / 2],
      [-sole.back, sole.width / 2], [sole.front, sole.width / 2]].forEach((c) => {
      fp.x.push(s.x + cy * c[0] - sy * c[1]); fp.y.push(s.y + sy * c[0] + cy * c[1]); fp.z.push(zf);
    });
    fp.x.push(null); fp.y.push(null); fp.z.push(null);
  });
  traces.push(Object.assign({ type: "scatter3d", mode: "lines", name: "planned footprints",
    line: { color: "#555", width: 3, dash: "dash" }, hoverinfo: "skip" }, fp));
  const dyn = [];  // per run: index of its first dynamic trace
  W.forEach((w, wi) => {
    const colour = COL[wi], op = R.ghost ? 0.3 : 1.0;
    w.zmpZ = w.frames.zmp.map((p) => groundZ(p[0], p[1]) + 0.004);
    dyn.push(traces.length);
    const tri = triangles(w.local.length), v = vertices(w, 0);
    traces.push(Object.assign({ type: "mesh3d", name: w.name, color: colour, opacity: op,
      flatshading: true, lighting: { ambient: 0.55, diffuse: 0.7 }, hoverinfo: "name" }, v, tri));
    traces.push({ type: "scatter3d", mode: "markers", name: w.name + " CoM", x: [], y: [], z: [],
      marker: { size: 6, color: colour, symbol: "diamond", line: { color: "#000", width: 1 } } });
    traces.push({ type: "scatter3d", mode: "lines", name: w.name + " ZMP trail", x: [], y: [], z: [],
      line: { color: colour, width: 4 } });
    traces.push({ type: "scatter3d", mode: "markers", name: w.name + " CoP per foot", x: [], y: [], z: [],
      marker: { size: 4, color: "#ff7f0e", symbol: "circle" } });
    traces.push({ type: "scatter3d", mode: "lines+markers", name: w.name + " push", x: [], y: [], z: [],
      line: { color: "#e41a1c", width: 8 }, marker: { size: [0, 7], symbol: "diamond", color: "#e41a1c" } });
    traces.push({ type: "scatter3d", mode: "markers+text", name: w.name + " fall", x: [], y: [], z: [],
      text: [], marker: { size: 9, color: "#e41a1c", symbol: "x" }, textfont: { color: "#e41a1c" } });
    if (R.ghost) traces.push({ type: "scatter3d", mode: "lines", name: w.name + " edges", x: [], y: [], z: [],
      line: { color: colour, width: 3 }, hoverinfo: "skip", showlegend: false });  // tells ghosts apart
  });
  const dx = viewX, dy = Y1 - Y0, dz = zHigh - zLow, dm = Math.max(dx, dy, dz);
  const sceneLayout = {
    margin: { l: 0, r: 0, t: 0, b: 0 }, showlegend: true, uirevision: "keep",
    legend: { x: 0, y: 1, bgcolor: "rgba(255,255,255,0.7)" },
    scene: {
      xaxis: { range: windowAt(0), title: { text: "x [m]" } }, yaxis: { range: [Y0, Y1], title: { text: "y [m]" } },
      zaxis: { range: [zLow, zHigh], title: { text: "z [m]" } }, aspectmode: "manual",
      aspectratio: { x: dx / dm, y: dy / dm, z: dz / dm },
      camera: { eye: { x: 0.45, y: -1.35, z: 0.55 }, center: { x: 0, y: 0, z: -0.1 } },
    },
  };

  function sceneData(k) {  // the dynamic traces' x, y, z, text at frame k, and their indices
    const t = times[k], upd = { x: [], y: [], z: [], text: [] }, idx = [];
    const put = (i, x, y, z, text) => { idx.push(i); upd.x.push(x); upd.y.push(y); upd.z.push(z); upd.text.push(text || []); };
    W.forEach((w, wi) => {
      const fr = w.frames, f = frameAt(t, fr.t), b = dyn[wi], v = vertices(w, f), c = fr.com[f];
      put(b, v.x, v.y, v.z);
      if (R.ghost) { const e = edges(v); put(b + 6, e.x, e.y, e.z); }
      put(b + 1, [c[0]], [c[1]], [c[2]]);
      put(b + 2, fr.zmp.slice(0, f + 1).map((p) => p[0]), fr.zmp.slice(0, f + 1).map((p) => p[1]), w.zmpZ.slice(0, f + 1));
      const cops = ["right", "left"].map((s) => fr.cop[s][f]).filter((p) => p !== null);
      put(b + 3, cops.map((p) => p[0]), cops.map((p) => p[1]), cops.map((p) => groundZ(p[0], p[1]) + 0.006));
      const F = fr.push ? fr.push[f] : null, p = pelvis(w, f);
      if (F && Math.hypot(F[0], F[1], F[2]) > 0) {
        const s = 0.4 / Math.hypot(F[0], F[1], F[2]);  // a 0.4 m arrow ending at the pelvis
        put(b + 4, [p[0] - s * F[0], p[0]], [p[1] - s * F[1], p[1]], [p[2] - s * F[2], p[2]]);
      } else put(b + 4, [], [], []);
      if (w.fall_time !== null && w.fall_time !== undefined && t >= w.fall_time) {
        const ff = frameAt(w.fall_time, fr.t), q = pelvis(w, ff);
        put(b + 5, [q[0]], [q[1]], [q[2]], ["fell at " + w.fall_time.toFixed(3) + " s"]);
      } else put(b + 5, [], [], [], []);
    });
    return { upd: upd, idx: idx };
  }
  let shownX = null;
  function sceneUpdate(k) {
    const d = sceneData(k), xr = windowAt(k), lay = {};
    if (shownX === null || Math.abs(xr[0] - shownX[0]) > 0.02) { lay["scene.xaxis.range"] = xr; shownX = xr; }
    return Plotly.update("scene3d", d.upd, lay, d.idx);
  }
  (function () {  // the first frame drawn by newPlot itself
    const d = sceneData(0);
    d.idx.forEach((i, n) => ["x", "y", "z", "text"].forEach((a) => { traces[i][a] = d.upd[a][n]; }));
  })();

  // ---------------------------------------------------------------- the linked plots
  const PLOTS = ["plot-angle", "plot-error", "plot-torque", "plot-forces", "plot-zmp"];
  const line = (t, y, name, colour, dash, extra) => Object.assign({ type: "scatter", mode: "lines",
    x: t, y: y, name: name, line: { color: colour, width: 1.5, dash: dash || "solid" } }, extra || {});
  const label = (w, what) => (W.length > 1 ? w.name + " " : "") + what;
  function jointTraces(j) {
    const angle = [], error = [], torque = [];
    W.forEach((w, wi) => {
      const p = w.plots;
      angle.push(line(p.t, p.q_deg[j], label(w, "q measured"), COL[wi]));
      if (p.q_track_deg) angle.push(line(p.t, p.q_track_deg[j], label(w, "q tracked (stabiliser)"), COL[wi], "dot", { opacity: 0.6 }));
      error.push(line(p.t, p.e_deg[j], label(w, "e = q_ref − q"), COL[wi]));
      torque.push(line(p.t, p.tau[j], label(w, "τ"), COL[wi]));
    });
    const p0 = W[0].plots;
    angle.push(line(p0.t, p0.q_ref_deg[j], "q_ref (plan)", "#000", "dash"));
    const lim = p0.tau_max[j], te = [p0.t[0], p0.t[p0.t.length - 1]];
    torque.push(line(te, [lim, lim], "τ limit", "#e41a1c", "dash"), line(te, [-lim, -lim], "−τ limit", "#e41a1c", "dash", { showlegend: false }));
    return { "plot-angle": angle, "plot-error": error, "plot-torque": torque };
  }
  function otherTraces() {
    const forces = [], zmp = [];
    W.forEach((w, wi) => {
      const p = w.plots;
      ["right", "left"].forEach((s) => {
        forces.push(line(p.t, p.F_z[s], label(w, "F_z " + s), COL[wi], s === "left" ? "dot" : "solid"));
        const td = p.touchdowns[s];
        forces.push({ type: "scatter", mode: "markers", name: label(w, "touchdowns " + s), x: td.map((d) => d[0]),
          y: td.map((d) => d[1]), marker: { color: COL[wi], size: 9, symbol: s === "left" ? "triangle-down-open" : "triangle-down" } });
      });
      zmp.push(line(p.t, p.zmp[0], label(w, "ZMP x measured"), COL[wi]), line(p.t, p.zmp[1], label(w, "ZMP y measured"), COL[wi], "dot"));
    });
    const plan = W[0].plots.zmp_plan;
    if (plan) zmp.push(line(plan.t, plan.x, "ZMP x planned", "#000", "dash"), line(plan.t, plan.y, "ZMP y planned", "#000", "dashdot"));
    return { "plot-forces": forces, "plot-zmp": zmp };
  }
  const YT = { "plot-angle": "joint angle [deg]", "plot-error": "error [deg]", "plot-torque": "torque [N·m]",
    "plot-forces": "vertical foot force [N]", "plot-zmp": "ZMP [m]" };
  const TITLE = { "plot-angle": "joint angle vs reference", "plot-error": "tracking error",
    "plot-torque": "joint torque and its limit", "plot-forces": "foot forces and the counted touchdowns",
    "plot-zmp": "ZMP: planned vs measured" };
  const cursor = (t) => [{ type: "line", xref: "x", yref: "paper", x0: t, x1: t, y0: 0, y1: 1, line: { color: "#e377c2", width: 2 } }];
  const plotLayout = (id, t) => ({ margin: { l: 60, r: 10, t: 28, b: 40 }, hovermode: "x", uirevision: "keep",
    height: 300 + 16 * Math.max(0, Math.ceil((W.length * (id === "plot-forces" ? 4 : 2)) / 3) - 1),
    title: { text: TITLE[id], font: { size: 13 }, x: 0.05 },
    xaxis: { title: { text: "t [s]" }, range: [times[0], times[times.length - 1]] }, yaxis: { title: { text: YT[id] } },
    legend: { orientation: "h", x: 0, y: -0.3, yanchor: "top", font: { size: 10 } }, shapes: cursor(t) });
  const CONFIG = { displaylogo: false, responsive: true };
  // the scene's WebGL canvas at the screen's resolution, not plotly's default 2x: a quarter
  // of the pixels to draw per frame (software WebGL draws them all on the CPU)
  const SCENE_CONFIG = Object.assign({ plotGlPixelRatio: Math.max(1, window.devicePixelRatio || 1) }, CONFIG);

  // ---------------------------------------------------------------- state and controls
  const MAX_FRAME_S = 0.1;  // [s] wall time one animation frame may advance the replay by
  let k = 0, playing = false, simT = times[0], lastTs = null, busy = false, pending = null, lastCursor = 0;
  const slider = $("scrub"), clock = $("clock"), play = $("play"), speed = $("speed");
  slider.max = String(times.length - 1);
  function cursorUpdate(t) {
    return Promise.all(PLOTS.map((id) => Plotly.relayout(id, { "shapes[0].x0": t, "shapes[0].x1": t })));
  }
  let waiters = [];  // resolved once no frame is being drawn nor waiting to be
  function show(kNew, force) {
    k = kNew; slider.value = String(k); clock.textContent = times[k].toFixed(3) + " s";
    if (busy) { pending = k; return new Promise((r) => waiters.push(r)); }
    busy = true;
    const drawing = k, now = performance.now(), jobs = [sceneUpdate(k)];
    if (force || now - lastCursor > 120) { lastCursor = now; jobs.push(cursorUpdate(times[k])); }
    return Promise.all(jobs).then(() => {
      busy = false;
      const next = pending;
      pending = null;
      if (next !== null && next !== drawing) return show(next, true);
      const w = waiters; waiters = []; w.forEach((r) => r());
      return null;
    });
  }
  function seek(t) { simT = t; return show(nearest(t), true); }
  function tick(ts) {
    if (!playing) return;
    // A stalled page (a slow software-GL redraw, a busy machine) resumes where it was:
    // one animation frame advances at most MAX_FRAME_S of wall time, not the whole stall.
    if (lastTs !== null) simT += Math.min((ts - lastTs) / 1000, MAX_FRAME_S) * Number(speed.value);
    lastTs = ts;
    if (simT >= times[times.length - 1]) { simT = times[times.length - 1]; pause(); show(times.length - 1, true); return; }
    const kn = frameAt(simT, times);
    if (kn !== k) show(kn, false);
    requestAnimationFrame(tick);
  }
  function start() {
    if (k >= times.length - 1) simT = times[0]; else simT = times[k];
    playing = true; lastTs = null; play.textContent = "pause"; requestAnimationFrame(tick);
  }
  function pause() { playing = false; play.textContent = "play"; cursorUpdate(times[k]); }
  play.addEventListener("click", () => (playing ? pause() : start()));
  slider.addEventListener("input", () => { simT = times[Number(slider.value)]; show(Number(slider.value), true); });
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT") return;
    if (e.key === " ") { e.preventDefault(); playing ? pause() : start(); }
    if (e.key === "ArrowRight") show(Math.min(k + 1, times.length - 1), true);
    if (e.key === "ArrowLeft") show(Math.max(k - 1, 0), true);
  });
  const joint = $("joint");
  JOINTS.forEach((n, j) => { const o = document.createElement("option"); o.value = String(j); o.textContent = n; joint.appendChild(o); });
  joint.value = "2";
  joint.addEventListener("change", () => {
    const tr = jointTraces(Number(joint.value));
    Object.keys(tr).forEach((id) => Plotly.react(id, tr[id], plotLayout(id, times[k]), CONFIG));
  });
  $("legend").innerHTML = W.map((w, wi) => '<span class="swatch" style="background:' + COL[wi] + '"></span>' + w.name).join(" ");

  window.exoReport = { ready: false, seek: seek, time: () => times[k], frame: () => k, frames: times.length, frameTimes: times,
    play: start, pause: pause, vertices: (wi, f) => vertices(W[wi], f), runs: W.length };
  const first = Object.assign(jointTraces(Number(joint.value)), otherTraces());
  Promise.all([Plotly.newPlot("scene3d", traces, sceneLayout, SCENE_CONFIG)].concat(
    PLOTS.map((id) => Plotly.newPlot(id, first[id], plotLayout(id, times[0]), CONFIG)))).then(() => {
    PLOTS.forEach((id) => $(id).on("plotly_click", (ev) => { if (ev.points && ev.points.length) seek(Number(ev.points[0].x)); }));
    clock.textContent = times[0].toFixed(3) + " s";
    window.exoReport.ready = true;
  });
})();
