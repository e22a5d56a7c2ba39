// The Web Worker that owns the WebAssembly module (classic worker: the emscripten glue is a
// classic script). Protocol:
//   main -> worker  {type: "run", id, toml, name, overrides: ["key=value", ...], signals: [...]}
//   worker -> main  {type: "ready", schema} | {type: "fatal", message}
//                   {type: "result", id, ok, errors?, config?, toml?, defaulted?, metrics?, run?,
//                    n?, elapsed_ms?, resolve_ms?, traces?: {signal: Float64Array}}
// The traces travel as transferables (no copy on the way back).

/* global importScripts, createFxsmc */
importScripts('fxsmc.js');

let mod = null;

const ready = createFxsmc()
  .then((m) => {
    mod = m;
    self.postMessage({ type: 'ready', schema: JSON.parse(mod.schema()) });
  })
  .catch((err) => {
    self.postMessage({ type: 'fatal', message: `could not start the WebAssembly module: ${err}` });
  });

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
  const sim = JSON.parse(mod.simulate(msg.toml, msg.name, overrides));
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

self.onmessage = async (ev) => {
  const msg = ev.data;
  if (msg.type !== 'run') return;
  await ready;
  if (!mod) return;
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
};
