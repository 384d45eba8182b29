#!/usr/bin/env node
// What the model view's long main-thread tasks during slice steps are made of (issue 17: no task over 100 ms
// after load): a Chrome trace (CDP Tracing) of --repeats coronal sliceModel steps, as tools/bench/drawers.mjs
// makes them, on a model it already wrote (--dir, its default), and per renderer main-thread task over --min ms
// the time inside the parts that made the long tasks of drawers.mjs: the JS of the worker's reply
// (HandlePostMessage), animation-frame callbacks (the three.js frame), ResizeObserver callbacks, the 2-D
// canvas's finalize, a program-status query (GetProgramiv: a sync wait for the GPU process), and the
// software compositor's ReadPixels of the WebGL canvas, which waits for SwiftShader to finish the frame.
// --trace FILE keeps the trace (chrome://tracing or Perfetto open it).
// Usage: node tools/bench/longtasks_trace.mjs [--dir DIR] [--repeats N] [--min MS] [--trace FILE]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { launchBrowser, openViewer, startServer } from '../../tests/support/browser.mjs';

const o = { dir: path.join(os.tmpdir(), 'bf-bench-drawers', 'out-20x20x32'), repeats: 5, min: 30, trace: '' };
for (let i = 2; i < process.argv.length; i += 2) {
  const k = process.argv[i].replace(/^--/, '');
  if (!(k in o) || i + 1 >= process.argv.length)
    throw new Error(
      `unknown argument '${process.argv[i]}' (usage: longtasks_trace.mjs [--dir DIR] [--repeats N] [--min MS] [--trace FILE])`,
    );
  o[k] = typeof o[k] === 'number' ? Number(process.argv[i + 1]) : process.argv[i + 1];
}
if (!fs.existsSync(path.join(o.dir, 'model', 'model.json')))
  throw new Error(
    `${o.dir}/model/model.json is missing: run tools/bench/drawers.mjs first (it writes the model)`,
  );

const parts = {
  'worker reply JS': 'HandlePostMessage',
  'rAF JS': 'FireAnimationFrame',
  ResizeObserver: 'LocalFrameView::NotifyResizeObservers',
  '2-D finalize': 'CanvasRenderingContext2D::FinalizeFrame',
  GetProgramiv: 'GLES2Implementation::GetProgramiv',
  'ReadPixels (GPU finish)': 'GLES2::ReadPixels',
};

const [server, browser] = await Promise.all([startServer({ outDir: o.dir }), launchBrowser()]);
let events = [];
try {
  const { page } = await openViewer(browser.context, server.url + '?feModel=/out/model/model.json');
  const cdp = await browser.context.newCDPSession(page);
  cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
  const complete = new Promise((done) => cdp.once('Tracing.tracingComplete', done));
  await cdp.send('Tracing.start', {
    transferMode: 'ReportEvents',
    traceConfig: {
      recordMode: 'recordAsMuchAsPossible',
      includedCategories: ['toplevel', 'devtools.timeline', 'blink', 'gpu', 'cc', 'v8.execute'],
    },
  });
  for (let r = 0; r < o.repeats; ++r)
    await page.evaluate(
      (p) =>
        window.brainforest
          .sliceModel(p)
          .then(() => new Promise((done) => requestAnimationFrame(() => done()))),
      { normal: [0, 1, 0], offset: 8 + ((r * 2) % 28) },
    );
  await page.waitForTimeout(500); // the last frame's commit
  await cdp.send('Tracing.end');
  await complete;
  await page.close();
} finally {
  await Promise.all([server.close(), browser.close()]);
}
if (o.trace) fs.writeFileSync(o.trace, JSON.stringify({ traceEvents: events }));

const mains = new Set(
  events
    .filter((e) => e.ph === 'M' && e.name === 'thread_name' && e.args.name === 'CrRendererMain')
    .map((e) => `${e.pid}:${e.tid}`),
);
const onMain = events.filter((e) => e.ph === 'X' && mains.has(`${e.pid}:${e.tid}`));
const tasks = onMain.filter((e) => e.name === 'ThreadControllerImpl::RunTask' && e.dur > o.min * 1000);
console.log(`renderer main-thread tasks over ${o.min} ms during ${o.repeats} slice steps (ms)`);
console.log(['task', 'source', ...Object.keys(parts)].join('\t'));
for (const t of tasks.sort((a, b) => a.ts - b.ts)) {
  const within = (name) =>
    onMain
      .filter(
        (e) => e.pid === t.pid && e.tid === t.tid && e.name === name && e.ts >= t.ts && e.ts < t.ts + t.dur,
      )
      .reduce((s, e) => s + e.dur / 1000, 0);
  console.log(
    [
      (t.dur / 1000).toFixed(0),
      t.args?.src_func ?? '',
      ...Object.values(parts).map((name) => within(name).toFixed(0)),
    ].join('\t'),
  );
}
console.log(
  `load average: ${os
    .loadavg()
    .map((x) => x.toFixed(2))
    .join(' ')}`,
);
