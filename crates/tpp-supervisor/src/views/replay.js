// da-tpp replay page (CONTRACTS.md section 7). Reads the JSON block #replay-data and draws the run at time T
// on a canvas; keeps the outputs #robot and #events current with T. No network requests.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const W = D.world, events = D.events;
  // The driven path, flat: t, x, y per point (points on straight motion between two others left out).
  const P = D.path, PN = P.length / 3, pT = (k) => P[3 * k], pX = (k) => P[3 * k + 1], pY = (k) => P[3 * k + 2];
  const END = Math.max(D.end || 0, events.length ? events[events.length - 1].t : 0);
  const $ = (id) => document.getElementById(id);
  const canvas = $("map"), ctx = canvas.getContext("2d");
  const scrub = $("scrub"), playBtn = $("play"), speedSel = $("speed");
  const outRobot = $("robot"), outEvents = $("events"), clock = $("clock"), detail = $("detail"), tip = $("tip");
  const COLORS = {
    known: "#9e9e9e", knownStroke: "#616161", unknown: "rgba(33,150,243,0.13)", unknownStroke: "rgba(13,71,161,0.35)",
    sensed: "rgba(33,150,243,0.75)", scan: "rgba(229,57,53,0.7)", plan: "#43a047", trail: "#fb8c00",
    robot: "#d81b60", landmark: "#c62828", start: "#ef6c00",
  };
  const EVENT_COLORS = {
    initial_plan: "#1e88e5", anytime_improvement: "#8e24aa", task_replan: "#5e35b1", obstacle_detected: "#039be5",
    local_correction: "#43a047", global_replan: "#e53935", landmark_sealed: "#6d4c41", action_done: "#757575",
    goal_reached: "#000000",
  };
  let T = 0, playing = false, lastFrame = null;
  const view = { scale: 1, ox: 0, oy: 0 }; // screen = (world - o) * scale, y flipped
  scrub.max = String(END);
  scrub.step = String(Math.max(END / 2000, 0.001));

  // ---- time lookups
  function upperIndex(n, t, key) { // first index i < n with key(i) > t, else n
    let lo = 0, hi = n;
    while (lo < hi) { const m = (lo + hi) >> 1; if (key(m) <= t) lo = m + 1; else hi = m; }
    return lo;
  }
  const upper = (list, t, key) => upperIndex(list.length, t, (i) => key(list[i]));
  function robotAt(t) {
    if (!PN) return [0, 0];
    if (t <= pT(0)) return [pX(0), pY(0)];
    if (t >= pT(PN - 1)) return [pX(PN - 1), pY(PN - 1)];
    const k = upperIndex(PN, t, pT), a = k - 1, span = pT(k) - pT(a);
    const s = span > 0 ? (t - pT(a)) / span : 1;
    return [pX(a) + s * (pX(k) - pX(a)), pY(a) + s * (pY(k) - pY(a))];
  }
  // Scan ranges arrive as base64 of 16-bit centimetres; only the scan drawn is decoded (kept once).
  function scanRanges(s) {
    if (!s.cm) {
      const bin = atob(s.r), bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
      s.cm = new Int16Array(bytes.buffer, 0, bytes.length >> 1);
    }
    return s.cm;
  }
  const eventsUpTo = (t) => events.reduce((n, e) => n + (e.t <= t ? 1 : 0), 0);

  // ---- view transform, pan and zoom
  function fit() {
    const r = canvas.getBoundingClientRect(), b = W.bounds, pad = 16;
    canvas.width = Math.max(1, Math.round(r.width * devicePixelRatio));
    canvas.height = Math.max(1, Math.round(r.height * devicePixelRatio));
    view.scale = Math.min((r.width - 2 * pad) / (b[2] - b[0]), (r.height - 2 * pad) / (b[3] - b[1]));
    view.ox = b[0] - (r.width / view.scale - (b[2] - b[0])) / 2;
    view.oy = b[3] + (r.height / view.scale - (b[3] - b[1])) / 2;
  }
  const sx = (x) => (x - view.ox) * view.scale, sy = (y) => (view.oy - y) * view.scale;
  let drag = null;
  canvas.addEventListener("mousedown", (e) => { drag = [e.clientX, e.clientY]; canvas.style.cursor = "grabbing"; });
  addEventListener("mouseup", () => { drag = null; canvas.style.cursor = "grab"; });
  addEventListener("mousemove", (e) => {
    if (!drag) return;
    view.ox -= (e.clientX - drag[0]) / view.scale; view.oy += (e.clientY - drag[1]) / view.scale;
    drag = [e.clientX, e.clientY]; draw();
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = canvas.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
    const wx = view.ox + mx / view.scale, wy = view.oy - my / view.scale;
    view.scale *= Math.exp(-e.deltaY * 0.0015);
    view.ox = wx - mx / view.scale; view.oy = wy + my / view.scale; draw();
  }, { passive: false });

  // ---- drawing
  function addShape(s) { // one subpath of the current path
    if (s.r) ctx.rect(sx(s.r[0]), sy(s.r[3]), (s.r[2] - s.r[0]) * view.scale, (s.r[3] - s.r[1]) * view.scale);
    else if (s.c) { ctx.moveTo(sx(s.c[0]) + s.c[2] * view.scale, sy(s.c[1])); ctx.arc(sx(s.c[0]), sy(s.c[1]), s.c[2] * view.scale, 0, 2 * Math.PI); }
    else if (s.p) {
      // Same winding as rect and arc (clockwise on screen), so overlaps in one path are not holes.
      if (s.ccw === undefined) s.ccw = s.p.reduce((a, q, i) => { const r = s.p[(i + 1) % s.p.length]; return a + q[0] * r[1] - r[0] * q[1]; }, 0) > 0;
      const pts = s.ccw ? s.p : s.p.slice().reverse();
      pts.forEach((q, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, sx(q[0]), sy(q[1]))); ctx.closePath();
    }
  }
  function fillShapes(list, fill, stroke, dash) { // every shape in one path: one fill, one stroke
    if (!list.length) return;
    ctx.beginPath(); list.forEach(addShape); ctx.fillStyle = fill; ctx.fill("nonzero");
    ctx.setLineDash(dash || []); ctx.strokeStyle = stroke; ctx.lineWidth = 1; ctx.stroke(); ctx.setLineDash([]);
  }
  function polyline(points, color, width) {
    if (points.length < 2) return;
    ctx.beginPath();
    points.forEach((q, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, sx(q[0]), sy(q[1])));
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.lineJoin = "round"; ctx.stroke();
  }
  function sensedAt(t) { // obstacles and cells on the robot's map at t
    const obs = new Set(), cells = new Map();
    for (const c of D.map) {
      if (c.t > t) break;
      c.o.forEach((i) => obs.add(i));
      c.r.forEach((r) => cells.delete(r.join(",")));
      c.a.forEach((r) => cells.set(r.join(","), r));
    }
    return [obs, cells];
  }
  function drawWorld(t) {
    const b = W.bounds;
    ctx.fillStyle = "#ffffff"; ctx.fillRect(sx(b[0]), sy(b[3]), (b[2] - b[0]) * view.scale, (b[3] - b[1]) * view.scale);
    ctx.strokeStyle = "#37474f"; ctx.lineWidth = 2; ctx.strokeRect(sx(b[0]), sy(b[3]), (b[2] - b[0]) * view.scale, (b[3] - b[1]) * view.scale);
    const [obs, cells] = sensedAt(t);
    const known = [], sensed = [], unseen = [];
    W.obstacles.forEach((o, i) => (o.k ? known : obs.has(i) ? sensed : unseen).push(o.s));
    fillShapes(unseen, COLORS.unknown, COLORS.unknownStroke, [4, 3]);
    fillShapes(sensed, COLORS.sensed, COLORS.unknownStroke);
    fillShapes(known, COLORS.known, COLORS.knownStroke);
    ctx.fillStyle = COLORS.sensed;
    for (const r of cells.values()) ctx.fillRect(sx(r[0]), sy(r[3]), (r[2] - r[0]) * view.scale, (r[3] - r[1]) * view.scale);
  }
  function drawScan(t) {
    const k = upper(D.scans, t, (s) => s.t) - 1;
    if (k < 0) return;
    const s = D.scans[k];
    ctx.fillStyle = COLORS.scan;
    scanRanges(s).forEach((cm, i) => {
      if (cm < 0) return;
      const a = s.a0 + i * s.da, d = cm / 100;
      ctx.fillRect(sx(s.x + d * Math.cos(a)) - 1.5, sy(s.y + d * Math.sin(a)) - 1.5, 3, 3);
    });
  }
  function drawLandmarks() {
    ctx.font = "12px system-ui, sans-serif"; ctx.textBaseline = "bottom";
    for (const l of W.landmarks) {
      const big = l.n === W.start || l.n === W.goal;
      ctx.beginPath(); ctx.arc(sx(l.x), sy(l.y), big ? 6 : 4, 0, 2 * Math.PI);
      ctx.fillStyle = big ? COLORS.start : COLORS.landmark; ctx.fill();
      ctx.fillStyle = "#212121";
      const label = l.tasks.length ? l.n + " [" + l.tasks.join(", ") + "]" : l.n;
      ctx.fillText(label, sx(l.x) + 6, sy(l.y) - 3);
    }
  }
  function drawRobot(t) {
    const k = upper(D.plans, t, (p) => p.t) - 1;
    if (k >= 0) polyline(D.plans[k].p, COLORS.plan, 2);
    const n = upperIndex(PN, t, pT), here = robotAt(t);
    if (n > 0) {
      ctx.beginPath(); ctx.moveTo(sx(pX(0)), sy(pY(0)));
      for (let k = 1; k < n; k++) ctx.lineTo(sx(pX(k)), sy(pY(k)));
      ctx.lineTo(sx(here[0]), sy(here[1]));
      ctx.strokeStyle = COLORS.trail; ctx.lineWidth = 3; ctx.lineJoin = "round"; ctx.stroke();
    }
    ctx.beginPath(); ctx.arc(sx(here[0]), sy(here[1]), Math.max(W.radius * view.scale, 6), 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.robot; ctx.globalAlpha = 0.85; ctx.fill(); ctx.globalAlpha = 1;
    ctx.strokeStyle = "#880e4f"; ctx.lineWidth = 1.5; ctx.stroke();
  }
  function draw() {
    ctx.setTransform(devicePixelRatio, 0, 0, devicePixelRatio, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    drawWorld(T); drawScan(T); drawLandmarks(); drawRobot(T);
  }

  // ---- figures of an event
  function figures(e) {
    return Object.keys(e).filter((k) => k !== "kind").map((k) => {
      const v = e[k];
      const text = typeof v === "number" ? String(Math.round(v * 1e4) / 1e4) : JSON.stringify(v);
      return k + ": " + text;
    }).join("\n");
  }
  function setTime(t, fromScrub) {
    T = Math.min(Math.max(Number.isFinite(t) ? t : 0, 0), END);
    const here = robotAt(T), n = eventsUpTo(T);
    outRobot.dataset.t = String(T); outRobot.dataset.x = here[0].toFixed(6); outRobot.dataset.y = here[1].toFixed(6);
    outRobot.textContent = "(" + here[0].toFixed(3) + ", " + here[1].toFixed(3) + ")";
    outEvents.dataset.count = String(n);
    const last = n ? events.filter((e) => e.t <= T).pop() : null;
    outEvents.textContent = last ? last.kind : "";
    detail.textContent = last ? last.kind + " at t = " + last.t.toFixed(2) + " s\n" + figures(last) : "";
    detail.style.display = last ? "block" : "none";
    clock.textContent = "t = " + T.toFixed(1) + " / " + END.toFixed(1) + " s, events " + n + "/" + events.length;
    if (!fromScrub) scrub.value = String(T);
    draw();
  }

  // ---- playing
  function setPlaying(p) { playing = p; playBtn.innerHTML = p ? "&#10074;&#10074;" : "&#9654;"; lastFrame = null; if (p) requestAnimationFrame(frame); }
  function frame(now) {
    if (!playing) return;
    if (lastFrame !== null) setTime(T + ((now - lastFrame) / 1000) * Number(speedSel.value));
    lastFrame = now;
    if (T >= END) { setPlaying(false); return; }
    requestAnimationFrame(frame);
  }
  playBtn.addEventListener("click", () => { if (T >= END) setTime(0); setPlaying(!playing); });
  scrub.addEventListener("input", () => setTime(Number(scrub.value), true));
  addEventListener("keydown", (e) => {
    if (e.target === speedSel) return;
    const step = e.shiftKey ? 10 : 1;
    if (e.key === " ") { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === "ArrowRight") { e.preventDefault(); setTime(T + step); }
    else if (e.key === "ArrowLeft") { e.preventDefault(); setTime(T - step); }
    else if (e.key === "Home") setTime(0);
    else if (e.key === "End") setTime(END);
  });

  // ---- timeline marks and legend
  const marks = $("marks");
  events.forEach((e) => {
    const m = document.createElement("span");
    m.style.left = (END > 0 ? (100 * e.t) / END : 0) + "%";
    m.style.background = EVENT_COLORS[e.kind] || "#444";
    m.addEventListener("mouseenter", () => {
      tip.textContent = e.kind + "\n" + figures(e); tip.style.display = "block";
      tip.style.left = Math.min(m.offsetLeft, innerWidth - 320) + "px";
    });
    m.addEventListener("mouseleave", () => { tip.style.display = "none"; });
    m.addEventListener("click", () => { setPlaying(false); setTime(e.t); });
    marks.appendChild(m);
  });
  const legend = [["known obstacle", COLORS.known], ["unknown (true, unseen)", COLORS.unknown],
    ["sensed: on the robot's map", COLORS.sensed], ["laser returns", COLORS.scan], ["path followed now", COLORS.plan],
    ["driven so far", COLORS.trail], ["robot", COLORS.robot], ["landmark [tasks]", COLORS.landmark]];
  $("legend").innerHTML = legend.map(([n, c]) => '<div><i style="background:' + c + '"></i>' + n + "</div>").join("")
    + '<div style="margin-top:4px;color:#555">space: play/pause, arrows: &plusmn;1 s<br>drag: pan, wheel: zoom</div>';

  // ---- start: #t=SECONDS opens paused there; otherwise play from 0
  function fromHash() {
    const m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(location.hash);
    return m ? Number(m[1]) : null;
  }
  addEventListener("resize", () => { fit(); draw(); });
  addEventListener("hashchange", () => { const t = fromHash(); if (t !== null) { setPlaying(false); setTime(t); } });
  fit();
  const t0 = fromHash();
  setTime(t0 === null ? 0 : t0);
  // When the first frame was drawn, in milliseconds since navigation began (for measurements).
  document.body.dataset.firstFrameMs = performance.now().toFixed(1);
  if (t0 === null) setPlaying(true);
})();
