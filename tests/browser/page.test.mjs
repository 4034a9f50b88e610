// The page in a real browser (Debian's chromium, driven by playwright-core) against a real
// `improv serve` on a free loopback port: it loads without console errors, builds its directing
// panel from the scene, a click directs an actor (the server's event comes back), and a
// malformed directive gets an error while the stage goes on. Screenshots go to build/screenshots.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { createRequire } from 'node:module';

const source = process.env.IMPROV_SOURCE_DIR;
const binary = process.env.IMPROV_BINARY;
const shots = join(process.env.IMPROV_BINARY_DIR, 'screenshots');
const require = createRequire(join(source, 'web', 'package.json'));
const { chromium } = require('playwright-core');

let server, url, browser;

before(async () => {
  mkdirSync(shots, { recursive: true });
  server = spawn(binary, ['serve', join(source, 'examples', 'joke.improv'), '--port', '0'],
                 { stdio: ['ignore', 'pipe', 'inherit'] });
  url = await new Promise((resolve, reject) => {
    let out = '';
    server.stdout.on('data', (chunk) => {
      out += chunk;
      const found = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (found) resolve(found[0]);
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
      const found = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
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
    const slider = page.getByRole('slider', { name: 'Mood' });
    await slider.fill('0.8');
    await slider.dispatchEvent('change');
    await page.getByText(/Sam\s+property\.set/).waitFor({ timeout: 10000 });
    await page.screenshot({ path: join(shots, 'widgets.png') });
    await button.waitFor({ state: 'detached', timeout: 15000 });  // hidden by its script
    assert.equal(await slider.count(), 1, 'the slider stays');
    await button.waitFor({ timeout: 15000 });  // and shown again
    await page.close();
  } finally {
    await widgets.stop();
  }
});
