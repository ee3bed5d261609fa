// A small static HTTP server for the viewer and the browser tests (Node only, no dependency).
//
// - `mounts` maps URL prefixes to folders ({ '/js/': '/work/main/js' }); paths outside a mount's
//   folder (`..`, symlinks are followed) are refused with 403.
// - Single HTTP range requests (`Range: bytes=A-B`, `A-`, `-N`) answer 206 with Content-Range;
//   an unsatisfiable range answers 416. A multi-range request gets the whole file (200), which
//   RFC 9110 allows.
// - Throttled streaming for progressive-loading tests: `?mpChunk=BYTES&mpDelay=MS` on any file
//   sends the body (or the range) in chunks of BYTES with MS milliseconds between them.
// - `routes` maps exact paths to handlers (req, res, url) for generated pages.
// Bound to 127.0.0.1 on a free port unless `port` is given.

import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream',
  '.mpk': 'application/octet-stream',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.map': 'application/json',
  '.md': 'text/plain; charset=utf-8',
  '.txt': 'text/plain; charset=utf-8',
};

export function contentType(file) {
  return TYPES[path.extname(file).toLowerCase()] || 'application/octet-stream';
}

/** Parses a Range header against a file size: null (whole file), 'invalid' (416) or {start, end} (inclusive). */
export function parseRange(header, size) {
  if (!header) return null;
  const m = /^bytes=(\d*)-(\d*)$/.exec(header.trim());
  if (!m) return null; // multi-range or another unit: serve the whole file
  let start, end;
  if (m[1] === '' && m[2] === '') return 'invalid';
  if (m[1] === '') {
    const n = Number(m[2]);
    if (n === 0) return 'invalid';
    start = Math.max(0, size - n);
    end = size - 1;
  } else {
    start = Number(m[1]);
    end = m[2] === '' ? size - 1 : Math.min(Number(m[2]), size - 1);
  }
  if (start >= size || start > end) return 'invalid';
  return { start, end };
}

function sendThrottled(res, file, start, end, chunk, delayMs) {
  // Reads the byte range once, then writes it piece by piece; stops when the client goes away.
  const fd = fs.openSync(file, 'r');
  const length = end - start + 1;
  const body = Buffer.alloc(length);
  fs.readSync(fd, body, 0, length, start);
  fs.closeSync(fd);
  let offset = 0;
  let timer = null;
  const step = () => {
    if (res.destroyed) return;
    const next = Math.min(length, offset + chunk);
    res.write(body.subarray(offset, next));
    offset = next;
    if (offset >= length) res.end();
    else timer = setTimeout(step, delayMs);
  };
  res.on('close', () => clearTimeout(timer));
  step();
}

function serveFile(req, res, file, url) {
  let st;
  try {
    st = fs.statSync(file);
  } catch {
    res.writeHead(404, { 'Content-Type': 'text/plain' });
    res.end(`not found: ${url.pathname}`);
    return;
  }
  if (st.isDirectory()) {
    // A JSON listing, for pages that enumerate test data (conformance vectors).
    const names = fs.readdirSync(file).sort();
    res.writeHead(200, { 'Content-Type': 'application/json', 'Cache-Control': 'no-store' });
    res.end(JSON.stringify(names));
    return;
  }
  const range = parseRange(req.headers.range, st.size);
  if (range === 'invalid') {
    res.writeHead(416, { 'Content-Range': `bytes */${st.size}` });
    res.end();
    return;
  }
  const start = range ? range.start : 0;
  const end = range ? range.end : st.size - 1;
  const headers = {
    'Content-Type': contentType(file),
    'Accept-Ranges': 'bytes',
    'Content-Length': String(Math.max(0, end - start + 1)),
    'Cache-Control': 'no-store',
  };
  if (range) headers['Content-Range'] = `bytes ${start}-${end}/${st.size}`;
  res.writeHead(range ? 206 : 200, headers);
  if (req.method === 'HEAD' || st.size === 0) {
    res.end();
    return;
  }
  const chunk = Number(url.searchParams.get('mpChunk') || 0);
  const delay = Number(url.searchParams.get('mpDelay') || 0);
  if (chunk > 0) {
    sendThrottled(res, file, start, end, chunk, Math.max(0, delay));
    return;
  }
  fs.createReadStream(file, { start, end }).pipe(res);
}

/**
 * Starts the server. Resolves to { server, port, origin, close() }.
 * @param {{ mounts: Record<string,string>, routes?: Record<string,Function>, port?: number, host?: string, log?: Function }} options
 */
export function startServer({ mounts, routes = {}, port = 0, host = '127.0.0.1', log = null }) {
  const table = Object.entries(mounts)
    .map(([prefix, dir]) => [prefix, path.resolve(dir)])
    .sort((a, b) => b[0].length - a[0].length);
  const server = http.createServer((req, res) => {
    let url;
    try {
      url = new URL(req.url, 'http://localhost');
    } catch {
      res.writeHead(400);
      res.end();
      return;
    }
    if (log) log(`${req.method} ${req.url}${req.headers.range ? ' ' + req.headers.range : ''}`);
    const route = routes[url.pathname];
    if (route) {
      // Routes see every method (the test runner takes uploads by POST).
      try {
        route(req, res, url);
      } catch (e) {
        res.writeHead(500, { 'Content-Type': 'text/plain' });
        res.end(String(e && e.stack || e));
      }
      return;
    }
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.writeHead(405);
      res.end();
      return;
    }
    let pathname;
    try {
      pathname = decodeURIComponent(url.pathname);
    } catch {
      res.writeHead(400);
      res.end();
      return;
    }
    for (const [prefix, dir] of table) {
      if (!pathname.startsWith(prefix)) continue;
      const file = path.resolve(dir, '.' + pathname.slice(prefix.length - 1));
      if (file !== dir && !file.startsWith(dir + path.sep)) {
        res.writeHead(403);
        res.end();
        return;
      }
      serveFile(req, res, file, url);
      return;
    }
    res.writeHead(404, { 'Content-Type': 'text/plain' });
    res.end(`not found: ${url.pathname}`);
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => {
      const actual = server.address().port;
      const sockets = new Set();
      server.on('connection', (s) => {
        sockets.add(s);
        s.on('close', () => sockets.delete(s));
      });
      resolve({
        server,
        port: actual,
        origin: `http://${host}:${actual}`,
        close: () =>
          new Promise((done) => {
            for (const s of sockets) s.destroy();
            server.close(() => done());
          }),
      });
    });
  });
}
