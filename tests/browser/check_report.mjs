// The report pages (cera report) in Debian's headless chromium, driven through the DevTools
// protocol by puppeteer-core. Usage:
//   node check_report.mjs CERA EPISODE NO_VIDEO_EPISODE SWEEP SCREENSHOT.png
// EPISODE has a video and lasts more than 200 s; NO_VIDEO_EPISODE ran with --no-video; SWEEP is
// a sweep folder. Prints what it measured; exits 1 with the failed checks.
import { execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import puppeteer from "puppeteer-core";

const [cera, episode, noVideoEpisode, sweep, screenshot] = process.argv.slice(2);
if (!screenshot) {
  console.error("usage: node check_report.mjs CERA EPISODE NO_VIDEO_EPISODE SWEEP SCREENSHOT.png");
  process.exit(2);
}
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
const failures = [];
function check(ok, what) {
  if (!ok) failures.push(what);
  return ok;
}
const ceraOut = (...args) => execFileSync(cera, args, { encoding: "utf8" });

// `cera trace DIR --at T`: each workspace's record time and winners.
function recordedAt(dir, t) {
  const out = {};
  let ws = null;
  for (const line of ceraOut("trace", dir, "--at", String(t)).split("\n")) {
    const head = line.match(/^(\w+) at t = ([\d.]+) s:/);
    if (head) { ws = head[1]; out[ws] = { t: head[2], winners: [] }; continue; }
    const w = line.match(/^  winners: (.*)$/);
    if (w && ws) out[ws].winners = [...w[1].matchAll(/(\d+) \(/g)].map((m) => m[1]);
  }
  return out;
}

const profile = mkdtempSync(path.join(tmpdir(), "cera-browser-"));
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  userDataDir: profile,
  args: ["--no-sandbox", "--disable-gpu", "--autoplay-policy=no-user-gesture-required", "--mute-audio"],
});

// A page at `file`, with its console errors, page errors and failed requests collected.
async function open(file) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const problems = [];
  page.on("console", (m) => { if (m.type() === "error") problems.push("console: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  // a media request that the browser itself aborts when the video seeks is not a failure; a
  // missing or unreadable video is (net::ERR_FILE_NOT_FOUND and the like)
  page.on("requestfailed", (r) => {
    const error = (r.failure() || {}).errorText;
    if (r.resourceType() === "media" && error === "net::ERR_ABORTED") return;
    problems.push("failed request: " + r.url() + " " + error);
  });
  page.on("response", (r) => { if (r.status() >= 400) problems.push("HTTP " + r.status() + ": " + r.url()); });
  await page.goto(pathToFileURL(file).href, { waitUntil: "load" });
  await page.waitForFunction(() => document.documentElement.dataset.ready === "true", { timeout: 20000 });
  return { page, problems };
}

// Waits until the video is not seeking and reports its time and the page's cursor.
async function settle(page) {
  await page.waitForFunction(() => {
    const v = document.getElementById("video");
    return v.hidden || (!v.seeking && v.readyState >= 2);
  }, { timeout: 30000 });
  await new Promise((r) => setTimeout(r, 100));  // a frame for the page to draw
  return page.evaluate(() => ({ cursor: window.ceraReport.cursor(), video: document.getElementById("video").currentTime }));
}

async function setTimeInput(page, t) {
  await page.$eval("#time", (input, value) => {
    input.value = String(value);
    input.dispatchEvent(new Event("change"));
  }, t);
}

// The timeline's x in page pixels for time t.
async function timelineX(page, t) {
  return page.evaluate((t) => {
    const canvas = document.getElementById("timeline");
    canvas.scrollIntoView({ block: "center" });
    const r = canvas.getBoundingClientRect();
    const labelW = 150, padR = 10;
    return { x: r.left + 150 + ((r.width - labelW - padR) * t) / window.ceraReport.end, y: r.top + 20, secondsPerPixel: window.ceraReport.end / (r.width - labelW - padR) };
  }, t);
}

// Leaves of the provenance text: lines not followed by a deeper one.
function leaves(tree) {
  const lines = tree.trimEnd().split("\n");
  const depth = (l) => l.length - l.trimStart().length;
  return lines.filter((l, i) => i + 1 === lines.length || depth(lines[i + 1]) <= depth(l));
}

// Counts the distinct colours of a PNG, decoded by the browser itself.
async function distinctColours(page, png) {
  return page.evaluate(async (data) => {
    const img = new Image();
    img.src = "data:image/png;base64," + data;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4 * 7) colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    return colours.size;
  }, png.toString("base64"));
}

try {
  // --- the episode with video --------------------------------------------------------------
  {
    const { page, problems } = await open(path.join(episode, "report.html"));
    const readyMs = await page.evaluate(() => window.ceraReport.readyMs);
    console.log(`episode report: interactive ${readyMs.toFixed(0)} ms after navigation start`);
    check(readyMs < 10000, `the episode report took ${readyMs} ms to be interactive`);
    const fps = await page.evaluate(() => JSON.parse(document.getElementById("report-data").textContent).fps);
    const frame = 1 / fps;
    await page.waitForFunction(() => document.getElementById("video").readyState >= 1, { timeout: 20000 });

    // click the timeline at 100 s: the cursor and the video go there
    const at100 = await timelineX(page, 100);
    await page.mouse.click(at100.x, at100.y);
    let s = await settle(page);
    check(Math.abs(s.cursor - 100) <= at100.secondsPerPixel, `a click at 100 s on the timeline put the cursor at ${s.cursor}`);
    check(Math.abs(s.video - s.cursor) <= frame, `after the click the video is at ${s.video} s, the cursor at ${s.cursor} s`);
    // drag to 150 s
    const at150 = await timelineX(page, 150);
    await page.mouse.move(at100.x, at100.y);
    await page.mouse.down();
    for (let i = 1; i <= 5; ++i) await page.mouse.move(at100.x + ((at150.x - at100.x) * i) / 5, at100.y);
    await page.mouse.up();
    s = await settle(page);
    check(Math.abs(s.cursor - 150) <= at150.secondsPerPixel, `a drag to 150 s put the cursor at ${s.cursor}`);
    check(Math.abs(s.video - s.cursor) <= frame, `after the drag the video is at ${s.video} s, the cursor at ${s.cursor} s`);

    // playing for a second moves the cursor with the video
    const before = await settle(page);
    await page.click("#play");
    await page.waitForFunction(() => !document.getElementById("video").paused, { timeout: 10000 });
    await new Promise((r) => setTimeout(r, 1000));
    const playing = await page.evaluate(() => ({ cursor: window.ceraReport.cursor(), video: document.getElementById("video").currentTime }));
    await page.click("#play");
    console.log(`played 1 s: cursor ${before.cursor} -> ${playing.cursor} s, video ${before.video} -> ${playing.video} s`);
    check(playing.cursor > before.cursor + 0.2, `playing for a second moved the cursor from ${before.cursor} to ${playing.cursor}`);
    check(Math.abs(playing.cursor - playing.video) < 0.5, `while playing the cursor (${playing.cursor}) is not with the video (${playing.video})`);

    // t = 200 s: the video within a frame, and each workspace's winners as the trace records them
    await setTimeInput(page, 200);
    s = await settle(page);
    console.log(`at t = 200 s: cursor ${s.cursor} s, video.currentTime ${s.video} s`);
    check(Math.abs(s.video - 200) <= frame, `at t = 200 s the video's currentTime is ${s.video}`);
    const recorded = recordedAt(episode, 200);
    check(Object.keys(recorded).length >= 2, "cera trace --at 200 shows fewer than two workspaces");
    const shown = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll(".competition")].map((card) => [
      card.dataset.ws, { t: card.querySelector("h3 .when").textContent, winners: [...card.querySelectorAll(".winners button.chip")].map((b) => b.dataset.id) }])));
    for (const [ws, r] of Object.entries(recorded)) {
      check(shown[ws] && shown[ws].t === "t = " + r.t + " s", `the ${ws} competition shows ${shown[ws] && shown[ws].t}, the trace ${r.t} s`);
      check(shown[ws] && JSON.stringify(shown[ws].winners) === JSON.stringify(r.winners),
            `the ${ws} winners at 200 s: page ${shown[ws] && shown[ws].winners}, trace ${r.winners}`);
    }

    // a winner's provenance, as cera trace --why prints it, down to raw sensor items
    const winner = (recorded.mission && recorded.mission.winners[0]) || recorded.physical.winners[0];
    await page.click(`.winners button.chip[data-id="${winner}"]`);
    const tree = await page.$eval("#provenance", (e) => e.textContent);
    check(tree === ceraOut("trace", episode, "--why", winner), `the provenance of ${winner} differs from cera trace --why's`);
    const ends = leaves(tree);
    const raw = ends.filter((l) => l.endsWith("(raw)"));
    check(raw.length > 0 && raw.every((l) => / raw_\w+ in /.test(l)), `the provenance of ${winner} reaches no raw sensor item`);
    check(ends.every((l) => l.endsWith("(raw)") || l.endsWith("(its sources are shown above)")),
          `the provenance of ${winner} has a leaf that is not a raw item: ${ends.find((l) => !l.endsWith("(raw)"))}`);
    console.log(`provenance of ${winner}: ${tree.split("\n").length - 1} lines, ${raw.length} raw leaves`);

    // the screenshot at t = 200 s: the video, the map, the timeline and the panels' tops
    await page.evaluate(() => document.getElementById("stage").scrollIntoView({ block: "start" }));
    await settle(page);
    const png = await page.screenshot({ fullPage: false });
    writeFileSync(screenshot, png);
    const colours = await distinctColours(page, png);
    console.log(`screenshot at t = 200 s: ${screenshot}, ${png.length} bytes, ${colours} colours`);
    check(colours > 100, `the screenshot at t = 200 s has ${colours} colours (blank?)`);
    check(problems.length === 0, "episode report: " + problems.join("; "));
    await page.close();
  }

  // --- without video -------------------------------------------------------------------------
  {
    const { page, problems } = await open(path.join(noVideoEpisode, "report.html"));
    const state = await page.evaluate(() => ({ video: document.getElementById("video").hidden, note: document.getElementById("no-video").hidden }));
    check(state.video && !state.note, "the report without video does not say so");
    const end = await page.evaluate(() => window.ceraReport.end);
    const at = await timelineX(page, end / 2);
    await page.mouse.click(at.x, at.y);
    const s = await settle(page);
    check(Math.abs(s.cursor - end / 2) <= at.secondsPerPixel, `without video a click put the cursor at ${s.cursor}, not ${end / 2}`);
    const recorded = recordedAt(noVideoEpisode, s.cursor.toFixed(1));
    const winners = await page.$$eval(".competition .winners button.chip", (b) => b.map((x) => x.dataset.id));
    check(Object.values(recorded).every((r) => r.winners.every((w) => winners.includes(w))), "without video the competition panel misses a recorded winner");
    await page.click("#play");
    await new Promise((r) => setTimeout(r, 1000));
    const moved = await page.evaluate(() => window.ceraReport.cursor());
    await page.click("#play");
    check(moved > s.cursor + 0.2, `without video playing for a second moved the cursor from ${s.cursor} to ${moved}`);
    check(problems.length === 0, "report without video: " + problems.join("; "));
    await page.close();
  }

  // --- the sweep: every episode's report linked, and each link opens ----------------------------
  {
    const { page, problems } = await open(path.join(sweep, "report.html"));
    const rows = await page.$$eval("#episodes tbody tr", (trs) => trs.map((tr) => ({
      status: tr.dataset.status, link: tr.querySelector("a.episode-link") ? tr.querySelector("a.episode-link").href : null,
      message: tr.querySelector("td.message").textContent, failed: tr.classList.contains("failed") })));
    const folders = JSON.parse(readFileSync(path.join(sweep, "report.html"), "utf8").match(/id="report-data">(.*?)<\/script>/s)[1]).episodes;
    check(rows.length === folders.length && rows.length > 0, `the sweep report has ${rows.length} rows for ${folders.length} episodes`);
    let opened = 0;
    for (const [i, row] of rows.entries()) {
      const hasReport = existsSync(path.join(sweep, folders[i].folder, "report.html"));
      check(!!row.link === hasReport, `episode ${folders[i].folder}: link ${row.link}, report.html ${hasReport ? "there" : "absent"}`);
      if (row.status !== "completed" && row.status !== "failed_expectations") {
        check(row.failed || row.status === "interrupted", `episode ${folders[i].folder} (${row.status}) is not marked`);
        check(row.message.length > 0, `episode ${folders[i].folder} (${row.status}) has no message`);
      }
      if (!row.link) continue;
      // the link is a file URL (percent-encoded: folders hold "="); open() takes a path
      const episodePage = await open(fileURLToPath(row.link));
      const title = await episodePage.page.$eval("#status", (e) => e.textContent);
      check(title === row.status, `the linked report of ${folders[i].folder} shows status ${title}`);
      check(episodePage.problems.length === 0, `the report of ${folders[i].folder}: ` + episodePage.problems.join("; "));
      await episodePage.page.close();
      ++opened;
    }
    const failed = rows.filter((r) => r.failed).length;
    console.log(`sweep report: ${rows.length} episodes, ${opened} linked reports opened, ${failed} marked failed`);
    check(failed > 0, "the sweep report marks no failed episode (the test sweep has two)");
    // frontier minus null over the seeds both completed (1 and 3), coverage with a number
    const paired = await page.$$eval("#paired tbody tr", (trs) => trs.map((tr) => [...tr.querySelectorAll("td")].map((td) => td.textContent)));
    check(paired.length === 1 && paired[0][0] === "frontier" && paired[0][1] === "2 with null",
          `the paired table reads ${JSON.stringify(paired)} (expected one row: frontier, 2 with null)`);
    const pairedHead = await page.$$eval("#paired thead th", (ths) => ths.map((th) => th.textContent));
    const coverageCell = paired.length ? paired[0][pairedHead.indexOf("coverage_final")] : "";
    check(/^-?[0-9.e+-]+ \[/.test(coverageCell), `the paired coverage cell reads "${coverageCell}" (expected a mean and interval)`);
    // sortable: a click on the seed column orders the rows by seed, descending on a second click
    // the seed is the row's first number cell
    const seeds = async () => page.$$eval("#episodes tbody tr", (trs) => trs.map((tr) => Number(tr.querySelector("td.num").dataset.sort)));
    await page.evaluate(() => [...document.querySelectorAll("#episodes thead th")].find((th) => th.textContent === "seed").click());
    await page.evaluate(() => [...document.querySelectorAll("#episodes thead th")].find((th) => th.textContent === "seed").click());
    const order = await seeds();
    check(order.every((v, i) => i === 0 || order[i - 1] >= v), `sorted by seed (descending) the rows read ${order}`);
    check(problems.length === 0, "sweep report: " + problems.join("; "));
    await page.close();
  }
} catch (e) {
  failures.push("the check itself failed: " + (e && e.stack ? e.stack : e));
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}

if (failures.length) {
  for (const f of failures) console.error("check_report: " + f);
  process.exit(1);
}
console.log("check_report: all checks passed");
