// Prints a ULog file as JSON, parsed by @foxglove/ulog (an implementation independent of FullAct's
// writer): header, info, initial parameters, formats, every data row per topic, parameter changes
// and logged strings. 64-bit integers become numbers (exact below 2^53); NaN becomes null.
"use strict";
const { ULog, MessageType } = require("@foxglove/ulog");
const { FileReader } = require("@foxglove/ulog/node");

function plain(v) {
  if (typeof v === "bigint") return Number(v);
  if (Array.isArray(v)) return v.map(plain);
  if (v !== null && typeof v === "object") {
    const o = {};
    for (const k of Object.keys(v)) o[k] = plain(v[k]);
    return o;
  }
  return v;
}

function paramValue(key, bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const type = key.split(" ")[0];
  return type === "int32_t" ? view.getInt32(0, true) : view.getFloat32(0, true);
}

async function main() {
  const path = process.argv[2];
  if (!path) {
    console.error("usage: node dump_ulog.js FILE.ulg");
    process.exit(2);
  }
  const ulog = new ULog(new FileReader(path));
  await ulog.open();
  const h = ulog.header;
  const out = {
    version: h.version,
    timestamp: Number(h.timestamp),
    info: plain(Object.fromEntries(h.information)),
    parameters: Object.fromEntries([...h.parameters].map(([k, p]) => [k, p.value])),
    formats: {},
    subscriptions: {},
    topics: {},
    parameter_changes: [],
    logs: [],
  };
  for (const [name, def] of h.definitions) {
    out.formats[name] = def.fields.map((f) => ({ type: f.type, name: f.name, array: f.arrayLength ?? 0 }));
  }
  for (const [id, sub] of ulog.subscriptions) {
    out.subscriptions[id] = sub.name;
    out.topics[sub.name] = [];
  }
  for await (const msg of ulog.readMessages()) {
    if (msg.type === MessageType.Data) {
      out.topics[ulog.subscriptions.get(msg.msgId).name].push(plain(msg.value));
    } else if (msg.type === MessageType.Parameter) {
      const [, name] = msg.key.split(" ");
      out.parameter_changes.push({ name, value: paramValue(msg.key, msg.value) });
    } else if (msg.type === MessageType.Log) {
      out.logs.push({ level: msg.logLevel, timestamp: Number(msg.timestamp), message: msg.message });
    }
  }
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
