// The page of `sas serve` and `sas run --serve`: plain JavaScript and SVG, no build step.
// The server sends the working memory as changed shapes and numbers; this file keeps the whole
// WM, writes each node's line as `sas replay` does, draws it (subtrees under merely allocated
// tasks folded), the Gantt chart, the decision log and a node's history, and asks the server
// for other cycles.
"use strict";

const F = {}; // row field -> position, from the server's hello
const view = {
  live: false, follow: false, arms: [],
  nodes: new Map(), // id -> shape (fields named by the server's hello)
  values: new Map(), // id -> [σ, λ, e] in thousandths, for a behaviour
  children: new Map(), // id -> [child ids]
  marks: { cycle: null, won: new Set(), waits: {} },
  cycle: 0, t: 0, lastCycle: 0, shown: false,
  opened: new Set(), closed: new Set(),
  decisions: [], gantt: null, history: null,
};
let socket = null;
// How long the page takes to take in the WM's changes (read by benchmarks/bench_web.py).
window.sasStats = { updates: 0, rowsChanged: 0, totalMs: 0, maxMs: 0 };

const $ = (id) => document.getElementById(id);
const esc = (text) => String(text).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));

// σ, λ or e from its thousandths, as Python's `.3f` writes it (-0.000 keeps its sign).
function fixed3(k) {
  const sign = k < 0 || Object.is(k, -0) ? "-" : "";
  const a = Math.abs(k);
  return `${sign}${Math.floor(a / 1000)}.${String(a % 1000).padStart(3, "0")}`;
}

// A node's line exactly as `sas replay` prints it, from its shape and its behaviour's σ, λ, e
// (sas.web.sample.page_label is the reference).
function lineOf(id, r) {
  const parts = [`#${id} ${r[F.task]}`, `[${r[F.state]}]`];
  const kind = r[F.kind];
  if (kind === "alternatives") parts.push("alternatives");
  if (kind !== "alive") {
    parts.push(`rel=${r[F.releaser] ? "T" : "F"}`, `post=${r[F.postcondition] ? "T" : "F"}`, `μ=${r[F.mu]}`);
  }
  const v = view.values.get(id);
  if (v) parts.push(`σ=${fixed3(v[0])} λ=${fixed3(v[1])}s e=${fixed3(v[2])}`);
  if (r[F.held].length) parts.push("holds " + r[F.held].join(", "));
  if (r[F.failure]) parts.push(`failed: ${r[F.failure]}`);
  return parts.join("  ");
}

// A node's line as spans: its title (click: history), its state coloured, the rest.
function labelHtml(id, r) {
  const title = `#${id} ${r[F.task]}`;
  const state = `  [${r[F.state]}]`;
  let rest = lineOf(id, r).slice(title.length);
  let html = `<span class="title" data-node="${id}">${esc(title)}</span>`;
  if (rest.startsWith(state)) {
    html += `  <span class="state s-${r[F.state]}">[${esc(r[F.state])}]</span>`;
    rest = rest.slice(state.length);
  }
  return html + esc(rest);
}

function markOf(id) {
  if (view.marks.won.has(id)) return ["won", "won"];
  const waits = view.marks.waits[String(id)];
  return waits ? ["waits", waits] : ["", ""];
}

function isOpen(id) {
  if (view.opened.has(id)) return true;
  if (view.closed.has(id)) return false;
  const state = view.nodes.get(id)[F.state];
  return state === "enabled" || state === "running";
}

function subtreeSize(id) {
  let size = 0;
  const stack = [...(view.children.get(id) || [])];
  while (stack.length) {
    const next = stack.pop();
    size += 1;
    stack.push(...(view.children.get(next) || []));
  }
  return size;
}

function rebuildChildren() {
  view.children = new Map();
  for (const [id, r] of view.nodes) {
    const parent = r[F.parent];
    if (parent === null) continue;
    if (!view.children.has(parent)) view.children.set(parent, []);
    view.children.get(parent).push(id);
  }
  for (const list of view.children.values()) list.sort((a, b) => a - b);
}

function nodeHtml(id, depth) {
  const r = view.nodes.get(id);
  const kids = view.children.get(id) || [];
  const toggle = kids.length ? (isOpen(id) ? "▾" : "▸") : " ";
  const [kind, text] = markOf(id);
  return `<div class="node" data-id="${id}" style="padding-left:${depth * 14}px">` +
    `<span class="toggle">${toggle}</span><span class="label">${labelHtml(id, r)}</span>` +
    `<span class="mark ${kind}">${esc(text)}</span></div>`;
}

// The tree is drawn as a window of fixed-height lines over the flattened visible nodes, so
// that a 10,000-node WM costs the page only the lines in view.
const LINE_PX = 18;
let flat = []; // visible lines in order: [id, depth] for a node, [id, depth, count] for a fold

function flatten() {
  const roots = [...view.nodes.keys()].filter((id) => view.nodes.get(id)[F.parent] === null);
  flat = [];
  const stack = roots.map((id) => [id, 0]);
  while (stack.length) {
    const [id, depth] = stack.pop();
    flat.push([id, depth]);
    const kids = view.children.get(id) || [];
    if (!kids.length) continue;
    if (isOpen(id)) {
      for (let i = kids.length - 1; i >= 0; i--) stack.push([kids[i], depth + 1]);
    } else {
      flat.push([id, depth + 1, subtreeSize(id)]);
    }
  }
}

function drawWindow() {
  const box = $("wm");
  const first = Math.max(0, Math.floor(box.scrollTop / LINE_PX) - 100);
  const last = Math.min(flat.length, first + Math.ceil((box.clientHeight || 800) / LINE_PX) + 200);
  const html = [`<div style="height:${first * LINE_PX}px"></div>`];
  for (const [id, depth, folded] of flat.slice(first, last)) {
    html.push(folded === undefined ? nodeHtml(id, depth)
      : `<div class="folded" style="padding-left:${depth * 14}px">… ${folded} nodes folded</div>`);
  }
  html.push(`<div style="height:${(flat.length - last) * LINE_PX}px"></div>`);
  $("wm-lines").innerHTML = html.join("");
}

function drawTree() {
  flatten();
  drawWindow();
}

// Changes that neither add nor remove a node nor change a state (which folds) only redraw
// the lines in view; others flatten the tree again first.
function applyWm(message) {
  const started = performance.now();
  let restructure = message.removed.length > 0;
  for (const id of message.removed) {
    view.nodes.delete(id);
    view.values.delete(id);
  }
  let changed = 0;
  for (const [key, shape] of Object.entries(message.shapes)) {
    const id = Number(key);
    const before = view.nodes.get(id);
    if (!before || before[F.state] !== shape[F.state]) restructure = true;
    view.nodes.set(id, shape);
    changed += 1;
  }
  const behaviours = message.behaviours, k = message.thousandths;
  for (let i = 0; i < behaviours.length; i++) {
    view.values.set(behaviours[i], [k[3 * i], k[3 * i + 1], k[3 * i + 2]]);
  }
  changed += behaviours.length;
  if (message.frame !== null && message.frame !== undefined) showFrame(`/frame.jpg?number=${message.frame}`);
  view.marks = { cycle: message.marks.cycle, won: new Set(message.marks.won), waits: message.marks.waits };
  view.cycle = message.cycle;
  view.t = message.t;
  view.shown = true;
  if (restructure) {
    rebuildChildren();
    flatten();
  }
  drawWindow();
  showCycle();
  moveGanttCursor();
  const spent = performance.now() - started;
  const stats = window.sasStats;
  stats.updates += 1;
  stats.rowsChanged += changed;
  stats.totalMs += spent;
  stats.maxMs = Math.max(stats.maxMs, spent);
}

// The camera frame at `url`: a live run's latest, or a recorded run's of the cycle shown.
function showFrame(url) {
  $("camera-panel").hidden = false;
  if ($("camera").getAttribute("src") !== url) $("camera").src = url;
}

function showCycle() {
  const slider = $("cycle");
  slider.max = String(Math.max(view.lastCycle, view.cycle));
  if (!dragging) slider.value = String(view.cycle);
  if (!view.shown) return; // no WM yet: say no cycle
  const following = view.follow ? " · following the live run" : "";
  $("cycle-label").textContent = `cycle ${view.cycle} · t=${view.t.toFixed(3)} s${following}`;
}

// ---------------------------------------------------------------- Gantt chart
const PALETTE = ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"];

// The chart's time axis as last drawn: a new cycle only moves the cursor while it fits.
let ganttX = null;

function moveGanttCursor() {
  const cursor = $("gantt-now");
  if (!ganttX || !cursor || view.t > ganttX.end) {
    drawGantt();
    return;
  }
  const at = String(ganttX.x(view.t));
  cursor.setAttribute("x1", at);
  cursor.setAttribute("x2", at);
}

function drawGantt() {
  const g = view.gantt;
  const svg = $("gantt");
  if (!g) return;
  const width = svg.clientWidth || 600;
  const left = 50, right = 10, rowH = 40;
  const height = 20 + rowH * g.arms.length;
  svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
  svg.style.height = `${height}px`;
  const end = Math.max(g.end_s, view.t, 1e-6);
  const x = (s) => left + (s / end) * (width - left - right);
  ganttX = { end, x };
  const colour = (group) => PALETTE[Math.max(0, g.groups.indexOf(group)) % PALETTE.length];
  const parts = [];
  g.arms.forEach((arm, i) => {
    const y = 10 + i * rowH;
    parts.push(`<text x="4" y="${y + 18}" font-size="12">${esc(arm)}</text>`);
    for (const [barArm, node, task, group, start, stop, status] of g.bars) {
      if (barArm !== arm) continue;
      parts.push(`<rect class="bar" data-node="${node}" x="${x(start)}" y="${y}" width="${Math.max(1, x(stop) - x(start))}" height="${rowH - 14}" fill="${colour(group)}" stroke="${status === "failure" ? "#900" : "none"}"><title>${esc(task)} (${status}) ${start.toFixed(2)}–${stop.toFixed(2)} s</title></rect>`);
    }
    for (const [waitArm, node, task, resource, rival, start, stop] of g.waits) {
      if (waitArm !== arm) continue;
      parts.push(`<rect class="wait" data-node="${node}" x="${x(start)}" y="${y + rowH - 12}" width="${Math.max(1, x(stop) - x(start))}" height="6" fill="#c0392b"><title>${esc(task)} waits for ${esc(resource)} (held by ${esc(rival)}) ${start.toFixed(2)}–${stop.toFixed(2)} s</title></rect>`);
    }
  });
  parts.push(`<line id="gantt-now" x1="${x(view.t)}" x2="${x(view.t)}" y1="0" y2="${height}" stroke="#000" stroke-dasharray="3 2"/>`);
  parts.push(`<text x="${width - right}" y="${height - 2}" font-size="10" text-anchor="end">${end.toFixed(1)} s</text>`);
  svg.innerHTML = parts.join("");
}

// ---------------------------------------------------------------- decisions
function drawDecisions() {
  const arm = $("filter-arm").value;
  const node = $("filter-node").value.trim().replace(/^#/, "");
  const shown = view.decisions.filter(([, , dArm, dNode, task]) =>
    (!arm || dArm === arm) && (!node || String(dNode) === node || task.includes(node)));
  const rows = shown.slice(-400).map(([cycle, t, dArm, dNode, , outcome, reason]) =>
    `<tr class="${outcome}" data-cycle="${cycle}" data-node="${dNode}"><td>${cycle}</td><td>${t.toFixed(2)}</td><td>${esc(dArm)}</td><td>#${dNode}</td><td>${esc(reason)}</td></tr>`);
  const more = shown.length > 400 ? `<tr><td colspan="5">… ${shown.length - 400} earlier</td></tr>` : "";
  $("decisions").tBodies[0].innerHTML = more + rows.join("");
}

// ---------------------------------------------------------------- a node's history
function drawHistory() {
  const h = view.history;
  if (!h) return;
  $("history-title").textContent = `#${h.node} ${h.task}`;
  const svg = $("history-plot");
  const width = svg.clientWidth || 600, height = 110, pad = 8;
  svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
  const end = Math.max(view.gantt ? view.gantt.end_s : 0, ...h.events.map((e) => e[1]), 1e-6);
  const values = h.emphasis.map((p) => p[2]);
  const top = Math.max(...values, 1e-6);
  const x = (s) => pad + (s / end) * (width - 2 * pad);
  const y = (e) => height - pad - (e / top) * (height - 2 * pad);
  const parts = [];
  if (h.emphasis.length) {
    let path = "";
    h.emphasis.forEach(([, t, e], i) => {
      path += i === 0 ? `M${x(t)},${y(e)}` : `H${x(t)}V${y(e)}`;
    });
    path += `H${x(end)}`;
    parts.push(`<path d="${path}" fill="none" stroke="#4e79a7" stroke-width="1.5"/>`);
    parts.push(`<text x="${pad}" y="12" font-size="10">e ≤ ${top.toFixed(2)}</text>`);
  }
  for (const [, t, text] of h.events) {
    const colour = /won/.test(text) ? "#1a7f1a" : /waits/.test(text) ? "#c0392b" : /fail/.test(text) ? "#900" : /retired/.test(text) ? "#2a6fb0" : "#999";
    parts.push(`<line x1="${x(t)}" x2="${x(t)}" y1="${height - 14}" y2="${height}" stroke="${colour}" stroke-width="2"><title>${esc(text)}</title></line>`);
  }
  svg.innerHTML = parts.join("");
  $("history-events").innerHTML = h.events.map(([cycle, t, text]) =>
    `<li data-cycle="${cycle}">cycle ${cycle} · t=${t.toFixed(2)} s: ${esc(text)}</li>`).join("");
}

// ---------------------------------------------------------------- talking to the server
function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

let dragging = false;
let pending = null;
let lastAsked = 0;
function goto(cycle) {
  cycle = Math.max(0, Math.min(cycle, view.lastCycle));
  view.follow = false;
  pending = cycle;
  const now = Date.now();
  if (now - lastAsked >= 100) flush();
  else setTimeout(flush, 100 - (now - lastAsked));
}
function flush() {
  if (pending === null) return;
  lastAsked = Date.now();
  send({ type: "goto", cycle: pending });
  pending = null;
}

function showError(text) {
  const box = $("error");
  box.hidden = !text;
  box.textContent = text || "";
}

function handle(message) {
  switch (message.type) {
    case "hello":
      message.fields.forEach((name, i) => { F[name] = i; });
      view.live = message.live;
      view.follow = message.live;
      view.arms = message.arms;
      $("source").textContent = `${message.live ? "live run" : "trace"} ${message.source} · ${message.task} · ${message.world} · seed ${message.seed}`;
      $("follow").hidden = !message.live;
      $("filter-arm").innerHTML = '<option value="">all</option>' + message.arms.map((a) => `<option>${esc(a)}</option>`).join("");
      break;
    case "wm":
      applyWm(message);
      break;
    case "decisions":
      view.decisions.push(...message.items);
      drawDecisions();
      break;
    case "gantt":
      view.gantt = message;
      drawGantt();
      break;
    case "history":
      view.history = message;
      drawHistory();
      break;
    case "frame":
      showFrame(`/frame.jpg?n=${message.number}`);
      break;
    case "status": {
      view.lastCycle = message.last_cycle;
      const what = message.state === "running" ? `running · cycle ${message.last_cycle} · t=${message.t.toFixed(2)} s` : message.state;
      $("status").textContent = `${what}${message.message ? ": " + message.message : ""}`;
      $("status").dataset.state = message.state;
      if (message.state === "error") showError(message.message);
      else if (message.state !== "running" && message.state !== "done") showError(`the run ended ${message.state}${message.message ? ": " + message.message : ""}`);
      showCycle();
      break;
    }
    case "error":
      showError(message.message);
      break;
  }
}

function connect() {
  socket = new WebSocket(`ws://${location.host}/ws`);
  socket.onmessage = (event) => handle(JSON.parse(event.data));
  socket.onclose = () => {
    $("status").textContent += " · disconnected";
    $("status").dataset.connection = "closed";
  };
}

// ---------------------------------------------------------------- controls
$("cycle").addEventListener("input", (event) => { dragging = true; goto(Number(event.target.value)); });
$("cycle").addEventListener("change", (event) => { dragging = false; goto(Number(event.target.value)); });
$("first").onclick = () => goto(0);
$("back").onclick = () => goto(view.cycle - 1);
$("next").onclick = () => goto(view.cycle + 1);
$("last").onclick = () => goto(view.lastCycle);
$("follow").onclick = () => { view.follow = true; send({ type: "follow" }); };
$("unfold").onclick = () => { view.closed.clear(); for (const id of view.nodes.keys()) view.opened.add(id); drawTree(); };
$("refold").onclick = () => { view.opened.clear(); view.closed.clear(); drawTree(); };
document.addEventListener("keydown", (event) => {
  if (event.target.tagName === "INPUT" && event.target.type !== "range") return;
  if (event.key === "ArrowLeft") { event.preventDefault(); goto(view.cycle - 1); }
  if (event.key === "ArrowRight") { event.preventDefault(); goto(view.cycle + 1); }
});
$("wm").addEventListener("click", (event) => {
  const node = event.target.closest(".node");
  if (!node) return;
  const id = Number(node.dataset.id);
  if (event.target.classList.contains("toggle")) {
    if (isOpen(id)) { view.opened.delete(id); view.closed.add(id); } else { view.closed.delete(id); view.opened.add(id); }
    drawTree();
  } else if (event.target.classList.contains("title")) {
    send({ type: "history", node: id });
  }
});
$("gantt").addEventListener("click", (event) => {
  const node = event.target.dataset && event.target.dataset.node;
  if (node !== undefined) send({ type: "history", node: Number(node) });
});
$("decisions").addEventListener("click", (event) => {
  const row = event.target.closest("tr[data-cycle]");
  if (row) goto(Number(row.dataset.cycle));
});
$("history-events").addEventListener("click", (event) => {
  const item = event.target.closest("li[data-cycle]");
  if (item) goto(Number(item.dataset.cycle));
});
$("filter-arm").onchange = drawDecisions;
$("filter-node").oninput = drawDecisions;
window.addEventListener("resize", () => { drawWindow(); drawGantt(); drawHistory(); });
let scrolled = false;
$("wm").addEventListener("scroll", () => {
  if (scrolled) return;
  scrolled = true;
  requestAnimationFrame(() => { scrolled = false; drawWindow(); });
});
connect();
