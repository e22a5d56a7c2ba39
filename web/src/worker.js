// The Web Worker that owns the WebAssembly module (classic worker: the emscripten glue is a
// classic script). Protocol:
//   main -> worker  {type: "run", id, toml, name, overrides: ["key=value", ...], signals: [...],
//                    engine: "scalar" | "simd"}
//   worker -> main  {type: "ready", schema, sync} | {type: "fatal", message}
//                   {type: "result", id, ok, errors?, config?, toml?, defaulted?, metrics?, run?,
//                    n?, elapsed_ms?, resolve_ms?, traces?: {signal: Float64Array}}
// The traces travel as transferables (no copy on the way back).
//
// Start-up is synchronous where the browser allows it: the module's bytes by a synchronous
// request, compiled and instantiated with new WebAssembly.Module / Instance, and the first run
// (the request main.js puts in this worker's URL after '#', JSON) done in the worker's top-level
// script. The page is then drawn before anything waits on a timer, so a headless browser with a
// virtual time budget (chromium --headless --virtual-time-budget=8000 --screenshot, which
// holds virtual time only while a worker's top-level script runs and network fetches are
// pending) sees the finished page. Where a synchronous start fails, the asynchronous path
// (WebAssembly.instantiateStreaming by emscripten's glue) is taken.

/* global importScripts, createFxsmc */

let mod = null;

function fatal(err) {
  self.postMessage({ type: 'fatal', message: `could not start the WebAssembly module: ${err}` });
}

function announce() {
  self.postMessage({ type: 'ready', schema: JSON.parse(mod.schema()), sync: syncStart });
}

// The module's bytes by a synchronous request (allowed in a worker), or null.
function wasmBytesSync() {
  try {
    const x = new XMLHttpRequest();
    x.open('GET', 'fxsmc.wasm', false);
    x.responseType = 'arraybuffer';
    x.send();
    return x.status === 200 || (x.status === 0 && x.response) ? x.response : null;
  } catch {
    return null;
  }
}

let syncStart = false;
let ready = null;
try {
  importScripts('fxsmc.js');
  const bytes = wasmBytesSync();
  const opts = {};
  let syncError = null;
  if (bytes) {
    opts.instantiateWasm = (imports, receive) => {
      try {
        const module = new WebAssembly.Module(bytes);
        const instance = new WebAssembly.Instance(module, imports);
        receive(instance, module);
        return instance.exports;
      } catch (err) {
        syncError = err;
        throw err;
      }
    };
    opts.onRuntimeInitialized = () => {
      mod = opts; // emscripten 3.1 (MODULARIZE): the argument is the module object
      syncStart = typeof opts.schema === 'function';
      if (!syncStart) mod = null;
    };
  }
  const asyncStart = (p) => p
    .then((m) => {
      if (!mod) {
        mod = m;
        announce();
      }
    })
    .catch((err) => fatal(err));
  const p = createFxsmc(opts);
  // a synchronous start that failed leaves that module object waiting: start a fresh one
  // asynchronously (it reports the failure itself when the bytes are bad)
  ready = asyncStart(syncError ? createFxsmc({}) : p);
  if (syncStart) announce();
} catch (err) {
  fatal(err);
  ready = Promise.resolve();
}

// Copies the columns the page draws out of wasm memory (only those the module knows).
function copyTraces(signals, known) {
  const traces = {};
  for (const s of signals) {
    if (!known.has(s)) continue;
    try {
      const view = mod.trace(s);
      if (view && view.length) traces[s] = view.slice();
    } catch {
      // a column this configuration does not have (multi-joint plants): not drawn
    }
  }
  return traces;
}

let knownSignals = null;

function run(msg) {
  const start = performance.now();
  const overrides = JSON.stringify(msg.overrides || []);
  const t0 = performance.now();
  const resolved = JSON.parse(mod.resolve(msg.toml, msg.name, overrides));
  const resolveMs = performance.now() - t0;
  if (!resolved.ok) {
    const out = { type: 'result', id: msg.id, ok: false, stage: 'resolve', errors: resolved.errors };
    if (msg.overrides && msg.overrides.length) {
      // the base alone, so that the page can show its controls (and the overrides to fix)
      const base = JSON.parse(mod.resolve(msg.toml, msg.name, '[]'));
      if (base.ok) out.base_config = base.config;
    }
    return out;
  }
  const sim = JSON.parse(mod.simulate(msg.toml, msg.name, overrides, msg.engine || 'scalar'));
  if (!sim.ok) {
    return {
      type: 'result', id: msg.id, ok: false, stage: 'simulate', errors: sim.errors,
      config: resolved.config, toml: resolved.toml, defaulted: resolved.defaulted,
    };
  }
  if (!knownSignals) knownSignals = new Set(JSON.parse(mod.schema()).signals || []);
  return {
    type: 'result', id: msg.id, ok: true,
    config: resolved.config, toml: resolved.toml, defaulted: resolved.defaulted,
    metrics: sim.metrics, run: sim.run, n: sim.n, elapsed_ms: sim.elapsed_ms,
    resolve_ms: resolveMs,
    traces: copyTraces(msg.signals || [], knownSignals),
    worker_ms: performance.now() - start,
  };
}

// Runs one request and posts its result (with the traces as transferables).
function answer(msg) {
  let out;
  try {
    out = run(msg);
  } catch (err) {
    out = {
      type: 'result', id: msg.id, ok: false, stage: 'exception',
      errors: [{ key: '', message: `internal error: ${err && err.message ? err.message : err}` }],
    };
  }
  const transfer = out.traces ? Object.values(out.traces).map((a) => a.buffer) : [];
  self.postMessage(out, transfer);
}

// The first request, from this worker's URL: run now when the module is already there.
let first = null;
try {
  const h = self.location.hash;
  if (h.length > 1) first = JSON.parse(decodeURIComponent(h.slice(1)));
} catch {
  first = null;
}
if (first && first.type === 'run') {
  if (mod) answer(first);
  else ready.then(() => { if (mod) answer(first); });
}

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (msg.type !== 'run') return;
  await ready;
  if (!mod) return;
  answer(msg);
};
