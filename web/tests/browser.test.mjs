// Browser test of the fxsmc page (web/dist) against the native CLI.
//   node web/tests/browser.test.mjs --dist web/dist --cli build/bin/fxsmc --out out/web
// Serves dist/ on 127.0.0.1, drives /usr/bin/chromium (headless, puppeteer-core) and checks:
//   a. the three paper presets: the page's metrics = `fxsmc simulate`'s (rel 1e-9)
//   b. a gain slider changes the metrics
//   c. an invalid value shows the CLI's rule message and marks its control
//   d. "Download config": fxsmc validate accepts it, fxsmc simulate on it gives the page's metrics
//   e. the URL after a change reproduces the view
//   f. timing (median data-total-ms over slider moves) and the bytes of the first load
//   g. pin / unpin (grey overlay and a second metrics column)
//   i. "Load config": a file becomes the base (config= in the URL, which reproduces it)
//   j. an error on an array element marks that element's control
//   h. lint: no schema key name or leaf name as a quoted string in web/src/*.js
//   k. loading state then metrics, labelled axes with readable ticks, gains tuned first first,
//      bounds in s, the error state, plain headless Chromium with --virtual-time-budget
// Writes <out>/web-test.json and <out>/web-screenshot.png; exit code = the number of failures.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawn, spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import puppeteer from 'puppeteer-core';
import { serve } from '../serve.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const web = path.dirname(here);
const root = path.dirname(web);

// ------------------------------------------------------------------------------------------
// arguments

function arg(name, dflt) {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : dflt;
}
const dist = path.resolve(arg('dist', path.join(web, 'dist')));
const cli = path.resolve(arg('cli', path.join(root, 'build/bin/fxsmc')));
const out = path.resolve(arg('out', path.join(root, 'out/web')));
const chromium = arg('chromium', '/usr/bin/chromium');
const REL_TOL = 1e-9;
const ABS_TOL = 1e-12;
const METHODS = ['ffsmc', 'ftsmc', 'ofsmc'];
fs.mkdirSync(out, { recursive: true });
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'fxsmc-web-'));

for (const [what, p] of [['--dist', path.join(dist, 'index.html')], ['--cli', cli],
  ['--chromium', chromium]]) {
  if (!fs.existsSync(p)) {
    console.error(`browser.test: ${what}: ${p} not found`);
    process.exit(1);
  }
}

// ------------------------------------------------------------------------------------------
// static server: counts the bytes it sends (gzip when the browser accepts it, as a web server)

const traffic = { bytes: 0, raw: 0, requests: 0, files: [] };
// The project's static server (web/serve.mjs, what `make web-serve` runs), on a free port.
const server = await serve(dist, {
  port: 0,
  onSend: ({ path: p, bytes, raw }) => {
    traffic.bytes += bytes;
    traffic.raw += raw;
    traffic.requests += 1;
    traffic.files.push({ path: p, bytes, raw });
  },
});
const base = `http://127.0.0.1:${server.address().port}`;

// ------------------------------------------------------------------------------------------
// helpers

const results = { checks: {}, dist, cli, chromium, base };
let failures = 0;

function report(name, ok, detail, data = {}) {
  results.checks[name] = { ok, detail, ...data };
  if (!ok) failures += 1;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}: ${detail}`);
}

// Compares every leaf of `ref` (the CLI's metrics.json without "run") with `got`.
function compareMetrics(ref, got) {
  const problems = [];
  let worst = { path: '', rel: 0, abs: 0 };
  let leaves = 0;
  const walk = (r, g, p) => {
    if (r === null || typeof r !== 'object') {
      leaves += 1;
      if (typeof r === 'number') {
        if (typeof g !== 'number') {
          problems.push(`${p}: CLI ${r}, page ${JSON.stringify(g)}`);
          return;
        }
        const abs = Math.abs(r - g);
        const scale = Math.max(Math.abs(r), Math.abs(g));
        const rel = scale > 0 ? abs / scale : 0;
        if (abs > ABS_TOL && rel > REL_TOL) problems.push(`${p}: CLI ${r}, page ${g} (rel ${rel.toExponential(2)})`);
        if (abs > ABS_TOL && rel > worst.rel) worst = { path: p, rel, abs };
      } else if (r !== g) {
        problems.push(`${p}: CLI ${JSON.stringify(r)}, page ${JSON.stringify(g)}`);
      }
      return;
    }
    if (g === null || typeof g !== 'object') {
      problems.push(`${p}: missing on the page`);
      return;
    }
    for (const k of Object.keys(r)) {
      if (p === '' && k === 'run') continue;
      walk(r[k], g[k], p ? `${p}/${k}` : k);
    }
  };
  walk(ref, got, '');
  return { ok: problems.length === 0, problems, worst, leaves };
}

function cliSimulate(config, sets = []) {
  const dir = fs.mkdtempSync(path.join(tmp, 'run-'));
  const r = spawnSync(cli, ['simulate', config, '--out', dir, '--force',
    ...sets.flatMap((s) => ['--set', s])], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`fxsmc simulate ${config}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(fs.readFileSync(path.join(dir, 'metrics.json'), 'utf8'));
}

const state = (page) => page.evaluate(() => document.body.dataset.state);
const seqOf = (page) => page.evaluate(() => Number(document.body.dataset.runSeq || 0));
const pageMetrics = async (page) => JSON.parse(await page.$eval('#metrics-json', (e) => e.textContent));

async function waitDone(page, afterSeq = 0, timeout = 60000) {
  await page.waitForFunction((s) => {
    const b = document.body.dataset;
    return (b.state === 'done' && Number(b.runSeq || 0) > s) || b.state === 'error';
  }, { timeout, polling: 50 }, afterSeq);
  return state(page);
}

async function openPage(browser, query) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const logs = [];
  page.on('console', (m) => logs.push(`${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
  page.logs = logs;
  await page.goto(`${base}/index.html${query}`, { waitUntil: 'load' });
  return page;
}

// Moves the range input `sel` by `delta` positions (clamped) and fires its input event.
async function moveSlider(page, sel, delta) {
  return page.$eval(sel, (el, d) => {
    const min = Number(el.min);
    const max = Number(el.max);
    let v = Number(el.value) + d;
    if (v > max || v < min) v = Number(el.value) - d;
    el.value = String(Math.min(max, Math.max(min, v)));
    el.dispatchEvent(new Event('input', { bubbles: true }));
    return el.value;
  }, delta);
}

// The first element slider of the first float_array key of the gains group.
const GAIN_SLIDER = '#controls details[data-section="gains"] .row.type-float_array input[type="range"]';

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const n = s.length;
  return n ? (n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2) : NaN;
};

// ------------------------------------------------------------------------------------------

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--headless=new', '--disable-dev-shm-usage'],
});
results.browser = await browser.version();

try {
  // f (part): bytes of the first load, in a fresh context (no cache)
  {
    const ctx = await browser.createBrowserContext();
    const page = await ctx.newPage();
    await page.setViewport({ width: 1400, height: 1000 });
    traffic.bytes = traffic.raw = traffic.requests = 0;
    traffic.files = [];
    const t0 = Date.now();
    await page.goto(`${base}/index.html?preset=paper-ffsmc`, { waitUntil: 'load' });
    const st = await waitDone(page);
    results.first_load = {
      bytes: traffic.bytes, raw_bytes: traffic.raw, requests: traffic.requests,
      files: traffic.files, ms_to_done: Date.now() - t0, state: st,
    };
    await ctx.close();
  }

  // a. presets against the CLI
  const presetPages = {};
  for (const m of METHODS) {
    const name = `preset paper-${m}`;
    try {
      const page = await openPage(browser, `?preset=paper-${m}`);
      const st = await waitDone(page);
      if (st !== 'done') {
        const errs = await page.$eval('#errors', (e) => e.textContent);
        report(name, false, `page state ${st}: ${errs} ${page.logs.join(' | ')}`);
        continue;
      }
      const got = await pageMetrics(page);
      const ref = cliSimulate(path.join(root, 'configs/paper', `${m}.toml`));
      const cmp = compareMetrics(ref, got);
      const runMs = await page.evaluate(() => Number(document.body.dataset.runMs));
      const totalMs = await page.evaluate(() => Number(document.body.dataset.totalMs));
      report(name, cmp.ok, cmp.ok
        ? `${cmp.leaves} leaves match, largest rel. difference ${cmp.worst.rel.toExponential(2)}` +
          `${cmp.worst.path ? ` (${cmp.worst.path})` : ''}; run ${runMs.toFixed(1)} ms, total ${totalMs.toFixed(1)} ms`
        : cmp.problems.slice(0, 8).join('; '), { worst: cmp.worst, leaves: cmp.leaves, run_ms: runMs, total_ms: totalMs });
      presetPages[m] = page;
    } catch (err) {
      report(name, false, String(err && err.stack ? err.stack : err));
    }
  }

  // b. a gain slider changes the metrics (and the URL)
  let changedPage = null;
  try {
    const page = presetPages.ffsmc || await openPage(browser, '?preset=paper-ffsmc');
    await page.bringToFront();
    if (await state(page) !== 'done') await waitDone(page);
    const before = await pageMetrics(page);
    const sliderId = await page.$eval(GAIN_SLIDER, (e) => e.id);
    const seq = await seqOf(page);
    await moveSlider(page, GAIN_SLIDER, 60);
    const st = await waitDone(page, seq);
    const after = await pageMetrics(page);
    const fieldId = sliderId.replace(/-range$/, '');
    const fieldValue = await page.$eval(`#${fieldId}`, (e) => e.value);
    const url = page.url();
    const changedKeys = Object.keys(before).filter((k) => typeof before[k] === 'number' && before[k] !== after[k]);
    const ok = st === 'done' && changedKeys.length > 0 && /[?&]set=/.test(url);
    report('slider changes metrics', ok, `#${sliderId} -> ${fieldValue}: ${changedKeys.length} metrics changed ` +
      `(IAE_e1 ${before.IAE_e1} -> ${after.IAE_e1}); URL ${decodeURIComponent(url.slice(url.indexOf('?')))}`,
    { slider: sliderId, value: fieldValue, url });
    changedPage = page;
  } catch (err) {
    report('slider changes metrics', false, String(err && err.stack ? err.stack : err));
  }

  // d. Download config: validate + simulate with the CLI = the page's metrics
  try {
    const page = changedPage;
    if (!page) throw new Error('no page from check b');
    const dlDir = fs.mkdtempSync(path.join(tmp, 'dl-'));
    const cdp = await page.createCDPSession();
    await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: dlDir });
    await page.click('#download-btn');
    const blobText = await page.evaluate(async () => {
      const a = document.getElementById('download-link');
      return { name: a.download, text: await (await fetch(a.href)).text() };
    });
    const dlFile = path.join(dlDir, 'fxsmc-config.toml');
    for (let i = 0; i < 50 && !fs.existsSync(dlFile); i++) await new Promise((r) => setTimeout(r, 100));
    const downloaded = fs.existsSync(dlFile) ? fs.readFileSync(dlFile, 'utf8') : null;
    const text = downloaded ?? blobText.text;
    const saved = path.join(out, 'web-downloaded-config.toml');
    fs.writeFileSync(saved, text);
    const v = spawnSync(cli, ['validate', saved], { encoding: 'utf8' });
    const ref = cliSimulate(saved);
    const cmp = compareMetrics(ref, await pageMetrics(page));
    const ok = v.status === 0 && cmp.ok && blobText.name === 'fxsmc-config.toml' &&
      (downloaded === null || downloaded === blobText.text);
    report('download config', ok, `${downloaded !== null ? 'downloaded' : 'blob read'} ${blobText.name} ` +
      `(${text.length} chars), fxsmc validate exit ${v.status}${v.status ? `: ${v.stderr.trim()}` : ''}; ` +
      `simulate: ${cmp.ok ? `${cmp.leaves} leaves match, largest rel. ${cmp.worst.rel.toExponential(2)}` : cmp.problems.slice(0, 5).join('; ')}`,
    { file: saved, validate_exit: v.status, worst: cmp.worst, via: downloaded !== null ? 'download' : 'blob' });
  } catch (err) {
    report('download config', false, String(err && err.stack ? err.stack : err));
  }

  // e. the URL reproduces the view
  try {
    const page = changedPage;
    if (!page) throw new Error('no page from check b');
    await page.click('#view-first');
    await new Promise((r) => setTimeout(r, 50));
    const url = page.url();
    const want = await pageMetrics(page);
    const wantValue = await page.$eval(GAIN_SLIDER.replace(/ input\[type="range"\]$/, ' input.num'), (e) => e.value);
    const wantScale = await page.evaluate(() => document.querySelector('#view-first').classList.contains('active'));
    const p2 = await browser.newPage();
    await p2.setViewport({ width: 1400, height: 1000 });
    await p2.goto(url, { waitUntil: 'load' });
    const st = await waitDone(p2);
    const got = await pageMetrics(p2);
    const gotValue = await p2.$eval(GAIN_SLIDER.replace(/ input\[type="range"\]$/, ' input.num'), (e) => e.value);
    const gotScale = await p2.evaluate(() => document.querySelector('#view-first').classList.contains('active'));
    const same = JSON.stringify(want) === JSON.stringify(got);
    const ok = st === 'done' && same && wantValue === gotValue && wantScale === gotScale && /view=first/.test(url);
    report('URL reproduces the view', ok, `${decodeURIComponent(url.slice(url.indexOf('?')))}: metrics ` +
      `${same ? 'identical' : 'differ'}, field ${gotValue} (${wantValue}), view first ${gotScale}`, { url });
    await p2.close();
  } catch (err) {
    report('URL reproduces the view', false, String(err && err.stack ? err.stack : err));
  }

  // c. invalid value: the rule's message, the CLI's text, the control marked, last plot kept
  try {
    const page = await openPage(browser, '?preset=paper-ffsmc');
    await waitDone(page);
    const good = await page.$eval('#metrics-json', (e) => e.textContent);
    const field = '#key-gains_beta1';
    await page.click(field, { clickCount: 3 });
    await page.keyboard.press('Backspace');
    await page.type(field, '2');
    await page.waitForFunction(() => document.body.dataset.state === 'error', { timeout: 30000, polling: 50 });
    const messages = await page.$$eval('#errors .error', (es) => es.map((e) => e.textContent));
    const marked = await page.evaluate(() => {
      const row = document.querySelector('.row[data-key="gains.beta1"]');
      return Boolean(row && row.classList.contains('invalid'));
    });
    const kept = (await page.$eval('#metrics-json', (e) => e.textContent)) === good;
    const cfg = path.join(root, 'configs/paper/ffsmc.toml');
    const v = spawnSync(cli, ['validate', cfg, '--set', 'gains.beta1=2'], { encoding: 'utf8' });
    const rule = 'must satisfy 0 < beta1 < 1';
    const pageMsg = messages.find((m) => m.includes(rule)) || '';
    const cliLine = v.stderr.split('\n').find((l) => l.includes(rule)) || '';
    // the same text after the file name each starts with
    const pageTail = pageMsg.slice(pageMsg.indexOf(': ') + 2);
    const cliTail = cliLine.slice(cliLine.indexOf(`${cfg}: `) >= 0 ? cliLine.indexOf(`${cfg}: `) + cfg.length + 2 : 0);
    const ok = pageMsg !== '' && v.status !== 0 && pageTail === cliTail && marked && kept;
    report('invalid value shows the rule', ok, `page: "${pageMsg}"; CLI (exit ${v.status}): "${cliLine.trim()}"; ` +
      `same text: ${pageTail === cliTail}; control marked: ${marked}; last plot kept: ${kept}`,
    { page: messages, cli: v.stderr.trim() });
    // back to valid
    await page.click(field, { clickCount: 3 });
    await page.type(field, '0.5');
    await page.waitForFunction(() => document.body.dataset.state === 'done', { timeout: 30000, polling: 50 });
    await page.close();
  } catch (err) {
    report('invalid value shows the rule', false, String(err && err.stack ? err.stack : err));
  }

  // f. timing over slider moves; g. pin; screenshot
  try {
    const page = await openPage(browser, '?preset=paper-ffsmc');
    await waitDone(page);
    // pin the paper run, then move the slider five times
    await page.click('#pin-btn');
    const totals = [];
    const runs = [];
    const workers = [];
    const draws = [];
    for (let i = 0; i < 5; i++) {
      const seq = await seqOf(page);
      await moveSlider(page, GAIN_SLIDER, 25 * (i + 1));
      const st = await waitDone(page, seq);
      if (st !== 'done') throw new Error(`slider move ${i}: state ${st}`);
      const ds = await page.evaluate(() => ({ ...document.body.dataset }));
      totals.push(Number(ds.totalMs));
      runs.push(Number(ds.runMs));
      workers.push(Number(ds.workerMs));
      draws.push(Number(ds.drawMs));
    }
    const med = median(totals);
    const bytes = results.first_load ? results.first_load.bytes : NaN;
    results.timing = {
      total_ms: totals, run_ms: runs, worker_ms: workers, draw_ms: draws, median_total_ms: med,
      median_run_ms: median(runs), median_worker_ms: median(workers), median_draw_ms: median(draws),
    };
    // The goals are measured and reported (docs/web.md), not asserted: a timing depends on the
    // machine's load, and the brief measures speed with benchmarks, not with timed tests.
    const verdict = (v, goal) => (v <= goal ? 'goal met' : `goal missed by ${((v / goal - 1) * 100).toFixed(0)} %`);
    results.goals = {
      run_and_redraw_ms: { median: med, goal: 100, met: med <= 100 },
      first_load_bytes: { value: bytes, goal: 1e6, met: bytes <= 1e6 },
    };
    report('timing', Number.isFinite(med) && Number.isFinite(bytes), `median data-total-ms ${med.toFixed(1)} ms over ${totals.length} ` +
      `slider moves (simulate ${median(runs).toFixed(1)} ms, worker ${median(workers).toFixed(1)} ms, ` +
      `draw ${median(draws).toFixed(1)} ms; goal <= 100 ms: ${verdict(med, 100)}); first load ${(bytes / 1e6).toFixed(3)} MB ` +
      `transferred (gzip; ${(results.first_load.raw_bytes / 1e6).toFixed(3)} MB uncompressed) in ` +
      `${results.first_load.requests} requests (goal <= 1 MB: ${verdict(bytes, 1e6)})`, { median_total_ms: med, first_load_bytes: bytes });

    // g. pin: the second column and the grey series
    const pin = await page.evaluate(() => ({
      button: document.getElementById('pin-btn').textContent,
      pinCells: document.querySelectorAll('#metrics td.pin').length,
      pinnedLegend: [...document.querySelectorAll('.u-legend .u-series')]
        .filter((s) => /pinned/.test(s.textContent) && !s.classList.contains('u-off')).length,
    }));
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: path.join(out, 'web-screenshot.png') });
    await page.click('#pin-btn');
    const unpinned = await page.evaluate(() => document.querySelectorAll('#metrics td.pin').length);
    report('pin / unpin', pin.button === 'Unpin' && pin.pinCells > 0 && pin.pinnedLegend > 0 && unpinned === 0,
      `pinned: ${pin.pinCells} metric cells, ${pin.pinnedLegend} grey series; after Unpin ${unpinned} cells`);
    await page.close();
  } catch (err) {
    report('timing', false, String(err && err.stack ? err.stack : err));
  }

  // i. Load config
  try {
    const page = await openPage(browser, '?preset=paper-ffsmc');
    await waitDone(page);
    const file = path.join(root, 'configs/paper/ftsmc.toml');
    const seq = await seqOf(page);
    const input = await page.$('#load-file');
    await input.uploadFile(file);
    const st = await waitDone(page, seq);
    const url = page.url();
    const got = await pageMetrics(page);
    const cmp = compareMetrics(cliSimulate(file), got);
    const sel = await page.$eval('#preset', (e) => e.options[e.selectedIndex].textContent);
    const p2 = await browser.newPage();
    await p2.goto(url, { waitUntil: 'load' });
    const st2 = await waitDone(p2);
    const same = st2 === 'done' && JSON.stringify(await pageMetrics(p2)) === JSON.stringify(got);
    await p2.close();
    await page.close();
    const ok = st === 'done' && cmp.ok && /[?&]config=/.test(url) && /[?&]name=ftsmc\.toml/.test(url) && same;
    report('load config', ok, `ftsmc.toml loaded (shown as "${sel}"): ${cmp.ok ? 'metrics = CLI' : cmp.problems.slice(0, 3).join('; ')}; ` +
      `URL config= (${url.length} chars) reproduces it: ${same}`);
  } catch (err) {
    report('load config', false, String(err && err.stack ? err.stack : err));
  }

  // j. error on an array element
  try {
    const page = await openPage(browser, '?preset=paper-ffsmc&set=gains.p%5B0%5D%3D102');
    const st = await waitDone(page);
    const r = await page.evaluate(() => ({
      errors: [...document.querySelectorAll('#errors .error')].map((e) => e.textContent),
      element: Boolean(document.querySelector('.input[data-key="gains.p[0]"].invalid')),
      others: document.querySelectorAll('.input.invalid').length,
      field: (document.getElementById('key-gains_p_0') || {}).value,
    }));
    await page.close();
    report('array element error marked', st === 'error' && r.element && r.others === 1 && r.field === '102',
      `state ${st}; "${r.errors.join(' | ')}"; element [0] marked: ${r.element} (${r.others} marked), field shows ${r.field}`);
  } catch (err) {
    report('array element error marked', false, String(err && err.stack ? err.stack : err));
  }

  // k. the page reads well (issue 30 item 6): the loading state, then the metrics; labelled
  // axes whose ticks read for any signal size; the gains people tune first; bounds in s; the
  // error state when the module cannot start; plain headless Chromium with a virtual time
  // budget gets the finished page (docs/web.md's screenshot recipe)
  try {
    const { tickLabels } = await import('../src/ticks.js');
    const { unitMap, mapUnit } = await import('../src/units.js');
    const tickCases = [
      [[-2e-7, -1e-7, 0, 1e-7, 2e-7], 1e-7, ['-200n', '-100n', '0', '100n', '200n']],
      [[0, 0.5, 1, 1.5], 0.5, ['0', '0.5', '1', '1.5']],
      [[-0.004, -0.002, 0, 0.002], 0.002, ['-4m', '-2m', '0', '2m']],
      [[0, 20000, 40000], 20000, ['0', '20k', '40k']],
      [[1000.0001, 1000.0002], 1e-4, ['1000.0001', '1000.0002']],
      [[-1.5e-5, 0, 1.5e-5], 1.5e-5, ['-15\u00b5', '0', '15\u00b5']],
    ];
    const tickBad = tickCases.filter(([sp, inc, want]) => tickLabels(sp, inc).join('|') !== want.join('|'))
      .map(([sp, inc]) => `${sp} -> ${tickLabels(sp, inc).join(' ')}`);
    const keys = [{ name: 'plant.position_unit', type: 'string', default: '"rad"' },
      { name: 'plant.input_unit', type: 'string', default: '"N m"' }];
    const umap = unitMap(keys, { plant: { position_unit: 'm', input_unit: 'V' } });
    const unitBad = [['rad/s^2', 'm/s^2'], ['N m/s', 'V/s'], ['rad s', 'm s'], ['s', 's']]
      .filter(([a, b]) => mapUnit(a, umap) !== b).map(([a]) => `${a} -> ${mapUnit(a, umap)}`);
    const fallback = mapUnit('N m', unitMap([], { plant: {} }));
    report('tick labels and units (ticks.js, units.js)', !tickBad.length && !unitBad.length && fallback === 'N m',
      `${tickCases.length} tick cases${tickBad.length ? `; wrong: ${tickBad.join('; ')}` : ' as expected'}; ` +
      `units with a plant-level key: ${unitBad.length ? unitBad.join('; ') : 'rad -> m, N m -> V'}; without: ${fallback}`);

    // the states the page went through, recorded from the first byte
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 1000 });
    await page.evaluateOnNewDocument(() => {
      window.fxsmcStates = [];
      const rec = () => {
        const b = document.body;
        if (!b) return;
        const l = document.getElementById('loading');
        const last = window.fxsmcStates[window.fxsmcStates.length - 1];
        if (last && last.state === b.dataset.state) return;
        window.fxsmcStates.push({
          state: b.dataset.state,
          loadingVisible: Boolean(l && getComputedStyle(l).display !== 'none'),
          loadingText: l ? l.textContent.trim() : '',
          metricCells: document.querySelectorAll('#metrics td.val').length,
        });
      };
      new MutationObserver(rec).observe(document, { attributes: true, subtree: true, attributeFilter: ['data-state'] });
      document.addEventListener('DOMContentLoaded', rec);
    });
    await page.goto(`${base}/index.html?preset=paper-ffsmc`, { waitUntil: 'load' });
    const st = await waitDone(page);
    const seen = await page.evaluate(() => window.fxsmcStates);
    const first = seen[0] || {};
    const done = seen.find((x) => x.state === 'done');
    const loadingNow = await page.$eval('#loading', (e) => getComputedStyle(e).display);
    report('loading state, then the metrics', st === 'done' && first.state === 'loading' && first.loadingVisible &&
      /Loading/.test(first.loadingText) && done && done.metricCells > 0 && loadingNow === 'none',
    `states ${seen.map((x) => x.state).join(' -> ')}; while loading the indicator ${first.loadingVisible ? 'shows' : 'is hidden'} ` +
      `("${first.loadingText}"); done with ${done ? done.metricCells : 0} metric cells; indicator then ${loadingNow}`,
    { states: seen });

    // axes: every plot labelled (t [s] and the signals' units), ticks that differ from each other
    const axes = await page.$$eval('#plots .plot', (bs) => bs.map((b) => ({
      x: b.dataset.xlabel, y: b.dataset.ylabel, ticks: (b.dataset.yticks || '').split(' ').filter(Boolean),
    })));
    const axesOk = axes.length === 5 && axes.every((a) => a.x === 't [s]' && a.y && new Set(a.ticks).size >= 2);
    // a small signal: zoom the e1 plot into the last 10 % of the run, where e1 is tiny
    const over = await page.$$('#plots .plot .u-over');
    const bb = await over[1].boundingBox();
    const seq = await seqOf(page);
    await page.mouse.move(bb.x + bb.width * 0.9, bb.y + bb.height / 2);
    await page.mouse.down();
    await page.mouse.move(bb.x + bb.width * 0.995, bb.y + bb.height / 2, { steps: 5 });
    await page.mouse.up();
    await new Promise((r) => setTimeout(r, 300));
    const small = await page.$$eval('#plots .plot', (bs) => (bs[1].dataset.yticks || '').split(' ').filter(Boolean));
    const smallOk = new Set(small).size >= 2 && small.some((x) => x !== '0');
    report('labelled axes, ticks for any size', axesOk && smallOk,
      `${axes.map((a) => `[${a.y}] ${a.ticks.join(' ')}`).join('; ')}; e1 zoomed into the last 10 %: ${small.join(' ')}`,
      { axes, small_signal_ticks: small, seq });
    await page.mouse.click(bb.x + bb.width / 2, bb.y + bb.height / 2, { count: 2 });

    // the gains people tune first come first: the odd-integer exponents (slider step 2) last
    const order = await page.$$eval('#controls details[data-section="gains"] .row', (rows) => rows.map((r) => ({
      key: r.dataset.key, odd: Boolean(r.querySelector('input[type="range"][step="2"]')),
    })));
    const firstOdd = order.findIndex((r) => r.odd);
    const orderOk = firstOdd > 0 && order.slice(firstOdd).every((r) => r.odd);
    const boundUnits = await page.$$eval('#metrics tr[title^="metrics.json: bounds/"] th', (ths) => ths.map((t) => t.textContent));
    const boundsOk = boundUnits.some((t) => /^T1 \[s\]$/.test(t)) && boundUnits.some((t) => /^T \[s\]$/.test(t));
    report('gains tuned first come first; bounds in s', orderOk && boundsOk,
      `gains: ${order.map((r) => r.key).join(', ')}; bounds: ${boundUnits.join(', ')}`);
    await page.screenshot({ path: path.join(out, 'web-screenshot-axes.png') });
    await page.close();

    // the error state: a module that cannot be compiled
    const broken = fs.mkdtempSync(path.join(tmp, 'broken-'));
    fs.cpSync(dist, broken, { recursive: true });
    fs.writeFileSync(path.join(broken, 'fxsmc.wasm'), 'not a WebAssembly module');
    const bad = await serve(broken, { port: 0 });
    try {
      const ep = await browser.newPage();
      await ep.setViewport({ width: 1400, height: 600 });
      await ep.goto(`http://127.0.0.1:${bad.address().port}/index.html?preset=paper-ffsmc`, { waitUntil: 'load' });
      const est = await waitDone(ep, 0, 30000);
      const box = await ep.$eval('#loading', (e) => ({
        shown: getComputedStyle(e).display !== 'none', failed: e.classList.contains('failed'),
        role: e.getAttribute('role'), text: e.textContent.trim(),
      }));
      await ep.screenshot({ path: path.join(out, 'web-error.png') });
      report('error state when the module cannot start', est === 'error' && box.shown && box.failed &&
        box.role === 'alert' && /could not be loaded/.test(box.text), `state ${est}: "${box.text}"`);
      await ep.close();
    } finally {
      bad.close();
    }

    // docs/web.md's recipe: plain headless Chromium, a virtual time budget, no puppeteer
    // (asynchronously: this process serves the page, a blocking spawn would starve the server)
    const headless = (extra) => new Promise((resolve) => {
      const p = spawn(chromium, ['--headless', '--no-sandbox', '--disable-gpu', '--hide-scrollbars',
        `--user-data-dir=${fs.mkdtempSync(path.join(tmp, 'chromium-'))}`,
        '--window-size=1400,1000', '--virtual-time-budget=8000', extra,
        `${base}/index.html?preset=paper-ffsmc`]);
      let text = '';
      p.stdout.on('data', (d) => { text += d; });
      p.stderr.on('data', () => {});
      const timer = setTimeout(() => p.kill('SIGKILL'), 120000);
      p.on('close', (code) => {
        clearTimeout(timer);
        resolve({ code, stdout: text });
      });
    });
    const vt = await headless('--dump-dom');
    const vtState = (/<body[^>]*data-state="([^"]*)"/.exec(vt.stdout || '') || [])[1];
    const vtShot = path.join(out, 'web-virtual-time.png');
    await headless(`--screenshot=${vtShot}`);
    report('headless --virtual-time-budget gets the finished page', vtState === 'done' && fs.existsSync(vtShot),
      `--dump-dom: data-state="${vtState}"; --screenshot: ${fs.existsSync(vtShot) ? vtShot : 'none'}`);
  } catch (err) {
    report('page reads well', false, String(err && err.stack ? err.stack : err));
  }

  // h. lint: every schema key name and leaf name, as a quoted string, in web/src/*.js
  try {
    const page = await openPage(browser, '?preset=paper-ffsmc');
    const schema = JSON.parse(await page.evaluate((origin) => new Promise((resolve, reject) => {
      const src = `importScripts('${origin}/fxsmc.js');` +
        `createFxsmc({locateFile: (f) => '${origin}/' + f}).then((m) => postMessage(m.schema()));`;
      const w = new Worker(URL.createObjectURL(new Blob([src], { type: 'text/javascript' })));
      w.onmessage = (e) => resolve(e.data);
      w.onerror = (e) => reject(new Error(e.message));
    }), base));
    await page.close();
    const allowed = new Set(['t', 'x1', 'xhat1', 'x1d', 'e1', 'xtilde1', 'u', 'd', 'dhat', 's1', 's2']);
    const names = new Set();
    for (const k of schema.keys) {
      names.add(k.name);
      names.add(k.name.split('.').pop());
    }
    const hits = [];
    const srcDir = path.join(web, 'src');
    for (const f of fs.readdirSync(srcDir).filter((x) => x.endsWith('.js'))) {
      const text = fs.readFileSync(path.join(srcDir, f), 'utf8');
      for (const n of names) {
        if (allowed.has(n)) continue;
        const esc = n.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
        const re = new RegExp(`(['"\`])${esc}\\1`, 'g');
        for (const m of text.matchAll(re)) {
          const line = text.slice(0, m.index).split('\n').length;
          hits.push(`${f}:${line}: ${m[0]}`);
        }
      }
    }
    report('lint: no key names in web/src', hits.length === 0, hits.length
      ? hits.join('; ') : `${names.size} key and leaf names, none quoted in web/src/*.js`);
  } catch (err) {
    report('lint: no key names in web/src', false, String(err && err.stack ? err.stack : err));
  }

  for (const p of Object.values(presetPages)) if (!p.isClosed()) await p.close();
} finally {
  await browser.close();
  server.close();
  results.failures = failures;
  fs.writeFileSync(path.join(out, 'web-test.json'), `${JSON.stringify(results, null, 2)}\n`);
  fs.rmSync(tmp, { recursive: true, force: true });
}

console.log(`${failures === 0 ? 'PASS' : 'FAIL'}: ${Object.keys(results.checks).length - failures}/` +
  `${Object.keys(results.checks).length} checks; results in ${path.join(out, 'web-test.json')}`);
process.exit(failures);
