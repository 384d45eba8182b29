// Shared set-up of the surface viewer's browser tests (tests/browser/surfaces_*.test.mjs): a suite's
// server and browser on an out/ folder of glbs made at test time, the two analytic glbs most of them
// open (tests/support/surface_fixtures.mjs), and the small helpers that read back what the page holds.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before } from 'node:test';

import { launchBrowser, openViewer, startServer } from './browser.mjs';
import { dentedSphere, icosphere, kDent, makeSurfaceGlb } from './surface_fixtures.mjs';

export const kRadius = 20;

// In the current describe: before its tests, a new temporary folder in which `make(dir)` writes the
// glbs (its result is `fixtures`), tools/serve.mjs serving it as out/, and Chromium; after them, all
// three gone.  With `outDir`, that folder is served as it is (nothing made, nothing removed).
// Returns {dir, fixtures, server, browser, open(query)}, filled in by the before hook.
export function viewerSuite({ prefix = 'bf-surfaces-', make = () => ({}), outDir } = {}) {
  const suite = {
    open: (query = '') => openViewer(suite.browser.context, suite.server.url + query),
  };
  before(async () => {
    if (!outDir) {
      suite.dir = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
      suite.fixtures = await make(suite.dir);
    }
    [suite.server, suite.browser] = await Promise.all([
      startServer({ outDir: outDir ?? suite.dir }),
      launchBrowser(),
    ]);
  });
  after(async () => {
    await Promise.all([suite.server?.close(), suite.browser?.close()]);
    if (suite.dir) fs.rmSync(suite.dir, { recursive: true, force: true });
  });
  return suite;
}

// out/sphere.glb (an icosphere of level 5 and radius kRadius) and out/dented.glb (the sphere with
// kDent's Gaussian dent), by the native CLI: -> {sphere, dented}, each makeSurfaceGlb's result.
export const makeSphereAndDent = (dir) => ({
  sphere: makeSurfaceGlb(dir, 'sphere', icosphere(kRadius, 5)),
  dented: makeSurfaceGlb(dir, 'dented', dentedSphere(kDent, 5)),
});

// Typed arrays do not survive page.evaluate; these copy what a test reads back into plain arrays.
export const readMesh = (page, name) =>
  page.evaluate((name) => {
    const d = window.brainforest.meshData(name);
    const metrics = Object.fromEntries(Object.entries(d.metrics).map(([k, v]) => [k, Array.from(v)]));
    return { positions: Array.from(d.positions), indices: Array.from(d.indices), metrics, extras: d.extras };
  }, name);

export function minMax(values) {
  let [lo, hi] = [Infinity, -Infinity];
  for (const x of values) [lo, hi] = [Math.min(lo, x), Math.max(hi, x)];
  return [lo, hi];
}

// Rendering is on demand; two frames make sure the last change reached the canvas.
export const frames = (page) =>
  page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

// loadModel(url) of a bad file on a page showing only the surface `shown`: it rejects with a message
// matching `words`, the page shows that message, and the shown surface stays.
export async function expectRefusedGlb(page, url, words, shown = 'sphere') {
  const message = await page.evaluate(
    (url) =>
      window.brainforest.loadModel(url).then(
        () => null,
        (e) => e.message,
      ),
    url,
  );
  assert.match(message ?? '', words, url);
  assert.equal(await page.isVisible('#error'), true, url);
  assert.equal(await page.textContent('#error'), message);
  const s = await page.evaluate(() => window.brainforest.stats());
  assert.deepEqual(
    s.surfaces.map((x) => x.name),
    [shown],
    `${url}: the ${shown} stays`,
  );
}

// The surface glbs `brainforest build` wrote into $BF_BUILD_OUT (tools/test.sh runs it there; a glb is
// written only when its surface met every guarantee): {buildOut, builtGlbs, skip}, skip false or why the
// suites on them cannot run.
export function builtSurfaceGlbs() {
  const buildOut = process.env.BF_BUILD_OUT;
  const builtGlbs = buildOut
    ? ['pial', 'white'].filter((n) => fs.existsSync(path.join(buildOut, `${n}.glb`)))
    : [];
  const skip = !buildOut
    ? 'BF_BUILD_OUT is not set'
    : !builtGlbs.length && `${buildOut} has no pial.glb or white.glb (no surface met every guarantee)`;
  return { buildOut, builtGlbs, skip };
}
