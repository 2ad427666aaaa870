// cli.pick_browser: `lsmap pick` driven in Debian's headless Chromium through
// playwright-core (docs/picker.md).
//
//   node pick_browser_test.mjs LSMAP REPO_DIR OUT_DIR
//
// Starts `lsmap pick data/e2/m1.off data/e2/m2.off`, clicks three landmark pairs
// on the canvases (one as a point on a face, two snapped to vertices), saves
// them as JSON, checks the file and maps with it (`lsmap map --iterations 0`),
// bakes, loads E2's 16 pairs through the file input, bakes twice more, checks
// M1' is shown coloured, shows an input error, writes OUT_DIR/pick.png (and
// pick_two_pairs.png, pick_morph.png) and quits the server through POST /api/quit.
// Exit 0 pass, 1 fail, 77 skipped (Chromium, playwright-core or the bundled
// three.js missing: run scripts/setup.sh).
import { spawn, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';

const SKIP = 77;
const [lsmap, repo, outDir] = process.argv.slice(2);
if (!lsmap || !repo || !outDir) {
  console.error('usage: node pick_browser_test.mjs LSMAP REPO_DIR OUT_DIR');
  process.exit(2);
}
const chromiumPath = process.env.LSMAP_CHROMIUM || '/usr/bin/chromium';
const m1 = path.join(repo, 'data/e2/m1.off');
const m2 = path.join(repo, 'data/e2/m2.off');
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'lsmap-pick-'));
let server = null;
let context = null;

function skip(why) {
  console.log(`cli.pick_browser: SKIPPED: ${why}`);
  process.exit(SKIP);
}

const t0 = Date.now();
const elapsed = () => `${((Date.now() - t0) / 1000).toFixed(1)} s`;

function check(cond, what) {
  if (!cond) throw new Error(`check failed (${elapsed()}): ${what}`);
  console.log(`ok (${elapsed()}): ${what}`);
}

if (!fs.existsSync(chromiumPath)) skip(`${chromiumPath} not found (Debian package chromium; run scripts/setup.sh)`);
let chromium;
try {
  chromium = createRequire(path.join(repo, 'tools/pick/web/package.json'))('playwright-core').chromium;
} catch {
  skip('playwright-core is not installed in tools/pick/web/node_modules (run scripts/setup.sh)');
}

// Starts the server and resolves with its URL from the first stdout line.
function startServer() {
  const urlFile = path.join(tmp, 'url.txt');
  server = spawn(lsmap, ['pick', m1, m2, '--port', '0', '--open-url-file', urlFile,
    '--save', 'default', '--save-dir', tmp, '--threads', '2'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const exited = new Promise((resolve) => server.on('exit', (code, signal) => resolve({ code, signal })));
  server.exited = exited;
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('lsmap pick printed no URL within 30 s')), 30000);
    exited.then((e) => reject(new Error(`lsmap pick exited early: ${JSON.stringify(e)}`)));
    const lines = readline.createInterface({ input: server.stdout });
    lines.once('line', (line) => {
      clearTimeout(timer);
      const m = /^lsmap pick: serving (http:\/\/127\.0\.0\.1:\d+\/)\?token=([0-9a-f]{32})$/.exec(line);
      if (!m) return reject(new Error(`unexpected first line: ${line}`));
      check(fs.readFileSync(urlFile, 'utf8').trim() === `${m[1]}?token=${m[2]}`, '--open-url-file holds the URL');
      resolve({ base: m[1], token: m[2], page: `${m[1]}?token=${m[2]}` });
    });
  });
}

// Share of a canvas' pixels that differ from the view's background colour.
async function drawnShare(page, selector) {
  return page.$eval(selector, (div) => {
    const src = div.querySelector('canvas');
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - 248) + Math.abs(px[i + 1] - 248) + Math.abs(px[i + 2] - 248) > 24) ++n;
    }
    return n / (px.length / 4);
  });
}

// The first vertex of `candidates` that is the visible surface in both views.
async function visibleVertex(page, candidates, not) {
  for (const v of candidates) {
    if ([].concat(not).includes(v)) continue;
    const [a, b] = await page.evaluate((v) => [1, 2].map((w) => window.lsmapPick.screenPointOfVertex(w, v)), v);
    if (a.visible && b.visible) return { v, a, b };
  }
  throw new Error('no candidate vertex is visible in both views');
}

async function main() {
  const { base: url, token, page: pageUrl } = await startServer();
  console.log(`server at ${pageUrl}`);
  const auth = { 'X-Lsmap-Token': token };
  check((await fetch(`${url}api/info`)).status === 403, 'the API refuses a call without the session token');
  const info = await (await fetch(`${url}api/info`, { headers: auth })).json();
  if (!info.bundled) {
    server.kill('SIGTERM');
    skip('three.js was not bundled into lsmap (tools/pick/web/node_modules missing at configure time: run scripts/setup.sh, then cmake)');
  }

  context = await chromium.launchPersistentContext(path.join(tmp, 'profile'), {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1400, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--no-first-run'],
  });
  console.log(`chromium started (${elapsed()})`);
  const page = context.pages()[0] || await context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  // Chromium logs every HTTP error as a console error; the 400s are the test's own.
  page.on('console', (m) => {
    if (m.type() === 'error' && !/status of (400|409)/.test(m.text())) pageErrors.push(m.text());
  });

  await page.goto(pageUrl);
  console.log(`page loaded (${elapsed()})`);
  await page.waitForFunction(() => window.lsmapPick && window.lsmapPick.ready, null, { timeout: 45000 });
  check(pageErrors.length === 0, `page loaded without errors ${pageErrors.join('; ')}`);
  check(await drawnShare(page, '#view1') > 0.02, 'M1 is drawn in #view1');
  check(await drawnShare(page, '#view2') > 0.02, 'M2 is drawn in #view2');

  // The tori share their grid: vertex j*40+i. The top ring (j = 6) faces the camera.
  const ring = Array.from({ length: 40 }, (_, i) => 6 * 40 + i);
  const first = await visibleVertex(page, ring);
  const second = await visibleVertex(page, [...ring.slice(20), ...ring.slice(0, 20)], first.v);
  const third = await visibleVertex(page, [...ring.slice(10), ...ring.slice(0, 10)], [first.v, second.v]);
  console.log(`clicking vertices ${first.v}, ${second.v} and ${third.v}`);

  // Pair 1: a point on a face (snap off). Pairs 2 and 3: snapped to the vertex
  // (a mapping needs 3 landmarks not on one line: three points of a ring).
  await page.mouse.click(first.a.x, first.a.y);
  await page.mouse.click(first.b.x, first.b.y);
  await page.check('#snap');
  await page.mouse.click(second.a.x, second.a.y);
  await page.mouse.click(second.b.x, second.b.y);
  await page.mouse.click(third.a.x, third.a.y);
  await page.mouse.click(third.b.x, third.b.y);
  await page.waitForSelector('#pairs[data-count="3"]', { timeout: 10000 });
  check(await page.locator('#pairs li').count() === 3, 'the page lists 3 pairs');

  // Save as JSON to a temporary path and check the file.
  const saved = path.join(tmp, 'picked.json');
  await page.selectOption('#format', 'json');
  await page.fill('#save-path', 'picked.json');
  await page.click('#save');
  await page.waitForSelector('#status[data-state="ok"]', { timeout: 10000 });
  const doc = JSON.parse(fs.readFileSync(saved, 'utf8'));
  check(doc.format === 'landmark-pairs' && doc.version === 1 && doc.pairs.length === 3, 'saved JSON holds 3 pairs');
  const faces = await page.evaluate(() => [1, 2].map((w) => Array.from(window.lsmapPick.state.meshes[w].indices)));
  for (const [side, which] of [['src', 0], ['dst', 1]]) {
    const p = doc.pairs[0][side];
    check(Number.isInteger(p.face) && p.face >= 0 && p.face < 2000, `pair 1 ${side} is a face id in range (${p.face})`);
    check(p.w.length === 3 && p.w.every((x) => x >= 0) && Math.abs(p.w[0] + p.w[1] + p.w[2] - 1) < 1e-9,
      `pair 1 ${side} weights are barycentric (${p.w.map((x) => x.toFixed(3))})`);
    const corners = faces[which].slice(3 * p.face, 3 * p.face + 3);
    check(corners[p.w.indexOf(Math.max(...p.w))] === first.v, `pair 1 ${side}: the heaviest corner is the clicked vertex ${first.v}`);
  }
  check(doc.pairs[1].src.vertex === second.v && doc.pairs[1].dst.vertex === second.v,
    `pair 2 is vertex ${second.v} on both meshes`);

  // Saving again under the same name does not replace the file: the page says
  // what to do; with "overwrite" ticked it does. Plain names only.
  await page.click('#save');
  await page.waitForSelector('#status[data-state="error"]', { timeout: 10000 });
  check((await page.textContent('#status')).includes('picked.json already exists in'), 'a second save under one name is refused with a message');
  await page.check('#overwrite');
  await page.click('#save');
  await page.waitForSelector('#status[data-state="ok"]', { timeout: 10000 });
  await page.uncheck('#overwrite');
  await page.fill('#save-path', '../escaped.json');
  await page.click('#save');
  await page.waitForSelector('#status[data-state="error"]', { timeout: 10000 });
  check((await page.textContent('#status')).includes('expected a plain file name'), 'a save path with a separator is refused');
  check(!fs.existsSync(path.join(tmp, '..', 'escaped.json')), 'nothing was written outside --save-dir');
  await page.fill('#save-path', 'picked.json');

  // CSV cannot hold a point on a face: the page shows the server's message.
  await page.selectOption('#format', 'csv');
  await page.click('#save');
  await page.waitForSelector('#status[data-state="error"]', { timeout: 10000 });
  check((await page.textContent('#status')).includes('CSV holds vertex pairs only'), 'CSV save of a face point is refused with a message');

  // The saved file drives the real mapping.
  const mapOut = path.join(tmp, 'map');
  execFileSync(lsmap, ['map', m1, m2, '--landmarks', saved, '--iterations', '0', '--no-metrics',
    '--out', mapOut, '--threads', '2'], { stdio: ['ignore', 'ignore', 'inherit'] });
  const report = JSON.parse(fs.readFileSync(path.join(mapOut, 'report.json'), 'utf8'));
  check(report.inputs.landmarks === 3 && report.constraints.initial === 3, 'lsmap map reads the saved file: 3 landmarks');

  // Bake: M1' and M2' coloured by error.
  await page.click('#bake');
  await page.waitForSelector('#result-view[data-state="baked"]', { timeout: 60000 });
  const rv = await page.$eval('#result-view', (el) => ({ ...el.dataset }));
  check(rv.vertices === '1000' && rv.iterations === '1', `result view shows M1' (${rv.vertices} vertices, iteration ${rv.iterations})`);
  check(Number.isFinite(Number(rv.errorMean)) && Number(rv.errorMax) >= Number(rv.errorMean) && Number(rv.errorMax) > 0,
    `error stats are set (mean ${rv.errorMean}, max ${rv.errorMax})`);
  check((await page.textContent('#result-stats')).includes('M1′→M2 error mean'), 'result stats are shown');
  await page.screenshot({ path: path.join(outDir, 'pick_two_pairs.png'), fullPage: true });

  // Load E2's 16 landmark pairs through the file input (parsed by the server),
  // bake: new landmarks rebuild the mapper.
  await page.setInputFiles('#load-file', path.join(repo, 'data/e2/landmarks.csv'));
  await page.waitForSelector('#pairs[data-count="16"]', { timeout: 10000 });
  check(true, 'loading data/e2/landmarks.csv lists 16 pairs');
  await page.click('#bake');
  await page.waitForSelector('#result-view[data-constraints]:not([data-constraints="3"])', { timeout: 60000 });
  const rv16 = await page.$eval('#result-view', (el) => ({ ...el.dataset }));
  check(rv16.iterations === '1' && Number(rv16.constraints) >= 16,
    `16 landmarks: the mapper is rebuilt (iteration ${rv16.iterations}, ${rv16.constraints} constraints)`);
  check(Number(rv16.errorMean) < Number(rv.errorMean), `the error drops with 16 landmarks (mean ${rv16.errorMean})`);
  check(await drawnShare(page, '#result1') > 0.02, "M1' is drawn in #result1");
  check(await drawnShare(page, '#result2') > 0.02, "M2' is drawn in #result2");
  await page.screenshot({ path: path.join(outDir, 'pick.png'), fullPage: true });
  console.log(`screenshot: ${path.join(outDir, 'pick.png')}`);

  // The morph slider moves M1' back towards M1 on the client.
  await page.$eval('#morph', (el) => { el.value = '0.5'; el.dispatchEvent(new Event('input')); });
  check((await page.textContent('#morph-value')) === '0.50', 'morph slider at t = 0.50');
  await page.screenshot({ path: path.join(outDir, 'pick_morph.png'), fullPage: true });

  // Same landmarks: the mapper is kept and iterates again.
  await page.click('#bake');
  await page.waitForSelector('#result-view[data-iterations="2"]', { timeout: 60000 });
  check(true, 'a second bake iterates the same mapper (iteration 2)');

  // A pair's delete button removes just that pair.
  await page.click('#pairs li[data-index="0"] [data-testid="delete-pair"]');
  await page.waitForSelector('#pairs[data-count="15"]', { timeout: 10000 });
  check(!(await page.textContent('#pairs li[data-index="0"]')).includes('M1 v 0 '), 'deleting pair 1 leaves 15 pairs');

  // An input error comes back as a message in the page, not a dead server.
  await page.click('#clear');
  await page.click('#bake');
  await page.waitForSelector('#status[data-state="error"]', { timeout: 10000 });
  const message = await page.textContent('#status');
  check(/landmark/i.test(message), `bake without landmarks shows the engine's error: ${message.trim()}`);
  check(pageErrors.length === 0, `no page errors ${pageErrors.join('; ')}`);

  await context.close();
  context = null;
  const quit = await fetch(`${url}api/quit`, { method: 'POST', headers: { 'Content-Type': 'application/json', ...auth }, body: '{}' });
  check(quit.status === 200, 'POST /api/quit answered');
  const end = await Promise.race([server.exited, new Promise((r) => setTimeout(() => r(null), 10000))]);
  check(end && end.code === 0, `lsmap pick exited 0 after /api/quit (${JSON.stringify(end)})`);
  server = null;
}

const watchdog = setTimeout(() => {
  console.error('cli.pick_browser: FAILED: no result within 110 s');
  if (server) server.kill('SIGKILL');
  process.exit(1);
}, 110000);

try {
  await main();
  console.log(`cli.pick_browser: passed (${elapsed()})`);
} catch (e) {
  console.error(`cli.pick_browser: FAILED: ${e.stack || e}`);
  process.exitCode = 1;
} finally {
  clearTimeout(watchdog);
  if (context) await context.close().catch(() => {});
  if (server) server.kill('SIGTERM');
  fs.rmSync(tmp, { recursive: true, force: true });
}
process.exit(process.exitCode ?? 0);  // do not wait for idle keep-alive sockets
