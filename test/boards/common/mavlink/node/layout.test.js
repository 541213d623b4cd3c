// Every message of the FullAct codec against mavlink-mappings (an independent MAVLink
// implementation): CRC_EXTRA, payload length, and each field's offset, type and array length.
// Usage: node --test layout.test.js, with FULLACT_MAVLINK_LAYOUT naming fullact_mavlink_layout.
'use strict';
const test = require('node:test');
const assert = require('node:assert');
const { execFileSync } = require('node:child_process');
const mappings = require('mavlink-mappings');

const ours = JSON.parse(execFileSync(process.env.FULLACT_MAVLINK_LAYOUT, { encoding: 'utf8' }));
const registry = Object.assign({}, mappings.minimal.REGISTRY, mappings.common.REGISTRY,
  mappings.standard.REGISTRY);

// Work-in-progress messages mavlink-mappings leaves out of its registry: their CRC_EXTRA comes from
// the XML tools' published value (development.xml), lengths from the field list.
const wip = { 300: { crc_extra: 217, length: 22 } };

test('the codec knows at least the messages the SITL link serves', () => {
  assert.ok(ours.length >= 30, `only ${ours.length} messages`);
});

for (const m of ours) {
  test(`${m.name} (${m.id}) matches mavlink-mappings`, () => {
    const ref = registry[m.id];
    if (ref === undefined) {
      assert.ok(wip[m.id], `${m.name} is neither in mavlink-mappings nor a known WIP message`);
      assert.strictEqual(m.crc_extra, wip[m.id].crc_extra);
      assert.strictEqual(m.length, wip[m.id].length);
      return;
    }
    assert.strictEqual(ref.MSG_NAME, m.name);
    assert.strictEqual(m.crc_extra, ref.MAGIC_NUMBER, 'CRC_EXTRA');
    assert.strictEqual(m.length, ref.PAYLOAD_LENGTH, 'payload length');
    assert.strictEqual(m.fields.length, ref.FIELDS.length, 'field count');
    for (const f of m.fields) {
      const r = ref.FIELDS.find((x) => x.source === f.name);
      assert.ok(r, `field ${f.name} unknown to mavlink-mappings`);
      assert.strictEqual(f.offset, r.offset, `${f.name} offset`);
      assert.strictEqual(f.extension, Boolean(r.extension), `${f.name} extension`);
      const base = r.type.replace('[]', '').replace('_mavlink_version', '');
      assert.strictEqual(f.type, base, `${f.name} type`);
      assert.strictEqual(f.count, r.length || 1, `${f.name} array length`);
    }
  });
}
