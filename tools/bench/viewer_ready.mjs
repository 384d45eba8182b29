#!/usr/bin/env node
// How long the viewer takes to be ready (window.brainforest.ready) on an out/ folder, in headless
// Chromium (SwiftShader), the way tests/browser/ open it: a fresh server and browser profile per
// run, page load to `ready` resolved.  Compares viewers side by side: each --repo is a checkout
// whose tools/serve.mjs, web/ and build/wasm/ are used (runs alternate between them, so that load
// from other jobs on the machine falls on both alike).
//
// Usage: NODE_PATH=/usr/share/nodejs node tools/bench/viewer_ready.mjs --out DIR [--runs N]
//          [--repo DIR]... [--query '?anatomy=...']
// Prints one line per run and, per repo, the medians, in ms:
//   ready        page load to window.brainforest.ready resolved, as tests/support/browser.mjs's
//                openViewer measures it (the tests print it).  The page only answers once the GPU
//                process has drawn every frame asked for, so this includes SwiftShader's frames;
//   first poll   when waitForFunction (polled on animation frames) first saw window.brainforest;
//   viewer       the viewer's own timings.readyMs (boot start to the end of boot's last step);
//   glbs loaded / shown   timings.lastModelLoadMs / lastModelShowMs;
//   frames, triangles drawn   colour-buffer clears and TRIANGLES indices / 3 over the whole page
//                load: the cost SwiftShader pays, in proportion to the triangles (and pixels).
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { launchBrowser } from '../../tests/support/browser.mjs';

const here = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

function parseArgs(argv) {
  const opts = { repos: [], runs: 3, out: null, query: '' };
  for (let i = 0; i < argv.length; ++i) {
    const [a, v] = [argv[i], argv[i + 1]];
    if (a === '--repo' && v) opts.repos.push(path.resolve(argv[++i]));
    else if (a === '--out' && v) opts.out = path.resolve(argv[++i]);
    else if (a === '--runs' && v) opts.runs = Number(argv[++i]);
    else if (a === '--query' && v) opts.query = argv[++i];
    else throw new Error(`unknown argument '${a}'`);
  }
  if (!opts.out) throw new Error('--out DIR is required');
  if (!Number.isInteger(opts.runs) || opts.runs < 1) throw new Error('--runs must be an integer >= 1');
  if (!opts.repos.length) opts.repos.push(here);
  return opts;
}

// `repo`'s server on a free port; resolves {url, close()}.
function serve(repo, out) {
  const child = spawn(process.execPath, [path.join(repo, 'tools/serve.mjs'), '--port', '0', '--out', out], {
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  return new Promise((resolve, reject) => {
    let text = '';
    child.on('exit', (code) => reject(new Error(`serve.mjs exited (${code})`)));
    child.stdout.on('data', (d) => {
      text += d;
      const m = text.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (!m) return;
      child.removeAllListeners('exit');
      resolve({ url: m[1], close: () => new Promise((done) => child.once('exit', done).kill('SIGTERM')) });
    });
  });
}

async function once(repo, out, query) {
  const [server, browser] = await Promise.all([serve(repo, out), launchBrowser()]);
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    // Every frame drawn costs SwiftShader time in proportion to the triangles drawn (work the CPU
    // cores do for the GPU process, next to the page's own): count the draws and their indices.
    await page.addInitScript(() => {
      const draws = (window.__bfDraws = { indices: 0, frames: 0 });
      const proto = WebGL2RenderingContext.prototype;
      const drawElements = proto.drawElements;
      proto.drawElements = function (mode, count, type, offset) {
        if (mode === this.TRIANGLES) draws.indices += count;
        return drawElements.call(this, mode, count, type, offset);
      };
      const clear = proto.clear;
      proto.clear = function (mask) {
        if (mask & this.COLOR_BUFFER_BIT) draws.frames += 1;
        return clear.call(this, mask);
      };
    });
    const t0 = Date.now();
    await page.goto(server.url + query);
    const loadedMs = Date.now() - t0;
    await page.waitForFunction(() => window.brainforest?.ready, null, { timeout: 120000 });
    const firstPollMs = Date.now() - t0;
    await page.evaluate(() => window.brainforest.ready.then(() => true));
    const readyMs = Date.now() - t0;
    const s = await page.evaluate(() => window.brainforest.stats());
    const draws = await page.evaluate(() => window.__bfDraws);
    if (s.error || errors.length) throw new Error(`viewer failed: ${s.error ?? errors.join('; ')}`);
    return {
      readyMs,
      loadedMs,
      firstPollMs,
      viewerReadyMs: s.timings.readyMs,
      modelLoadMs: s.timings.lastModelLoadMs,
      modelShowMs: s.timings.lastModelShowMs,
      anatomy: s.anatomy ? `${s.anatomy.gyri} gyri` : 'none',
      frames: draws.frames,
      drawnIndices: draws.indices,
    };
  } finally {
    await Promise.all([server.close(), browser.close()]);
  }
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

let opts;
try {
  opts = parseArgs(process.argv.slice(2));
} catch (e) {
  console.error(`viewer_ready.mjs: ${e.message} (usage: --out DIR [--runs N] [--repo DIR]... [--query Q])`);
  process.exit(2);
}
const results = new Map(opts.repos.map((r) => [r, []]));
for (let run = 0; run < opts.runs; ++run)
  for (const repo of opts.repos) {
    const r = await once(repo, opts.out, opts.query);
    results.get(repo).push(r);
    console.log(
      `${repo} run ${run + 1}: ready ${r.readyMs} ms (load event ${r.loadedMs}, first poll ${r.firstPollMs}; ` +
        `viewer ${r.viewerReadyMs?.toFixed(0)}, glbs loaded ${r.modelLoadMs?.toFixed(0)}, ` +
        `shown ${r.modelShowMs?.toFixed(0)}), anatomy ${r.anatomy}; ` +
        `${r.frames} frames, ${(r.drawnIndices / 3e6).toFixed(1)} M triangles drawn`,
    );
  }
for (const [repo, rs] of results) {
  const m = (k) => median(rs.map((r) => r[k] ?? NaN)).toFixed(0);
  console.log(
    `${repo}: median of ${rs.length}: ready ${m('readyMs')} ms (first poll ${m('firstPollMs')}; ` +
      `viewer ${m('viewerReadyMs')}, glbs loaded ${m('modelLoadMs')}, shown ${m('modelShowMs')}); ` +
      `${m('frames')} frames, ${(median(rs.map((r) => r.drawnIndices)) / 3e6).toFixed(1)} M triangles drawn`,
  );
}
