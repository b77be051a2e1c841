// The viewer in a real browser (headless Chromium, Debian's /usr/bin/chromium,
// driven by playwright-core): serves web/ on 127.0.0.1, opens the page with a
// fixed seed, and fails on any console error or page error, when the golden
// scenario's poses computed in the page's WebAssembly differ from the native
// golden (the lines of `cargo run -p mtr-capi --example golden_poses`), or
// when the live simulation does not run. Then it lets the simulation run
// live for a few seconds (frame times as the page measures them are
// printed), hovers a cell so the MTR inspection is drawn, and saves a
// screenshot.
//
//   node web/test/browser.mjs NATIVE_GOLDEN.txt SCREENSHOT.png
// Exit status: 0 pass, 1 a check failed, 2 bad arguments.
import { createServer } from 'node:http';
import { mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const [goldenPath, shotPath] = process.argv.slice(2);
if (!goldenPath || !shotPath) {
  console.error('usage: node web/test/browser.mjs NATIVE_GOLDEN.txt SCREENSHOT.png');
  process.exit(2);
}
const FRAMES = 300;
const native = readFileSync(goldenPath, 'utf8').trimEnd().split('\n');
if (native.length !== FRAMES) {
  console.error(`error: ${goldenPath}: ${native.length} lines, expected ${FRAMES}`);
  process.exit(2);
}

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.wasm': 'application/wasm', '.mtr': 'application/octet-stream' };
const server = createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const rel = normalize(decodeURIComponent(url.pathname === '/' ? '/index.html' : url.pathname));
  const file = join(root, rel);
  if (!file.startsWith(root)) {
    res.writeHead(403).end();
    return;
  }
  try {
    if (!statSync(file).isFile()) throw new Error('not a file');
    res.writeHead(200, { 'content-type': types[extname(file)] || 'application/octet-stream' });
    res.end(readFileSync(file));
  } catch {
    res.writeHead(404).end('not found');
  }
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const port = server.address().port;

const profile = mkdtempSync(join(tmpdir(), 'mtr-chromium-'));
const failures = [];
let context;
try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1300, height: 800 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = context.pages()[0] || (await context.newPage());
  page.on('console', (m) => {
    if (m.type() === 'error') failures.push(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => failures.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => failures.push(`request failed: ${r.url()}`));
  page.on('response', (r) => {
    if (r.status() >= 400) failures.push(`HTTP ${r.status()}: ${r.url()}`);
  });

  const url = `http://127.0.0.1:${port}/?map=bars&seed=1&targets=100&camera=mtr&frames=${FRAMES}&golden=${FRAMES}`;
  await page.goto(url);
  await page.waitForFunction(() => window.mtrApp && (window.mtrApp.ready || !document.getElementById('error').hidden), null, { timeout: 60000 });
  const err = await page.evaluate(() => (document.getElementById('error').hidden ? '' : document.getElementById('error').textContent));
  if (err) failures.push(`page shows an error: ${err}`);

  // 1. The golden scenario, computed in the page's WebAssembly.
  const lines = await page.evaluate(() => window.mtrApp.golden || []);
  let bad = 0;
  for (let i = 0; i < FRAMES; i++) {
    if (lines[i] !== native[i]) {
      if (bad++ < 5) failures.push(`golden frame ${i}: page '${lines[i]}', native '${native[i]}'`);
    }
  }
  if (bad) failures.push(`${bad} of ${FRAMES} golden poses differ`);
  else console.log(`golden: ${FRAMES} poses bit-identical to the native runtime`);

  // 2. The live simulation ran its fixed frames and the camera moved.
  const sim = await page.evaluate(() => {
    const s = window.mtrApp;
    const p = s.poses || [];
    const moved = p.length > 1 ? Math.hypot(p[p.length - 1].x - p[0].x, p[p.length - 1].y - p[0].y) : 0;
    return { frames: s.frame, poses: p.length, moved, finite: p.every((q) => Number.isFinite(q.x + q.y + q.heading)), mean: s.visSum / Math.max(1, s.frame), cell: s.map.cellSize };
  });
  if (sim.frames !== FRAMES || sim.poses !== FRAMES) failures.push(`simulation ran ${sim.frames} frames (${sim.poses} poses), expected ${FRAMES}`);
  if (!sim.finite) failures.push('a camera pose is not finite');
  if (!(sim.moved > 5 * sim.cell)) failures.push(`the camera hardly moved (${sim.moved.toFixed(2)} world units)`);
  if (!(sim.mean > 0)) failures.push('the camera never saw a target');
  console.log(`simulation: ${sim.frames} frames, 100 targets, mean visible ${(100 * sim.mean).toFixed(1)} %, camera moved ${sim.moved.toFixed(1)} units`);

  // 3. Live for 4 s, the group sent to a far free cell by a click on the
  // map: frame times as the page measures them.
  const farGoal = () => page.evaluate(() => {
    const s = window.mtrApp, m = s.map, canvas = document.getElementById('view');
    const b = canvas.getBoundingClientRect();
    const ww = m.width * m.cellSize, wh = m.height * m.cellSize;
    const scale = Math.min(canvas.width / ww, canvas.height / wh);
    // the free cell farthest from the group's centroid
    let gx = 0, gy = 0;
    for (let i = 0; i < s.flock.n; i++) {
      gx += s.flock.pos[2 * i] / s.flock.n;
      gy += s.flock.pos[2 * i + 1] / s.flock.n;
    }
    let best = -1, bd = -1;
    for (let c = 0; c < m.width * m.height; c++) {
      if (!s.free[c] || s.field.dist[c] < 0) continue;
      const x = m.originX + ((c % m.width) + 0.5) * m.cellSize, y = m.originY + (Math.floor(c / m.width) + 0.5) * m.cellSize;
      const d = Math.hypot(x - gx, y - gy);
      if (d > bd) {
        bd = d;
        best = c;
      }
    }
    const x = m.originX + ((best % m.width) + 0.5) * m.cellSize, y = m.originY + (Math.floor(best / m.width) + 0.5) * m.cellSize;
    const px = (canvas.width - ww * scale) / 2 + (x - m.originX) * scale;
    const py = canvas.height - (canvas.height - wh * scale) / 2 - (y - m.originY) * scale;
    return { x: b.left + (px * b.width) / canvas.width, y: b.top + (py * b.height) / canvas.height };
  });
  let goal = await farGoal();
  await page.mouse.click(goal.x, goal.y);
  await page.click('#run');
  await page.waitForTimeout(4000);
  const live = await page.evaluate(() => {
    const s = window.mtrApp;
    const med = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
    const st = s.frameStamps;
    return { frame: s.frame, step: med(s.stepMs), draw: med(s.drawMs), fps: (1000 * (st.length - 1)) / (st[st.length - 1] - st[0]) };
  });
  if (!(live.frame > FRAMES)) failures.push('the live simulation did not advance');
  console.log(`live: plan + sim ${live.step.toFixed(2)} ms, draw ${live.draw.toFixed(2)} ms (medians of the last 120 frames), ${live.fps.toFixed(0)} frames/s, ${live.frame - FRAMES} frames in 4 s`);

  // 4. Pause, send the group across the map again, 45 single steps (the
  // group on its way, partly hidden), hover a cell of an MTR, screenshot.
  await page.click('#run');
  goal = await farGoal();
  await page.mouse.click(goal.x, goal.y);
  for (let i = 0; i < 45; i++) await page.click('#step');
  const target = await page.evaluate(() => {
    const s = window.mtrApp;
    const m = s.map;
    const cells = s.regions[Math.min(2, s.regions.length - 1)];
    const c = cells[cells.length >> 1];
    const cx = c % m.width, cy = (c - cx) / m.width;
    const canvas = document.getElementById('view');
    const b = canvas.getBoundingClientRect();
    const x = m.originX + (cx + 0.5) * m.cellSize, y = m.originY + (cy + 0.5) * m.cellSize;
    // world -> canvas pixels, as app.js draws
    const ww = m.width * m.cellSize, wh = m.height * m.cellSize;
    const scale = Math.min(canvas.width / ww, canvas.height / wh);
    const px = (canvas.width - ww * scale) / 2 + (x - m.originX) * scale;
    const py = canvas.height - (canvas.height - wh * scale) / 2 - (y - m.originY) * scale;
    return { x: b.left + (px * b.width) / canvas.width, y: b.top + (py * b.height) / canvas.height };
  });
  await page.mouse.move(target.x, target.y);
  await page.waitForTimeout(300);
  const inspect = await page.evaluate(() => document.getElementById('inspect').textContent);
  if (!/MTR \d+: sees/.test(inspect)) failures.push(`hovering a cell of an MTR shows no interval: '${inspect}'`);
  await page.screenshot({ path: shotPath });
  console.log(`screenshot: ${shotPath}`);

  // 5. The other cameras and the other bundled maps run too.
  const frameNow = () => page.evaluate(() => window.mtrApp.frame);
  const poseOk = () => page.evaluate(() => Number.isFinite(window.mtrApp.pose.x + window.mtrApp.pose.y + window.mtrApp.pose.heading));
  for (const cam of ['mtr-noghost', 'reactive', 'mtr']) {
    await page.selectOption('#camera', cam);
    const f0 = await frameNow();
    for (let i = 0; i < 20; i++) await page.click('#step');
    if ((await frameNow()) !== f0 + 20 || !(await poseOk())) failures.push(`camera ${cam}: steps did not run`);
  }
  const names = await page.evaluate(() => [...document.querySelectorAll('#map option')].map((o) => o.value));
  for (const name of names) {
    await page.selectOption('#map', name);
    await page.waitForFunction((n) => window.mtrApp.mapName === `${n}.mtr`, name);
    for (let i = 0; i < 10; i++) await page.click('#step');
    if ((await frameNow()) !== 10 || !(await poseOk())) failures.push(`map ${name}: steps did not run`);
  }
  console.log(`cameras mtr-noghost, reactive, mtr and maps ${names.join(', ')}: ok`);

  // 6. Opening a file: a damaged one is refused with a message, a good one opens.
  const good = readFileSync(join(root, 'maps', 'disc.mtr'));
  const damaged = Buffer.from(good);
  damaged[damaged.length >> 1] ^= 0x40;
  await page.setInputFiles('#file', { name: 'damaged.mtr', mimeType: 'application/octet-stream', buffer: damaged });
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  const msg = await page.evaluate(() => document.getElementById('error').textContent);
  if (!/damaged\.mtr: not a valid \.mtr file: byte \d+: checksum mismatch/.test(msg)) failures.push(`damaged file: unexpected message '${msg}'`);
  await page.setInputFiles('#file', { name: 'mine.mtr', mimeType: 'application/octet-stream', buffer: good });
  await page.waitForFunction(() => window.mtrApp.mapName === 'mine.mtr' && document.getElementById('error').hidden);
  console.log(`file input: damaged file refused ('${msg}'), good file opened`);
} catch (e) {
  failures.push(`test error: ${e.stack || e}`);
} finally {
  if (context) await context.close();
  server.close();
  rmSync(profile, { recursive: true, force: true });
}
if (failures.length) {
  for (const f of failures) console.error(`FAIL ${f}`);
  process.exit(1);
}
console.log('browser test: ok');
