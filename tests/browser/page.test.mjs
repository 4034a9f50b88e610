// The page in a real browser (Debian's chromium, driven by playwright-core) against a real
// `improv serve` on a free loopback port: it loads without console errors, builds its directing
// panel from the scene, a click directs an actor (the server's event comes back) and its arm
// moves, a malformed directive gets an error while the stage goes on, script widgets and
// property sliders work, the keyboard steers the user's actor, the inspector shows why an
// actor does what it does, a page directs only what its token's seat allows, and a saved scene
// changes the stage as it runs (live reload). Screenshots go to build/screenshots.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, writeFileSync, renameSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createRequire } from 'node:module';

const source = process.env.IMPROV_SOURCE_DIR;
const binary = process.env.IMPROV_BINARY;
const shots = join(process.env.IMPROV_BINARY_DIR, 'screenshots');
const require = createRequire(join(source, 'web', 'package.json'));
const { chromium } = require('playwright-core');

let server, url, viewerUrl, browser;

before(async () => {
  mkdirSync(shots, { recursive: true });
  server = spawn(binary, ['serve', join(source, 'examples', 'joke.improv'), '--port', '0'],
                 { stdio: ['ignore', 'pipe', 'inherit'] });
  url = await new Promise((resolve, reject) => {
    let out = '';
    server.stdout.on('data', (chunk) => {
      out += chunk;
      const found = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+/);
      const viewing = out.match(/to watch only: (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+)/);
      if (found && viewing) {
        viewerUrl = viewing[1];
        resolve(found[0]);
      }
    });
    server.on('exit', (code) => reject(new Error(`improv serve exited with ${code}`)));
    setTimeout(() => reject(new Error('improv serve printed no URL')), 20000);
  });
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],  // WebGL without a GPU
  });
});

after(async () => {
  await browser?.close();
  if (server && server.exitCode === null) {
    const stopped = new Promise((resolve) => server.on('exit', resolve));
    server.kill('SIGINT');
    await stopped;
  }
});

test('the page loads without console errors and builds its panel from the scene', async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.getByRole('heading', { name: 'Otto (you)' }).waitFor();
  assert.ok(await page.getByRole('button', { name: 'Shrug' }).count() >= 3, 'a Shrug button for each actor');
  await page.getByText(/stage time/).waitFor();
  await page.screenshot({ path: join(shots, 'page.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('without its token a page gets nothing; a viewer directs nobody until it takes a seat', async () => {
  const page = await browser.newPage();
  await page.goto(url.replace(/\?token=.*/, ''));
  await page.getByText(/needs its token/).waitFor({ timeout: 10000 });
  assert.equal(await page.getByRole('button', { name: 'Shrug' }).count(), 0);
  await page.goto(viewerUrl);
  await page.getByText(/stage time/).waitFor();
  assert.equal(await page.getByRole('button', { name: 'Shrug' }).count(), 0, 'a viewer has no controls');
  assert.equal(await page.locator('#direct').isVisible(), false);
  await page.getByRole('button', { name: 'Play Otto' }).click();
  await page.getByRole('heading', { name: 'Otto (you)' }).waitFor({ timeout: 10000 });
  assert.equal(await page.getByRole('button', { name: 'Shrug' }).count(), 1, "Otto's controls only");
  await page.getByRole('button', { name: 'Shrug' }).click();
  await page.getByText(/Otto\s+action\.select\s+Shrug/).waitFor({ timeout: 10000 });
  await page.screenshot({ path: join(shots, 'player.png') });
  await page.close();
});

test('the canvas shows the actors standing on the floor', async () => {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(url);
  await page.getByText(/stage time/).waitFor();
  await page.waitForFunction(() => window.improvViewer && window.improvViewer.frames() > 10);
  // The actors stand around the middle of the view; the floor alone fills the bottom edge. The
  // middle must hold colours the floor row does not: the bodies.
  const { middle, floor } = await page.evaluate(() => {
    const source = window.improvViewer.canvas;
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const g = copy.getContext('2d');
    g.drawImage(source, 0, 0);
    const colours = (y0, y1) => {
      const set = new Set();
      const data = g.getImageData(0, Math.floor(copy.height * y0), copy.width, Math.max(1, Math.floor(copy.height * (y1 - y0)))).data;
      for (let i = 0; i < data.length; i += 4) set.add(((data[i] >> 4) << 8) | ((data[i + 1] >> 4) << 4) | (data[i + 2] >> 4));
      return set;
    };
    const floorColours = colours(0.95, 1.0);
    let novel = 0;
    for (const c of colours(0.35, 0.65)) if (!floorColours.has(c)) novel++;
    return { middle: novel, floor: floorColours.size };
  });
  await page.screenshot({ path: join(shots, 'stage.png') });
  assert.ok(middle > 20, `the bodies add colours the floor has not (${middle} new, floor ${floor})`);
  await page.close();
});

test('clicking an action directs the actor, and the server says so', async () => {
  const page = await browser.newPage();
  await page.goto(url);
  await page.getByRole('heading', { name: 'Otto (you)' }).waitFor();
  // Otto's panel is the second actor's: its Shrug button.
  const otto = page.locator('#cast h2', { hasText: 'Otto' });
  await otto.waitFor();
  const buttons = page.getByRole('button', { name: 'Shrug' });
  await buttons.nth(1).click();
  await page.getByText(/Otto\s+action\.select\s+Shrug/).waitFor({ timeout: 10000 });
  await page.close();
});

test('clicking Wave_left shows up as that selection, and the arm moves between two screenshots', async () => {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(url);
  await page.getByText(/stage time/).waitFor();
  await page.waitForFunction(() => window.improvViewer.partMatrix('Otto', 'L_HAND') !== null);
  const hand = () => page.evaluate(() => window.improvViewer.partMatrix('Otto', 'L_HAND'));
  const before = await hand();
  const box = await page.evaluate(() => {
    const at = window.improvViewer.project('Otto', 'L_UP_ARM');
    return { x: Math.max(0, at.x - 120), y: Math.max(0, at.y - 160), width: 240, height: 260 };
  });
  const canvas = await page.locator('#stage canvas').boundingBox();
  const clip = { x: canvas.x + box.x / 1, y: canvas.y + box.y, width: box.width, height: box.height };
  const first = await page.screenshot({ path: join(shots, 'wave-before.png'), clip });
  // The Waving group's buttons: Izzy's, Otto's, Elli's, in scene order.
  await page.getByRole('button', { name: 'Wave_left' }).nth(1).click();
  await page.getByText(/Otto\s+action\.select\s+Wave_left/).waitFor({ timeout: 10000 });
  await page.waitForTimeout(1200);  // past the action's fade-in
  const second = await page.screenshot({ path: join(shots, 'wave-after.png'), clip });
  const after = await hand();
  // Column-major: the translation is elements 12, 13, 14. The hand goes up over the head.
  assert.ok(after[13] - before[13] > 0.3, `the left hand rises (${before[13]} to ${after[13]} m)`);
  const differing = await page.evaluate(async ([a, b]) => {
    const load = async (bytes) => createImageBitmap(new Blob([new Uint8Array(bytes)], { type: 'image/png' }));
    const [x, y] = await Promise.all([load(a), load(b)]);
    const pixels = (image) => {
      const c = new OffscreenCanvas(image.width, image.height);
      const g = c.getContext('2d');
      g.drawImage(image, 0, 0);
      return g.getImageData(0, 0, image.width, image.height).data;
    };
    const p = pixels(x), q = pixels(y);
    let n = 0;
    for (let i = 0; i < p.length; i += 4) {
      if (Math.abs(p[i] - q[i]) + Math.abs(p[i + 1] - q[i + 1]) + Math.abs(p[i + 2] - q[i + 2]) > 60) n++;
    }
    return n;
  }, [[...first], [...second]]);
  assert.ok(differing > 300, `the screenshots around Otto's arm differ (${differing} pixels)`);
  await page.close();
});

test('a malformed directive gets an error and the stage goes on', async () => {
  const page = await browser.newPage();
  await page.goto(url);
  await page.getByText(/stage time/).waitFor();
  await page.fill('#directive', '"Otto" "Shrugg"');
  await page.press('#directive', 'Enter');
  await page.locator('.error', { hasText: 'did you mean "Shrug"?' }).waitFor({ timeout: 10000 });
  const time = async () => Number((await page.locator('#status').textContent()).match(/([\d.]+) s/)[1]);
  const before = await time();
  await page.waitForTimeout(500);
  assert.ok(await time() > before, 'stage time goes on');
  await page.screenshot({ path: join(shots, 'error.png') });
  await page.close();
});

// A second server, for a scene whose widgets come and go on a loop.
async function serve(scene) {
  const process = spawn(binary, ['serve', scene, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const address = await new Promise((resolve, reject) => {
    let out = '';
    process.stdout.on('data', (chunk) => {
      out += chunk;
      const found = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+/);
      if (found) resolve(found[0]);
    });
    process.on('exit', (code) => reject(new Error(`improv serve exited with ${code}`)));
  });
  return { address, stop: () => new Promise((resolve) => { process.on('exit', resolve); process.kill('SIGINT'); }) };
}

test('a widget a script shows appears, works, and goes when hidden; a slider sets a property', async () => {
  const widgets = await serve(join(source, 'tests', 'browser', 'widgets.improv'));
  try {
    const page = await browser.newPage();
    await page.goto(widgets.address);
    const button = page.getByRole('button', { name: 'Wave now' });
    await button.waitFor({ timeout: 15000 });
    await button.click();
    await page.getByText(/Sam\s+action\.select\s+Wave/).waitFor({ timeout: 10000 });
    const slider = page.getByRole('slider', { name: 'Mood', exact: true });
    await slider.fill('0.8');
    await slider.dispatchEvent('change');
    await page.getByText(/Sam\s+property\.set/).waitFor({ timeout: 10000 });
    // The panel's own slider for Sam's mood follows; and the widget follows a directive.
    await page.waitForFunction(() =>
      document.querySelector('input[aria-label="Sam mood"]').value === '0.8', null, { timeout: 10000 });
    await page.fill('#directive', '"Sam" set my "mood" to .25');
    await page.press('#directive', 'Enter');
    await page.waitForFunction(() =>
      document.querySelector('input[aria-label="Mood"]').value === '0.25', null, { timeout: 10000 });
    await page.screenshot({ path: join(shots, 'widgets.png') });
    await button.waitFor({ state: 'detached', timeout: 15000 });  // hidden by its script
    assert.equal(await slider.count(), 1, 'the slider stays');
    await button.waitFor({ timeout: 15000 });  // and shown again
    await page.close();
  } finally {
    await widgets.stop();
  }
});

test("a model from a glTF file is drawn as the file's skinned mesh, posed by its parts", async () => {
  const robot = await serve(join(source, 'examples', 'robot.improv'));
  try {
    const page = await browser.newPage();
    const fetched = [];
    page.on('response', (response) => {
      if (new URL(response.url()).pathname.startsWith('/models/')) fetched.push([response.url(), response.status()]);
    });
    await page.goto(robot.address);
    await page.waitForFunction(() => window.improvViewer?.nodeMatrix('Robo', 'RightHand') != null, null,
                               { timeout: 20000 });
    assert.equal(fetched.length, 1, `one model file fetched: ${JSON.stringify(fetched)}`);
    assert.match(fetched[0][0], /\/models\/\d+\/robot\.gltf\?token=[0-9a-f]+$/);
    assert.equal(fetched[0][1], 200);
    // Each node stands where its part's joint is (the node keeps only its rest turn).
    const pair = () => page.evaluate(() => [window.improvViewer.nodeMatrix('Robo', 'RightHand'),
                                             window.improvViewer.partMatrix('Robo', 'RightHand')]);
    const [node, part] = await pair();
    for (const i of [12, 13, 14]) assert.ok(Math.abs(node[i] - part[i]) < 1e-4, `node at its part (${i})`);
    // The robot waves (examples/robot.improv): its hand rises above its head within a few seconds.
    await page.waitForFunction(() => window.improvViewer.nodeMatrix('Robo', 'RightHand')[13] >
                                     window.improvViewer.nodeMatrix('Robo', 'Head')[13], null, { timeout: 15000 });
    const stats = await page.evaluate(() => window.improvViewer.stats());
    assert.ok(stats.triangles >= 16 * 12, `the robot's triangles are drawn (${stats.triangles})`);
    await page.screenshot({ path: join(shots, 'robot.png') });
    // A click on Otto, then on the robot's mesh, picks each for the inspector.
    const canvas = page.locator('#stage canvas');
    const inspector = page.locator('#inspector');
    for (const [actor, part] of [['Otto', 'CHEST'], ['Robo', 'Spine']]) {
      const at = await page.evaluate(([a, p]) => window.improvViewer.project(a, p), [actor, part]);
      await canvas.click({ position: { x: at.x, y: at.y } });
      await inspector.getByText(`Inspector: ${actor}`).waitFor({ timeout: 5000 });
    }
    await page.close();
  } finally {
    await robot.stop();
  }
});

test('sliders for numeric properties set them and follow the scripts', async () => {
  const page = await browser.newPage();
  await page.goto(url);
  const slider = page.getByRole('slider', { name: 'Otto mood', exact: true });
  await slider.waitFor();
  assert.equal(Number(await slider.inputValue()), 0.3, "the slider starts at Otto's mood");
  await slider.fill('0.9');
  await slider.dispatchEvent('change');
  await page.getByText(/Otto\s+property\.set/).waitFor({ timeout: 10000 });
  // Another page's directive (a user typing) moves this slider too.
  await page.fill('#directive', '"Otto" set my "mood" to .25');
  await page.press('#directive', 'Enter');
  await page.waitForFunction(() =>
    document.querySelector('input[aria-label="Otto mood"]').value === '0.25', null, { timeout: 10000 });
  await page.close();
});

test("the view starts at the scene's Camera place, looking at the cast", async () => {
  const camera = await serve(join(source, 'tests', 'browser', 'camera.improv'));
  try {
    const page = await browser.newPage();
    await page.goto(camera.address);
    await page.getByText(/stage time/).waitFor();
    const at = await page.evaluate(() => window.improvViewer.camera());
    assert.deepEqual(at.map((v) => Math.round(v * 100) / 100), [1.2, 0.7, 1.2]);
    await page.screenshot({ path: join(shots, 'camera.png') });
    await page.close();
  } finally {
    await camera.stop();
  }
});

test('the keyboard steers the actor the user controls', async () => {
  const widgets = await serve(join(source, 'tests', 'browser', 'widgets.improv'));
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(widgets.address);
    await page.getByText(/steer Sam with the arrow keys/).waitFor();
    const where = () => page.evaluate(() => {
      const h = window.improvInspector.history();
      return h.length ? h[h.length - 1] : null;
    });
    await page.waitForFunction(() => window.improvInspector.history().length > 2);
    const start = await page.evaluate(() => document.querySelector('#inspector').textContent);
    assert.match(start, /Inspector: Sam/);
    await page.locator('#stage canvas').click({ position: { x: 5, y: 5 } });
    await page.keyboard.down('ArrowUp');
    await page.getByText(/Sam\s+steer/).first().waitFor({ timeout: 10000 });
    await page.waitForTimeout(1500);
    await page.keyboard.up('ArrowUp');
    await page.keyboard.down('ArrowLeft');
    await page.waitForTimeout(1000);
    await page.keyboard.up('ArrowLeft');
    await page.waitForTimeout(500);
    const location = await page.evaluate(() => [...document.querySelectorAll('#inspector tr.where td')].map((td) => td.textContent));
    await page.screenshot({ path: join(shots, 'steering.png') });
    const [x, , z] = location[1].split(' ').map(Number);
    const heading = parseFloat(location[3]);
    assert.ok(z > 1.2, `walking forward from the origin goes toward +z (${location[1]})`);
    assert.ok(Math.abs(x) < 0.2, `and straight (${location[1]})`);
    assert.ok(heading > 45, `turning left turns the heading up (${location[3]})`);
    await page.close();
  } finally {
    await widgets.stop();
  }
});

test('the inspector shows scripts and clauses, weights, properties, decisions and a plot', async () => {
  const joke = await serve(join(source, 'examples', 'joke.improv'));  // the joke from its start
  try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await page.goto(joke.address);
  await page.getByRole('heading', { name: 'Elli' }).click();
  const inspector = page.locator('#inspector');
  await inspector.getByText('Inspector: Elli').waitFor();
  // The joke: Izzy cues Elli to listen; Elli's BEHAVIOR group runs "Listen To Joke".
  await inspector.locator('table.scripts td', { hasText: 'Listen To Joke' }).waitFor({ timeout: 20000 });
  assert.match(await inspector.locator('table.scripts').textContent(), /\d+ of \d+/);
  assert.ok(await inspector.locator('.weight .bar').count() > 10, 'a bar for every action');
  assert.match(await inspector.locator('table.properties').textContent(), /mood\s*0\.8/);
  // Listeners choose gestures by a rule: the table shows its candidates, weights and the pick.
  const decision = inspector.locator('table.decisions tr', { hasText: 'appropriate listening gestures' }).first();
  await decision.waitFor({ timeout: 20000 });
  assert.equal(await decision.locator('.picked').count(), 1, 'the pick is marked');
  const inked = await page.evaluate(() => {
    const c = document.querySelector('#inspector canvas.plot');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 3; i < d.length; i += 4) if (d[i] > 0) n++;
    return n;
  });
  assert.ok(inked > 500, `the plot draws (${inked} pixels)`);
  await page.screenshot({ path: join(shots, 'inspector.png') });
  // Speech shows over the speaker's head while the words last.
  await page.fill('#directive', '"Izzy" do "Tell Joke"');
  await page.press('#directive', 'Enter');
  await page.waitForFunction(() => window.improvViewer.speaking().includes('Izzy'), null,
                             { timeout: 10000 });
  await page.waitForTimeout(1500);
  await page.screenshot({ path: join(shots, 'speech.png') });
  await page.close();
  } finally {
    await joke.stop();
  }
});

test('a saved scene changes the pose smoothly; a broken one shows a banner while the stage goes on', async () => {
  const folder = mkdtempSync(join(tmpdir(), 'improv-live-'));
  const file = join(folder, 'scene.improv');
  // As editors save: a new file renamed over the old.
  const save = (text) => { writeFileSync(file + '.new', text); renameSync(file + '.new', file); };
  const scene = (angle, actor = 'ACTOR') => `define PLACE "Camera" at 0 1.5 5
define GROUP "Arms" of actions { "Rest" "Lift" }
define ACTION "Rest" { }
define ACTION "Lift" { L_UP_ARM ${angle} 0 0 { 0 0 0 } }
define ${actor} "Otto" { starts with { "Lift" } }
`;
  save(scene(-30));
  const live = await serve(file);
  try {
    const page = await browser.newPage();
    await page.goto(live.address);
    await page.getByText(/stage time/).waitFor();
    await page.waitForFunction(() => window.improvViewer.partMatrix('Otto', 'L_HAND') !== null);
    await page.waitForTimeout(800);  // past the action's fade-in
    const height = () => page.evaluate(() => window.improvViewer.partMatrix('Otto', 'L_HAND')[13]);
    const time = async () => Number((await page.locator('#status').textContent()).match(/([\d.]+) s/)[1]);
    const camera = await page.evaluate(() => window.improvViewer.camera());
    const before = await height();
    const startedAt = await time();
    save(scene(-130));
    // The hand's height, sampled as the pose eases from the old action's to the new one's.
    const samples = [];
    const end = Date.now() + 1500;
    while (Date.now() < end) {
      samples.push(await height());
      await page.waitForTimeout(30);
    }
    const after = samples.at(-1);
    const change = Math.abs(after - before);
    assert.ok(change > 0.2, `the hand moved to the new pose (${before} to ${after} m)`);
    let largest = 0;
    for (let i = 1; i < samples.length; i++) largest = Math.max(largest, Math.abs(samples[i] - samples[i - 1]));
    assert.ok(largest < change * 0.5, `no jump: the largest step between samples is ${largest} of ${change} m`);
    assert.ok(await time() > startedAt, 'the stage did not start again');
    assert.deepEqual(await page.evaluate(() => window.improvViewer.camera()), camera, 'the camera stays');
    // Broken: the banner says where, and the stage goes on.
    save(scene(-130, 'ACTR'));
    const banner = page.locator('#errors');
    await banner.getByText(/scene\.improv:5:8: error/).waitFor({ timeout: 10000 });
    const broken = await time();
    await page.waitForTimeout(400);
    assert.ok(await time() > broken, 'stage time goes on');
    await page.screenshot({ path: join(shots, 'reload-errors.png') });
    // Fixed: the banner goes.
    save(scene(-130));
    await banner.waitFor({ state: 'hidden', timeout: 10000 });
    await page.close();
  } finally {
    await live.stop();
    rmSync(folder, { recursive: true, force: true });
  }
});

test('the editor underlines a misspelled name as it is typed, completes names, and Apply reloads the stage', async () => {
  const folder = mkdtempSync(join(tmpdir(), 'improv-edit-'));
  const file = join(folder, 'scene.improv');
  const text = `define GROUP "Arms" of actions { "Rest" "Lift" }
define ACTION "Rest" { }
define ACTION "Lift" { L_UP_ARM -30 0 0 { 0 0 0 } }
define ACTOR "Otto" { starts with { "Lift" } }
`;
  writeFileSync(file, text);
  const process = spawn(binary, ['serve', file, '--port', '0', '--edit'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const urls = await new Promise((resolve, reject) => {
    let out = '';
    process.stdout.on('data', (chunk) => {
      out += chunk;
      const director = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+/);
      const viewer = out.match(/to watch only: (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+)/);
      if (director && viewer) resolve({ director: director[0], viewer: viewer[1] });
    });
    process.on('exit', (code) => reject(new Error(`improv serve exited with ${code}`)));
  });
  try {
    // A viewer's page has no editor.
    const watching = await browser.newPage();
    await watching.goto(urls.viewer);
    await watching.getByText(/stage time/).waitFor();
    assert.equal(await watching.locator('#edit').isHidden(), true);
    await watching.close();

    const page = await browser.newPage({ viewport: { width: 1600, height: 900 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await page.goto(urls.director);
    await page.getByText(/stage time/).waitFor();
    await page.getByRole('button', { name: 'Edit the scene' }).click();
    const content = page.locator('#editor .cm-content');
    await content.getByText('define ACTOR "Otto"').waitFor();
    // Typing a misspelled action: underlined, with the checker's message.
    await content.getByText('starts with').click();
    await page.keyboard.press('End');
    await page.keyboard.press('Enter');
    await page.keyboard.type('define ACTOR "Izzy" { starts with { "Lfit" } }');
    const underline = page.locator('#editor .cm-lintRange-error').first();
    await underline.waitFor({ timeout: 10000 });
    await underline.hover();
    await page.locator('.cm-tooltip-lint', { hasText: 'did you mean "Lift"?' }).waitFor({ timeout: 10000 });
    await page.screenshot({ path: join(shots, 'editor-error.png') });
    // Completion offers the scene's names.
    await page.keyboard.press('Control+End');
    await page.keyboard.type('-- "Ot');
    await page.keyboard.press('Control+Space');
    await page.locator('.cm-tooltip-autocomplete', { hasText: '"Otto"' }).waitFor({ timeout: 10000 });
    await page.keyboard.press('Escape');
    // Fixed and applied: the file is saved and the stage reloads, with Izzy.
    for (let i = 0; i < 6; i++) await page.keyboard.press('Backspace');
    const lfit = content.getByText('"Lfit"');
    await lfit.dblclick();
    await page.keyboard.type('Lift');
    await page.getByRole('button', { name: 'Apply' }).click();
    await page.getByText(/scene\.reload/).waitFor({ timeout: 10000 });
    await page.locator('#cast h2', { hasText: 'Izzy' }).waitFor({ timeout: 10000 });
    const { readFileSync } = await import('node:fs');
    assert.match(readFileSync(file, 'utf8'), /define ACTOR "Izzy" \{ starts with \{ "Lift" \} \}/);
    assert.deepEqual(errors, []);
    await page.close();
  } finally {
    await new Promise((resolve) => { process.on('exit', resolve); process.kill('SIGINT'); });
    rmSync(folder, { recursive: true, force: true });
  }
});
