// The surface viewer in headless Chromium (thesis Chapter III, Mesh Viewer), on glbs made at test
// time from analytic meshes by the native CLI (tests/support/surface_viewer.mjs): loading a surface
// glb (counts, vertices on the sphere, no request off the viewer's server), every colour map drawn
// with a legend whose range is the attribute's (full, robust, fixed), and the hover readout.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { decodePng } from '../support/png.mjs';
import {
  frames,
  kRadius,
  makeSphereAndDent,
  minMax,
  readMesh,
  viewerSuite,
} from '../support/surface_viewer.mjs';

const kMaps = ['shape_index', 'curvedness', 'mean', 'gauss', 'region'];
const kAttributeOf = {
  shape_index: '_shape_index',
  curvedness: '_curvedness',
  mean: '_mean',
  gauss: '_gauss',
  region: '_region_type',
};

describe('viewer: surfaces', () => {
  const suite = viewerSuite({ make: makeSphereAndDent });

  test('loads a surface glb: counts, vertices on the sphere, no errors', async (t) => {
    t.diagnostic(
      suite.fixtures.sphere.native
        ? 'glbs written by the native CLI (brainforest curvature --out X.glb)'
        : 'the CLI writes no .glb yet: glbs assembled from the CLI per-vertex PLY (uncompressed, no Draco)',
    );
    // Every request stays on the viewer's server (the Draco decoder included): no CDN.
    const foreign = [];
    const watch = (request) => {
      const url = request.url();
      if (!url.startsWith(suite.server.url) && !/^(blob|data):/.test(url)) foreign.push(url);
    };
    suite.browser.context.on('request', watch);
    const { page, problems } = await suite.open();
    const framesBefore = await page.evaluate(() => window.brainforest.stats().frames);
    const r = await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    suite.browser.context.off('request', watch);
    assert.deepEqual(foreign, []);
    // Icosphere of level 5: 10 * 4^5 + 2 vertices, 20 * 4^5 triangles.
    assert.deepEqual(r, { surfaces: [{ name: 'sphere', vertices: 10242, triangles: 20480 }] });
    const s = await page.evaluate(() => window.brainforest.stats());
    t.diagnostic(
      `sphere glb loaded in ${s.timings.lastModelLoadMs.toFixed(0)} ms, shown in ${s.timings.lastModelShowMs.toFixed(0)} ms`,
    );
    assert.equal(s.surfaces[0].rings, 2);
    assert.equal(s.error, null);
    // One frame per load: the camera fit and the colours each ask for one, and a frame of a cortex
    // costs seconds on SwiftShader.  No anatomy.json here, so no anatomy either.
    assert.equal(s.frames - framesBefore, 1);
    assert.equal(s.anatomy, null);
    const mesh = await readMesh(page, 'sphere');
    let worst = 0;
    for (let i = 0; i < mesh.positions.length; i += 3)
      worst = Math.max(worst, Math.abs(Math.hypot(...mesh.positions.slice(i, i + 3)) - kRadius));
    // float32 (and Draco's position quantization, if any) keep vertices within 0.01 mm.
    assert.ok(worst < 0.01, `vertex off the sphere by ${worst} mm`);
    assert.match(await page.textContent('#surface-body'), /sphere\s*10,242\s*20,480\s*2/);
    assert.equal(await page.isVisible('#legend'), true);
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('every colour map draws, with a legend whose range is the attribute', async (t) => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    const mesh = await readMesh(page, 'dented');
    const shots = {};
    for (const map of kMaps) {
      const legend = await page.evaluate((map) => window.brainforest.setColorMap(map), map);
      assert.equal(legend.map, map);
      const values = mesh.metrics[kAttributeOf[map]];
      if (map === 'region') {
        // Categorical legend: the four types, with the attribute's vertex counts.
        const counts = [0, 0, 0, 0];
        for (const x of values) ++counts[x];
        assert.deepEqual(legend.counts, counts);
        const items = await page.$$eval('#legend-categories li', (li) => li.map((x) => x.textContent));
        assert.equal(items.length, 4);
        ['plain', 'protrusion', 'depression', 'saddle'].forEach((name, i) =>
          assert.ok(
            items[i].startsWith(name) && items[i].includes(counts[i].toLocaleString('en-US')),
            items[i],
          ),
        );
        assert.equal(await page.isVisible('#legend-bar'), false);
      } else {
        // The legend's min/max are the file's metric_ranges, which are the attribute's extremes up to
        // the file's quantization (Draco: a grid of 2^bits - 1 steps over [min, max]) and float32.
        const key = kAttributeOf[map].toUpperCase();
        const [lo, hi] = minMax(values);
        assert.deepEqual(legend.range, mesh.extras.metric_ranges[key]);
        const bits = mesh.extras.quantization_bits?.[key];
        const tolerance =
          (bits ? (hi - lo) / (2 ** bits - 1) : 0) + 1e-7 * Math.max(Math.abs(lo), Math.abs(hi));
        assert.ok(Math.abs(legend.range[0] - lo) <= tolerance, `${map} min ${legend.range[0]} vs ${lo}`);
        assert.ok(Math.abs(legend.range[1] - hi) <= tolerance, `${map} max ${legend.range[1]} vs ${hi}`);
        assert.equal(Number(await page.getAttribute('#legend-min', 'data-value')), legend.range[0]);
        assert.equal(Number(await page.getAttribute('#legend-max', 'data-value')), legend.range[1]);
        assert.ok((await page.textContent('#legend-title')).includes(legend.label));
        if (legend.units) assert.ok((await page.textContent('#legend-title')).includes(legend.units));
        assert.equal(await page.isVisible('#legend-bar'), true);
      }
      await frames(page);
      shots[map] = decodePng(await page.locator('#canvas3d').screenshot());
    }
    // Each map colours the surface differently: pairwise, a good share of pixels change.
    const changed = (a, b) => {
      let n = 0;
      for (let i = 0; i < a.data.length; i += a.channels)
        if (
          Math.abs(a.data[i] - b.data[i]) +
            Math.abs(a.data[i + 1] - b.data[i + 1]) +
            Math.abs(a.data[i + 2] - b.data[i + 2]) >
          30
        )
          ++n;
      return n / (a.width * a.height);
    };
    for (let i = 0; i < kMaps.length; ++i)
      for (let j = i + 1; j < kMaps.length; ++j) {
        const f = changed(shots[kMaps[i]], shots[kMaps[j]]);
        t.diagnostic(`${kMaps[i]} vs ${kMaps[j]}: ${(100 * f).toFixed(1)} % of pixels differ`);
        assert.ok(f > 0.005, `${kMaps[i]} and ${kMaps[j]} look the same (${f})`);
      }
    // The robust range: the 2nd and 98th percentiles of the attribute (nearest rank), and a fixed one.
    const sorted = Float64Array.from(mesh.metrics._gauss).sort();
    const rank = (q) => sorted[Math.round(q * (sorted.length - 1))];
    const robust = await page.evaluate(() => window.brainforest.setColorMap('gauss', { range: 'robust' }));
    assert.deepEqual(robust.range, [rank(0.02), rank(0.98)]);
    assert.equal(robust.rangeMode, 'robust');
    assert.match(await page.textContent('#legend-title'), /2–98 %/);
    assert.equal(await page.isChecked('#robust-toggle'), true);
    const fixed = await page.evaluate(() => window.brainforest.setColorMap('mean', { range: [-0.1, 0.1] }));
    assert.deepEqual(fixed.range, [-0.1, 0.1]);
    const full = await page.evaluate(() => window.brainforest.setColorMap('mean', { range: 'full' }));
    assert.deepEqual(full.range, mesh.extras.metric_ranges._MEAN);
    // An unknown map is an error in the page.
    const message = await page.evaluate(() => {
      try {
        window.brainforest.setColorMap('rainbow');
      } catch (e) {
        return e.message;
      }
      return null;
    });
    assert.match(message, /unknown colour map "rainbow"/);
    assert.match(await page.textContent('#error'), /rainbow/);
    await page.close();
  });

  test('the hover readout shows the value under the cursor', async () => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    await page.evaluate(() => window.brainforest.setColorMap('curvedness'));
    // The vertex nearest the camera's side of the sphere, projected to the screen.
    const mesh = await readMesh(page, 'sphere');
    await page.evaluate(() => window.brainforest.view([0, 0, 1]));
    let top = 0;
    for (let v = 0; v < mesh.positions.length / 3; ++v)
      if (mesh.positions[3 * v + 2] > mesh.positions[3 * top + 2]) top = v;
    const at = await page.evaluate(
      (p) => window.brainforest.project(p),
      mesh.positions.slice(3 * top, 3 * top + 3),
    );
    await page.mouse.move(at.x, at.y);
    await page.waitForSelector('#hover-readout:not([hidden])');
    const hover = await page.evaluate(() => window.brainforest.stats().hover);
    assert.equal(hover.map, 'curvedness');
    // The hit triangle's corner nearest the cursor: the vertex under it or a neighbour of it.
    const p = mesh.positions.slice(3 * hover.vertex, 3 * hover.vertex + 3);
    assert.ok(
      Math.hypot(...p.map((x, c) => x - mesh.positions[3 * top + c])) < 1.5,
      `hovered vertex ${hover.vertex}`,
    );
    assert.equal(hover.value, mesh.metrics._curvedness[hover.vertex]);
    const text = await page.textContent('#hover-readout');
    assert.ok(
      text.includes('curvedness') && text.includes('1/mm') && text.includes(`vertex ${hover.vertex}`),
      text,
    );
    // Curvedness of a sphere of radius 20 mm is 1/20 /mm: the readout shows 0.05.
    assert.match(text, /curvedness 0\.05\d* 1\/mm/);
    await page.close();
  });
});
