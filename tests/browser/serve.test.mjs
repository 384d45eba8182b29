// tools/serve.mjs: routes, MIME types (application/wasm for instantiateStreaming), loopback only,
// and no way out of the served folders.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { startServer } from '../support/browser.mjs';

// Raw GET, so that '..' and encoded paths reach the server unnormalized.
function get(port, rawPath, method = 'GET') {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port, path: rawPath, method }, (res) => {
      let body = '';
      res.on('data', (d) => (body += d));
      res.on('end', () => resolve({ status: res.statusCode, type: res.headers['content-type'], body }));
    });
    req.on('error', reject);
    req.end();
  });
}

describe('serve.mjs', () => {
  let server;
  let out;
  before(async () => {
    out = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-serve-'));
    fs.mkdirSync(path.join(out, 'contours'));
    fs.writeFileSync(path.join(out, 'contours/pial.json'), '{"format": "brainforest-contours"}');
    fs.writeFileSync(path.join(out, 'secret.txt'), 'inside out/');
    server = await startServer({ outDir: out });
  });
  after(async () => {
    await server?.close();
    fs.rmSync(out, { recursive: true, force: true });
  });

  test('binds 127.0.0.1 on the port it printed', () => {
    assert.match(server.url, /^http:\/\/127\.0\.0\.1:\d+\/$/);
    assert.ok(server.port > 0);
  });

  test('serves web/, out/, three and the WASM build with their MIME types', async () => {
    const cases = [
      ['/', 200, 'text/html'],
      ['/index.html', 200, 'text/html'],
      ['/js/main.js', 200, 'text/javascript'],
      ['/style.css', 200, 'text/css'],
      ['/out/contours/pial.json', 200, 'application/json'],
      ['/three/build/three.module.js', 200, 'text/javascript'],
      ['/three/examples/jsm/controls/OrbitControls.js', 200, 'text/javascript'],
      // The Draco decoder of the surface glbs, served locally (no CDN).
      ['/three/examples/jsm/libs/draco/draco_wasm_wrapper.js', 200, 'text/javascript'],
      ['/three/examples/jsm/libs/draco/draco_decoder.wasm', 200, 'application/wasm'],
      ['/js/surface_worker.js', 200, 'text/javascript'],
      ['/wasm/brainforest.mjs', 200, 'text/javascript'],
      ['/wasm/brainforest_core.mjs', 200, 'text/javascript'],
      ['/wasm/brainforest_core.wasm', 200, 'application/wasm'],
      ['/out/contours/absent.json', 404, 'text/plain'],
    ];
    for (const [p, status, type] of cases) {
      const r = await get(server.port, p);
      assert.equal(r.status, status, p);
      assert.ok(r.type.startsWith(type), `${p}: ${r.type}`);
    }
    assert.equal((await get(server.port, '/out/contours/pial.json', 'HEAD')).status, 200);
    assert.equal((await get(server.port, '/index.html', 'POST')).status, 405);
  });

  test('path traversal is refused', async () => {
    for (const p of [
      '/../package.json',
      '/%2e%2e/package.json',
      '/three/../../package.json',
      '/three/%2e%2e/%2e%2e/package.json',
      '/out/..%2f..%2fpackage.json',
      '/out/%2e%2e%5c%2e%2e%5cpackage.json',
      '/wasm/../tools/serve.mjs',
      '/out/%00secret.txt',
      '/%E0%A4%A',
      '//etc/passwd',
    ]) {
      const r = await get(server.port, p);
      assert.equal(r.status, 404, p);
      assert.ok(!r.body.includes('"name": "brainforest"') && !r.body.includes('root:'), p);
    }
    assert.equal((await get(server.port, '/out/secret.txt')).body, 'inside out/');
  });
});
