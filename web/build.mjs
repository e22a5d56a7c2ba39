// Bundles the page into web/dist/: `node web/build.mjs` (from anywhere).
//   src/main.js (+ its CSS, uPlot's included) -> dist/main.js, dist/main.css
//   src/worker.js                              -> dist/worker.js (classic worker)
//   index.html, build/wasm/fxsmc.{js,wasm}, configs/paper/*.toml -> dist/, dist/presets/
import { build } from 'esbuild';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const web = path.dirname(fileURLToPath(import.meta.url));
const root = path.dirname(web);
const dist = path.join(web, 'dist');
const wasmDir = path.join(web, 'build', 'wasm');
const wasmFiles = ['fxsmc.js', 'fxsmc.wasm'];
const presets = ['ffsmc', 'ftsmc', 'ofsmc'];

const missing = wasmFiles.filter((f) => !fs.existsSync(path.join(wasmDir, f)));
if (missing.length) {
  console.error(`build.mjs: ${missing.map((f) => path.join('web/build/wasm', f)).join(', ')} ` +
    'missing: build the WebAssembly module first (make web, or cmake --preset wasm in web/)');
  process.exit(1);
}

fs.rmSync(dist, { recursive: true, force: true });
fs.mkdirSync(path.join(dist, 'presets'), { recursive: true });

await build({
  entryPoints: { main: path.join(web, 'src/main.js'), worker: path.join(web, 'src/worker.js') },
  outdir: dist,
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  sourcemap: false,
  legalComments: 'none',
  logLevel: 'warning',
});

fs.copyFileSync(path.join(web, 'index.html'), path.join(dist, 'index.html'));
for (const f of wasmFiles) fs.copyFileSync(path.join(wasmDir, f), path.join(dist, f));
for (const m of presets) {
  fs.copyFileSync(path.join(root, 'configs/paper', `${m}.toml`),
    path.join(dist, 'presets', `paper-${m}.toml`));
}

// Sizes: raw and gzip (what a server that compresses transfers). The first load fetches
// everything except the two presets it does not show.
function walk(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
    (e.isDirectory() ? walk(path.join(dir, e.name)) : [path.join(dir, e.name)]));
}
let raw = 0;
let gz = 0;
const rows = [];
for (const f of walk(dist)) {
  const data = fs.readFileSync(f);
  const z = zlib.gzipSync(data, { level: 9 }).length;
  raw += data.length;
  gz += z;
  rows.push([path.relative(dist, f), data.length, z]);
}
const kb = (n) => `${(n / 1024).toFixed(1)} KiB`;
for (const [f, r, z] of rows) console.log(`  ${f.padEnd(28)} ${kb(r).padStart(11)}  gzip ${kb(z).padStart(10)}`);
console.log(`dist/: ${rows.length} files, ${kb(raw)} (${(raw / 1e6).toFixed(3)} MB), ` +
  `gzip ${kb(gz)} (${(gz / 1e6).toFixed(3)} MB); goal: first load <= 1 MB transferred`);
