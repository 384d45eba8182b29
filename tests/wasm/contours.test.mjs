// The WASM core under Node: parseContours on analytic fixtures (checked against the analytic
// shapes), the same summary and the same error messages as the native `brainforest inspect`, and
// the JS layer's argument checks and BrainForestError.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { BrainForestError, loadBrainForest } from '../../wasm/brainforest_node.mjs';
import { kMaxTextBytes } from '../../wasm/brainforest_api.mjs';
import { badFixtures, sphereFixture, tubeFixture } from '../support/contour_fixtures.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const cli = process.env.BF_CLI ?? path.join(repo, 'build/native/native/brainforest');
const kCoronal = { origin: [0, 0, 0], u: [1, 0, 0], v: [0, 0, 1], normal: [0, -1, 0] };

function close(actual, expected, tolerance, what) {
  assert.ok(
    Math.abs(actual - expected) <= tolerance,
    `${what}: ${actual} vs ${expected} (tolerance ${tolerance})`,
  );
}

// Signed area (shoelace) of contour c from the uv array: > 0 counter-clockwise.
function signedArea(g, c) {
  let a = 0;
  const [s, e] = [g.contourStart[c], g.contourStart[c + 1]];
  for (let i = s; i < e; ++i) {
    const j = i + 1 < e ? i + 1 : s;
    a += g.uv[2 * i] * g.uv[2 * j + 1] - g.uv[2 * j] * g.uv[2 * i + 1];
  }
  return a / 2;
}

let bf;
let tmp;
before(async () => {
  bf = await loadBrainForest();
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-wasm-test-'));
});
after(() => fs.rmSync(tmp, { recursive: true, force: true }));

let fileCount = 0;
function inspectNative(text) {
  assert.ok(
    fs.existsSync(cli),
    `native CLI missing at ${cli}: build it (tools/build.sh native) or set BF_CLI`,
  );
  const file = path.join(tmp, `fixture${fileCount++}.json`);
  fs.writeFileSync(file, text);
  const r = spawnSync(cli, ['inspect', file], { encoding: 'utf8', timeout: 60000 });
  return { file, status: r.status, stdout: r.stdout, stderr: r.stderr };
}

describe('parseContours on analytic shapes', () => {
  test('sphere r = 20 mm at 0.7 mm sections: counts and bbox of the sphere', () => {
    const f = sphereFixture({ radius: 20, spacing: 0.7, pointsPerContour: 64 });
    const r = bf.parseContours(f.text);
    // |k| * 0.7 < 20 -> k = -28..28: 57 sections, one circle each.
    assert.equal(r.summary.sections, 57);
    assert.equal(r.summary.contours, 57);
    assert.equal(r.summary.points, 57 * 64);
    assert.equal(r.summary.max_nesting_depth, 0);
    assert.equal(r.name, 'sphere');
    for (let a = 0; a < 3; ++a) {
      close(r.summary.bbox[0][a], f.expected.bbox[0][a], 1e-9, `bbox min ${a}`);
      close(r.summary.bbox[1][a], f.expected.bbox[1][a], 1e-9, `bbox max ${a}`);
    }
    close(r.summary.bbox[1][2], 28 * 0.7, 1e-9, 'top section');
    // Flat arrays: offsets, one contour per section, every point on the sphere (float32 precision).
    assert.ok(r.sections instanceof Float64Array);
    assert.equal(r.sections.length, 57);
    r.sections.forEach((o, i) => close(o, (i - 28) * 0.7, 1e-9, `offset ${i}`));
    const g = r.geometry;
    assert.ok(g.points instanceof Float32Array && g.contourStart instanceof Uint32Array);
    assert.equal(g.points.length, 3 * 57 * 64);
    assert.equal(g.uv.length, 2 * 57 * 64);
    assert.deepEqual(
      Array.from(g.contourStart),
      Array.from({ length: 58 }, (_, i) => 64 * i),
    );
    assert.deepEqual(
      Array.from(g.sectionStart),
      Array.from({ length: 58 }, (_, i) => i),
    );
    assert.deepEqual(
      Array.from(g.contourSection),
      Array.from({ length: 57 }, (_, i) => i),
    );
    assert.deepEqual(Array.from(g.contourDepth), new Array(57).fill(0));
    let worst = 0;
    for (let i = 0; i < g.points.length; i += 3)
      worst = Math.max(worst, Math.abs(Math.hypot(g.points[i], g.points[i + 1], g.points[i + 2]) - 20));
    assert.ok(worst < 1e-4, `points off the sphere by ${worst}`);
    // Inscribed 64-gons: the equator's area is (64/2) sin(2 pi/64) r^2, counter-clockwise.
    close(signedArea(g, 28), 32 * Math.sin((2 * Math.PI) / 64) * 400, 1e-3, 'equator area');
  });

  test('sphere in a coronal frame (normal -y): world bbox follows the frame', () => {
    const f = sphereFixture({ radius: 20, spacing: 0.7, frame: kCoronal, name: 'coronal' });
    const r = bf.parseContours(f.text);
    assert.equal(r.summary.sections, 57);
    assert.deepEqual(Array.from(r.frame), [0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0]);
    for (let a = 0; a < 3; ++a) {
      close(r.summary.bbox[0][a], f.expected.bbox[0][a], 1e-9, `bbox min ${a}`);
      close(r.summary.bbox[1][a], f.expected.bbox[1][a], 1e-9, `bbox max ${a}`);
    }
    // Section k lies in the plane y = -offset.
    const g = r.geometry;
    const k = 40;
    for (let i = g.contourStart[k]; i < g.contourStart[k + 1]; ++i)
      close(g.points[3 * i + 1], -r.sections[k], 1e-5, 'y');
  });

  test('tube with a hole and an island: depth and orientation are normalized', () => {
    const f = tubeFixture();
    const r = bf.parseContours(f.text);
    assert.equal(r.summary.sections, 5);
    assert.equal(r.summary.contours, 15);
    assert.equal(r.summary.max_nesting_depth, 1);
    const g = r.geometry;
    for (let k = 0; k < 5; ++k) {
      const [first, last] = [g.sectionStart[k], g.sectionStart[k + 1]];
      assert.equal(last - first, 3);
      const depths = Array.from(g.contourDepth.slice(first, last));
      assert.deepEqual([...depths].sort(), [0, 0, 1]);
      for (let c = first; c < last; ++c) {
        const area = signedArea(g, c);
        // Holes clockwise, outer boundaries counter-clockwise, whatever order the file had.
        assert.ok(
          g.contourDepth[c] === 1 ? area < 0 : area > 0,
          `section ${k} contour ${c - first}: area ${area}`,
        );
      }
    }
    for (let a = 0; a < 3; ++a) {
      close(r.summary.bbox[0][a], f.expected.bbox[0][a], 1e-9, `bbox min ${a}`);
      close(r.summary.bbox[1][a], f.expected.bbox[1][a], 1e-9, `bbox max ${a}`);
    }
  });
});

describe('WASM and native agree', () => {
  const fixtures = () => [
    sphereFixture({ radius: 20, spacing: 0.7 }),
    sphereFixture({ radius: 20, spacing: 0.7, frame: kCoronal, name: 'coronal' }),
    sphereFixture({ radius: 7.3, spacing: 0.25, pointsPerContour: 12, name: 'small sphere' }),
    tubeFixture(),
  ];

  test('summary of `brainforest inspect` equals the WASM summary', () => {
    for (const f of fixtures()) {
      const wasm = bf.parseContours(f.text).summary;
      const native = inspectNative(f.text);
      assert.equal(native.status, 0, `${f.expected.name}: inspect failed: ${native.stderr}`);
      // The native CLI and the WASM core run the same C++: equal to the last bit.
      assert.deepEqual(wasm, JSON.parse(native.stdout), f.expected.name);
    }
  });

  test('bad inputs: the same message in WASM as native, as a BrainForestError', () => {
    for (const bad of badFixtures()) {
      let error = null;
      try {
        bf.parseContours(bad.text);
      } catch (e) {
        error = e;
      }
      assert.ok(error instanceof BrainForestError, `${bad.name}: expected a BrainForestError, got ${error}`);
      assert.ok(error instanceof Error);
      assert.equal(error.name, 'BrainForestError');
      for (const word of bad.words)
        assert.ok(
          error.message.toLowerCase().includes(word),
          `${bad.name}: '${error.message}' lacks '${word}'`,
        );
      const native = inspectNative(bad.text);
      assert.notEqual(native.status, 0, `${bad.name}: native accepted it`);
      if (bad.name === 'wrong format') {
        // `inspect` dispatches on the "format" key before the contour reader sees the file, so its
        // words differ; both name the bad value.
        assert.match(native.stderr, /something-else/);
        assert.match(error.message, /something-else/);
        continue;
      }
      assert.equal(native.stderr, `brainforest: ${native.file}: ${error.message}\n`, bad.name);
    }
  });
});

describe('the JS layer', () => {
  test('checks argument types before entering WASM', () => {
    for (const [value, type] of [
      [42, 'number'],
      [null, 'null'],
      [undefined, 'undefined'],
      [{}, 'object'],
      [[1, 2], 'array'],
    ]) {
      assert.throws(
        () => bf.parseContours(value),
        (e) =>
          e instanceof BrainForestError &&
          e.message === `parseContours: expected a string or bytes, got ${type}`,
      );
    }
    assert.throws(() => bf.parseContours(new Uint8Array([0xff, 0xfe, 0x00])), {
      name: 'BrainForestError',
      message: 'parseContours: not valid UTF-8 text',
    });
  });

  test('refuses input over the size limit before entering WASM', () => {
    const tooBig = new Uint8Array(kMaxTextBytes + 1);
    assert.throws(() => bf.parseContours(tooBig), {
      name: 'BrainForestError',
      message: `parseContours: ${kMaxTextBytes + 1} bytes is more than the ${kMaxTextBytes} accepted`,
    });
  });

  test('accepts bytes (Uint8Array, ArrayBuffer) as UTF-8 text', () => {
    const f = tubeFixture();
    const bytes = new TextEncoder().encode(f.text);
    assert.equal(bf.parseContours(bytes).summary.contours, 15);
    assert.equal(bf.parseContours(bytes.buffer).summary.contours, 15);
    assert.equal(bf.parseContours(Buffer.from(f.text)).summary.contours, 15);
  });

  test('a larger stack (sphere r = 60 mm at 0.25 mm, 345 K points) parses and stays consistent', (t) => {
    const f = sphereFixture({ radius: 60, spacing: 0.25, pointsPerContour: 720, name: 'large' });
    const t0 = performance.now();
    const r = bf.parseContours(f.text);
    t.diagnostic(
      `${r.summary.points} points, ${(f.text.length / 1e6).toFixed(1)} MB parsed in ${(performance.now() - t0).toFixed(0)} ms`,
    );
    assert.equal(r.summary.sections, 479);
    assert.equal(r.geometry.points.length, 3 * r.summary.points);
    assert.equal(r.geometry.contourStart[r.summary.contours], r.summary.points);
  });

  test('version() answers', () => {
    assert.match(bf.version(), /^\d+\.\d+\.\d+$/);
  });
});
