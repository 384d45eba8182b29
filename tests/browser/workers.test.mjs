// The viewer's workers in headless Chromium (issue 19): a big contour stack (~40 MB, made here) is
// read and parsed in the file worker, not on the page's thread, and a worker whose WASM core dies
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

describe('viewer workers', () => {
  let dir, out, server, browser;
  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-workers-'));
    out = path.join(dir, 'out');
    fs.mkdirSync(path.join(out, 'contours'), { recursive: true });
    fs.writeFileSync(path.join(out, 'contours', 'big.json'), big.text);
    fs.mkdirSync(path.join(out, 'surfaces'));
    makeSurfaceGlb(path.join(out, 'surfaces'), 'sphere', icosphere(20, 4));
    makeSectorModel(out, { spans: 16 });
    [server, browser] = await Promise.all([startServer({ outDir: out }), launchBrowser()]);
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
