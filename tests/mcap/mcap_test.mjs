// formation's MCAP logs read by a reader that is not ours: @mcap/core's indexed reader
// (the reference TypeScript implementation), with fzstd for the chunks, and every message
// validated by ajv against Foxglove's published JSON Schemas (@foxglove/schemas) and
// against the schema the file carries. Each check prints PASS or FAIL; any FAIL exits 1.
// Without the npm packages (scripts/setup-browser-tests.sh installs them) it reports
// itself skipped (exit 77), unless FORMATION_REQUIRE_BROWSER=1, when that is a failure.
//   node mcap_test.mjs FORMATION_BINARY WORLDS_DIR WORK_DIR
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const [formation, worlds, work] = process.argv.slice(2);
const require = process.env.FORMATION_REQUIRE_BROWSER === '1';
let McapIndexedReader, decompress, Ajv, foxglove, crc32;
try {
  ({ McapIndexedReader } = await import('@mcap/core'));
  ({ decompress } = await import('fzstd'));
  Ajv = (await import('ajv/dist/2020.js')).default;
  { const m = await import('@foxglove/schemas/jsonschema.js'); foxglove = m.default ?? m; }
  ({ crc32 } = await import('@foxglove/crc'));
} catch (e) {
  console.log((require ? 'FAIL' : 'SKIP') + ': the npm packages are not installed (npm ci --prefix tests/mcap; scripts/setup-browser-tests.sh): ' + e.message);
  process.exit(require ? 1 : 77);
}

let failures = 0;
function check(name, ok, detail) {
  console.log((ok ? 'PASS ' : 'FAIL ') + name + (ok || detail === undefined ? '' : ': ' + detail));
  if (!ok) failures++;
}

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const sh = (...args) => execFileSync(formation, args, { stdio: ['ignore', 'pipe', 'inherit'] }).toString();
function run(world, name, extra = []) {
  const out = path.join(work, name), file = path.join(work, name + '.mcap');
  try { sh('run', path.join(worlds, world), '--out', out, '--mcap', file, '--quiet', '--force', ...extra); } catch (e) { if (e.status !== 1) throw e; }
  return { out, file };
}
function csv(file) {
  const [head, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const cols = head.split(',');
  return rows.map(r => Object.fromEntries(r.split(',').map((v, k) => [cols[k], v])));
}
const bufferReadable = buf => ({
  size: async () => BigInt(buf.length),
  read: async (offset, size) => {
    if (offset + size > BigInt(buf.length)) throw new Error('read past the end');
    return buf.subarray(Number(offset), Number(offset + size));
  },
});
const handlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };
async function open(buf) {
  return McapIndexedReader.Initialize({ readable: bufferReadable(buf), decompressHandlers: handlers });
}
async function messages(reader) {
  const out = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) out.push(m);
  return out;
}
const dec = new TextDecoder();
const ajv = new Ajv({ strict: false, allErrors: true });
const published = {
  'foxglove.SceneUpdate': ajv.compile(foxglove.SceneUpdate),
  'foxglove.FrameTransforms': ajv.compile(foxglove.FrameTransforms),
  'foxglove.Log': ajv.compile(foxglove.Log),
};

// ---- a run with a fault, its succession and slots ----------------------------------------------
{
  const { out, file } = run('faults/leader_fails_next_in_order.yaml', 'fault');
  const buf = new Uint8Array(fs.readFileSync(file));
  const again = path.join(work, 'fault_export.mcap');
  sh('export', out, '-o', again, '--quiet');
  check('export gives the bytes run --mcap gave', Buffer.compare(fs.readFileSync(again), Buffer.from(buf)) === 0);
  const reader = await open(buf);
  const topics = [...reader.channelsById.values()].map(c => c.topic).sort();
  check('every channel is there', JSON.stringify(topics) === JSON.stringify(['/events', '/metrics', '/scene', '/tf', '/world']), topics.join(' '));
  const all = await messages(reader);
  const stats = reader.statistics;
  let counted = 0n;
  for (const n of stats.channelMessageCounts.values()) counted += n;
  check('the Statistics count every message, per channel too', stats.messageCount === BigInt(all.length) && counted === stats.messageCount &&
    stats.channelCount === reader.channelsById.size && stats.schemaCount === reader.schemasById.size &&
    stats.chunkCount === reader.chunkIndexes.length, `${stats.messageCount} vs ${all.length}`);
  check('the Statistics give the first and last message times', stats.messageStartTime === all.reduce((a, m) => m.logTime < a ? m.logTime : a, all[0].logTime) &&
    stats.messageEndTime === all.reduce((a, m) => m.logTime > a ? m.logTime : a, 0n));
  // The data section's CRC, computed here over the bytes before DataEnd.
  const view = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  const footer = buf.length - 8 - (1 + 8 + 8 + 8 + 4);
  const summaryStart = Number(view.getBigUint64(footer + 9, true));
  const dataEnd = summaryStart - (1 + 8 + 4);
  check('DataEnd holds the CRC of the data section', buf[dataEnd] === 0x0f && view.getUint32(dataEnd + 9, true) === crc32(buf.subarray(0, dataEnd)));
  // Positions on /tf equal trajectory.csv at every recorded state.
  const traj = csv(path.join(out, 'trajectory.csv'));
  const tfChannel = [...reader.channelsById.values()].find(c => c.topic === '/tf').id;
  const tf = all.filter(m => m.channelId === tfChannel).map(m => JSON.parse(dec.decode(m.data)));
  const names = [...new Set(traj.map(r => r.robot))];
  let worst = 0, rows = 0;
  tf.forEach((m, k) => m.transforms.forEach((x, i) => {
    const r = traj[k * names.length + i];
    rows++;
    if (x.child_frame_id !== r.robot) worst = Infinity;
    worst = Math.max(worst, Math.abs(x.translation.x - Number(r.x)), Math.abs(x.translation.y - Number(r.y)));
  }));
  check('/tf has a message per recorded state, each robot where trajectory.csv has it', tf.length * names.length === traj.length && rows === traj.length && worst === 0,
    `${tf.length} messages, worst ${worst}`);
  // The robots on /scene too.
  const sceneChannel = [...reader.channelsById.values()].find(c => c.topic === '/scene').id;
  const scenes = all.filter(m => m.channelId === sceneChannel).map(m => JSON.parse(dec.decode(m.data)));
  let sceneWorst = 0;
  scenes.forEach((s, k) => names.forEach((name, i) => {
    const e = s.entities.find(x => x.id === 'robot/' + name);
    const r = traj[k * names.length + i];
    sceneWorst = Math.max(sceneWorst, e ? Math.abs(e.cylinders[0].pose.position.x - Number(r.x)) + Math.abs(e.cylinders[0].pose.position.y - Number(r.y)) : Infinity);
  }));
  check('/scene draws each robot where trajectory.csv has it', scenes.length === tf.length && sceneWorst === 0, `worst ${sceneWorst}`);
  check('/scene draws the obstacles once and the leader as it changes', scenes[0].entities.filter(e => e.id.startsWith('obstacle/')).length === 3 &&
    scenes.slice(1).every(s => !s.entities.some(e => e.id.startsWith('obstacle/'))) &&
    scenes.at(-1).entities.find(e => e.id === 'robot/follower3').metadata[0].value === 'leader');
  // Events equal events.csv.
  const events = csv(path.join(out, 'events.csv'));
  const logChannel = [...reader.channelsById.values()].find(c => c.topic === '/events').id;
  const logs = all.filter(m => m.channelId === logChannel).map(m => ({ t: m.logTime, j: JSON.parse(dec.decode(m.data)) }));
  check('/events holds events.csv, each at its time', logs.length === events.length && logs.every((l, k) =>
    l.t === BigInt(Math.round(Number(events[k].t) * 1e9)) && l.j.message.startsWith(events[k].event + ' ' + events[k].subject)),
  JSON.stringify(logs.map(l => l.j.message)));
  // Every message against Foxglove's published schema, and against the schema the file carries.
  let bad = [];
  const own = new Map();
  for (const [id, s] of reader.schemasById) own.set(id, ajv.compile(JSON.parse(dec.decode(s.data))));
  for (const m of all) {
    const ch = reader.channelsById.get(m.channelId), schema = reader.schemasById.get(ch.schemaId);
    const msg = JSON.parse(dec.decode(m.data));
    const pub = published[schema.name];
    if (pub && !pub(msg)) bad.push(ch.topic + ': ' + ajv.errorsText(pub.errors));
    if (!own.get(ch.schemaId)(msg)) bad.push(ch.topic + ' (own schema): ' + ajv.errorsText(own.get(ch.schemaId).errors));
  }
  check('every message validates against Foxglove\'s published schema and the file\'s own', bad.length === 0, bad.slice(0, 3).join('; '));
  // The control of the validator: a robot entity without its cylinders' colour fails.
  const broken = structuredClone(scenes[0]);
  delete broken.entities[0].cylinders[0].color;
  check('negative control: a message missing a field fails the published schema', !published['foxglove.SceneUpdate'](broken));

  // A truncated file is refused: cut at points through the file.
  let accepted = [];
  for (const f of [0.1, 0.3, 0.5, 0.7, 0.9, 0.99]) {
    const cut = buf.subarray(0, Math.floor(buf.length * f));
    try { const r = await open(cut); await messages(r); accepted.push(f); } catch { /* refused, as it should be */ }
  }
  check('a truncated file is refused wherever it is cut', accepted.length === 0, 'accepted cuts at ' + accepted.join(', '));
  // One byte flipped inside a chunk's compressed records: the reader refuses it.
  const chunk = reader.chunkIndexes[0];
  const flipped = new Uint8Array(buf);
  const at = Number(chunk.chunkStartOffset + chunk.chunkLength) - Number(chunk.compressedSize) / 2;
  flipped[Math.floor(at)] ^= 0x40;
  let refused = false;
  try { await messages(await open(flipped)); } catch { refused = true; }
  check('one byte flipped inside a chunk is refused (its CRC)', refused);
}

// ---- a moving obstacle, a map, and decimation --------------------------------------------------
{
  const { out, file } = run('faults/moving_obstacle.yaml', 'moving', ['--mcap-every', '3']);
  const reader = await open(new Uint8Array(fs.readFileSync(file)));
  const all = await messages(reader);
  const states = csv(path.join(out, 'trajectory.csv')).length / JSON.parse(fs.readFileSync(path.join(out, 'world.json'))).robots.length;
  const kept = Math.ceil(states / 3) + ((states - 1) % 3 === 0 ? 0 : 1);
  const tf = [...reader.channelsById.values()].find(c => c.topic === '/tf').id;
  check('--mcap-every 3 keeps every third recorded state and the last', all.filter(m => m.channelId === tf).length === kept,
    `${all.filter(m => m.channelId === tf).length} vs ${kept}`);
  const scene = [...reader.channelsById.values()].find(c => c.topic === '/scene').id;
  const moves = all.filter(m => m.channelId === scene).map(m => JSON.parse(dec.decode(m.data)))
    .map(s => s.entities.find(e => e.id === 'obstacle/crosser')).filter(Boolean).map(e => e.cylinders[0].pose.position.y);
  check('a moving obstacle is sent again as it moves', moves.length > 10 && moves.at(-1) > moves[0] + 1, JSON.stringify(moves.slice(0, 3)));
}
{
  const { file } = run('rooms/warehouse.yaml', 'warehouse', ['--set', 'time.duration=2', '--set', 'expect=null']);
  const reader = await open(new Uint8Array(fs.readFileSync(file)));
  const first = JSON.parse(dec.decode((await messages(reader)).find(m => reader.channelsById.get(m.channelId).topic === '/scene').data));
  const map = first.entities.find(e => e.id === 'map');
  const world = JSON.parse(fs.readFileSync(path.join(work, 'warehouse', 'world.json')));
  check('the map is one entity of cubes, one per merged rectangle', map && map.cubes.length === world.map.rectangles, map ? map.cubes.length : 'none');
}
{
  // A safety filter's interventions per state on /metrics, as safety.csv has them.
  const { out, file } = run('safety/leader_follower_pure_cbf.yaml', 'safety');
  const reader = await open(new Uint8Array(fs.readFileSync(file)));
  const metrics = (await messages(reader)).filter(m => reader.channelsById.get(m.channelId).topic === '/metrics')
    .map(m => JSON.parse(dec.decode(m.data)));
  const rows = csv(path.join(out, 'safety.csv'));
  check('/metrics carries the safety filter\'s interventions and largest correction per state',
    metrics.length === rows.length && metrics.every((m, k) => m.safety_interventions === Number(rows[k].interventions) &&
      m.safety_max_correction === Number(rows[k].max_correction)) && rows.some(r => Number(r.interventions) > 0));
}
// ---- a path: the path and its carrot on /scene -------------------------------------------------
{
  const { out, file } = run('paths/u_trap.yaml', 'path');
  const reader = await open(new Uint8Array(fs.readFileSync(file)));
  const all = await messages(reader);
  const scenes = all.filter(m => reader.channelsById.get(m.channelId).topic === '/scene').map(m => JSON.parse(dec.decode(m.data)));
  const pathRows = csv(path.join(out, 'path.csv')), carrots = csv(path.join(out, 'carrot.csv'));
  const traj = csv(path.join(out, 'trajectory.csv'));
  const steps = [...new Set(traj.map(r => r.step))];
  const drawn = scenes.map(s => s.entities.find(e => e.id === 'path'));
  check('/scene draws the path at every state, with every vertex of path.csv', drawn.every(e => e && e.lines[0].points.length === pathRows.length &&
    e.lines[0].points.every((q, k) => q.x === Number(pathRows[k].x) && q.y === Number(pathRows[k].y))));
  let carrotMiss = 0;
  steps.forEach((step, k) => {
    const row = carrots.find(r => r.step === step);
    const sphere = drawn[k] && drawn[k].spheres[0];
    if (!!row !== !!sphere || (row && (sphere.pose.position.x !== Number(row.x) || sphere.pose.position.y !== Number(row.y)))) carrotMiss++;
  });
  check('/scene draws the carrot where carrot.csv has one, and none elsewhere', carrotMiss === 0 && carrots.length > 0, carrotMiss + ' states differ');
  const bad = scenes.filter(s => !published['foxglove.SceneUpdate'](s));
  check('the path\'s scenes validate against Foxglove\'s published schema', bad.length === 0,
    bad.length ? ajv.errorsText(published['foxglove.SceneUpdate'].errors) : '');
}
console.log(failures ? failures + ' check(s) failed' : 'every check passed');
process.exit(failures ? 1 : 0);
