// Reads the files of mcap_sample_writer with the official TypeScript MCAP readers and checks
// them against <name>.expected.json. Exit code 0 only if every check passes.
//   complete files: McapIndexedReader (summary, statistics, chunk CRCs) and McapStreamReader
//                   (every record, CRCs on, must end cleanly) both find every message, every
//                   attachment (through the AttachmentIndexes, CRC checked), every metadata
//                   record (through the MetadataIndexes) and the channel metadata
//   killed.mcap:    McapStreamReader yields every message of the complete chunks before it
//                   stops at the truncation
// Usage: node validate.mjs SAMPLES_DIR
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { open, readFile } from "node:fs/promises";
import path from "node:path";

const dir = process.argv[2];
if (!dir) throw new Error("usage: node validate.mjs SAMPLES_DIR");
const decompressHandlers = await loadDecompressHandlers();
let failures = 0;

function check(condition, what) {
  if (!condition) {
    failures++;
    console.error(`FAIL ${what}`);
  }
}

// A message as mcap_sample_writer makes it: CDR_LE header, then JointState stamp_ns and seq.
function checkPayload(file, message) {
  const d = message.data;
  const view = new DataView(d.buffer, d.byteOffset, d.byteLength);
  const ok = d[0] === 0 && d[1] === 1 && d[2] === 0 && d[3] === 0 &&
    view.getBigUint64(4, true) === message.logTime &&
    view.getBigUint64(12, true) === BigInt(message.sequence);
  if (!ok) check(false, `${file}: payload of message seq ${message.sequence} on channel ${message.channelId}`);
}

async function readIndexed(file, expected) {
  const handle = await open(file, "r");
  try {
    const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
    const perTopic = {};
    let count = 0;
    let lastTime = 0n;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const topic = reader.channelsById.get(message.channelId).topic;
      perTopic[topic] = (perTopic[topic] ?? 0) + 1;
      check(message.logTime >= lastTime, `${file}: indexed messages in log-time order`);
      lastTime = message.logTime;
      checkPayload(file, message);
      count++;
    }
    check(count === expected.messages, `${file}: indexed read found ${count} messages, expected ${expected.messages}`);
    check(reader.statistics?.messageCount === BigInt(expected.messages), `${file}: statistics.messageCount`);
    check(reader.chunkIndexes.length === expected.chunks, `${file}: ${reader.chunkIndexes.length} chunk indexes, expected ${expected.chunks}`);
    for (const [topic, n] of Object.entries(expected.topics)) {
      check(perTopic[topic] === n, `${file}: topic ${topic} has ${perTopic[topic]} messages, expected ${n}`);
    }
    for (const schema of reader.schemasById.values()) {
      check(schema.encoding === "omgidl" && schema.name.startsWith("adaptarm::msg::") && schema.data.length > 0,
        `${file}: schema ${schema.name} is omgidl`);
    }
    for (const channel of reader.channelsById.values()) {
      check(channel.messageEncoding === "cdr", `${file}: channel ${channel.topic} is cdr`);
      for (const [key, value] of Object.entries(expected.channel_metadata[channel.topic] ?? {})) {
        check(channel.metadata.get(key) === value, `${file}: channel ${channel.topic} metadata ${key} = ${channel.metadata.get(key)}`);
      }
    }
    const names = Object.keys(expected.attachments);
    check(reader.attachmentIndexes.length === names.length,
      `${file}: ${reader.attachmentIndexes.length} attachment indexes, expected ${names.length}`);
    check(reader.statistics?.attachmentCount === names.length, `${file}: statistics.attachmentCount`);
    const attachments = {};
    for await (const a of reader.readAttachments({ validateCrcs: true })) attachments[a.name] = a;
    for (const name of names) {
      const a = attachments[name];
      check(a !== undefined && new TextDecoder().decode(a.data) === expected.attachments[name] && a.mediaType === "application/yaml",
        `${file}: attachment ${name} read back through its index`);
    }
    const metadata = {};
    for await (const m of reader.readMetadata()) metadata[m.name] = Object.fromEntries(m.metadata);
    for (const [name, values] of Object.entries(expected.metadata)) {
      check(JSON.stringify(metadata[name]) === JSON.stringify(values),
        `${file}: metadata ${name} = ${JSON.stringify(metadata[name])}, expected ${JSON.stringify(values)}`);
    }
    check(reader.metadataIndexes.length === Object.keys(expected.metadata).length, `${file}: metadata indexes`);
    console.log(`${path.basename(file)}: indexed ok: ${count} messages, ${reader.chunkIndexes.length} chunks`);
  } finally {
    await handle.close();
  }
}

// Returns {records: counts by type, messages, error}; `error` is set if the reader threw.
async function readStreaming(file) {
  const reader = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  reader.append(new Uint8Array(await readFile(file)));
  const records = {};
  const attachments = [];
  let messages = 0;
  let error;
  try {
    for (let record; (record = reader.nextRecord());) {
      records[record.type] = (records[record.type] ?? 0) + 1;
      if (record.type === "Message") {
        messages++;
        checkPayload(file, record);
      }
      if (record.type === "Attachment") attachments.push(record.name);
    }
  } catch (e) {
    error = e;
  }
  return { records, messages, attachments, error, done: error === undefined && reader.done() };
}

const names = ["none", "zstd", "lz4"];
for (const name of names) {
  const file = path.join(dir, `${name}.mcap`);
  const expected = JSON.parse(await readFile(path.join(dir, `${name}.expected.json`), "utf8"));
  try {
    await readIndexed(file, expected);
  } catch (e) {
    check(false, `${file}: indexed reader threw: ${e.message}`);
  }
  const stream = await readStreaming(file);
  check(stream.error === undefined, `${file}: stream reader threw: ${stream.error?.message}`);
  check(stream.done, `${file}: stream reader did not reach the end cleanly`);
  check(stream.messages === expected.messages, `${file}: stream read ${stream.messages} messages, expected ${expected.messages}`);
  check(stream.records.Chunk === expected.chunks, `${file}: stream read ${stream.records.Chunk} chunks`);
  check(stream.records.DataEnd === 1 && stream.records.Footer === 1, `${file}: DataEnd and Footer present`);
  check(JSON.stringify(stream.attachments) === JSON.stringify(Object.keys(expected.attachments)),
    `${file}: stream attachments ${JSON.stringify(stream.attachments)}`);
  check(stream.records.AttachmentIndex === 2 && stream.records.MetadataIndex === 2 && stream.records.Metadata === 2,
    `${file}: stream AttachmentIndex/MetadataIndex/Metadata records`);
  console.log(`${name}.mcap: stream records: ${JSON.stringify(stream.records)}`);
}

{
  const file = path.join(dir, "killed.mcap");
  const expected = JSON.parse(await readFile(path.join(dir, "killed.expected.json"), "utf8"));
  const stream = await readStreaming(file);
  check(!stream.done, `${file}: a truncated file must not read as complete`);
  check(stream.attachments.length === Object.keys(expected.attachments).length,
    `${file}: the attachments before the truncation are readable (${stream.attachments.length})`);
  check(stream.messages === expected.messages,
    `${file}: stream read ${stream.messages} messages before the truncation, expected ${expected.messages}`);
  console.log(`killed.mcap: stream stopped at the truncation (${stream.error ? stream.error.message : "needs more data"}) ` +
    `after ${stream.messages} messages in ${stream.records.Chunk} complete chunks`);
  let indexedRefused = false;
  const handle = await open(file, "r");
  try {
    await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  } catch {
    indexedRefused = true;
  } finally {
    await handle.close();
  }
  check(indexedRefused, `${file}: the indexed reader must refuse a file without a footer`);
}

if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log("all MCAP files valid for @mcap/core");
