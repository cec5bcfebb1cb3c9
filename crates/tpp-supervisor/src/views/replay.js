// da-tpp replay page (CONTRACTS.md section 7). Reads the JSON block #replay-data and draws the run at time T
// on a canvas; keeps the outputs #robot and #events current with T. No network requests.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const W = D.world, path = D.path, events = D.events;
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
  function upper(list, t, key) { // first index with key(list[i]) > t
    let lo = 0, hi = list.length;
    while (lo < hi) { const m = (lo + hi) >> 1; if (key(list[m]) <= t) lo = m + 1; else hi = m; }
    return lo;
  }
  function robotAt(t) {
    if (!path.length) return [0, 0];
    if (t <= path[0][0]) return [path[0][1], path[0][2]];
    const last = path[path.length - 1];
    if (t >= last[0]) return [last[1], last[2]];
    const k = upper(path, t, (p) => p[0]);
    const a = path[k - 1], b = path[k], span = b[0] - a[0];
    const s = span > 0 ? (t - a[0]) / span : 1;
    return [a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])];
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
  function shapePath(s) {
    ctx.beginPath();
    if (s.r) ctx.rect(sx(s.r[0]), sy(s.r[3]), (s.r[2] - s.r[0]) * view.scale, (s.r[3] - s.r[1]) * view.scale);
    else if (s.c) ctx.arc(sx(s.c[0]), sy(s.c[1]), s.c[2] * view.scale, 0, 2 * Math.PI);
    else if (s.p) { s.p.forEach((q, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, sx(q[0]), sy(q[1]))); ctx.closePath(); }
  }
  function fillShape(s, fill, stroke, dash) {
    shapePath(s); ctx.fillStyle = fill; ctx.fill();
    if (stroke) { ctx.setLineDash(dash || []); ctx.strokeStyle = stroke; ctx.lineWidth = 1; ctx.stroke(); ctx.setLineDash([]); }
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
    W.obstacles.forEach((o, i) => {
      if (o.k) fillShape(o.s, COLORS.known, COLORS.knownStroke);
      else if (obs.has(i)) fillShape(o.s, COLORS.sensed, COLORS.unknownStroke);
      else fillShape(o.s, COLORS.unknown, COLORS.unknownStroke, [4, 3]);
    });
    ctx.fillStyle = COLORS.sensed;
    for (const r of cells.values()) ctx.fillRect(sx(r[0]), sy(r[3]), (r[2] - r[0]) * view.scale, (r[3] - r[1]) * view.scale);
  }
  function drawScan(t) {
    const k = upper(D.scans, t, (s) => s.t) - 1;
    if (k < 0) return;
    const s = D.scans[k];
    ctx.fillStyle = COLORS.scan;
    s.r.forEach((cm, i) => {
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
    const n = upper(path, t, (p) => p[0]);
    const here = robotAt(t);
    polyline(path.slice(0, n).map((p) => [p[1], p[2]]).concat([here]), COLORS.trail, 3);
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
