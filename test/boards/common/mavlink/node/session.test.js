// fullact_sitl --mavlink flown from node-mavlink as the ground station: one session, the steps in
// order (each a test), every wait bounded. Loopback only; the ground-station port is a free one the
// test binds, the API link is off. Environment: FULLACT_SITL (the binary), FULLACT_SOURCE_DIR.
'use strict';
const test = require('node:test');
const assert = require('node:assert');
const dgram = require('node:dgram');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { spawn } = require('node:child_process');
const { PassThrough } = require('node:stream');
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common, standard,
  registerCustomMessageMagicNumber } = require('node-mavlink');

// PROTOCOL_VERSION (300) is a work-in-progress message node-mavlink does not register; without its
// CRC_EXTRA the splitter drops it.
registerCustomMessageMagicNumber('300', 217);

const REGISTRY = Object.assign({}, minimal.REGISTRY, common.REGISTRY, standard.REGISTRY);
const SYS = 1;
const DEG = Math.PI / 180;
const SPEED = 10;

// ---- a minimal ground station ----------------------------------------------------------------
class Gcs {
  constructor() {
    this.socket = dgram.createSocket('udp4');
    this.protocol = new MavLinkProtocolV2(255, 190);
    this.seq = 0;
    this.remote = null;
    this.listeners = new Set();
    this.counts = {};
    this.last = {};
    this.statustexts = [];
    this.rawIds = [];
    const input = new PassThrough();
    const reader = input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser());
    reader.on('data', (packet) => this.onPacket(packet));
    this.socket.on('message', (msg, rinfo) => {
      this.remote = rinfo.port;
      input.write(msg);
    });
  }

  bind() {
    return new Promise((resolve) => this.socket.bind(0, '127.0.0.1', () => resolve(this.socket.address().port)));
  }

  onPacket(packet) {
    const id = packet.header.msgid;
    const clazz = REGISTRY[id];
    let data = null;
    if (clazz) {
      data = packet.protocol.data(packet.payload, clazz);
    } else {
      data = { raw: packet.payload };
    }
    const name = clazz ? clazz.MSG_NAME : `ID_${id}`;
    this.counts[name] = (this.counts[name] || 0) + 1;
    this.last[name] = data;
    if (name === 'STATUSTEXT') {
      this.statustexts.push(data.text);
    }
    for (const l of [...this.listeners]) {
      l(name, data, packet);
    }
  }

  // Resolves with the first message `name` for which pred(data) holds; rejects after timeout_ms.
  waitFor(name, pred = () => true, timeoutMs = 10000, what = name) {
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.listeners.delete(listener);
        reject(new Error(`timed out after ${timeoutMs} ms waiting for ${what}`));
      }, timeoutMs);
      const listener = (n, data, packet) => {
        if (n === name && pred(data, packet)) {
          clearTimeout(timer);
          this.listeners.delete(listener);
          resolve(data);
        }
      };
      this.listeners.add(listener);
    });
  }

  // Calls fn(data) on every `name` message until the returned function is called.
  watch(name, fn) {
    const listener = (n, data) => {
      if (n === name) fn(data);
    };
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  sendRaw(buf) {
    this.socket.send(buf, this.remote, '127.0.0.1');
  }

  send(msg) {
    this.sendRaw(this.protocol.serialize(msg, this.seq++ & 0xff));
  }

  async command(cmd, params = [], timeoutMs = 5000) {
    const c = new common.CommandLong();
    c.targetSystem = SYS;
    c.targetComponent = 1;
    c.command = cmd;
    c.confirmation = 0;
    for (let i = 0; i < 7; i++) c[`_param${i + 1}`] = params[i] === undefined ? 0 : params[i];
    const ack = this.waitFor('COMMAND_ACK', (a) => a.command === cmd, timeoutMs, `COMMAND_ACK ${cmd}`);
    this.send(c);
    return ack;
  }

  close() {
    this.socket.close();
  }
}

function sitlTime(gcs) {
  return gcs.last.ATTITUDE ? gcs.last.ATTITUDE.timeBootMs / 1000 : 0;
}

// Waits until `seconds` of simulated time have passed (bounded in wall time).
async function simWait(gcs, seconds) {
  const t0 = sitlTime(gcs);
  await gcs.waitFor('ATTITUDE', (a) => a.timeBootMs / 1000 >= t0 + seconds,
    Math.max(5000, (seconds / SPEED) * 1000 * 8), `${seconds} s simulated`);
}

function intOfFloatBytes(v) {
  const b = Buffer.alloc(4);
  b.writeFloatLE(v, 0);
  return b.readInt32LE(0);
}

function floatBytesOfInt(i) {
  const b = Buffer.alloc(4);
  b.writeInt32LE(i, 0);
  return b.readFloatLE(0);
}

function paramId(text) {
  return text;
}

async function setIntParam(gcs, name, value) {
  const m = new common.ParamSet();
  m.targetSystem = SYS;
  m.targetComponent = 1;
  m.paramId = paramId(name);
  m.paramValue = floatBytesOfInt(value);
  m.paramType = common.MavParamType.INT32;
  const echo = gcs.waitFor('PARAM_VALUE', (p) => p.paramId === name, 5000, `PARAM_VALUE ${name}`);
  gcs.send(m);
  return intOfFloatBytes((await echo).paramValue);
}

async function setMode(gcs, main, sub = 0) {
  return gcs.command(common.MavCmd.DO_SET_MODE, [1, main, sub]);
}

const custom = (main, sub = 0) => ((main << 16) | (sub << 24)) >>> 0;

function pos(gcs) {
  const p = gcs.last.LOCAL_POSITION_NED;
  return [p.x, p.y, p.z];
}

function dist(a, b) {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// ---- the session ------------------------------------------------------------------------------
const gcs = new Gcs();
// The streams a mode needs (offboard setpoints, sticks) come from one timer, so one test can hand
// the stream over to the next without a gap the failsafes would see.
let streamFn = null;
let streamTimer = null;
let sitl = null;
let outDir = null;
let exited = null;

test.before(async () => {
  const port = await gcs.bind();
  outDir = fs.mkdtempSync(path.join(os.tmpdir(), 'fullact-mavlink-'));
  const airframe = path.join(process.env.FULLACT_SOURCE_DIR, 'boards/airframes/omni_octo.params');
  sitl = spawn(process.env.FULLACT_SITL, ['--mavlink', '--speed', String(SPEED), '--gcs-port',
    String(port), '--api-port', '0', '--airframe', airframe, '--out', outDir],
  { stdio: ['ignore', 'pipe', 'pipe'] });
  sitl.stderr.on('data', (d) => process.stderr.write(d));
  exited = new Promise((resolve) => sitl.on('exit', (code, signal) => resolve({ code, signal })));
  await gcs.waitFor('HEARTBEAT', () => true, 10000);
  streamTimer = setInterval(() => streamFn && streamFn(), 20);
});

test.after(() => {
  clearInterval(streamTimer);
  if (sitl && sitl.exitCode === null) sitl.kill('SIGKILL');
  gcs.close();
});

test('heartbeat with a PX4 custom mode', async () => {
  const hb = await gcs.waitFor('HEARTBEAT');
  assert.strictEqual(hb.autopilot, minimal.MavAutopilot.PX4);
  assert.strictEqual(hb.type, minimal.MavType.OCTOROTOR);
  assert.strictEqual(hb.customMode, custom(4, 3), 'AUTO.LOITER (Hold) on the ground');
  assert.strictEqual(hb.baseMode & 128, 0, 'disarmed');
  assert.strictEqual(hb.mavlinkVersion, 3);
});

test('AUTOPILOT_VERSION and PROTOCOL_VERSION answered to REQUEST_MESSAGE', async () => {
  const av = gcs.waitFor('AUTOPILOT_VERSION');
  const ack1 = await gcs.command(common.MavCmd.REQUEST_MESSAGE, [148]);
  assert.strictEqual(ack1.result, common.MavResult.ACCEPTED);
  const caps = BigInt((await av).capabilities);
  for (const bit of [13n, 4n, 8n, 9n, 7n]) {
    assert.ok((caps >> bit) & 1n, `capability bit ${bit}`);
  }
  const pv = gcs.waitFor('ID_300');
  const ack2 = await gcs.command(common.MavCmd.REQUEST_MESSAGE, [300]);
  assert.strictEqual(ack2.result, common.MavResult.ACCEPTED);
  const raw = (await pv).raw;
  assert.strictEqual(raw.readUInt16LE(0), 200, 'PROTOCOL_VERSION.version');
  const unknown = await gcs.command(31999);
  assert.strictEqual(unknown.result, common.MavResult.UNSUPPORTED);
});

test('the full parameter list, indices complete, integers bytewise', async () => {
  const seen = new Map();
  let count = -1;
  const stop = gcs.watch('PARAM_VALUE', (p) => {
    count = p.paramCount;
    seen.set(p.paramIndex, p);
  });
  const r = new common.ParamRequestList();
  r.targetSystem = SYS;
  r.targetComponent = 1;
  gcs.send(r);
  const deadline = Date.now() + 15000;
  while ((count < 0 || seen.size < count) && Date.now() < deadline) {
    await new Promise((res) => setTimeout(res, 20));
  }
  stop();
  assert.ok(count > 50, `param_count ${count}`);
  assert.strictEqual(seen.size, count, 'every index received');
  for (let i = 0; i < count; i++) assert.ok(seen.has(i), `index ${i}`);
  const byName = new Map([...seen.values()].map((p) => [p.paramId, p]));
  const rotors = byName.get('CA_ROTOR_COUNT');
  assert.strictEqual(rotors.paramType, common.MavParamType.INT32);
  assert.strictEqual(intOfFloatBytes(rotors.paramValue), 8, 'CA_ROTOR_COUNT bytewise');
  const mass = byName.get('SIH_MASS');
  assert.strictEqual(mass.paramType, common.MavParamType.REAL32);
  assert.ok(mass.paramValue > 0.1);
});

test('FA_ATT_MODE = 2 set and echoed', async () => {
  assert.strictEqual(await setIntParam(gcs, 'FA_ATT_MODE', 2), 2);
});

test('arm, then take off', async () => {
  const ack = await gcs.command(400, [1]);
  assert.strictEqual(ack.result, common.MavResult.ACCEPTED);
  await gcs.waitFor('HEARTBEAT', (h) => (h.baseMode & 128) !== 0, 5000, 'armed heartbeat');
  const home = await gcs.waitFor('HOME_POSITION');
  const takeoffAmsl = home.altitude / 1000 + 3;
  const t = await gcs.command(22, [0, 0, 0, NaN, NaN, NaN, takeoffAmsl]);
  assert.strictEqual(t.result, common.MavResult.ACCEPTED);
  await gcs.waitFor('LOCAL_POSITION_NED', (p) => p.z < -2.9 && Math.abs(p.vz) < 0.1, 20000,
    'climb to 3 m');
  await gcs.waitFor('EXTENDED_SYS_STATE', (e) => e.landedState === 2, 5000, 'in air');
});

test('two-waypoint mission uploaded and flown with zero tilt', async (t) => {
  const home = gcs.last.HOME_POSITION;
  const items = [[4, 0], [4, 4]].map(([n, e], seq) => {
    const it = new common.MissionItemInt();
    it.targetSystem = SYS;
    it.targetComponent = 1;
    it.seq = seq;
    it.frame = common.MavFrame.GLOBAL_RELATIVE_ALT_INT;
    it.command = common.MavCmd.NAV_WAYPOINT;
    it.current = 0;
    it.autocontinue = 1;
    it.param1 = 0;
    it.param2 = 0.3;
    it.param3 = 0;
    it.param4 = NaN;
    const lat = home.latitude / 1e7 + (n / 6371000) / DEG;
    const lon = home.longitude / 1e7 + (e / (6371000 * Math.cos(home.latitude / 1e7 * DEG))) / DEG;
    it.x = Math.round(lat * 1e7);
    it.y = Math.round(lon * 1e7);
    it.z = 3;
    it.missionType = 0;
    return it;
  });
  const stopReq = gcs.watch('MISSION_REQUEST_INT', (r) => gcs.send(items[r.seq]));
  const ack = gcs.waitFor('MISSION_ACK', () => true, 5000);
  const count = new common.MissionCount();
  count.targetSystem = SYS;
  count.targetComponent = 1;
  count.count = items.length;
  count.missionType = 0;
  gcs.send(count);
  assert.strictEqual((await ack).type, common.MavMissionResult.ACCEPTED);
  stopReq();

  // Download it back.
  const back = gcs.waitFor('MISSION_COUNT');
  const list = new common.MissionRequestList();
  list.targetSystem = SYS;
  list.targetComponent = 1;
  list.missionType = 0;
  gcs.send(list);
  assert.strictEqual((await back).count, 2);
  const item1 = gcs.waitFor('MISSION_ITEM_INT', (i) => i.seq === 1);
  const req = new common.MissionRequestInt();
  req.targetSystem = SYS;
  req.targetComponent = 1;
  req.seq = 1;
  req.missionType = 0;
  gcs.send(req);
  assert.strictEqual((await item1).x, items[1].x);

  let maxTilt = 0;
  const stopAtt = gcs.watch('ATTITUDE', (a) => {
    maxTilt = Math.max(maxTilt, Math.abs(a.roll), Math.abs(a.pitch));
  });
  const reached1 = gcs.waitFor('MISSION_ITEM_REACHED', (r) => r.seq === 1, 30000, 'item 1 reached');
  const m = await setMode(gcs, 4, 4);
  assert.strictEqual(m.result, common.MavResult.ACCEPTED);
  await gcs.waitFor('HEARTBEAT', (h) => h.customMode === custom(4, 4), 3000, 'AUTO.MISSION');
  await reached1;
  stopAtt();
  assert.ok(dist(pos(gcs), [4, 4, -3]) < 0.5, `at the last waypoint: ${pos(gcs)}`);
  t.diagnostic(`mission: max |roll|, |pitch| ${(maxTilt / DEG).toFixed(3)} deg, end ${pos(gcs)}`);
  assert.ok(maxTilt < 1 * DEG, `max roll/pitch ${(maxTilt / DEG).toFixed(2)} deg`);
});

test('FA_ATT_MODE = 0 in flight, then offboard setpoints followed (the tilt appears)', async (t) => {
  const switched = gcs.waitFor('STATUSTEXT', (s) => s.text === 'Attitude strategy switched to full_tilt',
    5000, 'strategy STATUSTEXT');
  assert.strictEqual(await setIntParam(gcs, 'FA_ATT_MODE', 0), 0);
  await switched;
  const target = [0, 0, -3];
  const sp = () => {
    const m = new common.SetPositionTargetLocalNed();
    m.timeBootMs = 0;
    m.targetSystem = SYS;
    m.targetComponent = 1;
    m.coordinateFrame = common.MavFrame.LOCAL_NED;
    m.typeMask = 0b0000_1101_1111_1000;  // position and yaw only
    m.x = target[0];
    m.y = target[1];
    m.z = target[2];
    m.yaw = 0;
    gcs.send(m);
  };
  streamFn = sp;
  sp();
  await new Promise((r) => setTimeout(r, 50));
  let maxTilt = 0;
  const stopAtt = gcs.watch('ATTITUDE', (a) => {
    maxTilt = Math.max(maxTilt, Math.abs(a.roll), Math.abs(a.pitch));
  });
  const m = await setMode(gcs, 6);
  assert.strictEqual(m.result, common.MavResult.ACCEPTED);
  await gcs.waitFor('HEARTBEAT', (h) => h.customMode === custom(6), 3000, 'OFFBOARD');
  await simWait(gcs, 8);
  stopAtt();
  t.diagnostic(`offboard: max tilt ${(maxTilt / DEG).toFixed(2)} deg, error ${dist(pos(gcs), target).toFixed(3)} m`);
  assert.ok(maxTilt > 2 * DEG, `full-tilt tilts while it moves: ${(maxTilt / DEG).toFixed(2)} deg`);
  assert.ok(dist(pos(gcs), target) < 0.3, `offboard position ${pos(gcs)}`);
});

test('SET_ATTITUDE_TARGET in full-pose holds a 10 deg roll at a fixed position', async (t) => {
  assert.strictEqual(await setIntParam(gcs, 'FA_ATT_MODE', 5), 5);
  const held = pos(gcs);
  const half = 10 * DEG / 2;
  const send = () => {
    const m = new common.SetAttitudeTarget();
    m.timeBootMs = 0;
    m.targetSystem = SYS;
    m.targetComponent = 1;
    m.typeMask = 0b0000_0111;  // body rates ignored
    m.q = [Math.cos(half), Math.sin(half), 0, 0];
    m.bodyRollRate = 0;
    m.bodyPitchRate = 0;
    m.bodyYawRate = 0;
    m.thrust = 0.5;
    m.thrustBody = [0, 0, 0];
    gcs.send(m);
  };
  streamFn = send;
  send();
  await simWait(gcs, 6);
  const a = gcs.last.ATTITUDE;
  t.diagnostic(`full-pose: roll ${(a.roll / DEG).toFixed(2)} deg, pitch ${(a.pitch / DEG).toFixed(2)} deg, drift ${dist(pos(gcs), held).toFixed(3)} m`);
  assert.ok(Math.abs(a.roll - 10 * DEG) < 1 * DEG, `roll ${(a.roll / DEG).toFixed(2)} deg`);
  assert.ok(Math.abs(a.pitch) < 1 * DEG, `pitch ${(a.pitch / DEG).toFixed(2)} deg`);
  assert.ok(dist(pos(gcs), held) < 0.3, `position ${pos(gcs)} vs ${held}`);
  assert.strictEqual(await setIntParam(gcs, 'FA_ATT_MODE', 2), 2);
});

test('MANUAL_CONTROL moves the vehicle in Position mode', async (t) => {
  let pitch = 0;
  const send = () => {
    const m = new common.ManualControl();
    m.target = SYS;
    m.x = pitch;
    m.y = 0;
    m.z = 500;
    m.r = 0;
    m.buttons = 0;
    gcs.send(m);
  };
  streamFn = send;
  send();
  await new Promise((r) => setTimeout(r, 50));
  const m = await setMode(gcs, 3);
  assert.strictEqual(m.result, common.MavResult.ACCEPTED);
  await gcs.waitFor('HEARTBEAT', (h) => h.customMode === custom(3), 3000, 'POSCTL');
  const start = pos(gcs);
  pitch = 600;
  await simWait(gcs, 3);
  pitch = 0;
  await simWait(gcs, 3);
  const moved = pos(gcs)[0] - start[0];
  t.diagnostic(`manual: moved ${moved.toFixed(2)} m north`);
  assert.ok(moved > 1, `moved north ${moved.toFixed(2)} m`);
  assert.ok(Math.abs(pos(gcs)[2] - start[2]) < 0.5, 'altitude kept with the throttle centred');
  const zBefore = pos(gcs)[2];
  const hold = await setMode(gcs, 4, 3);
  assert.strictEqual(hold.result, common.MavResult.ACCEPTED);
  streamFn = null;
  await simWait(gcs, 3);
  assert.ok(Math.abs(pos(gcs)[2] - zBefore) < 0.3, `Hold keeps the altitude: ${zBefore} -> ${pos(gcs)[2]}`);
});

test('DO_REPOSITION (COMMAND_INT, AMSL) flies to the point and holds', async () => {
  const home = gcs.last.HOME_POSITION;
  const here = pos(gcs);
  const target = [here[0], here[1] + 2, -4];
  const lat = home.latitude / 1e7 + ((target[0] - home.x) / 6371000) / DEG;
  const lon = home.longitude / 1e7 +
    ((target[1] - home.y) / (6371000 * Math.cos(home.latitude / 1e7 * DEG))) / DEG;
  const c = new common.CommandInt();
  c.targetSystem = SYS;
  c.targetComponent = 1;
  c.frame = common.MavFrame.GLOBAL;
  c.command = common.MavCmd.DO_REPOSITION;
  c.current = 0;
  c.autocontinue = 0;
  c._param1 = -1;
  c._param2 = 1;
  c._param3 = 0;
  c._param4 = NaN;
  // node-mavlink names COMMAND_INT's x, y, z _param5.._param7.
  c._param5 = Math.round(lat * 1e7);
  c._param6 = Math.round(lon * 1e7);
  c._param7 = home.altitude / 1000 - (target[2] - home.z);  // AMSL
  const ack = gcs.waitFor('COMMAND_ACK', (a) => a.command === common.MavCmd.DO_REPOSITION, 5000);
  gcs.send(c);
  assert.strictEqual((await ack).result, common.MavResult.ACCEPTED);
  await simWait(gcs, 6);
  assert.ok(dist(pos(gcs), target) < 0.3,
    `at ${pos(gcs)}, asked ${target}; mode ${gcs.last.HEARTBEAT.customMode.toString(16)}; ${gcs.statustexts.slice(-4).join(' | ')}`);
});

test('an out-of-range PARAM_SET is refused with the old value and a STATUSTEXT', async () => {
  const before = gcs.statustexts.length;
  const text = gcs.waitFor('STATUSTEXT', (s) => s.text.includes('FA_ATT_MODE'), 5000);
  assert.strictEqual(await setIntParam(gcs, 'FA_ATT_MODE', 9), 2);
  await text;
  assert.ok(gcs.statustexts.length > before);
});

test('bad frames are ignored while telemetry continues', async () => {
  const good = new common.ParamRequestRead();
  good.targetSystem = SYS;
  good.targetComponent = 1;
  good.paramId = 'FA_ATT_MODE';
  good.paramIndex = -1;
  const frame = gcs.protocol.serialize(good, 1);
  const badCrc = Buffer.from(frame);
  badCrc[badCrc.length - 1] ^= 0xff;
  const truncated = frame.subarray(0, frame.length - 5);
  const unknown = Buffer.from(frame);
  unknown[7] = 0x33;
  unknown[8] = 0x77;  // msgid 0x7733: not a message the vehicle knows
  const random = Buffer.alloc(512);
  for (let i = 0; i < random.length; i++) random[i] = (i * 73 + 11) & 0xff;
  for (const b of [badCrc, truncated, unknown, random, Buffer.concat([random, badCrc, truncated])]) {
    gcs.sendRaw(b);
  }
  const before = gcs.counts.ATTITUDE;
  await simWait(gcs, 1);
  assert.ok(gcs.counts.ATTITUDE - before >= 30, 'ATTITUDE keeps streaming');
  const answer = gcs.waitFor('PARAM_VALUE', (p) => p.paramId === 'FA_ATT_MODE', 5000);
  gcs.send(good);
  assert.strictEqual(intOfFloatBytes((await answer).paramValue), 2, 'a good frame still answered');
});

test('land and disarm', async () => {
  const ack = await gcs.command(21);
  assert.strictEqual(ack.result, common.MavResult.ACCEPTED);
  await gcs.waitFor('EXTENDED_SYS_STATE', (e) => e.landedState === 1, 30000, 'on the ground');
  await gcs.waitFor('HEARTBEAT', (h) => (h.baseMode & 128) === 0, 10000, 'disarmed');
});

test('SIGINT ends the session with complete logs; the ULog reads back', async () => {
  sitl.kill('SIGINT');
  const { code } = await Promise.race([exited,
    new Promise((_, rej) => setTimeout(() => rej(new Error('no exit after SIGINT')), 10000))]);
  assert.strictEqual(code, 0);
  for (const f of ['flight.csv', 'flight.ulg', 'summary.json']) {
    assert.ok(fs.existsSync(path.join(outDir, f)), f);
  }
  const { ULog } = require('@foxglove/ulog');
  const { FileReader } = require('@foxglove/ulog/node');
  const ulog = new ULog(new FileReader(path.join(outDir, 'flight.ulg')));
  await ulog.open();
  const params = ulog.header.parameters;
  assert.strictEqual(params.get('FA_ATT_MODE').value, 0, 'initial FA_ATT_MODE in the header');
  let messages = 0;
  let lastTime = 0n;
  for await (const m of ulog.readMessages()) {
    messages++;
    if (m.timestamp !== undefined && typeof m.timestamp === 'bigint') lastTime = m.timestamp;
  }
  assert.ok(messages > 1000, `${messages} messages`);
  assert.ok(Number(lastTime) / 1e6 > 20, `log spans ${Number(lastTime) / 1e6} s`);
  const summary = JSON.parse(fs.readFileSync(path.join(outDir, 'summary.json'), 'utf8'));
  assert.ok(summary.sim_time_s > 20);
  fs.rmSync(outDir, { recursive: true, force: true });
});
