// The spline stage in WASM under Node: the same fits as the native `brainforest fit-surface` /
// `fit-curve` on the same fixtures (knots exactly, coefficients to 1e-9 relative: an independent
// build of the same core must give the same spline), an analytic sphere patch whose evaluated
// WASM surface lies on the sphere within the fit residual, iso-lines consistent with the surface
// grid, and the JS layer's argument checks (BrainForestError with a readable message).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { BrainForestError, loadBrainForest } from '../../wasm/brainforest_node.mjs';
import { splineFromJson, splineToJson } from '../../wasm/brainforest_api.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const cli = process.env.BF_CLI ?? path.join(repo, 'build/native/native/brainforest');

let bf;
let tmp;
before(async () => {
  bf = await loadBrainForest();
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-wasm-splines-'));
});
after(() => fs.rmSync(tmp, { recursive: true, force: true }));

const linspace = (a, b, n) => Float64Array.from({ length: n }, (_, i) => a + ((b - a) * i) / (n - 1));

// Deterministic pseudo-noise in [-1, 1] (no Math.random: the fixtures must be the same each run).
const wobble = (i, j, d) => Math.sin(12.9898 * i + 78.233 * j + 37.719 * d) * 0.5 + Math.sin(3.1 * i * j + d);

// Grid data from f(u, v) -> number[dim].
function grid(u, v, dim, f) {
  const values = new Float64Array(u.length * v.length * dim);
  for (let i = 0; i < u.length; ++i)
    for (let j = 0; j < v.length; ++j) values.set(f(u[i], v[j], i, j), (i * v.length + j) * dim);
  return { u, v, values, dim };
}

// Sphere of radius R with colatitude theta along u and longitude phi along v.
const kRadius = 10;
const sphere = (theta, phi) => [
  kRadius * Math.sin(theta) * Math.cos(phi),
  kRadius * Math.sin(theta) * Math.sin(phi),
  kRadius * Math.cos(theta),
];

let fileCount = 0;
function runNative(args, input) {
  assert.ok(
    fs.existsSync(cli),
    `native CLI missing at ${cli}: build it (tools/build.sh native) or set BF_CLI`,
  );
  const file = path.join(tmp, `input${fileCount}.json`);
  const out = path.join(tmp, `spline${fileCount++}.json`);
  fs.writeFileSync(file, JSON.stringify(input));
  const r = spawnSync(cli, [...args(file), '--out', out], { encoding: 'utf8', timeout: 120000 });
  return {
    status: r.status,
    stderr: r.stderr,
    spline: r.status === 0 ? JSON.parse(fs.readFileSync(out, 'utf8')) : null,
  };
}

// GRID.json (docs/formats.md) of grid data.
function gridJson({ u, v, values, dim }, { periodicU = false, periodicV = false } = {}) {
  const rows = [];
  for (let i = 0; i < u.length; ++i) {
    const row = [];
    for (let j = 0; j < v.length; ++j) {
      const k = (i * v.length + j) * dim;
      row.push(dim === 1 ? values[k] : Array.from(values.subarray(k, k + dim)));
    }
    rows.push(row);
  }
  return { u: Array.from(u), v: Array.from(v), values: rows, periodic_u: periodicU, periodic_v: periodicV };
}

function assertSameNumbers(actual, expected, what, relative) {
  assert.equal(actual.length, expected.length, `${what}: length`);
  const scale = expected.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
  for (let i = 0; i < expected.length; ++i) {
    if (relative === 0) {
      assert.ok(actual[i] === expected[i], `${what}[${i}]: ${actual[i]} !== ${expected[i]} (native)`);
    } else {
      // Relative to the number itself, floored at 1e-6 of the largest (a zero coefficient).
      const tol = relative * Math.max(Math.abs(expected[i]), 1e-6 * scale);
      assert.ok(
        Math.abs(actual[i] - expected[i]) <= tol,
        `${what}[${i}]: ${actual[i]} vs native ${expected[i]}`,
      );
    }
  }
}

// The numbers cross exactly both ways (JSON.stringify and the CLI's SPLINE.json print text that reads
// back as the same double: core/json.cpp formatNumber), so the 1e-9 relative below is not for printing
// but a margin for the two builds' rounding (Emscripten's libm and code generation, which does differ in
// the curvature code: tests/wasm/features.test.mjs); measured, these fixtures give identical doubles.
function assertSameSurface(wasm, native) {
  assert.deepEqual(wasm.degree, native.degree);
  assert.equal(wasm.dim, native.dim);
  assert.equal(wasm.periodicU, native.periodic_u);
  assert.equal(wasm.periodicV, native.periodic_v);
  assertSameNumbers(wasm.knotsU, native.knots_u, 'knotsU', 0);
  assertSameNumbers(wasm.knotsV, native.knots_v, 'knotsV', 0);
  assertSameNumbers(wasm.coefficients, native.coefficients, 'coefficients', 1e-9);
  assertSameNumbers([wasm.residual], [native.residual], 'residual', 1e-9);
  if (native.smoothing_p === null) assert.equal(wasm.smoothingP, Infinity);
  else assertSameNumbers([wasm.smoothingP], [native.smoothing_p], 'smoothingP', 1e-9);
}

describe('fitGridSurface: WASM equals the native build', () => {
  const cases = [
    {
      name: 'height field d = 1, 37 x 29, S = 0.5',
      data: grid(linspace(0, 2, 37), linspace(-1, 1, 29), 1, (u, v, i, j) => [
        Math.sin(2 * u) * Math.cos(3 * v) + 0.05 * wobble(i, j, 0),
      ]),
      options: { smoothing: 0.5 },
      args: (f) => ['fit-surface', '--grid', f, '--smoothing', '0.5'],
    },
    {
      name: "noisy parametric d = 3, 45 x 40, S' = 1",
      data: grid(linspace(0, 1, 45), linspace(0, 1, 40), 3, (u, v, i, j) => [
        30 * u + 0.1 * wobble(i, j, 0),
        30 * v + 0.1 * wobble(i, j, 1),
        3 * Math.sin(6 * u) * Math.cos(5 * v) + 0.1 * wobble(i, j, 2),
      ]),
      options: { relativeSmoothing: 1 },
      args: (f) => ['fit-surface', '--grid', f, '--relative-smoothing', '1'],
    },
    {
      name: 'periodic in u (cylinder), d = 3, 33 x 21, S = 0.02',
      data: grid(linspace(0, 2 * Math.PI, 33), linspace(0, 4, 21), 3, (u, v, i, j) => [
        (2 + 0.3 * Math.cos(3 * u) * Math.sin(v)) * Math.cos(u),
        (2 + 0.3 * Math.cos(3 * u) * Math.sin(v)) * Math.sin(u),
        v,
      ]),
      options: { smoothing: 0.02, periodicU: true },
      grid: { periodicU: true },
      args: (f) => ['fit-surface', '--grid', f, '--smoothing', '0.02'],
    },
  ];
  for (const c of cases)
    test(c.name, () => {
      const native = runNative(c.args, gridJson(c.data, c.grid));
      assert.equal(native.status, 0, native.stderr);
      const wasm = bf.fitGridSurface(c.data.u, c.data.v, c.data.values, c.data.dim, c.options);
      assertSameSurface(wasm, native.spline);
      // SPLINE.json round trip through the JS layer keeps the numbers.
      assertSameSurface(splineFromJson(JSON.stringify(native.spline)), native.spline);
      assert.deepEqual(splineToJson(wasm).knots_u, native.spline.knots_u);
    });

  test('the core rejects what the native CLI rejects, with the same words', () => {
    const u = Float64Array.from([0, 1, 1, 2, 3, 4, 5]);
    const data = grid(u, linspace(0, 1, 6), 1, (x, y) => [x + y]);
    const native = runNative((f) => ['fit-surface', '--grid', f, '--smoothing', '0'], gridJson(data));
    assert.notEqual(native.status, 0);
    assert.throws(
      () => bf.fitGridSurface(data.u, data.v, data.values, 1, { smoothing: 0 }),
      (e) => {
        assert.ok(e instanceof BrainForestError);
        assert.match(e.message, /^fitGridSurface: /);
        const core = e.message.replace(/^fitGridSurface: /, '');
        assert.ok(native.stderr.includes(core), `native says ${native.stderr.trim()}; WASM says ${core}`);
        return true;
      },
    );
  });
});

describe('fitCurve: WASM equals the native build', () => {
  test('parametric d = 2 curve, 60 points, S = 0.05', () => {
    const t = linspace(0, 3, 60);
    const values = new Float64Array(120);
    t.forEach((x, i) =>
      values.set([Math.cos(2 * x) + 0.02 * wobble(i, 1, 0), Math.sin(3 * x) + 0.02 * wobble(i, 2, 1)], 2 * i),
    );
    const points = Array.from(t, (_, i) => [values[2 * i], values[2 * i + 1]]);
    const native = runNative((f) => ['fit-curve', '--points', f, '--smoothing', '0.05'], {
      points,
      t: Array.from(t),
    });
    assert.equal(native.status, 0, native.stderr);
    const wasm = bf.fitCurve(t, values, 2, { smoothing: 0.05 });
    assert.equal(wasm.degree, native.spline.degree);
    assert.equal(wasm.periodic, false);
    assertSameNumbers(wasm.knots, native.spline.knots, 'knots', 0);
    // 1e-9 relative: the two builds' rounding, as assertSameSurface (the JSON numbers are exact).
    assertSameNumbers(wasm.coefficients, native.spline.coefficients, 'coefficients', 1e-9);
    assertSameNumbers([wasm.residual], [native.spline.residual], 'residual', 1e-9);
    // The fit stays near the data: every point within sqrt(F) of its datum.
    const at = bf.evaluateCurve(wasm, t);
    for (let i = 0; i < t.length; ++i)
      assert.ok(
        Math.hypot(at[2 * i] - values[2 * i], at[2 * i + 1] - values[2 * i + 1]) <=
          Math.sqrt(wasm.residual) + 1e-12,
      );
  });
});

describe("sphere patch at S' = 0.01, evaluated in WASM", () => {
  const data = grid(linspace(0.4, 1.4, 40), linspace(0.2, 1.7, 45), 3, (u, v) => sphere(u, v));
  let spline;
  before(() => {
    spline = bf.fitGridSurface(data.u, data.v, data.values, 3, { relativeSmoothing: 0.01 });
  });

  test('F <= S and the data points lie on the sphere within the residual', () => {
    const S = 0.01 * bf.approximateGridArea(data.u, data.v, data.values, 3);
    // FITPACK stops with a least-squares spline (p = inf) once F <= S, else at |F(p) - S| <= 0.001 S.
    assert.ok(spline.residual > 0, 'a smoothing fit, not interpolation');
    if (Number.isFinite(spline.smoothingP))
      assert.ok(Math.abs(spline.residual - S) <= 1e-3 * S, `F = ${spline.residual}, S = ${S}`);
    else assert.ok(spline.residual <= S, `least-squares spline with F = ${spline.residual} > S = ${S}`);
    const uv = new Float64Array(2 * data.u.length * data.v.length);
    let k = 0;
    for (const a of data.u) for (const b of data.v) uv.set([a, b], 2 * k++);
    const p = bf.evaluateSurface(spline, uv);
    // |(|s| - R)| <= |s - P| for P on the sphere, so the radial errors squared sum to at most F.
    let radial2 = 0;
    for (let i = 0; i < p.length; i += 3) radial2 += (Math.hypot(p[i], p[i + 1], p[i + 2]) - kRadius) ** 2;
    assert.ok(
      radial2 <= spline.residual * (1 + 1e-9),
      `sum of radial errors^2 ${radial2} > F ${spline.residual}`,
    );
  });

  test('evaluateSurfaceGrid: vertices on the sphere within sqrt(F), normals radial', () => {
    const nu = 31;
    const nv = 27;
    const g = bf.evaluateSurfaceGrid(spline, nu, nv);
    assert.equal(g.positions.length, nu * nv * 3);
    assert.equal(g.normals.length, nu * nv * 3);
    assert.equal(g.indices.length, 6 * (nu - 1) * (nv - 1));
    assert.ok(g.positions instanceof Float32Array && g.indices instanceof Uint32Array);
    const bound = Math.sqrt(spline.residual) + 1e-5 * kRadius; // + float32 rounding
    let worst = 0;
    for (let i = 0; i < nu * nv; ++i) {
      const [x, y, z] = g.positions.subarray(3 * i, 3 * i + 3);
      const r = Math.hypot(x, y, z);
      worst = Math.max(worst, Math.abs(r - kRadius));
      const [a, b, c] = g.normals.subarray(3 * i, 3 * i + 3);
      assert.ok(Math.abs(Math.hypot(a, b, c) - 1) < 1e-5, 'unit normal');
      assert.ok(Math.abs((a * x + b * y + c * z) / r) > 0.999, `normal ${i} not radial`);
    }
    assert.ok(worst <= bound, `max radial error ${worst} > sqrt(F) ${bound}`);
    // Corner samples sit at the domain corners: the analytic corner within the same bound.
    const corner = sphere(0.4, 0.2);
    for (let d = 0; d < 3; ++d) assert.ok(Math.abs(g.positions[d] - corner[d]) <= bound);
  });

  test('isoLines: counts, offsets, and the same points as the surface grid', () => {
    const countU = 6;
    const countV = 4;
    const samples = 21;
    const lines = bf.isoLines(spline, countU, countV, samples);
    assert.equal(lines.offsets.length, countU + countV + 1);
    assert.deepEqual(
      Array.from(lines.offsets),
      Array.from({ length: countU + countV + 1 }, (_, i) => i * samples),
    );
    assert.equal(lines.points.length, (countU + countV) * samples * 3);
    // u-line a at u index a*(nu-1)/(countU-1) of a grid with nu = 11, nv = samples.
    const g = bf.evaluateSurfaceGrid(spline, 11, samples);
    for (let a = 0; a < countU; ++a)
      for (let k = 0; k < samples; ++k)
        for (let d = 0; d < 3; ++d)
          assert.ok(
            Math.abs(lines.points[3 * (a * samples + k) + d] - g.positions[3 * (a * 2 * samples + k) + d]) <
              1e-5,
          );
    for (let i = 0; i < lines.points.length; i += 3) {
      const r = Math.hypot(lines.points[i], lines.points[i + 1], lines.points[i + 2]);
      assert.ok(Math.abs(r - kRadius) <= Math.sqrt(spline.residual) + 1e-4);
    }
  });
});

describe('argument checks raise BrainForestError before entering WASM', () => {
  const data = grid(linspace(0, 1, 8), linspace(0, 1, 7), 3, (u, v) => [u, v, u * v]);
  const fit = () => bf.fitGridSurface(data.u, data.v, data.values, 3, { smoothing: 0 });
  const throwsBf = (fn, pattern) =>
    assert.throws(fn, (e) => e instanceof BrainForestError && pattern.test(e.message), `expected ${pattern}`);

  test('fitGridSurface', () => {
    throwsBf(
      () => bf.fitGridSurface(Array.from(data.u), data.v, data.values, 3, { smoothing: 0 }),
      /u must be a Float64Array, got an Array/,
    );
    throwsBf(
      () => bf.fitGridSurface(new Float32Array(data.u), data.v, data.values, 3, { smoothing: 0 }),
      /got a Float32Array/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values.subarray(3), 3, { smoothing: 0 }),
      /values has 165 numbers, expected 168/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 2, { smoothing: 0 }),
      /values has 168 numbers, expected 112/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 0, { smoothing: 0 }),
      /dim must be an integer/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, { smoothing: NaN }),
      /smoothing must be a finite number >= 0/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, { smoothing: -1 }),
      /smoothing must be a finite number >= 0/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, { relativeSmoothing: Infinity }),
      /relativeSmoothing must be a finite/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, {}),
      /exactly one of the options smoothing/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, { smoothing: 1, relativeSmoothing: 1 }),
      /exactly one/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, { smoothing: 1, periodic: true }),
      /unknown option "periodic"/,
    );
    throwsBf(
      () => bf.fitGridSurface(data.u, data.v, data.values, 3, { smoothing: 1, periodicU: 1 }),
      /periodicU must be true or false/,
    );
    const bad = new Float64Array(data.values);
    bad[5] = NaN;
    throwsBf(() => bf.fitGridSurface(data.u, data.v, bad, 3, { smoothing: 0 }), /^fitGridSurface: .*finite/);
  });

  test('evaluateSurfaceGrid, isoLines, evaluateSurface on bad splines and counts', () => {
    const s = fit();
    throwsBf(() => bf.evaluateSurfaceGrid(null, 4, 4), /spline must be an object, got null/);
    throwsBf(
      () => bf.evaluateSurfaceGrid({ ...s, coefficients: s.coefficients.subarray(1) }, 4, 4),
      /spline.coefficients has \d+ numbers, expected \d+/,
    );
    throwsBf(
      () => bf.evaluateSurfaceGrid({ ...s, knotsU: Array.from(s.knotsU) }, 4, 4),
      /knotsU must be a Float64Array/,
    );
    throwsBf(() => bf.evaluateSurfaceGrid({ ...s, dim: 2 }, 4, 4), /dim must be 1 or 3/);
    throwsBf(
      () => bf.evaluateSurfaceGrid({ ...s, degree: [7, 3] }, 4, 4),
      /degree u must be an integer in 1..5/,
    );
    const reversed = Float64Array.from(s.knotsU).reverse();
    throwsBf(
      () => bf.evaluateSurfaceGrid({ ...s, knotsU: reversed }, 4, 4),
      /knotsU: knots must be non-decreasing/,
    );
    const nan = new Float64Array(s.coefficients);
    nan[0] = NaN;
    throwsBf(() => bf.evaluateSurfaceGrid({ ...s, coefficients: nan }, 4, 4), /coefficients: must be finite/);
    throwsBf(() => bf.evaluateSurfaceGrid(s, 1, 4), /nu must be an integer in 2..4096, got 1/);
    throwsBf(() => bf.evaluateSurfaceGrid(s, 4, 2.5), /nv must be an integer/);
    throwsBf(() => bf.isoLines(s, 0, 0, 10), /countU \+ countV must be at least 1/);
    throwsBf(() => bf.isoLines(s, 3, 3, 1), /samples must be an integer in 2/);
    throwsBf(() => bf.evaluateSurface(s, new Float64Array(3)), /uv must hold \(u, v\) pairs/);
  });

  test('splineFromJson and fitCurve', () => {
    throwsBf(() => splineFromJson('{not json'), /SPLINE.json: not valid JSON/);
    throwsBf(() => splineFromJson('{"degree": [3, 3]}'), /missing key "knots_u"/);
    const j = splineToJson(fit());
    throwsBf(
      () => splineFromJson({ ...j, knots_v: [0, 'a'] }),
      /key "knots_v"\[1\]: expected a finite number/,
    );
    throwsBf(
      () => splineFromJson({ ...j, coefficients: j.coefficients.slice(1) }),
      /coefficients has \d+ numbers, expected/,
    );
    throwsBf(
      () => bf.fitCurve(new Float64Array(5), new Float64Array(9), 2, { smoothing: 0 }),
      /values has 9 numbers, expected 10/,
    );
    throwsBf(
      () =>
        bf.fitCurve(linspace(0, 1, 5), new Float64Array(5), 1, {
          smoothing: 0,
          weights: new Float64Array(4),
        }),
      /weights has 4 numbers, expected 5/,
    );
  });
});
