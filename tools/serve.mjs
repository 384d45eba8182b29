#!/usr/bin/env node
// A tiny static HTTP server for the BrainForest viewer, with no dependencies.
//
// Binds 127.0.0.1 only.  Routes (first matching root that has the file wins):
//   /        -> web/
//   /wasm/   -> the WASM build output (build/wasm/wasm/, or $BF_WASM_DIR), then wasm/ (the JS layer)
//   /out/    -> out/ (what `brainforest build` wrote, or $BF_OUT_DIR)
//   /three/  -> node_modules/three/
// Usage: node tools/serve.mjs [--port N] [--out DIR] [--wasm DIR] [--quiet]
//   Port from --port, else $PORT, else 8080; 0 picks a free port.  Once listening it prints
//   "serving http://127.0.0.1:PORT/" on stdout (tests read the port back from that line).
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

const kMimeTypes = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.cjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream',
  '.drc': 'application/octet-stream',
  '.gii': 'application/xml',
  '.gz': 'application/gzip',
};

function parseArgs(argv) {
  const opts = {
    port: process.env.PORT ?? '8080',
    out: process.env.BF_OUT_DIR,
    wasm: process.env.BF_WASM_DIR,
  };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--quiet') opts.quiet = true;
    else if (['--port', '--out', '--wasm'].includes(a) && i + 1 < argv.length) opts[a.slice(2)] = argv[++i];
    else
      throw new Error(
        `unknown argument '${a}' (usage: serve.mjs [--port N] [--out DIR] [--wasm DIR] [--quiet])`,
      );
  }
  const port = Number(opts.port);
  if (!Number.isInteger(port) || port < 0 || port > 65535) throw new Error(`bad port '${opts.port}'`);
  return { ...opts, port };
}

// Mount table: URL prefix -> ordered list of directories.
export function makeRoutes({ out, wasm } = {}) {
  return [
    ['/wasm/', [path.resolve(wasm ?? path.join(repo, 'build/wasm/wasm')), path.join(repo, 'wasm')]],
    ['/out/', [path.resolve(out ?? path.join(repo, 'out'))]],
    ['/three/', [path.join(repo, 'node_modules/three')]],
    ['/', [path.join(repo, 'web')]],
  ];
}

function inside(root, file) {
  const rel = path.relative(root, file);
  return rel === '' || (!rel.startsWith('..') && !path.isAbsolute(rel));
}

// Resolve a URL path to a file, or null.  Rejects anything that escapes its root, also through
// symbolic links, and never lists directories (a directory serves its index.html).
function resolveFile(routes, urlPath) {
  let decoded;
  try {
    decoded = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  if (decoded.includes('\0') || decoded.includes('\\')) return null;
  for (const [prefix, roots] of routes) {
    if (!decoded.startsWith(prefix)) continue;
    const rest = decoded.slice(prefix.length);
    if (rest.split('/').includes('..')) return null;
    for (const root of roots) {
      let file = path.resolve(root, '.' + path.posix.sep + rest);
      if (!inside(root, file)) return null;
      try {
        let st = fs.statSync(file);
        if (st.isDirectory()) {
          file = path.join(file, 'index.html');
          st = fs.statSync(file);
        }
        if (!st.isFile()) continue;
        const real = fs.realpathSync(file);
        if (!inside(fs.realpathSync(root), real)) return null;
        return { file: real, size: st.size, mtime: st.mtime };
      } catch {
        // not under this root; try the next one
      }
    }
    return null;
  }
  return null;
}

export function createServer(options = {}) {
  const routes = makeRoutes(options);
  return http.createServer((req, res) => {
    const send = (status, text) => {
      res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', 'Cache-Control': 'no-store' });
      res.end(req.method === 'HEAD' ? undefined : text + '\n');
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed');
    let urlPath;
    try {
      urlPath = new URL(req.url, 'http://127.0.0.1').pathname;
    } catch {
      return send(400, 'bad request');
    }
    const found = resolveFile(routes, urlPath);
    if (!found) return send(404, `not found: ${urlPath}`);
    const type = kMimeTypes[path.extname(found.file).toLowerCase()] ?? 'application/octet-stream';
    res.writeHead(200, {
      'Content-Type': type,
      'Content-Length': found.size,
      'Last-Modified': found.mtime.toUTCString(),
      // Files change under a running demo (rebuilds, new out/): always revalidate.
      'Cache-Control': 'no-cache',
      'X-Content-Type-Options': 'nosniff',
    });
    if (req.method === 'HEAD') return res.end();
    const stream = fs.createReadStream(found.file);
    stream.on('error', () => res.destroy());
    stream.pipe(res);
  });
}

const isMain = process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url);
if (isMain) {
  let opts;
  try {
    opts = parseArgs(process.argv.slice(2));
  } catch (e) {
    console.error(`serve.mjs: ${e.message}`);
    process.exit(2);
  }
  const server = createServer(opts);
  server.on('error', (e) => {
    console.error(`serve.mjs: ${e.message}`);
    process.exit(1);
  });
  server.listen(opts.port, '127.0.0.1', () => {
    console.log(`serving http://127.0.0.1:${server.address().port}/`);
  });
  for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => server.close(() => process.exit(0)));
}
