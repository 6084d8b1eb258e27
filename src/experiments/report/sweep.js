"use strict";
// The sweep or comparison report (experiments/report.hpp): the conditions' statistics and the
// episodes, both sortable, the plots, and a link to each episode's report. The data's layout is
// in src/experiments/src/sweep_report.hpp.

const D = readData();

function header() {
  const counts = {};
  for (const e of D.episodes) counts[e.status] = (counts[e.status] || 0) + 1;
  const complete = (counts.completed || 0) + (counts.failed_expectations || 0);
  const status = document.getElementById("status");
  status.textContent = complete + " of " + D.episodes.length + " episodes complete";
  status.className = "status " + (complete === D.episodes.length ? "ok" : "bad");
  const parts = ["scenario " + D.scenario, "seeds " + D.seeds.join(", ")];
  if (D.varied.length) parts.push("varied: " + D.varied.join(", "));
  if (D.fixed.length) parts.push("set: " + D.fixed.map(([p, v]) => p + "=" + v).join(", "));
  parts.push(Object.entries(counts).map(([s, n]) => n + " " + s).join(", "));
  document.getElementById("summary").textContent = parts.join(" · ");
}

// Columns that vary across episodes or conditions are the interesting ones; wall-clock ones last.
function metricOrder() {
  const order = D.columns.map((c, i) => i);
  return order.filter((i) => !D.columns[i].wall_clock).concat(order.filter((i) => D.columns[i].wall_clock));
}

// "mean [low, high]", "(n=K)" when only K of `count` have the metric, "n/a" without one
function statisticText([n, mean, , lo, hi], count) {
  if (n === 0) return "n/a";
  return formatG(mean, 3) + (lo !== null ? " [" + formatG(lo, 3) + ", " + formatG(hi, 3) + "]" : "") + (n < count ? " (n=" + n + ")" : "");
}

// One row per entry: its values, a count column, then each metric's statistics.
function statisticsTable(id, entries, countName, count) {
  const table = document.getElementById(id);
  const columns = metricOrder();
  const head = el("tr", {}, el("th", { text: D.varied.length ? D.varied.join(", ") : "condition" }),
                  el("th", { text: countName }), ...columns.map((i) => el("th", { text: D.columns[i].name })));
  table.append(el("thead", {}, head));
  const body = el("tbody");
  for (const e of entries) {
    const [text, value] = count(e);
    const row = el("tr", {}, cell(e.values.length ? e.values.join(", ") : e.label, e.values.join(",")), cell(text, value, "num"));
    for (const i of columns) {
      row.append(cell(statisticText(e.metrics[i], value), e.metrics[i][0] === 0 ? null : e.metrics[i][1], "num"));
    }
    body.append(row);
  }
  table.append(body);
  makeSortable(table);
}

function aggregateTable() {
  statisticsTable("aggregate", D.conditions, "complete", (c) => [c.complete + "/" + c.episodes, c.complete]);
}

function pairedTable() {
  if (!D.paired.length) {
    document.getElementById("paired-card").hidden = true;
    return;
  }
  statisticsTable("paired", D.paired, "pairs", (p) => [p.pairs + " with " + p.reference.join(", "), p.pairs]);
}

function episodesTable() {
  const table = document.getElementById("episodes");
  const columns = metricOrder();
  table.append(el("thead", {}, el("tr", {}, el("th", { text: "episode" }), ...D.varied.map((p) => el("th", { text: p })),
    el("th", { text: "seed" }), el("th", { text: "status" }), el("th", { text: "message" }),
    ...columns.map((i) => el("th", { text: D.columns[i].name })))));
  const body = el("tbody");
  for (const e of D.episodes) {
    const link = e.report ? el("a", { href: encodeURIComponent(e.folder) + "/report.html", class: "episode-link", text: e.folder })
                          : el("span", { title: "no report.html in this folder", text: e.folder + " (no report)" });
    const status = e.status === "completed" || e.status === "failed_expectations" ? "" : e.status === "interrupted" ? "interrupted" : e.status === "missing" ? "missing" : "failed";
    const row = el("tr", { class: status, "data-status": e.status }, cell(link, e.folder));
    e.values.forEach((v) => row.append(cell(v, v)));
    row.append(cell(String(e.seed), e.seed, "num"), cell(e.status, e.status), cell(e.message, e.message, "message"));
    for (const i of columns) row.append(cell(formatValue(e.metrics[i]), e.metrics[i], "num"));
    body.append(row);
  }
  table.append(body);
  makeSortable(table);
}

function plots() {
  const box = document.getElementById("plots");
  if (!D.plots.length) box.append(el("p", { class: "note", text: "no plots (no complete episode)" }));
  for (const p of D.plots) box.append(el("figure", {}, el("img", { src: encodeURIComponent(p), alt: p }), el("figcaption", { text: p })));
}

header();
aggregateTable();
pairedTable();
episodesTable();
plots();
document.documentElement.dataset.ready = "true";
