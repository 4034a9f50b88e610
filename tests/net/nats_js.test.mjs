// A stage directed and watched by a NATS client that is none of this project's code: nats.js (the
// npm package `nats`, a devDependency of web/) against a real nats-server and a real
// `improv serve --nats`, using nothing but docs/NETWORK.md. A valid directive is answered
// {"ok":true} and shows up as an event and as a selection in the bucket; a malformed, oversized,
// binary or unknown-actor directive is refused with a reason and changes nothing; a watcher of the
// bucket sees every value as NETWORK.md describes it.
//
// Environment: IMPROV_BINARY (the improv command), IMPROV_SOURCE_DIR (the repository: its
// examples/ and web/node_modules), NATS_SERVER (default /usr/sbin/nats-server).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createRequire } from 'node:module';

const source = process.env.IMPROV_SOURCE_DIR;
const binary = process.env.IMPROV_BINARY;
const natsServerBinary = process.env.NATS_SERVER || '/usr/sbin/nats-server';
assert.ok(source && binary, 'IMPROV_SOURCE_DIR and IMPROV_BINARY must be set');
const require = createRequire(join(source, 'web', 'package.json'));
const { connect, StringCodec, ErrorCode } = require('nats');

const sc = StringCodec();
const stage = `js${process.pid % 100000}`;
const direct = `improv.${stage}.direct`;
const bucket = `improv_${stage}`;
const actors = new Set(['Izzy', 'Otto', 'Elli']);

let dir, natsServer, improv, nc, kv, watcher;
const watched = [];       // every entry the bucket's watcher delivered, in order
const violations = [];    // every way one of them differs from NETWORK.md
const ottoEvents = [];    // every message on improv.<stage>.events.Otto
const otherEvents = [];   // every message on improv.<stage>.events.> about anyone but Izzy, Otto, Elli

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// Polls `probe` until it returns something other than undefined, for at most `ms`.
async function until(what, ms, probe) {
  const deadline = Date.now() + ms;
  for (;;) {
    const found = await probe();
    if (found !== undefined) return found;
    if (Date.now() > deadline) throw new Error(`timed out after ${ms} ms waiting for ${what}`);
    await sleep(50);
  }
}

// A process's exit, or a kill after `ms`.
function stop(child, ms = 5000) {
  if (!child || child.exitCode !== null || child.signalCode !== null) return Promise.resolve();
  return new Promise((resolve) => {
    const timer = setTimeout(() => { child.kill('SIGKILL'); }, ms);
    child.on('exit', () => { clearTimeout(timer); resolve(); });
    child.kill('SIGTERM');
  });
}

async function request(payload) {
  const data = typeof payload === 'string' ? sc.encode(payload) : payload;
  const reply = await nc.request(direct, data, { timeout: 5000 });
  return JSON.parse(sc.decode(reply.data));
}

// Every key of the bucket and its revision. (The keys are listed first, then read: nats.js's key
// listing ends early when its reader awaits between keys.)
async function snapshot() {
  const revisions = new Map();
  const keys = [];
  for await (const key of await kv.keys()) keys.push(key);
  for (const key of keys) {
    const entry = await kv.get(key);
    if (entry && entry.operation === 'PUT') revisions.set(key, entry.revision);
  }
  return revisions;
}

// NETWORK.md "Names in keys and subjects": a token's bytes, or null when it is not an encoding.
function decodeToken(token) {
  if (token === '=') return '';
  if (!/^(?:[A-Za-z0-9_-]|=[0-9A-F]{2})+$/.test(token)) return null;
  const bytes = [];
  for (let i = 0; i < token.length; ++i) {
    if (token[i] === '=') {
      bytes.push(parseInt(token.slice(i + 1, i + 3), 16));
      i += 2;
    } else {
      bytes.push(token.charCodeAt(i));
    }
  }
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(new Uint8Array(bytes));
  } catch {
    return null;
  }
}

const isNumber = (v) => typeof v === 'number' && Number.isFinite(v);
const isPosition = (v) => Array.isArray(v) && v.length === 3 && v.every(isNumber);
const objectKinds = ['actor', 'action', 'script', 'place', 'group'];

// What is wrong with one key and its value by NETWORK.md "The bucket", or null.
function check(key, text) {
  let value;
  try {
    value = JSON.parse(text);
  } catch {
    return `not JSON: ${text}`;
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) return 'not a JSON object';
  if (text.endsWith('\n')) return 'a trailing newline';
  if (key === 'stage') {
    if (!/"epoch":\d+[,}]/.test(text)) return 'stage: epoch is not an integer';
    if (!isNumber(value.rate) || value.rate <= 0) return 'stage: rate';
    if (typeof value.seed !== 'string' || !/^\d+$/.test(value.seed)) return 'stage: seed is not a decimal string';
    if (typeof value.scene !== 'string' || !/^[0-9a-f]{16}$/.test(value.scene)) return 'stage: scene hash';
    if ('reloaded' in value && !Number.isInteger(value.reloaded)) return 'stage: reloaded';
    return null;
  }
  if (key === 'scene') {
    if (typeof value.scene !== 'string' || !Array.isArray(value.load) || !Array.isArray(value.files))
      return 'scene: scene, load, files';
    const paths = value.files.map((f) => f.path);
    if (!value.files.every((f) => typeof f.path === 'string' && typeof f.text === 'string' &&
                                  !f.path.startsWith('/') && !f.path.split('/').includes('..')))
      return 'scene: a file';
    return value.load.every((p) => paths.includes(p)) ? null : 'scene: load';
  }
  const tokens = key.split('.');
  const names = tokens.map(decodeToken);
  if (names.some((n) => n === null)) return 'a token that is not an encoded name';
  if (tokens[0] === 'node' && tokens.length === 2) {
    if (!/^[0-9a-f]{16}$/.test(tokens[1])) return 'node: not 16 hexadecimal digits';
    return /^\{"until":\d+\}$/.test(text) ? null : 'node: until is not an integer';
  }
  if (tokens[0] === 'claim' && tokens.length === 2) {
    if (!actors.has(names[1])) return `a claim of an actor the scene does not have: ${names[1]}`;
    return typeof value.node === 'string' && /^[0-9a-f]{16}$/.test(value.node) ? null : 'claim: node';
  }
  if (tokens[0] === 'actor' && !actors.has(names[1])) return `an actor the scene does not have: ${names[1]}`;
  const shape = tokens.slice(2).map((t, i) => (i % 2 === 0 ? t : '*')).join('.');
  if (tokens[0] === 'actor' && shape === 'selection.*') {
    if (!isNumber(value.t) || typeof value.action !== 'string' || typeof value.release !== 'boolean')
      return 'selection: t, action, release';
    if ('target' in value && !isPosition(value.target)) return 'selection: target';
    // This node runs the minds and has their bodies, so instance, since and begun are there.
    if (!Number.isInteger(value.instance) || !isNumber(value.since) || !Number.isInteger(value.begun))
      return 'selection: instance, since, begun';
    if (value.since > value.t) return 'selection: since after t';
    return null;
  }
  if (tokens[0] === 'actor' && shape === 'script.*') {
    if (!('script' in value) || (value.script !== null && typeof value.script !== 'string')) return 'script';
    return null;
  }
  if (tokens[0] === 'actor' && shape === 'steering') {
    if (!isNumber(value.t) || !isNumber(value.speed) || !isNumber(value.turning)) return 'steering';
    return null;
  }
  if (tokens[0] === 'actor' && shape === 'finished.*') return isNumber(value.t) ? null : 'finished';
  if (tokens[0] === 'actor' && shape === 'speech') {
    if (!isNumber(value.t) || !isNumber(value.seconds) || !Array.isArray(value.mouth)) return 'speech';
    let last = 0;
    for (const shape of value.mouth) {
      if (!Array.isArray(shape) || shape.length !== 2 || !isNumber(shape[0]) || !isNumber(shape[1]) ||
          shape[0] < last || shape[0] > value.seconds || shape[1] < 0 || shape[1] > 1)
        return `speech: a mouth shape NETWORK.md does not describe: ${JSON.stringify(shape)}`;
      last = shape[0];
    }
    return null;
  }
  if (['actor', 'action', 'script', 'place'].includes(tokens[0]) && tokens[2] === 'property' &&
      (tokens.length === 4 || (tokens.length === 6 && objectKinds.includes(tokens[4])))) {
    if (!('value' in value)) return 'property: no value';
    if ('node' in value && !/^[0-9a-f]{16}$/.test(value.node)) return 'property: node';
    const v = value.value;
    if (v === null || isNumber(v) || typeof v === 'string') return null;
    if (typeof v === 'object' && !Array.isArray(v) && Object.keys(v).length === 1) {
      const [kind] = Object.keys(v);
      if (objectKinds.includes(kind) && typeof v[kind] === 'string') return null;
      if (kind === 'position' && isPosition(v.position)) return null;
    }
    return `property: a value NETWORK.md does not describe: ${text}`;
  }
  return 'a key NETWORK.md does not describe';
}

before(async () => {
  dir = mkdtempSync(join(tmpdir(), 'improv-nats-js-'));
  // Port -1: nats-server picks a free one and says which in its log.
  natsServer = spawn(natsServerBinary, ['-a', '127.0.0.1', '-p', '-1', '-js', '-sd', join(dir, 'store')],
                     { stdio: ['ignore', 'ignore', 'pipe'] });
  const url = await new Promise((resolve, reject) => {
    let log = '';
    const timer = setTimeout(() => reject(new Error(`nats-server did not start:\n${log}`)), 10000);
    natsServer.stderr.on('data', (chunk) => {
      log += chunk;
      const found = log.match(/Listening for client connections on (127\.0\.0\.1:\d+)/);
      if (found && /Server is ready/.test(log)) {
        clearTimeout(timer);
        resolve(`nats://${found[1]}`);
      }
    });
    natsServer.on('exit', (code) => reject(new Error(`nats-server exited with ${code}:\n${log}`)));
  });
  nc = await connect({ servers: url, timeout: 5000 });

  (async () => {
    for await (const m of nc.subscribe(`improv.${stage}.events.>`)) {
      const event = { subject: m.subject, text: sc.decode(m.data) };
      if (m.subject === `improv.${stage}.events.Otto`) ottoEvents.push(event);
      else if (!/\.events\.(Izzy|Elli)$/.test(m.subject)) otherEvents.push(event);
    }
  })();

  improv = spawn(binary, ['serve', join(source, 'examples', 'joke.improv'), '--nats', url, '--stage', stage,
                          '--no-page', '--seconds', '30'],
                 { stdio: ['ignore', 'ignore', 'inherit'] });
  improv.on('error', (e) => console.error(`improv did not start: ${e.message}`));
  improv.on('exit', (code, signal) => {
    if (code !== 0 || signal) console.error(`improv exited with ${code ?? signal}`);
  });

  // The stage answers once its mind node subscribes: until then a request has no responders.
  await until('the stage to answer on ' + direct, 15000, async () => {
    if (improv.exitCode !== null || improv.signalCode !== null) throw new Error('improv stopped before its stage answered');
    try {
      await nc.request(direct, sc.encode('Nobody "Stand"'), { timeout: 1000 });
      return true;
    } catch (e) {
      if (e.code === ErrorCode.NoResponders || e.code === ErrorCode.Timeout) return undefined;
      throw e;
    }
  });
  const js = nc.jetstream();
  kv = await until('the bucket ' + bucket, 10000, async () => {
    try {
      return await js.views.kv(bucket, { bindOnly: true });
    } catch {
      return undefined;
    }
  });
  watcher = await kv.watch();  // every key's current value, then each change
  (async () => {
    for await (const e of watcher) {
      if (e.operation !== 'PUT') continue;
      const text = sc.decode(e.value);
      watched.push({ key: e.key, revision: e.revision, text });
      const wrong = check(e.key, text);
      if (wrong) violations.push(`${e.key} = ${text}: ${wrong}`);
    }
  })();
  // The stage has begun when Otto's scripts have started.
  await until("Otto's scripts in the bucket", 10000, async () =>
    (await kv.get('actor.Otto.script.Follow=20the=20keys')) ? true : undefined);
});

after(async () => {
  watcher?.stop();
  await nc?.close().catch(() => {});
  await stop(improv);
  await stop(natsServer);
  if (dir) rmSync(dir, { recursive: true, force: true });
});

test('the bucket holds the stage and the scene as NETWORK.md describes', { timeout: 10000 }, async () => {
  const first = await kv.get('stage');
  assert.ok(first, 'the stage key');
  const value = first.json();
  assert.equal(value.rate, 60);
  assert.equal(value.seed, '0');
  assert.ok(BigInt(first.string().match(/"epoch":(\d+)/)[1]) > 1_600_000_000_000_000_000n, 'epoch in ns');
  assert.equal((await kv.get('actor.Otto.property.mood')).json().value, 0.3);
  assert.equal((await kv.get('actor.Elli.property.sympathy=20toward.actor.Otto')).json().value, 0.2);
  assert.deepEqual((await kv.get('actor.Izzy.script.BEHAVIOR')).json(), { script: 'Tell Joke' });
  assert.deepEqual((await kv.get('actor.Otto.script.Offer=20the=20player=20a=20say')).json(),
                   { script: 'Offer the player a say' });
  const properties = await kv.get('script.No=20Soap=2C=20Radio.property.completed');
  assert.ok(properties, 'a script name with a comma and spaces, encoded');
  assert.equal(decodeToken('No=20Soap=2C=20Radio'), 'No Soap, Radio');
  await until('the watcher to deliver the current values', 5000, async () =>
    watched.some((e) => e.key === 'actor.Otto.script.Follow=20the=20keys') ? true : undefined);
  assert.deepEqual(violations, []);
});

test('a malformed, oversized, binary or unknown-actor directive is refused with a reason and changes nothing',
     { timeout: 20000 }, async () => {
  // Each would, if it were carried out, make Otto wave right or set his mood: neither is in the
  // scene's own story, so the bucket and the events would show it.
  const bytes = (...parts) => new Uint8Array(parts.flatMap((p) => typeof p === 'string' ? [...sc.encode(p)] : p));
  const refused = [
    ['malformed (an unterminated name)', 'Otto "Wave_right" "x', /^<directive>:1:\d+: error: unterminated name/],
    ['malformed (no command)', 'Otto', /^<directive>:1:1: error: expected a command/],
    ['malformed (an unknown action)', 'Otto "Wave sideways"', /^<directive>:1:6: error: unknown action or script "Wave sideways"/],
    ['malformed (a bad number)', 'Otto set my "mood" to .3.3', /^<directive>:1:\d+: error: /],
    ['empty', '', /^<directive>:1:1: error: expected the actor's name/],
    ['oversized (4097 bytes)', ('Otto "Wave_right"' + ' '.repeat(4096)).slice(0, 4097), /at most 4096 bytes/],
    ['oversized (a huge setting)', `Otto set my "mood" to ${'1'.repeat(5000)}`, /at most 4096 bytes/],
    ['binary (a 0xFF byte)', bytes('Otto "Wave', [0xff], '_right"'), /UTF-8/],
    ['binary (a truncated sequence)', bytes('Otto "Wave_right', [0xc3], '"'), /UTF-8/],
    ['binary (an overlong encoding)', bytes('Otto "Wave_right', [0xc0, 0xa2]), /UTF-8/],
    ['binary (an encoded surrogate)', bytes('Otto "Wave_right', [0xed, 0xa0, 0x80], '"'), /UTF-8/],
    ['binary (a NUL byte)', bytes('Otto "Wave_right"', [0]), /NUL/],
    ['binary (a NUL byte inside)', bytes('Otto "Wave', [0], '_right"'), /NUL/],
    ['two lines', 'Otto "Wave_right"\nOtto set my "mood" to 1', /line break/],
    ['a carriage return', 'Otto "Wave_right"\r', /line break/],
    ['an unknown actor', 'Nobody "Wave_right"', /^<directive>:1:1: error: unknown actor "Nobody"/],
    ['an unknown actor (quoted)', '"Otto " set my "mood" to 1', /^<directive>:1:1: error: unknown actor "Otto "/],
  ];
  const before = await snapshot();
  assert.ok(before.size >= 60, `the bucket lists ${before.size} keys`);
  const ottoSeen = ottoEvents.length;
  const mood = await kv.get('actor.Otto.property.mood');
  for (const [what, payload, reason] of refused) {
    const reply = await request(payload);
    assert.equal(reply.ok, false, `${what}: not ok`);
    assert.equal(typeof reply.error, 'string', `${what}: ${JSON.stringify(reply)}`);
    assert.match(reply.error, reason, `${what}: the reason`);
    assert.deepEqual(Object.keys(reply), ['ok', 'error'], `${what}: two fields`);
  }
  // A request without a reply subject is ignored.
  nc.publish(direct, sc.encode('Otto "Wave_right"'));
  nc.publish(direct, sc.encode('Otto set my "mood" to 1'));
  await nc.flush();

  // The stage steps 60 times a second and publishes as it steps: within 1.5 s any of them would show.
  await sleep(1500);
  const after = await snapshot();
  const ottoKeys = (m) => [...m.keys()].filter((k) => k.startsWith('actor.Otto.')).sort();
  assert.deepEqual(ottoKeys(after), ottoKeys(before), "no key of Otto's came or went");
  assert.equal(after.has('actor.Otto.selection.Waving'), false, 'Otto has never waved');
  assert.equal(after.get('actor.Otto.property.mood'), mood.revision, "Otto's mood was not written");
  assert.equal((await kv.get('actor.Otto.property.mood')).json().value, 0.3);
  assert.deepEqual([...after.keys()].filter((k) => !before.has(k) && !/^actor\.(Izzy|Elli)\./.test(k)), [],
                   'no key of anyone else');
  for (const [key, revision] of before) {
    if (!key.startsWith('actor.Otto.') || key === 'actor.Otto.selection.Stances') continue;  // Idle re-stands
    assert.equal(after.get(key), revision, `${key} unchanged`);
  }
  const since = ottoEvents.slice(ottoSeen).map((e) => JSON.parse(e.text));
  assert.deepEqual(since.filter((e) => e.group === 'Waving' || e.action === 'Wave_right' || e.event === 'property.set'),
                   [], 'no event of a refused directive');
  assert.deepEqual(otherEvents, [], 'no event about anyone else');
});

test('a valid directive is answered, shows up as an event and as a selection in the bucket',
     { timeout: 15000 }, async () => {
  const seen = ottoEvents.length;
  assert.deepEqual(await request('Otto "Wave_left"'), { ok: true });
  const event = await until('the action.select event on events.Otto', 5000, async () =>
    ottoEvents.slice(seen).map((e) => JSON.parse(e.text))
      .find((e) => e.event === 'action.select' && e.group === 'Waving') ?? undefined);
  assert.equal(event.actor, 'Otto');
  assert.equal(event.action, 'Wave_left');
  assert.ok(isNumber(event.t));

  const entry = await until('actor.Otto.selection.Waving in the bucket', 5000, async () =>
    (await kv.get('actor.Otto.selection.Waving')) ?? undefined);
  const selection = entry.json();
  assert.equal(selection.action, 'Wave_left');
  assert.equal(selection.release, false);
  assert.equal(selection.t, event.t, 'selected when the event says');
  assert.equal(selection.since, event.t, 'a fresh instance');
  assert.equal(check(entry.key, entry.string()), null);

  // The watcher saw it too, and Otto's first wave was this one: no refused directive waved before.
  const waves = await until('the watcher to deliver the selection', 5000, async () => {
    const w = watched.filter((e) => e.key === 'actor.Otto.selection.Waving');
    return w.length ? w : undefined;
  });
  assert.equal(JSON.parse(waves[0].text).action, 'Wave_left');
  assert.ok(!watched.some((e) => /Wave_right/.test(e.text)), 'never Wave_right');
  assert.ok(!watched.some((e) => e.key === 'actor.Otto.property.mood' && JSON.parse(e.text).value !== 0.3),
            "Otto's mood stayed .3");

  // A setting, too: it shows up as a property.set event and in the bucket as {"value":V}.
  const before = ottoEvents.length;
  assert.deepEqual(await request('"Otto" set my "mood" to .75'), { ok: true });
  const set = await until('the property.set event on events.Otto', 5000, async () =>
    ottoEvents.slice(before).map((e) => JSON.parse(e.text)).find((e) => e.event === 'property.set') ?? undefined);
  assert.equal(set.property, 'mood');
  assert.equal(set.value, 0.75);
  await until("Otto's new mood in the watcher", 5000, async () =>
    watched.some((e) => e.key === 'actor.Otto.property.mood' && JSON.parse(e.text).value === 0.75)
      ? true : undefined);
});

test('every value the watcher saw is as NETWORK.md describes', () => {
  assert.ok(watched.length >= 60, `the watcher saw ${watched.length} values`);
  assert.deepEqual(violations, []);
  const keys = new Set(watched.map((e) => e.key));
  for (const key of ['stage', 'actor.Otto.selection.Stances', 'actor.Otto.selection.Waving',
                     'actor.Izzy.script.Joke', 'actor.Izzy.finished.No=20Joke', 'action.Lean=20back.property.reactive'])
    assert.ok(keys.has(key), key);
});
