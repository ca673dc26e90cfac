// The page of `sca view` in a real browser: Debian's headless Chromium driven by playwright-core
// (pointed at /usr/bin/chromium; nothing is downloaded). Run by ctest (tests/CMakeLists.txt):
//   node browser_test.cjs SCA_BINARY NODE_MODULES SOURCE_DIR WORK_DIR
// Exit 0: all checks passed; 1: a check failed; 77: skipped (no chromium).
// SCA_UPDATE_SCREENSHOTS=1 stores the new screenshots as the reference in results/viewer/.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawn, execFileSync } = require('child_process');

const [scaBinary, nodeModules, sourceDir, workDir] = process.argv.slice(2, 6).map((p) => path.resolve(p));
const chromiumPath = process.env.SCA_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.log(`SKIPPED: no Chromium at ${chromiumPath} (scripts/install-deps.sh installs Debian's chromium)`);
  process.exit(77);
}
const { chromium } = require(path.join(nodeModules, 'playwright-core'));
const { PNG } = require(path.join(nodeModules, 'pngjs'));
const pixelmatch = require(path.join(nodeModules, 'pixelmatch'));

// Screenshot tolerance: a pixel differs when pixelmatch's YIQ colour distance exceeds 0.1
// (its default, anti-aliased pixels not counted); at most 1 % of the 1280x800 pixels may differ.
// SwiftShader renders the same image every time on one machine (measured: 0 pixels apart
// between runs); the margin covers font hinting and rasterisation on another CPU.
const kPixelThreshold = 0.1;
const kMaxDifferentFraction = 0.01;
const kViewport = { width: 1280, height: 800 };
const kChromiumArgs = [
  '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',  // WebGL 2 on the CPU
  '--disable-background-networking', '--disable-component-update', '--no-first-run', '--disable-sync',
];

const resultsDir = path.join(sourceDir, 'results', 'viewer');
let failures = 0;
const kStart = Date.now();
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}  [${((Date.now() - kStart) / 1000).toFixed(1)} s]`);
  if (!ok) failures += 1;
}

function scaView(args, outDir) {
  fs.rmSync(outDir, { recursive: true, force: true });
  execFileSync(scaBinary, ['view', ...args, '--out', outDir], { stdio: ['ignore', 'pipe', 'inherit'] });
  return outDir;
}

function compareScreenshot(name, png) {
  const actualPath = path.join(workDir, `${name}.png`);
  fs.writeFileSync(actualPath, png);
  const referencePath = path.join(resultsDir, `${name}.png`);
  if (process.env.SCA_UPDATE_SCREENSHOTS === '1') {
    fs.mkdirSync(resultsDir, { recursive: true });
    fs.copyFileSync(actualPath, referencePath);
    console.log(`updated ${referencePath}`);
    return;
  }
  if (!fs.existsSync(referencePath)) {
    check(false, `${name}: reference screenshot ${referencePath} exists (SCA_UPDATE_SCREENSHOTS=1 writes it)`);
    return;
  }
  const actual = PNG.sync.read(png);
  const reference = PNG.sync.read(fs.readFileSync(referencePath));
  if (actual.width !== reference.width || actual.height !== reference.height) {
    check(false, `${name}: screenshot size ${actual.width}x${actual.height} equals the reference's ${reference.width}x${reference.height}`);
    return;
  }
  const diff = new PNG({ width: actual.width, height: actual.height });
  const different = pixelmatch(actual.data, reference.data, diff.data, actual.width, actual.height, { threshold: kPixelThreshold });
  fs.writeFileSync(path.join(workDir, `${name}.diff.png`), PNG.sync.write(diff));
  const fraction = different / (actual.width * actual.height);
  check(fraction <= kMaxDifferentFraction,
    `${name}: ${different} pixels (${(100 * fraction).toFixed(3)} %) differ from ${path.relative(sourceDir, referencePath)} (tolerance ${100 * kMaxDifferentFraction} %)`);
}

/** Opens a page, recording console errors and uncaught exceptions. */
async function openPage(context, url) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url);
  await page.waitForSelector('body[data-volumes], body[data-error]', { timeout: 60000 });
  return { page, errors };
}

const bodyData = (page) => page.evaluate(() => ({ ...document.body.dataset }));

async function testConfiguration(context) {
  const dir = scaView(['models/justin', '--config', 'arms_crossed'], path.join(workDir, 'justin'));
  const { page, errors } = await openPage(context, `file://${dir}/index.html`);
  const body = await bodyData(page);
  check(errors.length === 0, `justin page loads without a console error (${errors.join(' | ') || 'none'})`);
  check(body.volumes === '28', `justin: data-volumes = ${body.volumes} (expected the model's 28 volumes)`);
  check(body.pairs === '25', `justin: data-pairs = ${body.pairs} (expected n_p = 25 segments)`);
  const rows = await page.locator('#pairs-table tbody tr').count();
  check(rows === 25, `justin: the pairs table has ${rows} rows (expected n_p = 25)`);
  const counts = await page.locator('#pair-counts').innerText();
  check(/checked pairs 302, excluded pairs 76/.test(counts), `justin: counts shown ("${counts.slice(0, 48)}")`);
  compareScreenshot('justin', await page.screenshot());
  // Hover: the head (unoccluded, on top) names itself and its link.
  const [x, y] = await page.evaluate(() => window.scaViewer.volumeScreenPosition('head'));
  await page.mouse.move(x, y);
  const tip = await page.locator('#tooltip').innerText();
  check(/^head — link head_link/.test(tip), `justin: hovering the head shows "${tip}"`);
  await page.close();
}

async function testRun(context) {
  const dir = scaView(['models/justin', '--config', 'home', '--run', 'tests/viewer/run_fixture'], path.join(workDir, 'justin_run'));
  const { page, errors } = await openPage(context, `file://${dir}/index.html`);
  check(errors.length === 0, `run page loads without a console error (${errors.join(' | ') || 'none'})`);
  const slider = page.locator('#time-slider');
  const last = Number(await slider.getAttribute('max'));
  check(last === 100, `run: the slider has ${last + 1} frames (expected the fixture's 101 cycles)`);
  const before = await page.evaluate(() => window.scaViewer.volumeWorldPosition('left_hand'));
  await slider.fill(String(last));
  const after = await page.evaluate(() => window.scaViewer.volumeWorldPosition('left_hand'));
  const moved = Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]);
  check(moved > 0.1, `run: moving the slider to the end moves left_hand by ${moved.toFixed(3)} m (> 0.1 m)`);
  // The pose at the end is arms_crossed: the same world position as `sca pose --config arms_crossed`.
  const pose = JSON.parse(execFileSync(scaBinary, ['pose', 'models/justin', '--config', 'arms_crossed', '--json']));
  const expected = pose.volumes.find((v) => v.name === 'left_hand').points_world[0];
  const error = Math.hypot(after[0] - expected[0], after[1] - expected[1], after[2] - expected[2]);
  check(error < 1e-5, `run: left_hand at the last frame is ${error.toExponential(2)} m from sca pose's (< 1e-5 m, 6-digit data)`);
  const body = await bodyData(page);
  const activeRows = await page.locator('#active-table tbody tr[data-pair]').count();
  check(Number(body.pairs) > 0 && Number(body.pairs) <= activeRows,
    `run: ${body.pairs} pair segments drawn at the last frame, ${activeRows} active pairs listed`);
  await slider.fill('60');
  check((await bodyData(page)).frame === '60', 'run: the slider sets frame 60');
  compareScreenshot('justin_run', await page.screenshot());
  await page.locator('#play').click();
  const played = await page.waitForFunction(() => Number(document.body.dataset.frame) > 60, null, { timeout: 30000 })
    .then(() => true, () => false);
  await page.locator('#play').click();
  check(played, `run: Play advances the frame (now ${(await bodyData(page)).frame})`);
  await page.close();
}

/** The page on real `sca simulate` output (not compared with a stored screenshot: the simulator
 * evolves on its own; SCA_UPDATE_SCREENSHOTS=1 stores it for the README). */
async function testSimulatedRun(context) {
  const simDir = path.join(workDir, 'simulated');
  fs.rmSync(simDir, { recursive: true, force: true });
  execFileSync(scaBinary, ['simulate', 'models/justin', '--scenario', 'throw', '--zeta', '0.7', '--out', simDir], { stdio: 'ignore' });
  const dir = scaView(['models/justin', '--config', 'arms_in_front', '--run', simDir], path.join(workDir, 'justin_throw'));
  const { page, errors } = await openPage(context, `file://${dir}/index.html`);
  check(errors.length === 0, `simulated throw: the page loads without a console error (${errors.join(' | ') || 'none'})`);
  const slider = page.locator('#time-slider');
  const frames = Number(await slider.getAttribute('max')) + 1;
  const before = await page.evaluate(() => window.scaViewer.volumeWorldPosition('left_hand'));
  await slider.fill(String(Math.round(frames * 0.45)));
  const after = await page.evaluate(() => window.scaViewer.volumeWorldPosition('left_hand'));
  const moved = Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]);
  check(frames > 100 && moved > 0.01, `simulated throw: ${frames} frames; the slider moves left_hand by ${moved.toFixed(3)} m`);
  const selected = await page.locator('#pair-select option:checked').innerText();
  check(selected.length > 0, `simulated throw: curves of "${selected}" (the summary's crucial pair)`);
  const png = await page.screenshot();
  fs.writeFileSync(path.join(workDir, 'justin_throw.png'), png);
  if (process.env.SCA_UPDATE_SCREENSHOTS === '1') fs.writeFileSync(path.join(resultsDir, 'justin_throw.png'), png);
  await page.close();
}

async function testBadData(context) {
  const base = scaView(['models/justin'], path.join(workDir, 'bad_missing'));
  fs.rmSync(path.join(base, 'data.js'));
  let { page } = await openPage(context, `file://${base}/index.html`);
  let message = await page.locator('#error').innerText();
  check(/data\.js was not found/.test(message), `missing data.js: the page says "${message.slice(0, 60)}..."`);
  await page.close();

  const broken = scaView(['models/justin'], path.join(workDir, 'bad_malformed'));
  const text = fs.readFileSync(path.join(broken, 'data.js'), 'utf8');
  fs.writeFileSync(path.join(broken, 'data.js'), text.slice(0, text.length / 2));
  ({ page } = await openPage(context, `file://${broken}/index.html`));
  message = await page.locator('#error').innerText();
  check(/malformed/.test(message), `truncated data.js: the page says "${message.slice(0, 60)}..."`);
  await page.close();

  fs.writeFileSync(path.join(broken, 'data.js'), 'window.SCA_VIEW_DATA = {"format": "sca-view/1", "volumes": []};\n');
  ({ page } = await openPage(context, `file://${broken}/index.html`));
  message = await page.locator('#error').innerText();
  check(/key "links" is missing/.test(message), `data.js without links: the page says "${message.slice(0, 60)}..."`);
  await page.close();
}

/** `sca view --serve 0` serves the page on 127.0.0.1 and stops on SIGINT. */
async function testServe(context) {
  const dir = path.join(workDir, 'served');
  fs.rmSync(dir, { recursive: true, force: true });
  const server = spawn(scaBinary, ['view', 'models/justin', '--out', dir, '--serve', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const exited = new Promise((resolve) => server.on('exit', (code, signal) => resolve({ code, signal })));
  try {
    const url = await new Promise((resolve, reject) => {
      let out = '';
      const timer = setTimeout(() => reject(new Error(`no URL printed within 60 s: ${out}`)), 60000);
      server.stdout.on('data', (chunk) => {
        out += chunk;
        const m = out.match(/http:\/\/127\.0\.0\.1:\d+\/index\.html/);
        if (m) { clearTimeout(timer); resolve(m[0]); }
      });
    });
    check(true, `--serve prints ${url}`);
    const { page, errors } = await openPage(context, url);
    const body = await bodyData(page);
    check(body.volumes === '28' && errors.length === 0, `served page draws ${body.volumes} volumes without a console error (${errors.join(" | ") || "none"})`);
    await page.close();
  } finally {
    server.kill('SIGINT');
    const timeout = new Promise((resolve) => setTimeout(() => resolve(null), 10000));
    const result = await Promise.race([exited, timeout]);
    if (result === null) server.kill('SIGKILL');
    check(result !== null && result.code === 0, `--serve stops on SIGINT with status 0 (${JSON.stringify(result)})`);
  }
}

(async () => {
  fs.mkdirSync(workDir, { recursive: true });
  process.chdir(sourceDir);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'sca-viewer-chromium-'));
  let context = null;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath, headless: true, viewport: kViewport, deviceScaleFactor: 1, args: kChromiumArgs,
    });
    await testConfiguration(context);
    await testRun(context);
    await testSimulatedRun(context);
    await testBadData(context);
    await testServe(context);
  } catch (e) {
    check(false, `unexpected error: ${e.stack || e}`);
  } finally {
    if (context) await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(failures === 0 ? 'viewer browser test: all checks passed' : `viewer browser test: ${failures} check(s) failed`);
  process.exit(failures === 0 ? 0 : 1);
})();
