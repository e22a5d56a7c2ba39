// fxsmc in the browser: the page's main thread. The worker (worker.js) owns the WebAssembly
// module; this thread keeps the state (base configuration, overrides, view, pin), generates
// the controls from the module's schema, and draws what each run returns.

import 'uplot/dist/uPlot.min.css';
import './style.css';
import { Controls } from './controls.js';
import { Plots, PLOT_SIGNALS } from './plots.js';
import { MetricsTable } from './metrics.js';
import { splitElement } from './schema.js';
import { readUrl, writeUrl } from './url.js';
import { unitMap } from './units.js';

const PRESETS = ['paper-ffsmc', 'paper-ftsmc', 'paper-ofsmc'];
const DEBOUNCE_MS = 150;

const $ = (id) => document.getElementById(id);
const body = document.body;

const state = {
  base: null, // {preset | null, toml, name}
  overrides: new Map(), // "key" or "key[i]" -> TOML value text
  view: 'all',
  pinned: null, // {traces, metrics}
  last: null, // the last good run: {traces, metrics, toml}
  resolvedToml: null, // resolve()'s toml of the current state (what "Download config" saves)
};

let schema = null;
let controls = null;
let plots = null;
let table = null;

// ---------------------------------------------------------------------------------------------
// The worker and the run queue: one run in flight, the newest request waits (an older waiting
// one is dropped), a result that a newer request has superseded is not drawn.

// Created by boot() once the base configuration is known: the first run travels in the
// worker's URL and is done while the worker starts (worker.js).
let worker = null;
let nextId = 0;
let inflight = null; // {id, t0}
let waiting = null; // the request to post when the run in flight ends
let debounce = 0;
let runsDone = 0;

function request() {
  return {
    type: 'run', id: ++nextId, toml: state.base.toml, name: state.base.name,
    overrides: [...state.overrides].map(([k, v]) => `${k}=${v}`), signals: PLOT_SIGNALS,
    // ?engine=simd: the single-run SIMD engine (the module says which engine ran: metrics.engine)
    engine: new URLSearchParams(location.search).get('engine') === 'simd' ? 'simd' : 'scalar',
  };
}

function post(req) {
  inflight = { id: req.id, t0: performance.now() };
  body.dataset.state = 'running';
  worker.postMessage(req);
}

// Runs the current state now (or as soon as the run in flight ends).
function runNow() {
  clearTimeout(debounce);
  const req = request();
  if (inflight) waiting = req;
  else post(req);
}

function scheduleRun() {
  clearTimeout(debounce);
  debounce = setTimeout(runNow, DEBOUNCE_MS);
}

const errorText = (err) => String(err && err.message ? err.message : err);

function onWorkerMessage(ev) {
  const msg = ev.data;
  if (msg.type === 'ready') {
    schema = msg.schema;
    try {
      start();
    } catch (err) {
      fatal(errorText(err));
    }
  } else if (msg.type === 'fatal') {
    fatal(msg.message);
  } else if (msg.type === 'result') {
    const t0 = inflight ? inflight.t0 : performance.now();
    inflight = null;
    if (waiting) {
      const req = waiting;
      waiting = null;
      post(req); // superseded: skip drawing this one
      return;
    }
    onResult(msg, t0).catch((err) => fatal(errorText(err)));
  }
}

// An error that stops the page. Before the module has started it replaces the loading
// indicator (the page has nothing else to show); later it joins the error list.
function fatal(message) {
  if (!schema) {
    const box = $('loading');
    box.classList.add('failed');
    box.setAttribute('role', 'alert');
    $('loading-text').textContent = `The simulator could not be loaded: ${message}`;
  } else {
    showErrors([{ message }]);
  }
  body.dataset.state = 'error';
}

// ---------------------------------------------------------------------------------------------
// Results

function showErrors(errors) {
  const box = $('errors');
  box.replaceChildren(...(errors || []).map((e) => {
    const line = document.createElement('div');
    line.className = 'error';
    line.textContent = e.message;
    if (e.key) line.dataset.key = e.key;
    return line;
  }));
  box.hidden = !(errors && errors.length);
}

async function onResult(msg, t0) {
  const received = performance.now();
  if (msg.config) {
    controls.update(msg.config, state.overrides, msg.defaulted || []);
    state.resolvedToml = msg.toml;
    // units from the configuration echo (metrics.json "run"), the tables' units otherwise
    const units = unitMap(schema.keys, msg.config);
    plots.setUnits(units);
    table.setUnits(units);
  }
  if (!msg.ok) {
    showErrors(msg.errors);
    controls.markErrors(msg.errors);
    if (!msg.config && msg.base_config && !controls.signature) {
      controls.update(msg.base_config, state.overrides, []);
      controls.markErrors(msg.errors);
    }
    $('run-status').textContent = `not run: ${msg.errors.length} problem${msg.errors.length === 1 ? '' : 's'}`;
    $('run-status').className = 'bad';
    body.dataset.state = 'error';
    return;
  }
  showErrors([]);
  controls.markErrors([]);
  state.last = { traces: msg.traces, metrics: msg.metrics, toml: msg.toml };
  plots.setRun(msg.traces, state.pinned ? state.pinned.traces : null);
  table.render(msg.metrics, state.pinned ? state.pinned.metrics : null);
  await plots.settled();
  const total = performance.now() - t0;
  $('metrics-json').textContent = JSON.stringify(msg.metrics);
  const st = msg.metrics.status;
  $('run-status').textContent = `${st} \u00b7 ${msg.n} samples \u00b7 run ${msg.elapsed_ms.toFixed(1)} ms` +
    ` \u00b7 total ${total.toFixed(0)} ms`;
  $('run-status').className = st === 'ok' ? 'good' : 'bad';
  body.dataset.runMs = String(msg.elapsed_ms);
  body.dataset.totalMs = total.toFixed(2);
  body.dataset.workerMs = msg.worker_ms.toFixed(2); // resolve + simulate + copying the traces
  body.dataset.drawMs = (performance.now() - received).toFixed(2); // controls, table, plots
  body.dataset.runSeq = String(++runsDone);
  body.dataset.state = 'done';
}

// ---------------------------------------------------------------------------------------------
// State changes

function changed({ immediate = false } = {}) {
  writeUrl(state);
  if (immediate) runNow();
  else scheduleRun();
}

// A control changed: name "key" or "key[i]"; value the TOML text, null to remove.
function onControl(name, value, opts = {}) {
  if (opts.wholeKey) {
    for (const k of [...state.overrides.keys()]) {
      if (splitElement(k).base === name) state.overrides.delete(k);
    }
    changed({ immediate: true });
    return;
  }
  if (value === null) state.overrides.delete(name);
  else state.overrides.set(name, value);
  controls.markOverrides(state.overrides);
  changed();
}

async function loadPreset(name) {
  const res = await fetch(`presets/${name}.toml`);
  if (!res.ok) throw new Error(`presets/${name}.toml: HTTP ${res.status}`);
  return { preset: name, toml: await res.text(), name: `${name}.toml` };
}

function setBase(base, overrides = []) {
  state.base = base;
  state.overrides = new Map(overrides);
  const sel = $('preset');
  const fileOpt = sel.querySelector('option[data-file]');
  if (!base.preset) {
    fileOpt.hidden = false;
    fileOpt.textContent = base.name;
    sel.value = fileOpt.value;
  } else {
    fileOpt.hidden = true;
    sel.value = base.preset;
  }
  controls.signature = null; // the applicable keys may differ: rebuild on the next result
}

function setView(view) {
  state.view = view;
  $('view-first').classList.toggle('active', view === 'first');
  $('view-all').classList.toggle('active', view === 'all');
  plots.setView(view);
  writeUrl(state);
}

// A zoom in a plot: the buttons (and the URL's view) follow when it is one of theirs.
function onZoom(win) {
  const t = state.last && state.last.traces.t;
  let view = null;
  if (!win) view = 'all';
  else if (t && Math.abs(win.min - t[0]) < 1e-9 && Math.abs(win.max - Math.min(t[t.length - 1], t[0] + 1)) < 1e-9) view = 'first';
  $('view-first').classList.toggle('active', view === 'first');
  $('view-all').classList.toggle('active', view === 'all');
  if (view) {
    state.view = view;
    writeUrl(state);
  }
}

function togglePin() {
  if (state.pinned) {
    state.pinned = null;
  } else if (state.last) {
    state.pinned = { traces: state.last.traces, metrics: state.last.metrics };
  }
  $('pin-btn').textContent = state.pinned ? 'Unpin' : 'Pin';
  $('pin-btn').classList.toggle('active', Boolean(state.pinned));
  plots.setPinned(state.pinned ? state.pinned.traces : null);
  if (state.last) table.render(state.last.metrics, state.pinned ? state.pinned.metrics : null);
}

function download() {
  const text = state.resolvedToml || (state.last && state.last.toml);
  if (!text) return;
  const link = $('download-link');
  if (link.href) URL.revokeObjectURL(link.href);
  link.href = URL.createObjectURL(new Blob([text], { type: 'application/toml' }));
  link.download = 'fxsmc-config.toml';
  link.click();
}

// ---------------------------------------------------------------------------------------------
// Start: the schema is known; build the page and run what the URL says.

function start() {
  const sel = $('preset');
  for (const p of PRESETS) {
    const o = document.createElement('option');
    o.value = p;
    o.textContent = p;
    sel.append(o);
  }
  const fileOpt = document.createElement('option');
  fileOpt.value = '(file)';
  fileOpt.dataset.file = '1';
  fileOpt.hidden = true;
  sel.append(fileOpt);

  controls = new Controls($('controls'), schema, onControl);
  plots = new Plots($('plots'), onZoom, schema.signal_units || {});
  table = new MetricsTable($('metrics'), schema.metrics);
  $('version').textContent = schema.version ? `v${schema.version}` : '';

  sel.addEventListener('change', async () => {
    if (!PRESETS.includes(sel.value)) return;
    setBase(await loadPreset(sel.value));
    changed({ immediate: true });
  });
  $('load-btn').addEventListener('click', () => $('load-file').click());
  $('load-file').addEventListener('change', async () => {
    const file = $('load-file').files[0];
    if (!file) return;
    setBase({ preset: null, toml: await file.text(), name: file.name });
    $('load-file').value = '';
    changed({ immediate: true });
  });
  $('download-btn').addEventListener('click', download);
  $('reset-btn').addEventListener('click', () => {
    state.overrides.clear();
    changed({ immediate: true });
  });
  $('view-first').addEventListener('click', () => setView('first'));
  $('view-all').addEventListener('click', () => setView('all'));
  $('pin-btn').addEventListener('click', togglePin);

  // The state boot() read from the URL; its run is already in flight (the worker's first).
  setBase(state.base, [...state.overrides]);
  setView(bootView || 'all');
  writeUrl(state);
  body.dataset.state = 'running';
}

let bootView = null; // the URL's view, applied by start()

// Reads the URL, fetches the base configuration and starts the worker with the first run.
async function boot() {
  if (typeof WebAssembly !== 'object' || typeof Worker !== 'function') {
    fatal('this browser runs no WebAssembly in a Web Worker');
    return;
  }
  const u = readUrl(location.search);
  let base;
  if (u.config !== null) base = { preset: null, toml: u.config, name: u.name || 'config.toml' };
  else base = await loadPreset(PRESETS.includes(u.preset) ? u.preset : PRESETS[0]);
  state.base = base;
  state.overrides = new Map(u.overrides);
  bootView = u.view;
  const first = request();
  inflight = { id: first.id, t0: performance.now() };
  worker = new Worker(`worker.js#${encodeURIComponent(JSON.stringify(first))}`);
  worker.onmessage = onWorkerMessage;
  worker.onerror = (ev) => fatal(`worker: ${ev.message || 'failed to start'}`);
}

body.dataset.state = 'loading';
boot().catch((err) => fatal(errorText(err)));
