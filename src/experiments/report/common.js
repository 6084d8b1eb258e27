"use strict";
// Shared by the report pages: the page's data, number formats as the cera program prints them,
// DOM helpers and sortable tables. No library, no network.

function readData() {
  return JSON.parse(document.getElementById("report-data").textContent);
}

// C's "%.<p>g": p significant digits, trailing zeros dropped, an exponent below 1e-4 or from
// 10^p on ("1.5e-05"), as `cera trace` prints activations (%.4g).
function formatG(v, p) {
  if (v === null || v === undefined) return "null";
  if (Number.isNaN(v)) return "nan";
  if (!Number.isFinite(v)) return v > 0 ? "inf" : "-inf";
  if (v === 0) return Object.is(v, -0) ? "-0" : "0";
  const e = v.toExponential(p - 1);
  const exponent = parseInt(e.slice(e.indexOf("e") + 1), 10);
  const strip = (s) => (s.indexOf(".") < 0 ? s : s.replace(/0+$/, "").replace(/\.$/, ""));
  if (exponent < -4 || exponent >= p) {
    const mantissa = strip(e.slice(0, e.indexOf("e")));
    const sign = exponent < 0 ? "-" : "+";
    const digits = String(Math.abs(exponent)).padStart(2, "0");
    return mantissa + "e" + sign + digits;
  }
  return strip(v.toFixed(Math.max(0, p - 1 - exponent)));
}

// Seconds from ms with three decimals, as `cera trace` prints times ("%.3f").
function seconds(ms) {
  return (ms / 1000).toFixed(3);
}

// A number for a table: integers as they are, others with 4 significant digits.
function formatValue(v) {
  if (v === null || v === undefined) return "–";
  if (typeof v === "number") return Number.isInteger(v) ? String(v) : formatG(v, 4);
  if (typeof v === "boolean") return v ? "true" : "false";
  return String(v);
}

function el(tag, attributes, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("data-")) e.setAttribute(k, v);
    else if (k in e) e[k] = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) {
    if (c === null || c === undefined || c === false) continue;
    e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return e;
}

// [["a.b", value], ...] for every leaf of a JSON value (arrays of scalars stay whole).
function flatten(value, prefix, out) {
  out = out || [];
  if (value !== null && typeof value === "object" && !Array.isArray(value)) {
    for (const [k, v] of Object.entries(value)) flatten(v, prefix ? prefix + "." + k : k, out);
  } else if (Array.isArray(value) && value.some((v) => v !== null && typeof v === "object")) {
    value.forEach((v, i) => flatten(v, prefix + "[" + i + "]", out));
  } else {
    out.push([prefix, Array.isArray(value) ? value.map(formatValue).join(", ") : value]);
  }
  return out;
}

function statusClass(status) {
  if (status === "completed") return "ok";
  if (status === "failed_expectations" || status === "interrupted") return "warn";
  return "bad";
}

// Click a header to sort by its column (numbers as numbers, empty cells last); again to reverse.
function makeSortable(table) {
  const headers = Array.from(table.querySelectorAll("thead th"));
  headers.forEach((th, column) => {
    th.addEventListener("click", () => {
      const ascending = !th.classList.contains("asc");
      headers.forEach((h) => h.classList.remove("asc", "desc"));
      th.classList.add(ascending ? "asc" : "desc");
      const body = table.tBodies[0];
      const rows = Array.from(body.rows);
      const key = (row) => {
        const cell = row.cells[column];
        const sort = cell.dataset.sort;
        if (sort === undefined || sort === "") return null;
        const n = Number(sort);
        return Number.isNaN(n) ? sort : n;
      };
      rows.sort((a, b) => {
        const x = key(a), y = key(b);
        if (x === null && y === null) return 0;
        if (x === null) return 1;
        if (y === null) return -1;
        const c = typeof x === "number" && typeof y === "number" ? x - y : String(x).localeCompare(String(y));
        return ascending ? c : -c;
      });
      for (const r of rows) body.append(r);
    });
  });
}

// A cell whose sort key is `sort` (a number, or text).
function cell(content, sort, className) {
  const td = el("td", { class: className }, content);
  td.dataset.sort = sort === null || sort === undefined ? "" : String(sort);
  return td;
}
