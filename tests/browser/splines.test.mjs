// The viewer's spline patch in headless Chromium: an analytic sphere patch fitted in WASM in the
// page (showPatch), its iso-lines counted in stats() and in the drawn three.js geometry, mesh
// vertices read back through page.evaluate lying on the analytic sphere within the fit residual;
// a SPLINE.json loaded by URL (loadSpline); bad splines showing a readable error in the page.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { loadBrainForest } from '../../wasm/brainforest_node.mjs';
import { splineToJson } from '../../wasm/brainforest_api.mjs';
import { launchBrowser, openViewer, startServer } from '../support/browser.mjs';
import { countNonBackground, decodePng } from '../support/png.mjs';

const kRadius = 10;
const sphere = (theta, phi) => [
  kRadius * Math.sin(theta) * Math.cos(phi),
  kRadius * Math.sin(theta) * Math.sin(phi),
  kRadius * Math.cos(theta),
];
const linspace = (a, b, n) => Array.from({ length: n }, (_, i) => a + ((b - a) * i) / (n - 1));

// Sphere patch: colatitude 0.4..1.4 along u, longitude 0.2..1.7 along v, nested [n][m][3].
function spherePatch() {
  const u = linspace(0.4, 1.4, 40);
  const v = linspace(0.2, 1.7, 45);
  return { u, v, values: u.map((a) => v.map((b) => sphere(a, b))), dim: 3, relativeSmoothing: 0.01 };
}

describe('viewer: spline patches', () => {
  let server;
  let browser;
  let outDir;
  let splineJson;
  before(async () => {
    outDir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-out-splines-'));
    // A SPLINE.json for loadSpline, fitted by the Node build of the core (a height field).
    const bf = await loadBrainForest();
    const u = Float64Array.from(linspace(-2, 2, 30));
    const v = Float64Array.from(linspace(-1, 1, 20));
    const z = new Float64Array(u.length * v.length);
    u.forEach((a, i) => v.forEach((b, j) => (z[i * v.length + j] = Math.exp(-(a * a + b * b)))));
    splineJson = splineToJson(bf.fitGridSurface(u, v, z, 1, { smoothing: 1e-4 }));
    fs.writeFileSync(path.join(outDir, 'bump.json'), JSON.stringify(splineJson));
    [server, browser] = await Promise.all([startServer({ outDir }), launchBrowser()]);
  });
  after(async () => {
    await Promise.all([server?.close(), browser?.close()]);
    fs.rmSync(outDir, { recursive: true, force: true });
  });

  test('showPatch fits a sphere patch in WASM: iso-lines, knots, vertices on the sphere', async (t) => {
    const { page, problems } = await openViewer(browser.context, server.url);
    const empty = countNonBackground(decodePng(await page.locator('#canvas3d').screenshot()));
    const stats = await page.evaluate(
      (data) => window.brainforest.showPatch(data, { name: 'sphere' }),
      spherePatch(),
    );
    const p = stats.patch;
    t.diagnostic(
      `fit ${stats.timings.lastFitMs.toFixed(1)} ms, draw ${stats.timings.lastPatchMs.toFixed(1)} ms`,
    );
    assert.equal(stats.error, null);
    assert.equal(p.name, 'sphere');
    assert.deepEqual(p.degree, [3, 3]);
    assert.equal(p.dim, 3);
    assert.ok(p.knotsU >= 8 && p.knotsV >= 8, `${p.knotsU} x ${p.knotsV} knots`);
    assert.equal(p.coefficients, (p.knotsU - 4) * (p.knotsV - 4));
    assert.ok(p.residual > 0);
    // 11 + 11 iso-lines by default, in stats and in the drawn LineSegments.
    assert.deepEqual(p.isoLines, { u: 11, v: 11, total: 22, samples: p.isoLines.samples });
    assert.equal(p.drawn.isoLines, 22);
    assert.equal(p.drawn.isoSegments, 22 * (p.isoLines.samples - 1));
    assert.equal(p.drawn.vertices, p.vertices);
    assert.equal(p.drawn.triangles, p.triangles);

    // Vertices of the drawn mesh: on the sphere and at the analytic point of their (u, v), within
    // sqrt(F) (every datum is within sqrt(F) of the fit) plus float32 rounding.
    const bound = Math.sqrt(p.residual) + 1e-4;
    const picks = [0, 1, 777, Math.floor(p.vertices / 2), p.vertices - 1];
    const vertices = await page.evaluate((ids) => ids.map((i) => window.brainforest.patchVertex(i)), picks);
    for (const [k, vertex] of vertices.entries()) {
      assert.ok(vertex, `vertex ${picks[k]} missing`);
      const [x, y, z] = vertex.position;
      assert.ok(Math.abs(Math.hypot(x, y, z) - kRadius) <= bound, `vertex ${picks[k]} off the sphere`);
      const truth = sphere(...vertex.uv);
      const d = Math.hypot(x - truth[0], y - truth[1], z - truth[2]);
      assert.ok(d <= bound, `vertex ${picks[k]} at uv ${vertex.uv}: ${d} from the analytic point > ${bound}`);
    }
    assert.deepEqual(
      vertices[0].uv.map((a) => Math.round(a * 1e6) / 1e6),
      [0.4, 0.2],
      'vertex 0 is the domain corner',
    );
    assert.equal(await page.evaluate(() => window.brainforest.patchVertex(1e9)), null);

    // Other iso-line counts.
    const again = await page.evaluate(
      (data) => window.brainforest.showPatch(data, { isoLines: [5, 7] }),
      spherePatch(),
    );
    assert.deepEqual([again.patch.isoLines.total, again.patch.drawn.isoLines], [12, 12]);

    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const lit = countNonBackground(decodePng(await page.locator('#canvas3d').screenshot()));
    assert.ok(lit > empty + 1000, `the patch draws pixels (${lit} vs ${empty} before)`);
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('loadSpline draws a SPLINE.json from a URL', async () => {
    const { page, problems } = await openViewer(browser.context, server.url);
    const stats = await page.evaluate(() => window.brainforest.loadSpline('/out/bump.json'));
    assert.equal(stats.patch.name, 'bump');
    assert.equal(stats.patch.knotsU, splineJson.knots_u.length);
    assert.equal(stats.patch.knotsV, splineJson.knots_v.length);
    assert.equal(stats.patch.dim, 1);
    assert.ok(
      Math.abs(stats.patch.residual - splineJson.residual) <= 1e-12 * Math.max(1, splineJson.residual),
    );
    // A height field is drawn as (u, v, z(u, v)): z of the bump within sqrt(F) + float32 rounding.
    const bound = Math.sqrt(splineJson.residual) + 1e-5;
    for (const i of [0, 100, 2000, stats.patch.vertices - 1]) {
      const { position, uv } = await page.evaluate((k) => window.brainforest.patchVertex(k), i);
      assert.ok(Math.abs(position[0] - uv[0]) < 1e-5 && Math.abs(position[1] - uv[1]) < 1e-5);
      assert.ok(Math.abs(position[2] - Math.exp(-(uv[0] ** 2 + uv[1] ** 2))) <= bound, `vertex ${i}`);
    }
    assert.equal(await page.isVisible('#error'), false);
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('a bad spline shows a readable error and keeps the patch shown', async () => {
    const { page } = await openViewer(browser.context, server.url);
    await page.evaluate(() => window.brainforest.loadSpline('/out/bump.json'));
    const bad = [
      [
        { ...splineJson, coefficients: splineJson.coefficients.slice(2) },
        /^spline: SPLINE.json: spline.coefficients has \d+ numbers, expected \d+/,
      ],
      [
        { ...splineJson, knots_u: [...splineJson.knots_u].reverse() },
        /^spline: evaluateSurfaceGrid: spline.knotsU: knots must be non-decreasing/,
      ],
      [{ ...splineJson, knots_v: undefined }, /^spline: SPLINE.json: missing key "knots_v"/],
      [{ ...splineJson, dim: 2 }, /dim must be 1 or 3, got 2/],
    ];
    for (const [json, pattern] of bad) {
      const message = await page.evaluate(
        (text) =>
          window.brainforest.loadSpline(text).then(
            () => null,
            (e) => e.message,
          ),
        JSON.stringify(json),
      );
      assert.match(message ?? 'no error', pattern);
      assert.equal(await page.isVisible('#error'), true);
      assert.match(await page.textContent('#error'), pattern);
      const stats = await page.evaluate(() => window.brainforest.stats());
      assert.equal(stats.error, message);
      assert.equal(stats.patch.name, 'bump', 'the earlier patch is still shown');
    }
    const notJson = await page.evaluate(() =>
      window.brainforest.loadSpline('{"degree": [3, 3],').then(
        () => null,
        (e) => e.message,
      ),
    );
    assert.match(notJson, /SPLINE.json: not valid JSON/);
    const missing = await page.evaluate(() =>
      window.brainforest.loadSpline('/out/none.json').then(
        () => null,
        (e) => e.message,
      ),
    );
    assert.match(missing, /HTTP 404/);
    const badGrid = await page.evaluate(() =>
      window.brainforest
        .showPatch({ u: [0, 1, 2, 3], v: [0, 1, 2, 3], values: [1, 2, 3], dim: 1, smoothing: 0 })
        .then(
          () => null,
          (e) => e.message,
        ),
    );
    assert.match(badGrid, /^patch: fitGridSurface: values has 3 numbers, expected 16/);
    // A good load clears the error.
    await page.evaluate(() => window.brainforest.loadSpline('/out/bump.json'));
    assert.equal(await page.isVisible('#error'), false);
    await page.close();
  });
});
