// The page's frame rate with many actors: a generated scene of N humanoids on a grid, each
// idling through gestures and stances, served by a real `improv serve` on a free loopback port
// and drawn by Debian's chromium (playwright-core). Counts the frames the page rendered over a
// fixed window of wall-clock time. Run by `make bench`; figures go in bench/README.md.
//
//   node bench/page/frame_rate.mjs [improv binary] [actors ...]
//
// Without a GPU, chromium draws WebGL with SwiftShader on the CPU: the figures then measure
// this machine's cores, not a laptop's graphics.

import { spawn } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { createRequire } from 'node:module';

const root = resolve(new URL('../..', import.meta.url).pathname);
const binary = process.argv[2] ?? join(root, 'build', 'improv');
const counts = process.argv.length > 3 ? process.argv.slice(3).map(Number) : [12, 100];
const seconds = 10;
const require = createRequire(join(root, 'web', 'package.json'));
const { chromium } = require('playwright-core');

function scene(n) {
  const side = Math.ceil(Math.sqrt(n));
  let text = `include "${join(root, 'examples', 'gestures.improv')}"\n` +
    'define SCRIPT "Idle" { { choose from { entire set of "Gestures" } }\n' +
    '                       { choose from { "Stand" "Lean back" "Lean in" } }\n' +
    '                       { wait between 1 and 3 seconds } { repeat } }\n';
  for (let i = 0; i < n; i++) {
    const x = ((i % side) - (side - 1) / 2) * 1.2, z = -Math.floor(i / side) * 1.2;
    text += `define ACTOR "A${i}" { at ${x.toFixed(2)} 0 ${z.toFixed(2)} starts with { "Idle" } }\n`;
  }
  const dir = mkdtempSync(join(tmpdir(), 'improv-fps-'));
  writeFileSync(join(dir, 'crowd.improv'), text);
  return join(dir, 'crowd.improv');
}

async function serve(file) {
  const server = spawn(binary, ['serve', file, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((done, fail) => {
    let out = '';
    server.stdout.on('data', (chunk) => {
      out += chunk;
      const found = out.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+/);
      if (found) done(found[0]);
    });
    server.on('exit', (code) => fail(new Error(`improv serve exited with ${code}`)));
  });
  return { url, stop: () => new Promise((done) => { server.on('exit', done); server.kill('SIGINT'); }) };
}

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-sync',
         '--disable-background-networking', '--disable-component-update',
         '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  for (const n of counts) {
    const served = await serve(scene(n));
    const page = await browser.newPage({ viewport: { width: Number(process.env.W ?? 1280), height: Number(process.env.H ?? 800) } });
    await page.goto(served.url);
    await page.waitForFunction(() => window.improvViewer && window.improvViewer.frames() > 5,
                               null, { timeout: 60000 });
    await page.waitForTimeout(2000);  // warm up
    const f0 = await page.evaluate(() => window.improvViewer.frames());
    const s0 = await page.evaluate(() => window.improvViewer.stats().scriptMs);
    const t0 = Date.now();
    await page.waitForTimeout(seconds * 1000);
    const f1 = await page.evaluate(() => window.improvViewer.frames());
    const fps = (f1 - f0) / ((Date.now() - t0) / 1000);
    const { calls, triangles, scriptMs } = await page.evaluate(() => window.improvViewer.stats());
    const busy = (scriptMs - s0) / (Date.now() - t0);  // share of the window
    const size = await page.evaluate(() => [window.improvViewer.canvas.width, window.improvViewer.canvas.height]);
    console.log(`${n} actors: ${fps.toFixed(1)} frames per second, ${calls} draw calls and ` +
                `${triangles} triangles a frame, canvas ${size[0]}×${size[1]}, ` +
                `the page's script (poses and render calls) ${(busy * 100).toFixed(1)} % of the time`);
    await page.close();
    await served.stop();
  }
} finally {
  await browser.close();
}
