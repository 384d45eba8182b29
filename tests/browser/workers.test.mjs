// The viewer's workers in headless Chromium (issue 19): a big contour stack (~40 MB, made here) is
// read and parsed in the file worker, not on the page's thread; so are anatomy.json and
// macro_elements.json (the page neither fetches nor JSON.parses them), with the same messages as
// before; and a worker whose WASM core dies
// (abort() inside the module, or an uncaught error in the worker) is reported in the page and
// replaced, after which the same request gives the same answer as before: curvature and cuts of a
// surface (the curvature worker), sections of a finite-element model (the model worker), contour
// stacks (the file worker).  The kills go through window.brainforest.debug, offered with ?debug only.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { launchBrowser, openViewer, startServer } from '../support/browser.mjs';
import { sphereFixture, tubeFixture } from '../support/contour_fixtures.mjs';
import { icosphere, makeSurfaceGlb } from '../support/surface_fixtures.mjs';
import { writeLayoutOut } from '../support/macro_element_fixtures.mjs';
import { makeSectorModel, meridianPlane } from './model_fixture.mjs';

// 1199 sections of 512 points: ~40 MB of text, seconds of parsing in the core.
const big = sphereFixture({ radius: 60, spacing: 0.1, pointsPerContour: 512, name: 'big' });
const tube = tubeFixture();

// Typed arrays do not survive page.evaluate: the numbers a recompute and a cut give, as plain arrays.
const recomputeAndCut = (page) =>
  page.evaluate(async () => {
    const bf = window.brainforest;
    const r = await bf.recompute(2);
    const cut = await bf.slice('y', 0);
    return {
      shapeIndex: Array.from(r.values.shapeIndex),
      k1: Array.from(r.values.k1),
      regionId: Array.from(r.values.regionId),
      crest: Array.from(r.values.crest),
      cut: cut.polylines.map((p) => ({ closed: p.closed, length: p.length, points: p.points.length })),
    };
  });

const errorText = (page) => page.evaluate(() => document.getElementById('error').textContent);

// With ?watchPageIo in the URL: the URLs the page's own thread fetches with GET, and the start of
// every text it JSON.parses, in window.__pageIo (the file worker's fetch and JSON.parse are its own).
function watchPageIo() {
  if (typeof window === 'undefined' || !new URLSearchParams(location.search).has('watchPageIo')) return;
  const io = (window.__pageIo = { gets: [], parsed: [] });
  const fetch = window.fetch;
  window.fetch = (input, init) => {
    if ((init?.method ?? input?.method ?? 'GET').toUpperCase() === 'GET')
      io.gets.push(String(input?.url ?? input));
    return fetch(input, init);
  };
  const parse = JSON.parse;
  JSON.parse = (text, reviver) => {
    io.parsed.push(String(text).slice(0, 80));
    return parse(text, reviver);
  };
}

describe('viewer workers', () => {
  let dir, out, server, browser, layout;
  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-workers-'));
    out = path.join(dir, 'out');
    fs.mkdirSync(path.join(out, 'contours'), { recursive: true });
    fs.writeFileSync(path.join(out, 'contours', 'big.json'), big.text);
    fs.mkdirSync(path.join(out, 'surfaces'));
    makeSurfaceGlb(path.join(out, 'surfaces'), 'sphere', icosphere(20, 4));
    makeSectorModel(out, { spans: 16 });
    // In a folder of its own: the viewer started on out/ finds no surfaces, anatomy or MEs.
    layout = writeLayoutOut(path.join(out, 'layout'));
    fs.writeFileSync(
      path.join(out, 'layout', 'truncated.json'),
      JSON.stringify(layout.anatomy).slice(0, 300),
    );
    fs.writeFileSync(path.join(out, 'layout', 'wrong.json'), JSON.stringify({ format: 'x' }));
    [server, browser] = await Promise.all([startServer({ outDir: out }), launchBrowser()]);
    await browser.context.addInitScript(watchPageIo);
  });
  after(async () => {
    await Promise.all([server?.close(), browser?.close()]);
    if (dir) fs.rmSync(dir, { recursive: true, force: true });
  });

  test('a 40 MB contour stack is read and parsed in the file worker, the page thread stays free', async (t) => {
    const { page, problems } = await openViewer(browser.context, server.url);
    // A ticker on the page's thread: if the parse ran there, no tick could fall inside it.
    const result = await page.evaluate(async () => {
      const ticks = [];
      let on = true;
      const tick = () => {
        ticks.push(performance.now());
        if (on) setTimeout(tick, 0);
      };
      tick();
      const longest = { ms: 0 };
      const observer = new PerformanceObserver((list) => {
        for (const e of list.getEntries()) longest.ms = Math.max(longest.ms, e.duration);
      });
      observer.observe({ type: 'longtask' });
      const s = await window.brainforest.loadContours('/out/contours/big.json');
      on = false;
      observer.disconnect();
      const { postedAt, receivedAt } = s.parsing.last;
      return {
        stacks: s.stacks,
        parsing: s.parsing,
        ticksDuring: ticks.filter((x) => x > postedAt && x < receivedAt).length,
        longestTaskMs: longest.ms,
      };
    });
    const p = result.parsing;
    t.diagnostic(
      `${(p.last.bytes / 1e6).toFixed(1)} MB parsed in ${p.last.ms.toFixed(0)} ms in the worker; ` +
        `${result.ticksDuring} page ticks meanwhile; longest page task ${result.longestTaskMs.toFixed(0)} ms`,
    );
    assert.ok(big.text.length > 30e6, `the fixture is ${big.text.length} bytes`);
    assert.deepEqual(result.stacks, [
      {
        name: 'big',
        sections: big.expected.sections,
        contours: big.expected.contours,
        points: big.expected.points,
      },
    ]);
    assert.equal(p.count, 1);
    assert.equal(p.last.kind, 'contours');
    assert.equal(p.last.bytes, big.text.length, 'the worker read the whole file');
    assert.equal(p.last.scope, 'DedicatedWorkerGlobalScope', 'parsed in a worker');
    assert.ok(result.ticksDuring > 0, 'the page thread ran while the worker parsed');
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('text, bad files and missing URLs go through the worker with the same messages', async () => {
    const { page } = await openViewer(browser.context, server.url);
    const s = await page.evaluate((text) => window.brainforest.loadContours(text), tube.text);
    assert.equal(s.stacks[0].contours, tube.expected.contours);
    assert.equal(s.parsing.last.scope, 'DedicatedWorkerGlobalScope');
    const bad = await page.evaluate(() =>
      window.brainforest.loadContours('{"format": "nope"}', { name: 'broken' }).catch((e) => e.message),
    );
    assert.match(bad, /^broken: /);
    const missing = await page.evaluate(() =>
      window.brainforest.loadContours('/out/contours/nothing.json').catch((e) => e.message),
    );
    assert.match(missing, /nothing\.json: HTTP 404/);
    const after = await page.evaluate(() => window.brainforest.stats());
    assert.equal(after.stacks[0].name, tube.expected.name, 'the stack shown stays');
    await page.close();
  });

  test('anatomy.json and macro_elements.json are fetched, parsed and checked in the file worker', async () => {
    const dirUrl = '/out/layout';
    const { page, problems } = await openViewer(
      browser.context,
      `${server.url}?watchPageIo&model=${dirUrl}/pial.glb,${dirUrl}/white.glb`,
    );
    const size = (f) => fs.readFileSync(path.join(out, 'layout', f), 'utf8').length;
    const files = {
      anatomy: { url: `${dirUrl}/anatomy/anatomy.json`, bytes: size('anatomy/anatomy.json') },
      macroElements: {
        url: `${dirUrl}/macro_elements/macro_elements.json`,
        bytes: size('macro_elements/macro_elements.json'),
      },
    };
    // At start both were found next to the glbs and loaded: anatomy.json first, then the MEs.
    const start = await page.evaluate(() => window.brainforest.stats());
    assert.equal(start.anatomy.gyri, layout.anatomy.gyri.length);
    assert.equal(start.macroElements.macroElements, layout.macroElements.length);
    assert.equal(start.parsing.count, 2);
    assert.deepEqual(
      { kind: start.parsing.last.kind, label: start.parsing.last.label, bytes: start.parsing.last.bytes },
      { kind: 'macroElements', label: files.macroElements.url, bytes: files.macroElements.bytes },
    );
    assert.equal(start.parsing.last.scope, 'DedicatedWorkerGlobalScope');
    // Loaded again through the API: each parse recorded, in the worker, the whole file read there.
    let count = start.parsing.count;
    for (const [kind, { url, bytes }] of Object.entries(files)) {
      const load = kind === 'anatomy' ? 'loadAnatomy' : 'loadMacroElements';
      const p = await page.evaluate(
        async ([load, url]) => {
          await window.brainforest[load](url);
          return window.brainforest.stats().parsing;
        },
        [load, url],
      );
      count += 1;
      assert.equal(p.count, count, kind);
      assert.deepEqual(
        { kind: p.last.kind, label: p.last.label, bytes: p.last.bytes },
        { kind, label: url, bytes },
      );
      assert.equal(p.last.scope, 'DedicatedWorkerGlobalScope', `${kind} parsed in a worker`);
    }
    assert.equal((await page.evaluate(() => window.brainforest.macroElements())).length, 20);
    assert.equal(
      (await page.evaluate(() => window.brainforest.anatomy())).gyri.length,
      layout.anatomy.gyri.length,
    );
    // The page's own thread never fetched either file (HEAD probes aside) nor parsed its text.
    const io = await page.evaluate(() => window.__pageIo);
    assert.ok(io, 'the page I/O watcher ran');
    assert.deepEqual(
      io.gets.filter((u) => /(anatomy|macro_elements)\.json/.test(u)),
      [],
    );
    assert.deepEqual(
      io.parsed.filter((t) => /brainforest-(anatomy|macro-elements)/.test(t)),
      [],
    );
    assert.deepEqual(problems, []);
    // The messages the page gave when it read the files itself, now from the worker.
    const refused = (url) =>
      page.evaluate(
        (u) =>
          window.brainforest.loadAnatomy(u).then(
            () => null,
            (e) => e.message,
          ),
        url,
      );
    assert.equal(
      await refused(`${dirUrl}/wrong.json`),
      `${dirUrl}/wrong.json: format: expected "brainforest-anatomy", got "x"`,
    );
    assert.match(await refused(`${dirUrl}/truncated.json`), /^\/out\/layout\/truncated\.json: not JSON \(/);
    assert.equal(
      await refused(`${dirUrl}/nothing.json`),
      `${dirUrl}/nothing.json: could not fetch (HTTP 404)`,
    );
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.equal(s.error, `${dirUrl}/nothing.json: could not fetch (HTTP 404)`);
    assert.equal(s.anatomy.source, files.anatomy.url, 'the anatomy shown stays');
    assert.equal(s.parsing.count, count, 'a refused file is no parse');
    await page.close();
  });

  test('no debug hook without ?debug', async () => {
    const { page } = await openViewer(browser.context, server.url);
    assert.equal(await page.evaluate(() => window.brainforest.debug), undefined);
    await page.close();
  });

  for (const how of ['abort', 'error']) {
    test(`the curvature worker killed (${how}): the page says so, restarts it, and answers as before`, async () => {
      const { page } = await openViewer(
        browser.context,
        `${server.url}?debug&model=/out/surfaces/sphere.glb`,
      );
      const before = await recomputeAndCut(page);
      assert.ok(before.cut.length > 0);
      const killed = await page.evaluate((how) => window.brainforest.debug.killWorker('surfaces', how), how);
      assert.deepEqual(
        { running: killed.running, starts: killed.starts, deaths: killed.deaths },
        { running: true, starts: 2, deaths: 1 },
      );
      const message = await errorText(page);
      assert.match(
        message,
        how === 'abort'
          ? /the curvature worker stopped: the WASM core aborted in debugKill\. A new one was started; try again\./
          : /the curvature worker stopped: .*debugKill: an uncaught error in the worker.*A new one was started/,
      );
      assert.ok(await page.isVisible('#error'));
      assert.equal((await page.evaluate(() => window.brainforest.stats())).error, message);
      // The new worker got the surface again: the same request, the same numbers.
      const again = await recomputeAndCut(page);
      assert.deepEqual(again, before);
      const s = await page.evaluate(() => window.brainforest.stats());
      assert.equal(s.error, null, 'the next request cleared the message');
      assert.equal(await page.isVisible('#error'), false);
      assert.equal(s.workers.surfaces.deaths, 1);
      await page.close();
    });
  }

  test('a request waiting in the worker when its core dies fails with the message; the next one works', async () => {
    const { page } = await openViewer(browser.context, `${server.url}?debug&model=/out/surfaces/sphere.glb`);
    const before = await recomputeAndCut(page);
    // The kill is posted first, so the recompute's request is still queued in the worker when it dies.
    const failed = await page.evaluate(async () => {
      const bf = window.brainforest;
      const kill = bf.debug.killWorker('surfaces', 'abort');
      const r = bf.recompute(2).then(
        () => null,
        (e) => e.message,
      );
      await kill;
      return r;
    });
    assert.match(failed, /^the curvature worker stopped: the WASM core aborted in debugKill\./);
    assert.equal(await errorText(page), failed);
    assert.deepEqual(await recomputeAndCut(page), before);
    await page.close();
  });

  test('the model worker killed: restarted with the model, the same section after', async () => {
    const { page } = await openViewer(browser.context, `${server.url}?debug&mode=model`);
    const plane = meridianPlane(0.6);
    const cut = (plane) =>
      page.evaluate(async (plane) => {
        const r = await window.brainforest.sliceModel(plane);
        return { area: r.area_mm2, elements: r.elements, polygons: r.polygons.length };
      }, plane);
    const before = await cut(plane);
    assert.ok(before.area > 0);
    const killed = await page.evaluate(() => window.brainforest.debug.killWorker('model', 'abort'));
    assert.equal(killed.deaths, 1);
    assert.match(await errorText(page), /the model worker stopped: the WASM core aborted/);
    // Asked at once: the new worker reloads the model first.
    assert.deepEqual(await cut(plane), before);
    const located = await page.evaluate(() => window.brainforest.locate([0, 41.5 * Math.sin(1.0), 0]));
    assert.equal(typeof located.fe, 'number');
    assert.equal((await page.evaluate(() => window.brainforest.stats())).error, null);
    await page.close();
  });

  test('the file worker killed: the next stack parses', async () => {
    const { page } = await openViewer(browser.context, `${server.url}?debug`);
    await page.evaluate((text) => window.brainforest.loadContours(text), tube.text);
    const killed = await page.evaluate(() => window.brainforest.debug.killWorker('files', 'abort'));
    assert.equal(killed.starts, 2);
    assert.match(await errorText(page), /the file worker stopped: the WASM core aborted/);
    const s = await page.evaluate((text) => window.brainforest.loadContours(text), tube.text);
    assert.equal(s.stacks[0].contours, tube.expected.contours);
    assert.equal(s.error, null);
    await page.close();
  });
});
