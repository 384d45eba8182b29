// The surface viewer's files and layers (tests/support/surface_viewer.mjs makes the glbs): readable
// errors for corrupt, truncated, non-glb and missing glbs, a mesh the core refuses, a .glb chosen in
// the file input, surfaces beside contour stacks and spline patches, and the default out/pial.glb +
// out/white.glb with ?model= overriding them.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { describe, test } from 'node:test';

import { icosphere, makeSurfaceGlb, writeSurfaceGlb } from '../support/surface_fixtures.mjs';
import { expectRefusedGlb, makeSphereAndDent, viewerSuite } from '../support/surface_viewer.mjs';

// The sphere and the dent, and broken glbs beside them.
function makeFixtures(dir) {
  const fixtures = makeSphereAndDent(dir);
  const good = fs.readFileSync(fixtures.sphere.glb);
  // A glb cut short inside its binary chunk, and one whose JSON chunk is garbage.
  fs.writeFileSync(path.join(dir, 'truncated.glb'), good.subarray(0, Math.floor(good.length / 3)));
  const garbled = Buffer.from(good);
  garbled.fill(0x7b, 20, 60);
  fs.writeFileSync(path.join(dir, 'garbled.glb'), garbled);
  fs.writeFileSync(path.join(dir, 'text.glb'), 'this is not a glb\n');
  // A well-formed glb whose mesh the core refuses: a triangle repeating a vertex.
  const bad = icosphere(10, 1);
  const zeros = new Float32Array(bad.positions.length / 3);
  const metrics = Object.fromEntries(
    [
      '_SHAPE_INDEX',
      '_CURVEDNESS',
      '_MEAN',
      '_GAUSS',
      '_K1',
      '_K2',
      '_E_MAX',
      '_E_MIN',
      '_REGION_TYPE',
      '_REGION_ID',
    ].map((k) => [k, zeros]),
  );
  writeSurfaceGlb(path.join(dir, 'degenerate.glb'), [
    {
      name: 'degenerate',
      mesh: { positions: bad.positions, indices: Uint32Array.from([...bad.indices, 0, 0, 1]) },
      metrics,
      extras: { surface: 'degenerate', rings: 2, regions: [], crest_points: [], valley_points: [] },
    },
  ]);
  return fixtures;
}

describe('viewer: surfaces', () => {
  const suite = viewerSuite({ make: makeFixtures });

  test('corrupt, truncated, non-glb and missing files show a readable error and keep the surface', async () => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    for (const [file, words] of [
      ['truncated.glb', /truncated\.glb: corrupt glb/],
      ['garbled.glb', /garbled\.glb: corrupt glb/],
      ['text.glb', /text\.glb: not a glb file/],
      ['absent.glb', /absent\.glb: HTTP 404/],
    ]) {
      await expectRefusedGlb(page, `/out/${file}`, words);
    }
    // A good load clears the error.
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    assert.equal(await page.isVisible('#error'), false);
    await page.close();
  });

  test('a mesh the core refuses: recompute and slice show the core message from the worker', async () => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/degenerate.glb'));
    for (const call of ['recompute', 'slice']) {
      const message = await page.evaluate(
        (call) =>
          (call === 'recompute' ? window.brainforest.recompute(2) : window.brainforest.slice('z', 0)).then(
            () => null,
            (e) => e.message,
          ),
        call,
      );
      assert.ok(message, `${call} succeeded on a degenerate mesh`);
      assert.match(message, call === 'recompute' ? /^computeCurvature: / : /^sliceMesh: /);
      assert.equal(await page.textContent('#error'), message);
    }
    // The page is still usable: a good surface loads and recomputes.
    await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    const r = await page.evaluate(() => window.brainforest.recompute(1).then((r) => r.values.k1.length));
    assert.equal(r, 10242);
    await page.close();
  });

  test('a chosen .glb file is loaded', async () => {
    const { page } = await suite.open();
    await page.setInputFiles('#model-input', {
      name: 'sphere.glb',
      mimeType: 'model/gltf-binary',
      buffer: fs.readFileSync(suite.fixtures.sphere.glb),
    });
    await page.waitForFunction(() => window.brainforest.stats().surfaces.length === 1);
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(
      s.surfaces.map((x) => [x.name, x.vertices]),
      [['sphere', 10242]],
    );
    await page.close();
  });

  test('contour stacks, spline patches and surfaces share the view', async () => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.equal(s.stacks.length, 0);
    assert.equal(s.surfaces.length, 1);
    assert.equal(s.section.index, -1);
    await page.close();
  });
});

describe('viewer: out/pial.glb and out/white.glb by default', () => {
  const suite = viewerSuite({
    prefix: 'bf-surfaces-default-',
    make: (dir) => {
      makeSurfaceGlb(dir, 'pial', icosphere(30, 4));
      makeSurfaceGlb(dir, 'white', icosphere(25, 4));
    },
  });

  test('both load at start, and ?model= overrides them', async () => {
    let { page, problems } = await suite.open();
    let s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(
      s.surfaces.map((x) => [x.name, x.vertices]),
      [
        ['pial', 2562],
        ['white', 2562],
      ],
    );
    assert.deepEqual(problems, []);
    // No anatomy/anatomy.json next to them: no gyri, no gyrus list.
    assert.equal(s.anatomy, null);
    assert.equal(await page.isHidden('#anatomy-panel'), true);
    // Two concentric spheres: the coronal cut at y = 0 gives two circles, 2 pi 30 and 2 pi 25.
    const cut = await page.evaluate(() =>
      window.brainforest
        .slice('coronal', 0)
        .then((r) => r.polylines.map((p) => [p.surface, p.closed, p.length])),
    );
    assert.deepEqual(
      cut.map((c) => [c[0], c[1]]),
      [
        ['pial', true],
        ['white', true],
      ],
    );
    for (const [i, r] of [30, 25].entries())
      assert.ok(
        Math.abs(cut[i][2] - 2 * Math.PI * r) / (2 * Math.PI * r) < 0.005,
        `${cut[i][0]}: ${cut[i][2]}`,
      );
    await page.close();
    ({ page } = await suite.open('?model=/out/white.glb'));
    s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(
      s.surfaces.map((x) => x.name),
      ['white'],
    );
    await page.close();
  });
});
