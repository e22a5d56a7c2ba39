// Static server for web/dist (make web-serve, and the browser test): http://127.0.0.1:8000.
// Serves each file gzip-compressed when the browser accepts it, as any static host would
// (nginx gzip_static, GitHub Pages); the wasm is 0.9 MB raw and 0.3 MB compressed.
//   node web/serve.mjs [--dir web/dist] [--port 8000] [--host 127.0.0.1]
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { gzipSync } from 'node:zlib';
import { fileURLToPath } from 'node:url';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.toml': 'text/plain; charset=utf-8',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
};

/**
 * Starts serving `dir`; resolves to the http.Server once it listens (port 0: any free port).
 * onSend({path, bytes, raw}) is told of every file sent (bytes on the wire, raw file size).
 */
export function serve(dir, { port = 8000, host = '127.0.0.1', onSend = () => {} } = {}) {
  const root = resolve(dir);
  const gz = new Map(); // path -> {mtime, body}: each file compressed once
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      let path = normalize(join(root, decodeURIComponent(url.pathname)));
      if (path !== root && !path.startsWith(root + sep)) {
        res.writeHead(403).end('forbidden');
        return;
      }
      let st = await stat(path).catch(() => null);
      if (st && st.isDirectory()) {
        path = join(path, 'index.html');
        st = await stat(path).catch(() => null);
      }
      if (!st || !st.isFile()) {
        res.writeHead(404, { 'Content-Type': 'text/plain' }).end('not found');
        return;
      }
      const type = TYPES[extname(path)] ?? 'application/octet-stream';
      const headers = { 'Content-Type': type, 'Cache-Control': 'no-cache' };
      let body = await readFile(path);
      if (/\bgzip\b/.test(req.headers['accept-encoding'] ?? '')) {
        let c = gz.get(path);
        if (!c || c.mtime !== st.mtimeMs) {
          c = { mtime: st.mtimeMs, body: gzipSync(body, { level: 9 }) };
          gz.set(path, c);
        }
        body = c.body;
        headers['Content-Encoding'] = 'gzip';
        headers.Vary = 'Accept-Encoding';
      }
      headers['Content-Length'] = body.length;
      onSend({ path: url.pathname, bytes: body.length, raw: st.size });
      res.writeHead(200, headers);
      res.end(req.method === 'HEAD' ? undefined : body);
    } catch (e) {
      res.writeHead(500, { 'Content-Type': 'text/plain' }).end(String(e));
    }
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, () => ok(server));
  });
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const arg = (name, dflt) => {
    const i = process.argv.indexOf(name);
    return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : dflt;
  };
  const here = fileURLToPath(new URL('.', import.meta.url));
  const dir = arg('--dir', join(here, 'dist'));
  const port = Number(arg('--port', '8000'));
  const host = arg('--host', '127.0.0.1');
  const s = await serve(dir, { port, host });
  console.log(`fxsmc web: serving ${dir} on http://${host}:${s.address().port}/ (Ctrl-C stops)`);
}
