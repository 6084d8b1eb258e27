// An independent reader of the MCAP files `cera export` writes: node check_mcap.mjs OUT.mcap DIR
// reads OUT.mcap with @mcap/core (through its summary: chunk indexes, statistics, and again
// record by record from the start, checking CRCs) and compares it with the episode's trace in DIR
// (read with zstdcat): the channel list, the message count of every channel, log times that
// never go backwards in the file, JSON messages. Exit codes: 0 all checks hold, 1 a check failed
// (each is printed), 2 the file cannot be read (one line on stderr).
import { execFileSync } from "node:child_process";
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";

const [file, dir] = process.argv.slice(2);
if (!file || !dir) {
  console.error("usage: node check_mcap.mjs OUT.mcap EPISODE_DIR");
  process.exit(2);
}

const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

// What the trace says the file must hold.
function expectedCounts() {
  const text = execFileSync("zstdcat", [`${dir}/trace.jsonl.zst`], { maxBuffer: 1 << 30 }).toString();
  const counts = {
    "/robot/ground_truth_pose": 0, "/robot/odometry_pose": 0, "/robot/sonar": 0, "/robot/bumpers": 0,
    "/core/attention": 0, "/core/model_state": 0, "/map": 0,
  };
  const scans = new Set();
  for (const line of text.split("\n")) {
    if (!line) continue;
    const j = JSON.parse(line);
    if (j.ws === "episode" && j.ev === "ground_truth") counts["/robot/ground_truth_pose"]++;
    if (j.ws === "episode" && j.ev === "map") counts["/map"]++;
    if (j.ws === "core") {
      if (j.state) counts["/core/model_state"]++;
      if (j.ev === "attention") counts["/core/attention"]++;
    }
    if (j.ev === "win") {
      const topic = `/workspace/${j.ws}/winners`;
      counts[topic] = (counts[topic] ?? 0) + 1;
    }
    if (j.ev === "post" && j.ws === "physical") {
      if (j.type === "raw_odometry") counts["/robot/odometry_pose"]++;
      if (j.type === "raw_sonar_echo") scans.add(j.data.scan);
      if (j.type === "raw_bumper_contact" && j.data.panel >= 0 && j.data.panel < 10) counts["/robot/bumpers"]++;
    }
  }
  counts["/robot/sonar"] = scans.size;
  return counts;
}

async function readIndexed() {
  const handle = await open(file, "r");
  try {
    const readable = {
      size: async () => BigInt((await handle.stat()).size),
      read: async (offset, size) => {
        const buf = new Uint8Array(Number(size));
        const { bytesRead } = await handle.read(buf, 0, buf.length, Number(offset));
        if (bytesRead !== buf.length) throw new Error(`short read at byte ${offset}`);
        return buf;
      },
    };
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    const topics = new Map([...reader.channelsById].map(([id, c]) => [id, c.topic]));
    const counts = {};
    for (const topic of topics.values()) counts[topic] = 0;
    let messages = 0;
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      counts[topics.get(m.channelId)]++;
      messages++;
      JSON.parse(new TextDecoder().decode(m.data));
    }
    const stats = reader.statistics;
    return { counts, messages, stats, topics, chunks: reader.chunkIndexes.length, schemas: reader.schemasById };
  } finally {
    await handle.close();
  }
}

// Record by record from the start, as a streaming reader does: log times in file order.
async function readStream() {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(await readFile(file));
  let last = -1n, backwards = 0, messages = 0, footer = false;
  for (let r; (r = reader.nextRecord());) {
    if (r.type === "Message") {
      messages++;
      if (r.logTime < last) backwards++;
      last = r.logTime;
    }
    if (r.type === "Footer") footer = true;
  }
  if (!reader.done() || !footer) throw new Error("the file ends before its footer (truncated?)");
  return { messages, backwards };
}

let indexed, stream;
try {
  indexed = await readIndexed();
  stream = await readStream();
} catch (e) {
  console.error(`check_mcap: ${file}: ${String(e.message ?? e).split("\n")[0]}`);
  process.exit(2);
}

const failures = [];
const want = expectedCounts();
const wantTopics = Object.keys(want).sort();
const gotTopics = Object.keys(indexed.counts).sort();
if (JSON.stringify(wantTopics) !== JSON.stringify(gotTopics)) failures.push(`channels: ${gotTopics} instead of ${wantTopics}`);
for (const topic of wantTopics) {
  if (indexed.counts[topic] !== want[topic]) failures.push(`${topic}: ${indexed.counts[topic]} messages, the trace has ${want[topic]}`);
  if (want[topic] === 0) failures.push(`${topic}: no messages to check (choose an episode that has them)`);
}
for (const [id, topic] of indexed.topics) {
  const n = indexed.stats?.channelMessageCounts.get(id);
  if (n !== BigInt(indexed.counts[topic])) failures.push(`statistics: ${topic} ${n}, read ${indexed.counts[topic]}`);
}
if (!indexed.stats || indexed.stats.messageCount !== BigInt(indexed.messages)) failures.push("statistics: message count");
if (indexed.stats && indexed.stats.chunkCount !== indexed.chunks) failures.push("statistics: chunk count");
if (indexed.chunks === 0) failures.push("no chunk indexes");
if (stream.messages !== indexed.messages) failures.push(`stream read ${stream.messages} messages, indexed ${indexed.messages}`);
if (stream.backwards > 0) failures.push(`log time goes backwards ${stream.backwards} times`);

for (const f of failures) console.log(`FAIL ${f}`);
if (failures.length > 0) process.exit(1);
console.log(`ok: ${file}: ${indexed.messages} messages, ${gotTopics.length} channels, ${indexed.chunks} chunks`);
for (const topic of gotTopics) console.log(`  ${topic} ${indexed.counts[topic]}`);
