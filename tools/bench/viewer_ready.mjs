#!/usr/bin/env node
// How long the viewer takes to be ready (window.brainforest.ready) on an out/ folder, in headless
// Chromium (SwiftShader), the way tests/browser/ open it: a fresh server and browser profile per
// run, page load to `ready` resolved.  Compares viewers side by side: each --repo is a checkout
// whose tools/serve.mjs, web/ and build/wasm/ are used (runs alternate between them, so that load
// from other jobs on the machine falls on both alike).
//
// Usage: NODE_PATH=/usr/share/nodejs node tools/bench/viewer_ready.mjs --out DIR [--runs N]
//          [--repo DIR]... [--query '?anatomy=...'] [--reload]
// Prints one line per run and, per repo, the medians, in ms:
//   ready        page load to window.brainforest.ready resolved, as tests/support/browser.mjs's
//                openViewer measures it (the tests print it).  The page only answers once the GPU
//                process has drawn every frame asked for, so this includes SwiftShader's frames;
//   first poll   when waitForFunction (polled on animation frames) first saw window.brainforest;
//   viewer       the viewer's own timings.readyMs (boot start to the end of boot's last step);
//   glbs loaded / shown   timings.lastModelLoadMs / lastModelShowMs;
//   frames, triangles drawn   colour-buffer clears and TRIANGLES indices / 3 over the whole page
//                load: the cost SwiftShader pays, in proportion to the triangles (and pixels);
//   longest task the longest main-thread task (PerformanceObserver 'longtask', >= 50 ms) from page
//                load to ready, and the number of long tasks: how long the page could not answer
//                (issue 19: the glbs are parsed in workers); "while parsing": the longest of those
//                that overlap the glbs' reading and parsing (from the first glb GET on the page or
//                glb request to a worker, for timings.lastModelLoadMs), "while showing": of those
//                after it until the surfaces were shown (lastModelShowMs: meshes, colours, the
//                first frame, which SwiftShader draws on the CPU);
//   JSON.parse   the longest text the page's own thread JSON.parsed (a glb's JSON chunk is MBs);
//   reload       with --reload: once ready, the page loads the surfaces it shows again
//                (loadModel of the same URLs) with nothing else running, and the longest long task
//                and the longest gap of a 0 ms timer on the page's thread are measured while the glbs
//                are read and parsed (loadModel's start to timings.lastModelLoadMs) and while they
//                are shown (to lastModelShowMs): the parse's cost to the page, apart from the boot's.
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { launchBrowser } from '../../tests/support/browser.mjs';

const here = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

function parseArgs(argv) {
  const opts = { repos: [], runs: 3, out: null, query: '', reload: false };
  for (let i = 0; i < argv.length; ++i) {
    const [a, v] = [argv[i], argv[i + 1]];
    if (a === '--repo' && v) opts.repos.push(path.resolve(argv[++i]));
    else if (a === '--out' && v) opts.out = path.resolve(argv[++i]);
    else if (a === '--runs' && v) opts.runs = Number(argv[++i]);
    else if (a === '--query' && v) opts.query = argv[++i];
    else if (a === '--reload') opts.reload = true;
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

// Once ready: loadModel of the glbs shown, again, with a 0 ms ticker and the long tasks watched.
function reloadInPage() {
  return (async () => {
    const bf = window.brainforest;
    const urls = bf.stats().glbParsing?.last?.map((p) => p.label) ?? ['/out/pial.glb', '/out/white.glb'];
    const ticks = [];
    let on = true;
    const tick = () => {
      ticks.push(performance.now());
      if (on) setTimeout(tick, 0);
    };
    const t0 = performance.now();
    tick();
    await bf.loadModel(urls);
    on = false;
    await new Promise((r) => setTimeout(r, 100)); // the long-task entries come after
    const { lastModelLoadMs, lastModelShowMs } = bf.stats().timings;
    const [parsed, shown] = [t0 + lastModelLoadMs, t0 + lastModelShowMs];
    const tasks = window.__bfBusy.tasks;
    const longest = (a, b) => Math.max(0, ...tasks.filter(([t, d]) => t < b && t + d > a).map(([, d]) => d));
    const gap = (a, b) => {
      let g = 0;
      for (let i = 1; i < ticks.length; ++i)
        if (ticks[i] > a && ticks[i - 1] < b) g = Math.max(g, ticks[i] - ticks[i - 1]);
      return g;
    };
    return {
      loadMs: lastModelLoadMs,
      showMs: lastModelShowMs,
      parseTaskMs: longest(t0, parsed),
      parseGapMs: gap(t0, parsed),
      showTaskMs: longest(parsed, shown),
      showGapMs: gap(parsed, shown),
    };
  })();
}

async function once(repo, out, query, reload) {
  const [server, browser] = await Promise.all([serve(repo, out), launchBrowser()]);
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    // Every frame drawn costs SwiftShader time in proportion to the triangles drawn (work the CPU
    // cores do for the GPU process, next to the page's own): count the draws and their indices.
    await page.addInitScript(() => {
      // Long tasks of the page's thread, from the first script on; and the longest JSON.parse.
      const busy = (window.__bfBusy = {
        longest: 0,
        count: 0,
        total: 0,
        parsedChars: 0,
        tasks: [],
        glbAt: null,
      });
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) {
          busy.longest = Math.max(busy.longest, e.duration);
          busy.count += 1;
          busy.total += e.duration;
          busy.tasks.push([e.startTime, e.duration]);
        }
      }).observe({ type: 'longtask', buffered: true });
      // When the glbs start loading: the page's own GET of a .glb (GLTFLoader on the page) or a
      // glb request to a worker (glb_worker.js).
      const fetch = window.fetch;
      window.fetch = function (input, init) {
        const get = (init?.method ?? 'GET').toUpperCase() === 'GET';
        if (get && /\.glb(\?|$)/.test(String(input?.url ?? input))) busy.glbAt ??= performance.now();
        return fetch.call(this, input, init);
      };
      // The page-side cost of every worker message: Blink deserializes a message's data on its
      // first read, so timing that read gives the structured-clone cost the page's thread pays.
      busy.receive = { max: 0, total: 0, count: 0 };
      const NativeWorker = window.Worker;
      window.Worker = class extends NativeWorker {
        constructor(...args) {
          super(...args);
          this.addEventListener('message', (e) => {
            const t = performance.now();
            void e.data;
            const dt = performance.now() - t;
            busy.receive.max = Math.max(busy.receive.max, dt);
            busy.receive.total += dt;
            busy.receive.count += 1;
          });
        }
      };
      const post = Worker.prototype.postMessage;
      Worker.prototype.postMessage = function (data, ...rest) {
        if (data?.op === 'glb') busy.glbAt ??= performance.now();
        return post.call(this, data, ...rest);
      };
      const parse = JSON.parse;
      JSON.parse = function (text, reviver) {
        busy.parsedChars = Math.max(busy.parsedChars, String(text).length);
        return parse.call(this, text, reviver);
      };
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
    await page.waitForFunction(() => window.brainforest?.ready, null, { timeout: 600000 });
    const firstPollMs = Date.now() - t0;
    await page.evaluate(() => window.brainforest.ready.then(() => true));
    const readyMs = Date.now() - t0;
    const s = await page.evaluate(() => window.brainforest.stats());
    const again = reload ? await page.evaluate(reloadInPage) : null;
    const draws = await page.evaluate(() => window.__bfDraws);
    // Long tasks reach the observer after they end: one task later, all are in.
    await page.evaluate(() => new Promise((r) => setTimeout(r, 100)));
    const busy = await page.evaluate(() => window.__bfBusy);
    // The longest long task overlapping [a, b) (page time, ms).
    const longestIn = (a, b) =>
      Math.max(0, ...busy.tasks.filter(([t, d]) => t < b && t + d > a).map(([, d]) => d));
    const parsedAt = busy.glbAt + (s.timings.lastModelLoadMs ?? 0);
    const shownAt = busy.glbAt + (s.timings.lastModelShowMs ?? 0);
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
      again,
      longestTaskMs: busy.longest,
      receiveMaxMs: busy.receive.max,
      receiveMs: busy.receive.total,
      parsingTaskMs: busy.glbAt === null ? NaN : longestIn(busy.glbAt, parsedAt),
      showingTaskMs: busy.glbAt === null ? NaN : longestIn(parsedAt, shownAt),
      longTasks: busy.count,
      longTasksMs: busy.total,
      parsedChars: busy.parsedChars,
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
    const r = await once(repo, opts.out, opts.query, opts.reload);
    results.get(repo).push(r);
    console.log(
      `${repo} run ${run + 1}: ready ${r.readyMs} ms (load event ${r.loadedMs}, first poll ${r.firstPollMs}; ` +
        `viewer ${r.viewerReadyMs?.toFixed(0)}, glbs loaded ${r.modelLoadMs?.toFixed(0)}, ` +
        `shown ${r.modelShowMs?.toFixed(0)}), anatomy ${r.anatomy}; ` +
        `${r.frames} frames, ${(r.drawnIndices / 3e6).toFixed(1)} M triangles drawn; ` +
        `longest main-thread task ${r.longestTaskMs.toFixed(0)} ms (${r.longTasks} long tasks, ` +
        `${r.longTasksMs.toFixed(0)} ms in all; while parsing the glbs ${r.parsingTaskMs.toFixed(0)}, ` +
        `while showing them ${r.showingTaskMs.toFixed(0)}); longest JSON.parse on the page ${r.parsedChars} chars; ` +
        `worker messages received in ${r.receiveMs.toFixed(0)} ms (longest ${r.receiveMaxMs.toFixed(0)})` +
        (r.again
          ? `; reload: glbs loaded in ${r.again.loadMs.toFixed(0)} ms, longest task ${r.again.parseTaskMs.toFixed(0)} ` +
            `(timer gap ${r.again.parseGapMs.toFixed(0)}), shown after ${r.again.showMs.toFixed(0)} ms, longest task ` +
            `${r.again.showTaskMs.toFixed(0)} (timer gap ${r.again.showGapMs.toFixed(0)})`
          : ''),
    );
  }
for (const [repo, rs] of results) {
  const m = (k) => median(rs.map((r) => r[k] ?? NaN)).toFixed(0);
  const a = (k) => median(rs.map((r) => r.again?.[k] ?? NaN)).toFixed(0);
  console.log(
    `${repo}: median of ${rs.length}: ready ${m('readyMs')} ms (first poll ${m('firstPollMs')}; ` +
      `viewer ${m('viewerReadyMs')}, glbs loaded ${m('modelLoadMs')}, shown ${m('modelShowMs')}); ` +
      `${m('frames')} frames, ${(median(rs.map((r) => r.drawnIndices)) / 3e6).toFixed(1)} M triangles drawn; ` +
      `longest main-thread task ${m('longestTaskMs')} ms (${m('longTasks')} long tasks, ${m('longTasksMs')} ms in all; ` +
      `while parsing the glbs ${m('parsingTaskMs')}, while showing them ${m('showingTaskMs')}); ` +
      `worker messages received in ${m('receiveMs')} ms (longest ${m('receiveMaxMs')})` +
      (opts.reload
        ? `; reload: loaded in ${a('loadMs')} ms, longest task ${a('parseTaskMs')} (timer gap ${a('parseGapMs')}), ` +
          `shown after ${a('showMs')} ms, longest task ${a('showTaskMs')} (timer gap ${a('showGapMs')})`
        : ''),
  );
}
