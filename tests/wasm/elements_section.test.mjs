// Plane sections, face neighbours, drawer rings and drawing faces of the finite-element model in WASM
// (wasm/elements_api.mjs: section, neighbours, rings, surface) on a model written by the native
// stage from the analytic shell sector (tests/browser/model_fixture.mjs: bf_sector_macro_folder with
// 16 knot spans, then `brainforest elements`).  The section is checked against analytic truth (a
// meridian plane through the centre: the annular sector (rp^2 - rw^2) / 2 (theta1 - theta0), within
// 0.1 %) and against the native `brainforest section` on the same files and planes (the same
// elements, polygons and area: the same C++ compiled twice, equal to 1e-9 relative); neighbours and
// rings against model.json's own neighbour columns; the drawing faces against its face kinds.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { BrainForestError, loadBrainForest } from '../../wasm/brainforest_node.mjs';
import {
  fileNeighbours,
  makeSectorModel,
  meridianArea,
  meridianPlane,
  nativeSection,
} from '../browser/model_fixture.mjs';

let bf, tmp, dir, model, modelJson;
before(async () => {
  bf = await loadBrainForest();
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-wasm-section-'));
  dir = makeSectorModel(tmp, { spans: 16 });
  modelJson = JSON.parse(fs.readFileSync(path.join(dir, 'model.json'), 'utf8'));
  model = bf.loadModel(
    fs.readFileSync(path.join(dir, 'model.json')),
    fs.readFileSync(path.join(dir, 'model.geometry.bin')),
  );
});
after(() => {
  model?.delete();
  fs.rmSync(tmp, { recursive: true, force: true });
});

const planes = [
  { name: 'meridian phi = 0.63 (through the centre)', ...meridianPlane(0.63) },
  { name: 'z = 20', normal: [0, 0, 1], offset: 20 },
  { name: 'oblique', normal: [0.3, -0.5, 0.8], offset: 14.2 },
];

describe('sectionModel in WASM', () => {
  test('a meridian plane cuts the annular sector of analytic area (0.1 %)', () => {
    const { normal, offset } = meridianPlane(0.63);
    const cut = model.section(normal, offset);
    const rel = (cut.area_mm2 - meridianArea) / meridianArea;
    console.log(
      `WASM meridian section ${cut.area_mm2.toFixed(6)} mm2, exact ${meridianArea.toFixed(6)}, rel ${rel.toExponential(2)}`,
    );
    assert.ok(Math.abs(rel) < 1e-3, `relative error ${rel}`);
    // 16 spans cut at every second knot: 8 elements per ME along u, 2 MEs: one column of 16 elements.
    assert.equal(cut.elements.length, 16);
    assert.equal(cut.polygons.starts.length, cut.polygons.element.length + 1);
    assert.equal(cut.polygons.starts.at(-1) * 3, cut.polygons.points.length);
    const sum = cut.elementArea.reduce((a, b) => a + b, 0);
    assert.ok(Math.abs(sum - cut.area_mm2) < 1e-9 * cut.area_mm2);
  });

  for (const plane of planes)
    test(`equals the native brainforest section: ${plane.name}`, () => {
      const cut = model.section(plane.normal, plane.offset);
      const native = nativeSection(dir, plane);
      const rel = Math.abs(cut.area_mm2 - native.area_mm2) / native.area_mm2;
      console.log(
        `${plane.name}: WASM ${cut.area_mm2} mm2, native ${native.area_mm2}, rel diff ${rel.toExponential(2)}, ${cut.elements.length} elements`,
      );
      assert.ok(cut.elements.length > 0);
      assert.ok(rel < 1e-9, `relative difference ${rel}`);
      assert.deepEqual(
        Array.from(cut.elements),
        native.elements.map((e) => e.id),
      );
      native.elements.forEach((e, i) =>
        assert.ok(Math.abs(e.area_mm2 - cut.elementArea[i]) < 1e-9 * e.area_mm2),
      );
      assert.equal(cut.polygons.element.length, native.polygons.length);
      let worst = 0;
      native.polygons.forEach((p, i) => {
        assert.equal(cut.polygons.element[i], p.element);
        const start = cut.polygons.starts[i],
          end = cut.polygons.starts[i + 1];
        assert.equal(3 * (end - start), p.points.length, `polygon ${i}: point count`);
        for (let k = 0; k < p.points.length; ++k)
          worst = Math.max(worst, Math.abs(p.points[k] - cut.polygons.points[3 * start + k]));
      });
      assert.ok(worst < 1e-9, `largest point difference ${worst} mm`);
      assert.deepEqual(
        cut.normal.map((x) => Number(x.toPrecision(12))),
        native.plane.normal.map((x) => Number(x.toPrecision(12))),
      );
    });

  test('a finer resolution is accepted and closer to the analytic area', () => {
    const { normal, offset } = meridianPlane(0.63);
    const coarse = model.section(normal, offset, { resolution: 2 });
    const fine = model.section(normal, offset, { resolution: 8 });
    assert.ok(Math.abs(fine.area_mm2 - meridianArea) <= Math.abs(coarse.area_mm2 - meridianArea));
    assert.equal(
      nativeSection(dir, meridianPlane(0.63), 8).area_mm2.toPrecision(12),
      fine.area_mm2.toPrecision(12),
    );
  });

  test('a plane missing the model cuts nothing', () => {
    const cut = model.section([0, 0, 1], 500);
    assert.equal(cut.area_mm2, 0);
    assert.equal(cut.elements.length, 0);
    assert.equal(cut.polygons.starts.length, 1);
  });

  test('bad arguments are BrainForestErrors', () => {
    const bad = [
      [() => model.section([0, 0], 0), /normal must be 3 finite numbers/],
      [() => model.section([0, 0, 0], 0), /normal must not be zero/],
      [() => model.section([0, NaN, 1], 0), /normal must be 3 finite numbers/],
      [() => model.section('0,0,1', 0), /normal must be 3 finite numbers/],
      [() => model.section([0, 0, 1], Infinity), /offset must be a finite number/],
      [() => model.section([0, 0, 1], 0, { resolution: 0 }), /resolution must be an integer in 1..32/],
      [() => model.section([0, 0, 1], 0, { resolution: 2.5 }), /resolution must be an integer in 1..32/],
      [() => model.section([0, 0, 1], 0, { resoluton: 4 }), /unknown option "resoluton"/],
    ];
    for (const [f, words] of bad)
      assert.throws(f, (e) => e instanceof BrainForestError && words.test(e.message));
  });
});

describe('neighbours and rings in WASM', () => {
  test('neighbours are model.json neighbour columns, rings(1) the element and them', () => {
    const n = modelJson.elements.count;
    for (let fe = 1; fe <= n; ++fe) {
      const expected = fileNeighbours(modelJson, fe);
      const nb = model.neighbours(fe);
      assert.deepEqual(nb.neighbours, expected, `element ${fe}`);
      assert.deepEqual(nb.faces, modelJson.elements.faces.slice(6 * (fe - 1), 6 * fe));
      assert.equal(nb.byDirection['+u'], expected[3]);
      assert.equal(nb.byDirection['-w'], expected[0]);
      const ring = Array.from(model.rings(fe, 1));
      assert.deepEqual(
        ring,
        [fe, ...expected.filter((x) => x)].sort((a, b) => a - b),
        `rings(${fe}, 1)`,
      );
    }
  });

  test('rings(k) is the breadth-first neighbourhood of model.json', () => {
    const bfs = (fe, k) => {
      const seen = new Set([fe]);
      let front = [fe];
      for (let r = 0; r < k; ++r) {
        const next = [];
        for (const e of front)
          for (const x of fileNeighbours(modelJson, e)) if (x && !seen.has(x)) (seen.add(x), next.push(x));
        front = next;
      }
      return [...seen].sort((a, b) => a - b);
    };
    for (const fe of [1, 37, 100, 256])
      for (const k of [0, 2, 3])
        assert.deepEqual(Array.from(model.rings(fe, k)), bfs(fe, k), `rings(${fe}, ${k})`);
  });

  test('bad ids are BrainForestErrors', () => {
    assert.throws(() => model.neighbours(0), /neighbours: 0 is not an element id \(1..256\)/);
    assert.throws(() => model.neighbours(257), /not an element id/);
    assert.throws(() => model.rings(1.5, 1), /rings: 1.5 is not an element id/);
    assert.throws(() => model.rings(1, -1), /number of rings must be an integer/);
  });
});

describe('drawing faces in WASM', () => {
  test('the boundary surface has the faces model.json marks white, pial or border', () => {
    const boundaryFaces = modelJson.elements.faces.filter((k) => k !== 0).length;
    const fine = model.surface();
    assert.equal(fine.indices.length, boundaryFaces * 18 * 3);
    assert.equal(fine.positions.length, boundaryFaces * 16 * 3);
    assert.equal(fine.element.length, boundaryFaces * 16);
    const coarse = model.surface({ detail: 1 });
    assert.equal(coarse.indices.length, boundaryFaces * 6);
    const drawer = model.surface({ elements: new Int32Array([5, 6]), boundaryOnly: false });
    assert.equal(drawer.indices.length, 2 * 6 * 18 * 3);
    assert.deepEqual(new Set(drawer.element), new Set([5, 6]));
    assert.throws(() => model.surface({ detail: 2 }), /detail must be 1 or 3/);
    assert.throws(() => model.surface({ elements: new Int32Array([0]) }), /surface: 0 is not an element id/);
  });
});
