"use strict";
// The episode report (experiments/report.hpp): the video and a timeline of the mind, synchronised
// both ways, and at the cursor the map, each workspace's competition, the explicit content, the
// model's output and, for a clicked winner, its provenance tree. The data's layout is in
// src/experiments/src/report_data.hpp.

const D = readData();
const T = D.trace;  // null: the episode was not traced (trace level none)
const PERIOD = T ? T.period_ms : 100;
const END_S = T ? T.end_ms / 1000 : (D.metrics.sim_time_s || (D.coverage.length ? D.coverage[D.coverage.length - 1][0] : 0));
const S = (i) => T.strings[i];
const COLORS = ["#2f6fde", "#e0672b", "#1b8a4b", "#9c4fd6", "#c4332b", "#1a9ba6", "#b7791f", "#d6479c", "#5b6b82"];

const view = { t: 0, playing: false, lastFrame: 0, selected: null, drawn: -1, dragging: false };
const video = document.getElementById("video");
const hasVideo = !!D.video;

// --- ids and items -----------------------------------------------------------------------
const BASE = T ? T.workspaces : {};
function fullId(compact, ws) {
  return typeof compact === "string" ? compact : String(BASE[ws] + compact);
}
// The items of the provenance trees, column by column per workspace (report_data.hpp), and
// itemOf(id) to look one up: {t, ws, type, by, activation, from: [full ids], signal, j} or null.
const LOCAL = 2 ** 48;
const TABLES = new Map();  // base -> {ws, ids, t, kind, activation, first (into from), from, content}
if (T) {
  for (const [ws, c] of Object.entries(T.items)) {
    const n = c.id.length;
    const table = { ws, ids: new Float64Array(n), t: new Float64Array(n), kind: c.kind, activation: c.activation,
                    first: new Uint32Array(n + 1), from: c.from, content: c.content };
    let id = BASE[ws], t = 0, at = 0;
    for (let i = 0; i < n; ++i) {
      id += c.id[i]; t += c.t[i];
      table.ids[i] = id; table.t[i] = t;
      table.first[i] = at; at += c.sources[i];
    }
    table.first[n] = at;
    TABLES.set(BASE[ws], table);
  }
}
function itemOf(id) {
  const n = Number(id);
  const table = TABLES.get(Math.floor(n / LOCAL) * LOCAL);
  if (!table) return null;
  let lo = 0, hi = table.ids.length - 1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (table.ids[mid] < n) lo = mid + 1;
    else if (table.ids[mid] > n) hi = mid - 1;
    else {
      const from = [];
      for (let k = table.first[mid]; k < table.first[mid + 1]; ++k) {
        const f = table.from[k];
        from.push(typeof f === "string" ? f : String(n - f));
      }
      const [type, by] = T.kinds[table.kind[mid]];
      const content = table.content[String(n - Math.floor(n / LOCAL) * LOCAL)];
      return { t: table.t[mid], ws: table.ws, type: S(type), by: S(by), activation: table.activation[mid], from,
               signal: content && content[0] !== null ? S(content[0]) : "", j: content ? content[1] : null };
    }
  }
  return null;
}

// --- lookups at a time ------------------------------------------------------------------
function tickAt(t) {
  if (!T) return 0;
  return Math.max(0, Math.min(T.ticks - 1, Math.round((t * 1000) / PERIOD)));
}
// The last row whose time (row[0], ms) is at or before `ms`; -1 if none.
function lastAtOrBefore(rows, ms) {
  let lo = 0, hi = rows.length - 1, found = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (rows[mid][0] <= ms) { found = mid; lo = mid + 1; } else hi = mid - 1;
  }
  return found;
}
function poseAt(k) {
  return [T.pose[3 * k], T.pose[3 * k + 1], T.pose[3 * k + 2]];
}
// The competition record of workspace `ws` for tick k: the tick's own, else the nearest tick's.
function competitionAt(ws, k) {
  const records = T.competitions[ws];
  if (!records || !records.length) return null;
  for (let d = 0; d < records.length; ++d) {
    if (k - d >= 0 && records[k - d]) return records[k - d];
    if (k + d < records.length && records[k + d]) return records[k + d];
  }
  return null;
}

// --- derived series (once) ----------------------------------------------------------------
let attentionDistance = null, kernelScale = null;
if (T) {
  attentionDistance = new Float64Array(T.ticks).fill(NaN);
  kernelScale = new Float64Array(T.ticks).fill(NaN);
  let a = -1;
  for (let k = 0; k < T.ticks; ++k) {
    while (a + 1 < T.attention.length && T.attention[a + 1][0] <= k * PERIOD) ++a;
    if (a < 0) continue;
    const [, x, y, , , scale] = T.attention[a];
    const [px, py] = poseAt(k);
    attentionDistance[k] = Math.hypot(x - px, y - py);
    if (typeof scale === "number") kernelScale[k] = scale;
  }
}
const palette = new Map();
function colorOf(label) {
  if (!palette.has(label)) palette.set(label, COLORS[palette.size % COLORS.length]);
  return palette.get(label);
}
if (T) for (const b of T.behaviors) colorOf(b[3]);

// --- header -------------------------------------------------------------------------------
function renderHeader() {
  const m = D.metrics;
  const status = document.getElementById("status");
  status.textContent = m.status || "unknown";
  status.className = "status " + statusClass(m.status);
  document.getElementById("message").textContent = m.message || "";
  const parts = [];
  for (const k of ["scenario", "world", "model", "seed", "mode", "workers"]) if (k in m) parts.push(k + " " + m[k]);
  if ("sim_time_s" in m) parts.push(formatValue(m.sim_time_s) + " s simulated");
  if ("wall_time_s" in m) parts.push(formatValue(m.wall_time_s) + " s wall");
  if (!T) parts.push("no trace (trace level none): the timeline shows coverage only");
  document.getElementById("summary").textContent = parts.join(" · ");

  // every key of metrics.json but the expectations, grouped by its first part
  const groups = new Map();
  for (const [key, value] of Object.entries(m)) {
    if (key === "expectations" || key === "message" || key === "status") continue;
    const rows = flatten(value, key);
    const group = rows.length > 1 ? key : "";
    if (!groups.has(group)) groups.set(group, []);
    groups.get(group).push(...rows);
  }
  const box = document.getElementById("metrics");
  for (const [group, rows] of groups) {
    const table = el("table", { class: "metric-group", "data-group": group || "episode" });
    if (group) table.append(el("tr", {}, el("td", { class: "group", colSpan: 2, text: group })));
    for (const [key, value] of rows) {
      const name = group ? key.slice(group.length + 1) : key;
      table.append(el("tr", { "data-key": key }, el("td", { text: name }), el("td", { class: "num", text: formatValue(value) })));
    }
    box.append(table);
  }

  const expectations = Array.isArray(m.expectations) ? m.expectations : [];
  const section = document.getElementById("expectations-section");
  if (!expectations.length) {
    document.getElementById("expectations-summary").textContent = "Expectations: none";
  } else {
    const failed = expectations.filter((e) => !e.passed).length;
    document.getElementById("expectations-summary").textContent =
      "Expectations: " + expectations.length + (failed ? ", " + failed + " failed" : ", all passed");
    if (failed) section.open = true;
    const table = document.getElementById("expectations");
    table.append(el("thead", {}, el("tr", {}, ...["expectation", "at", "", "measured", "bound", "margin", "note"].map((h) => el("th", { text: h })))));
    const body = el("tbody");
    for (const e of expectations) {
      body.append(el("tr", { class: e.passed ? "passed" : "failed" },
        el("td", { text: e.expectation || "" }), el("td", { class: "mono", text: e.at || "" }),
        el("td", { class: "verdict", text: e.passed ? "passed" : "failed" }),
        el("td", { class: "num", text: formatValue(e.measured) }), el("td", { class: "num", text: formatValue(e.bound) }),
        el("td", { class: "num", text: formatValue(e.margin) }), el("td", { text: e.note || "" })));
    }
    table.append(body);
  }

  const settings = document.getElementById("settings");
  for (const [path, value] of D.scenario) settings.append(el("tr", {}, el("td", { class: "mono", text: path }), el("td", { class: "mono", text: value })));
}

// --- timeline -------------------------------------------------------------------------------
const canvas = document.getElementById("timeline");
const LABEL_W = 150, AXIS_H = 18, PAD_R = 10;
const tracks = [];
function track(label, height, draw, describe) { tracks.push({ label, height, draw, describe }); }
const stateColors = T ? T.state_names.map((_, i) => COLORS[i % COLORS.length]) : [];

function plotLine(ctx, x, y, w, h, points, lo, hi, color, dashed) {
  ctx.save();
  ctx.beginPath();
  ctx.strokeStyle = color;
  ctx.lineWidth = 1.5;
  if (dashed) ctx.setLineDash([4, 3]);
  let pen = false;
  for (const [t, v] of points) {
    if (v === null || Number.isNaN(v)) { pen = false; continue; }
    const px = x + (t / END_S) * w, py = y + h - ((v - lo) / (hi - lo || 1)) * h;
    if (pen) ctx.lineTo(px, py); else ctx.moveTo(px, py);
    pen = true;
  }
  ctx.stroke();
  ctx.restore();
}
function tickSeries(values) {
  const out = [];
  for (let k = 0; k < values.length; ++k) out.push([(k * PERIOD) / 1000, values[k]]);
  return out;
}
function maxOf(values, floor) {
  let m = floor;
  for (const v of values) if (typeof v === "number" && v > m) m = v;
  return m;
}
function nearestMark(list, t, tolerance) {
  let best = null;
  for (const row of list) {
    const d = Math.abs(row[0] / 1000 - t);
    if (d <= tolerance && (!best || d < best.d)) best = { d, row };
  }
  return best && best.row;
}

track("coverage", 36, (ctx, x, y, w, h) => {
  plotLine(ctx, x, y, w, h, D.coverage, 0, 1, COLORS[2]);
}, (t) => {
  const i = lastAtOrBefore(D.coverage.map((r) => [r[0] * 1000, r[1]]), t * 1000);
  return i < 0 ? "" : "coverage " + formatG(D.coverage[i][1], 3);
});
if (T) {
  const stateMax = maxOf(T.state.flatMap((r) => r.slice(1)), 1);
  track("model state", 48, (ctx, x, y, w, h) => {
    T.state_names.forEach((name, i) => {
      plotLine(ctx, x, y, w, h, T.state.map((r) => [r[0] / 1000, r[i + 1]]), 0, stateMax, stateColors[i]);
    });
  }, (t) => {
    const i = lastAtOrBefore(T.state, t * 1000);
    return i < 0 ? "" : T.state_names.map((n, k) => n + " " + formatValue(T.state[i][k + 1])).join(", ");
  });
  const distMax = maxOf([...attentionDistance, ...kernelScale], 1);
  track("attention: distance, kernel (m)", 40, (ctx, x, y, w, h) => {
    plotLine(ctx, x, y, w, h, tickSeries(attentionDistance), 0, distMax, COLORS[0]);
    plotLine(ctx, x, y, w, h, tickSeries(kernelScale), 0, distMax, COLORS[1], true);
  }, (t) => {
    const k = tickAt(t);
    if (Number.isNaN(attentionDistance[k])) return "no context command yet";
    return "target at " + formatG(attentionDistance[k], 3) + " m, kernel scale " + formatValue(kernelScale[k]) + " m";
  });
  track("behaviors: mission / simple", 30, (ctx, x, y, w, h) => {
    for (const [t0, t1, layer, label] of T.behaviors) {
      const row = layer === "mission" ? 0 : 1;
      ctx.fillStyle = colorOf(label);
      const x0 = x + (t0 / 1000 / END_S) * w, x1 = x + (t1 / 1000 / END_S) * w;
      ctx.fillRect(x0, y + row * (h / 2) + 1, Math.max(1, x1 - x0), h / 2 - 2);
    }
  }, (t) => {
    const ms = t * 1000;
    const now = T.behaviors.filter((b) => b[0] <= ms && ms <= b[1]);
    return now.length ? now.map((b) => b[2] + ": " + b[3] + " (" + b[4] + ")").join("\n") : "no behavior";
  });
  track("bumps ▼ / reflexes |", 24, (ctx, x, y, w, h) => {
    ctx.fillStyle = COLORS[4];
    for (const [t] of T.bumps) {
      const px = x + (t / 1000 / END_S) * w;
      ctx.beginPath(); ctx.moveTo(px - 4, y + 1); ctx.lineTo(px + 4, y + 1); ctx.lineTo(px, y + h / 2); ctx.fill();
    }
    ctx.fillStyle = COLORS[1];
    for (const [t] of T.reflexes) ctx.fillRect(x + (t / 1000 / END_S) * w - 0.5, y + h / 2 + 1, 2, h / 2 - 2);
  }, (t) => {
    const b = nearestMark(T.bumps, t, 0.5), r = nearestMark(T.reflexes, t, 0.5);
    return [b ? "bump: panel " + b[1] + " at " + seconds(b[0]) + " s" : "", r ? "reflex: " + r[1] + " (" + r[2] + ") at " + seconds(r[0]) + " s" : ""]
      .filter(Boolean).join("\n");
  });
  const mismatchMax = maxOf(T.signals.mismatch, 1), noveltyMax = maxOf(T.signals.novelty, 1);
  track("mismatch / novelty per s", 36, (ctx, x, y, w, h) => {
    const bw = Math.max(1, w / END_S);
    T.signals.mismatch.forEach((n, s) => {
      if (!n) return;
      ctx.fillStyle = COLORS[4];
      const bh = (n / mismatchMax) * (h / 2 - 1);
      ctx.fillRect(x + (s / END_S) * w, y + h / 2 - bh, bw, bh);
    });
    T.signals.novelty.forEach((n, s) => {
      if (!n) return;
      ctx.fillStyle = COLORS[3];
      ctx.fillRect(x + (s / END_S) * w, y + h / 2 + 1, bw, (n / noveltyMax) * (h / 2 - 1));
    });
  }, (t) => {
    const s = Math.floor(t);
    return "in second " + s + ": " + (T.signals.mismatch[s] || 0) + " mismatch, " + (T.signals.novelty[s] || 0) + " novelty";
  });
  track("context commands", 18, (ctx, x, y, w, h) => {
    ctx.fillStyle = COLORS[0];
    for (const [t] of T.attention) ctx.fillRect(x + (t / 1000 / END_S) * w - 0.5, y + 2, 2, h - 4);
    ctx.fillStyle = COLORS[3];
    for (const [t] of T.params) ctx.fillRect(x + (t / 1000 / END_S) * w - 0.5, y + h / 2, 2, h / 2 - 2);
  }, (t) => {
    const a = nearestMark(T.attention, t, 0.5), p = nearestMark(T.params, t, 0.5);
    return [a ? "attention to (" + a[1] + ", " + a[2] + "), " + S(a[3]) + " at " + seconds(a[0]) + " s" : "",
            p ? "parameters of " + p[1] + ": " + JSON.stringify(p[2]) : ""].filter(Boolean).join("\n");
  });
}

let staticLayer = null;
function layout() {
  const ratio = window.devicePixelRatio || 1;
  const width = canvas.clientWidth || 900;
  const height = tracks.reduce((h, tr) => h + tr.height + 4, 0) + AXIS_H;
  canvas.style.height = height + "px";
  canvas.width = Math.round(width * ratio);
  canvas.height = Math.round(height * ratio);
  staticLayer = document.createElement("canvas");
  staticLayer.width = canvas.width;
  staticLayer.height = canvas.height;
  const ctx = staticLayer.getContext("2d");
  ctx.scale(ratio, ratio);
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, width, height);
  ctx.font = "12px system-ui, sans-serif";
  const w = width - LABEL_W - PAD_R;
  let y = 0;
  for (const tr of tracks) {
    tr.y = y;
    ctx.fillStyle = "#f3f5f8";
    ctx.fillRect(LABEL_W, y, w, tr.height);
    ctx.fillStyle = "#667085";
    ctx.textBaseline = "middle";
    ctx.fillText(tr.label, 4, y + tr.height / 2, LABEL_W - 8);
    tr.draw(ctx, LABEL_W, y, w, tr.height);
    y += tr.height + 4;
  }
  // the time axis
  ctx.fillStyle = "#667085";
  ctx.strokeStyle = "#c7ced9";
  ctx.textBaseline = "top";
  const step = [1, 2, 5, 10, 20, 30, 60, 120, 300, 600].find((s) => (END_S / s) * 60 <= w) || 600;
  for (let s = 0; s <= END_S + 1e-9; s += step) {
    const px = LABEL_W + (s / END_S) * w;
    ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, y); ctx.stroke();
    ctx.fillText(s + " s", px + 2, y + 2);
  }
  view.drawn = -1;
  render(true);
}
function xToTime(clientX) {
  const r = canvas.getBoundingClientRect();
  const w = r.width - LABEL_W - PAD_R;
  return Math.max(0, Math.min(END_S, ((clientX - r.left - LABEL_W) / w) * END_S));
}
function drawTimeline() {
  const ctx = canvas.getContext("2d");
  const ratio = window.devicePixelRatio || 1;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.drawImage(staticLayer, 0, 0);
  ctx.scale(ratio, ratio);
  const width = canvas.width / ratio, height = canvas.height / ratio;
  const px = LABEL_W + (view.t / END_S) * (width - LABEL_W - PAD_R);
  ctx.strokeStyle = "#c4332b";
  ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, height - AXIS_H); ctx.stroke();
}

// --- the map ------------------------------------------------------------------------------------
const mapCanvas = document.getElementById("map");
const mapImages = new Map();  // map index -> canvas of its cells
let mapBounds = null;
if (T) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const [, ox, oy, res, w, h] of T.maps) {
    x0 = Math.min(x0, ox); y0 = Math.min(y0, oy); x1 = Math.max(x1, ox + w * res); y1 = Math.max(y1, oy + h * res);
  }
  for (let k = 0; k < T.ticks; ++k) {
    const [px, py] = poseAt(k);
    x0 = Math.min(x0, px - 0.5); y0 = Math.min(y0, py - 0.5); x1 = Math.max(x1, px + 0.5); y1 = Math.max(y1, py + 0.5);
  }
  if (Number.isFinite(x0)) mapBounds = { x0: x0 - 0.5, y0: y0 - 0.5, x1: x1 + 0.5, y1: y1 + 0.5 };
}
function mapImage(i) {
  if (mapImages.has(i)) return mapImages.get(i);
  const [, , , , w, h, runs] = T.maps[i];
  const c = document.createElement("canvas");
  c.width = w; c.height = h;
  const ctx = c.getContext("2d");
  const img = ctx.createImageData(w, h);
  let cellIndex = 0, n = 0;
  for (const ch of runs) {
    if (ch >= "0" && ch <= "9") { n = n * 10 + (ch.charCodeAt(0) - 48); continue; }
    const v = ch === "f" ? [255, 255, 255, 255] : ch === "o" ? [40, 44, 52, 255] : [200, 205, 212, 255];
    for (let k = 0; k < n; ++k, ++cellIndex) {
      const col = cellIndex % w, row = Math.floor(cellIndex / w);
      const p = ((h - 1 - row) * w + col) * 4;  // rows go up from the origin
      img.data[p] = v[0]; img.data[p + 1] = v[1]; img.data[p + 2] = v[2]; img.data[p + 3] = v[3];
    }
    n = 0;
  }
  ctx.putImageData(img, 0, 0);
  mapImages.set(i, c);
  return c;
}
function drawMap(k, mission) {
  const ratio = window.devicePixelRatio || 1;
  const cw = mapCanvas.clientWidth || 480, ch = Math.round(cw * 0.75);
  if (mapCanvas.width !== Math.round(cw * ratio)) { mapCanvas.width = Math.round(cw * ratio); mapCanvas.height = Math.round(ch * ratio); }
  const ctx = mapCanvas.getContext("2d");
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = "#e8ebef";
  ctx.fillRect(0, 0, mapCanvas.width, mapCanvas.height);
  if (!T || !mapBounds) {
    ctx.fillStyle = "#667085"; ctx.font = 14 * ratio + "px system-ui, sans-serif";
    ctx.fillText("no map in the trace", 12 * ratio, 24 * ratio);
    return;
  }
  const b = mapBounds;
  const scale = Math.min(mapCanvas.width / (b.x1 - b.x0), mapCanvas.height / (b.y1 - b.y0));
  const ox = (mapCanvas.width - (b.x1 - b.x0) * scale) / 2, oy = (mapCanvas.height - (b.y1 - b.y0) * scale) / 2;
  const X = (x) => ox + (x - b.x0) * scale, Y = (y) => mapCanvas.height - oy - (y - b.y0) * scale;
  const i = lastAtOrBefore(T.maps, k * PERIOD);
  if (i >= 0) {
    const [, mx, my, res, w, h] = T.maps[i];
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapImage(i), X(mx), Y(my + h * res), w * res * scale, h * res * scale);
  }
  // the believed path up to the cursor
  ctx.strokeStyle = COLORS[0]; ctx.lineWidth = 2 * ratio; ctx.beginPath();
  for (let q = 0; q <= k; ++q) {
    const [px, py] = poseAt(q);
    if (q === 0) ctx.moveTo(X(px), Y(py)); else ctx.lineTo(X(px), Y(py));
  }
  ctx.stroke();
  // the attention target and its kernel
  const a = lastAtOrBefore(T.attention, k * PERIOD);
  if (a >= 0) {
    const [, tx, ty, , , sc] = T.attention[a];
    ctx.strokeStyle = COLORS[1]; ctx.lineWidth = 1.5 * ratio;
    if (typeof sc === "number") {
      ctx.setLineDash([5 * ratio, 4 * ratio]);
      ctx.beginPath(); ctx.arc(X(tx), Y(ty), sc * scale, 0, 2 * Math.PI); ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.beginPath(); ctx.moveTo(X(tx) - 6 * ratio, Y(ty)); ctx.lineTo(X(tx) + 6 * ratio, Y(ty));
    ctx.moveTo(X(tx), Y(ty) - 6 * ratio); ctx.lineTo(X(tx), Y(ty) + 6 * ratio); ctx.stroke();
  }
  // the explicit content's referents
  if (mission) {
    for (const c of mission[2]) {
      const item = itemOf(fullId(c, T.explicit_content));
      if (!item || !item.j) continue;
      ctx.fillStyle = item.signal === "novelty" ? COLORS[3] : item.signal === "mismatch" ? COLORS[4] : "#5b6b82";
      ctx.beginPath(); ctx.arc(X(item.j[0]), Y(item.j[1]), 3 * ratio, 0, 2 * Math.PI); ctx.fill();
    }
  }
  // the robot
  const [rx, ry, th] = poseAt(k);
  const r = 0.25 * scale;
  ctx.fillStyle = COLORS[4];
  ctx.beginPath();
  ctx.moveTo(X(rx) + Math.cos(th) * r * 1.4, Y(ry) - Math.sin(th) * r * 1.4);
  ctx.lineTo(X(rx) + Math.cos(th + 2.5) * r, Y(ry) - Math.sin(th + 2.5) * r);
  ctx.lineTo(X(rx) + Math.cos(th - 2.5) * r, Y(ry) - Math.sin(th - 2.5) * r);
  ctx.fill();
}

// --- the panels at the cursor ------------------------------------------------------------------
function itemChip(id, label, winner, ws) {
  const b = el("button", { type: "button", class: "chip" + (winner ? " winner" : "") + (view.selected === id ? " selected" : ""),
                           "data-id": id, "data-ws": ws, title: "provenance of " + id }, label);
  b.addEventListener("click", () => showProvenance(id));
  return b;
}
function renderCompetitions(k) {
  const box = document.getElementById("competitions");
  box.replaceChildren();
  for (const ws of Object.keys(T.competitions)) {
    const c = competitionAt(ws, k);
    const card = el("div", { class: "card competition", "data-ws": ws });
    card.append(el("h3", {}, "Competition in the " + ws + " workspace", el("span", { class: "when", text: c ? "t = " + seconds(c[0]) + " s" : "" })));
    if (!c) { card.append(el("p", { class: "note", text: "no competition record" })); box.append(card); continue; }
    const [, threshold, winners, types, context] = c;
    const winnerSet = new Set(winners.map((w) => fullId(w, ws)));
    card.append(el("div", { class: "meta", text: "threshold " + formatG(threshold, 4) + " · context " +
      (context.length ? context.map((r) => "(" + formatG(r[0], 4) + ", " + formatG(r[1], 4) + ")").join(" ") : "none") }));
    const table = el("table", { class: "grid" });
    table.append(el("tr", {}, el("th", { text: "type" }), el("th", { text: "competing" }), el("th", { text: "best candidates: id activation" })));
    const typeOf = new Map(), activationOf = new Map();
    for (const [type, n, best] of types) {
      const chips = el("td", { class: "candidates" });
      for (let i = 0; i < best.length; i += 2) {
        const id = fullId(best[i], ws);
        typeOf.set(id, S(type)); activationOf.set(id, best[i + 1]);
        const label = id + " " + formatG(best[i + 1], 4) + (winnerSet.has(id) ? "*" : "");
        chips.append(winnerSet.has(id) ? itemChip(id, label, true, ws) : el("span", { class: "chip", "data-id": id, text: label }));
      }
      table.append(el("tr", { "data-type": S(type) }, el("td", { class: "mono", text: S(type) }), el("td", { class: "num", text: String(n) }), chips));
    }
    card.append(table);
    const list = el("div", { class: "winners" }, "winners: ");
    if (!winners.length) list.append("none");
    for (const w of winners) {
      const id = fullId(w, ws);
      list.append(itemChip(id, id + (typeOf.has(id) ? " (" + typeOf.get(id) + ", " + formatG(activationOf.get(id), 4) + ")" : ""), true, ws));
    }
    card.append(list);
    box.append(card);
  }
}
function renderExplicit(k, mission) {
  const box = document.getElementById("explicit");
  document.getElementById("explicit-when").textContent = mission ? "t = " + seconds(mission[0]) + " s, the " + T.explicit_content + " workspace's winners" : "";
  box.replaceChildren();
  if (!mission || !mission[2].length) { box.append(el("p", { class: "note", text: "nothing won" })); return; }
  const activation = new Map();
  for (const [, , best] of mission[3]) for (let i = 0; i < best.length; i += 2) activation.set(fullId(best[i], T.explicit_content), best[i + 1]);
  const table = el("table", { class: "grid" });
  table.append(el("tr", {}, ...["item", "type", "by", "signal", "activation", "referent"].map((h) => el("th", { text: h }))));
  for (const w of mission[2]) {
    const id = fullId(w, T.explicit_content);
    const item = itemOf(id);
    table.append(el("tr", {},
      el("td", {}, itemChip(id, id, true, T.explicit_content)),
      el("td", { class: "mono", text: item ? item.type : "?" }), el("td", { class: "mono", text: item ? item.by : "" }),
      el("td", { text: item && item.signal ? item.signal : "" }),
      el("td", { class: "num", text: activation.has(id) ? formatG(activation.get(id), 4) : "" }),
      el("td", { class: "num", text: item && item.j ? "(" + item.j[0] + ", " + item.j[1] + ")" : "" })));
  }
  box.append(table);
}
function renderOutput(k) {
  const box = document.getElementById("output");
  box.replaceChildren();
  const ms = k * PERIOD;
  const s = lastAtOrBefore(T.state, ms);
  document.getElementById("output-when").textContent = s >= 0 ? "model state at t = " + seconds(T.state[s][0]) + " s" : "";
  if (s >= 0) {
    const table = el("table", { class: "grid state" });
    T.state_names.forEach((name, i) => {
      const v = T.state[s][i + 1];
      table.append(el("tr", { "data-name": name }, el("td", {}, el("span", { class: "swatch", style: "background:" + stateColors[i] }), name),
        el("td", { class: "num", text: formatValue(v) }),
        el("td", {}, el("span", { class: "bar", style: "width:" + Math.round(Math.max(0, Math.min(1, v || 0)) * 120) + "px;background:" + stateColors[i] }))));
    });
    box.append(table);
  }
  const a = lastAtOrBefore(T.attention, ms);
  if (a < 0) {
    box.append(el("p", { class: "note", text: "no context command yet (attention not modulated)" }));
  } else {
    const [t, x, y, reason, kernel, scale] = T.attention[a];
    const [px, py] = poseAt(k);
    box.append(el("p", { class: "attention" }, el("b", { text: "attention" }), " to (" + x + ", " + y + "), " +
      formatG(Math.hypot(x - px, y - py), 3) + " m from the robot; kernel " + (kernel || "?") + " with scale " + formatValue(scale) +
      " m; reason " + S(reason) + "; commanded at t = " + seconds(t) + " s"));
  }
  const p = lastAtOrBefore(T.params, ms);
  if (p >= 0) {
    const [t, ws, fields] = T.params[p];
    box.append(el("p", {}, el("b", { text: "parameters" }), " of the " + ws + " workspace: " +
      Object.entries(fields).map(([key, v]) => key + " " + formatValue(v)).join(", ") + " (t = " + seconds(t) + " s)"));
  }
}

// The provenance tree as tracing::format_provenance prints it (`cera trace --why`), built the
// same way: depth first, each item's sources once, at most 1000 nodes.
const MAX_NODES = 1000;
function provenanceText(rootId) {
  let nodes = 0;
  const seen = new Set();
  const build = (id) => {
    const n = { id, found: false, repeated: false, sources: [], left: 0 };
    ++nodes;
    const item = itemOf(id);
    if (item) Object.assign(n, { found: true, t: item.t, ws: item.ws, type: item.type, by: item.by, activation: item.activation });
    if (seen.has(id)) { n.repeated = true; return n; }
    seen.add(id);
    for (const source of item ? item.from : []) {
      if (nodes >= MAX_NODES) { ++n.left; continue; }
      n.sources.push(build(source));
    }
    return n;
  };
  let out = "";
  const format = (n, depth) => {
    out += " ".repeat(depth * 2) + n.id;
    if (!n.found) {
      out += T.items_complete ? " (not in the trace: posted before it began, or not traced)\n"
                              : " (not in this report's data: `cera trace DIR --why " + n.id + "` shows it)\n";
      return;
    }
    out += " " + n.type + " in " + n.ws + " by " + n.by + ", t = " + seconds(n.t) + " s, activation " + formatG(n.activation, 4);
    if (n.repeated) out += " (its sources are shown above)";
    else if (n.sources.length === 0 && n.left === 0) out += " (raw)";
    out += "\n";
    for (const s of n.sources) format(s, depth + 1);
    if (n.left > 0) out += " ".repeat((depth + 1) * 2) + "... " + n.left + " more sources left out\n";
  };
  format(build(rootId), 0);
  return out;
}
function showProvenance(id) {
  view.selected = id;
  document.getElementById("provenance-id").textContent = "of " + id;
  document.getElementById("provenance-hint").textContent = "as `cera trace DIR --why " + id + "` prints it:";
  document.getElementById("provenance").textContent = provenanceText(id);
  for (const c of document.querySelectorAll(".chip.selected")) c.classList.remove("selected");
  for (const c of document.querySelectorAll('button.chip[data-id="' + id + '"]')) c.classList.add("selected");
}

// --- cursor, video, playing -----------------------------------------------------------------------
const timeInput = document.getElementById("time");
const playButton = document.getElementById("play");
function render(force) {
  drawTimeline();
  const k = tickAt(view.t);
  document.getElementById("clock").textContent = "t = " + view.t.toFixed(2) + " s of " + END_S.toFixed(1) + " s";
  if (document.activeElement !== timeInput) timeInput.value = view.t.toFixed(1);
  if (!force && k === view.drawn) return;
  view.drawn = k;
  const mission = T ? competitionAt(T.explicit_content, k) : null;
  drawMap(k, mission);
  if (!T) return;
  renderCompetitions(k);
  renderExplicit(k, mission);
  renderOutput(k);
}
let pending = false;
function scheduleRender() {
  if (pending) return;
  pending = true;
  requestAnimationFrame(() => { pending = false; render(false); });
}
// Moves the cursor to t seconds; the video follows unless it is what moved.
function seek(t, fromVideo) {
  view.t = Math.max(0, Math.min(END_S, t));
  if (hasVideo && !fromVideo) video.currentTime = view.t;
  scheduleRender();
}
function setPlaying(on) {
  view.playing = on;
  playButton.innerHTML = on ? "&#10074;&#10074; pause" : "&#9654; play";
  if (on) { view.lastFrame = performance.now(); requestAnimationFrame(step); }
}
function step(now) {
  if (!view.playing) return;
  if (hasVideo) {
    if (!video.seeking) seek(video.currentTime, true);
  } else {
    seek(view.t + (now - view.lastFrame) / 1000, false);
    if (view.t >= END_S) setPlaying(false);
  }
  view.lastFrame = now;
  if (view.playing) requestAnimationFrame(step);
}
function togglePlay() {
  if (hasVideo) {
    if (video.paused) video.play().catch((e) => { document.getElementById("message").textContent = "the video cannot play: " + e.message; });
    else video.pause();
  } else {
    if (view.t >= END_S) view.t = 0;
    setPlaying(!view.playing);
  }
}

function setUp() {
  renderHeader();
  if (hasVideo) {
    video.src = D.video;
    video.addEventListener("play", () => setPlaying(true));
    video.addEventListener("pause", () => setPlaying(false));
    video.addEventListener("ended", () => setPlaying(false));
    video.addEventListener("seeked", () => { if (!view.dragging && !view.playing && Math.abs(video.currentTime - view.t) > 0.5 / D.fps) seek(video.currentTime, true); });
  } else {
    video.hidden = true;
    document.getElementById("no-video").hidden = false;
  }
  playButton.addEventListener("click", togglePlay);
  timeInput.addEventListener("change", () => {
    const t = Number(timeInput.value);
    if (Number.isFinite(t)) seek(t, false);
  });
  const tooltip = document.getElementById("tooltip");
  canvas.addEventListener("pointerdown", (e) => {
    view.dragging = true;
    canvas.setPointerCapture(e.pointerId);
    seek(xToTime(e.clientX), false);
  });
  canvas.addEventListener("pointermove", (e) => {
    const t = xToTime(e.clientX);
    if (view.dragging) seek(t, false);
    const r = canvas.getBoundingClientRect();
    const y = e.clientY - r.top;
    const tr = tracks.find((q) => y >= q.y && y < q.y + q.height);
    tooltip.textContent = "t = " + t.toFixed(1) + " s" + (tr ? "\n" + tr.label + ": " + tr.describe(t) : "");
    tooltip.style.left = Math.min(e.clientX - r.left + 12, r.width - 260) + "px";
    tooltip.style.top = y + 12 + "px";
    tooltip.hidden = false;
  });
  canvas.addEventListener("pointerleave", () => { tooltip.hidden = true; });
  const release = () => { view.dragging = false; };
  canvas.addEventListener("pointerup", release);
  canvas.addEventListener("pointercancel", release);
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement) return;
    if (e.key === "ArrowLeft" || e.key === "ArrowRight") {
      seek(view.t + (e.key === "ArrowLeft" ? -1 : 1) * (e.shiftKey ? 1 : 0.1), false);
      e.preventDefault();
    } else if (e.key === " ") {
      togglePlay();
      e.preventDefault();
    }
  });
  window.addEventListener("resize", layout);

  const legend = document.getElementById("timeline-legend");
  const swatch = (color, text) => el("span", {}, el("span", { class: "swatch", style: "background:" + color }), text);
  legend.append(swatch(COLORS[2], "coverage"));
  if (T) {
    T.state_names.forEach((n, i) => legend.append(swatch(stateColors[i], n)));
    legend.append(swatch(COLORS[0], "attention target's distance"), swatch(COLORS[1], "kernel scale (dashed)"));
    for (const [label, color] of palette) legend.append(swatch(color, label));
    legend.append(swatch(COLORS[4], "bump / mismatch"), swatch(COLORS[1], "reflex"), swatch(COLORS[3], "novelty / parameter command"),
                  swatch(COLORS[0], "context command"));
  }
  const mapLegend = document.getElementById("map-legend");
  mapLegend.append(swatch(COLORS[0], "believed path"), swatch(COLORS[4], "robot"), swatch(COLORS[1], "attention target, kernel scale"),
                   swatch(COLORS[3], "novelty"), swatch("#5b6b82", "other explicit content"));
  layout();
  window.ceraReport = { cursor: () => view.t, seek: (t) => seek(t, false), end: END_S, provenance: provenanceText,
                        readyMs: performance.now() };
  document.documentElement.dataset.ready = "true";
}

setUp();
