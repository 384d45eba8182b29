// The surface viewer's recompute in its worker against the native CLI, on the very float32 positions
// the page decoded (tests/support/surface_viewer.mjs makes the glbs): recompute(2) against
// `brainforest curvature`, recompute(2, {order, fit}) and the panel's order / fit controls against
// `--order` / `--fit`, and recompute(k) redrawing the crest/valley glyphs at the CLI's extremal points.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { describe, test } from 'node:test';

import {
  cliPath,
  nativeCurvatureCsv,
  nativeExtremalPoints,
  runCli,
  writePly,
} from '../support/surface_fixtures.mjs';
import { makeSphereAndDent, minMax, readMesh, viewerSuite } from '../support/surface_viewer.mjs';

// The worker's recompute keys and the native CLI's CSV columns they match.
const kColumns = {
  k1: 'k1',
  k2: 'k2',
  mean: 'mean',
  gauss: 'gauss',
  shapeIndex: 'shape_index',
  curvedness: 'curvedness',
  eMax: 'e_max',
  eMin: 'e_min',
};

describe('viewer: surfaces', () => {
  const suite = viewerSuite({ make: makeSphereAndDent });

  test('recompute(2) in the worker gives the native CLI values on the same float32 mesh', async (t) => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    // The mesh as the page decoded it (Draco may reorder vertices), run through the native CLI.
    const mesh = await readMesh(page, 'dented');
    const ply = path.join(suite.dir, 'dented-decoded.ply');
    writePly(ply, { positions: Float32Array.from(mesh.positions), indices: Uint32Array.from(mesh.indices) });
    const native = nativeCurvatureCsv(ply, path.join(suite.dir, 'dented-decoded.csv'), 2);
    const r = await page.evaluate(() =>
      window.brainforest.recompute(2).then((r) => ({
        ms: r.ms,
        rings: r.rings,
        values: Object.fromEntries(Object.entries(r.values).map(([k, v]) => [k, Array.from(v)])),
      })),
    );
    t.diagnostic(
      `recompute(2) of 10,242 vertices in the worker: ${r.ms.toFixed(0)} ms (first call loads the core)`,
    );
    assert.equal(r.rings, 2);
    for (const [key, column] of Object.entries(kColumns)) {
      const w = r.values[key];
      const n = native[column];
      assert.equal(w.length, n.length, key);
      const scale = Math.max(...n.map(Math.abs));
      let worst = 0;
      for (let v = 0; v < n.length; ++v) {
        const err = Math.abs(w[v] - n[v]);
        // The CSV holds 17 significant digits (%.17g: the exact double) and the PLY the page's float32
        // positions exactly, so what differs is the two builds' rounding (Emscripten's libm and code
        // generation; 1e-9 in the test below and in tests/wasm/features.test.mjs): 1e-8 relative, with a
        // floor for values near zero.
        assert.ok(err <= 1e-8 * Math.abs(n[v]) + 1e-9 * scale, `${key}[${v}]: page ${w[v]}, native ${n[v]}`);
        if (Math.abs(n[v]) > 1e-6 * scale) worst = Math.max(worst, err / Math.abs(n[v]));
      }
      t.diagnostic(`${key}: worst relative difference ${worst.toExponential(2)}`);
    }
    assert.deepEqual(r.values.region, Array.from(native.region));
    // Recoloured from the new values: the legend's range is theirs.
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(s.colorMap.range, minMax(r.values.shapeIndex));
    assert.equal(s.surfaces[0].recomputed, true);
    assert.match(
      await page.textContent('#recompute-status'),
      /done in [\d.]+ s \(rings 2, auto; auto chose /,
    );
    assert.equal(await page.isVisible('#recompute-progress'), false);
    // Bad rings are refused with a message in the page.
    const bad = await page.evaluate(() =>
      window.brainforest.recompute(7).then(
        () => null,
        (e) => e.message,
      ),
    );
    assert.match(bad, /rings must be an integer in 1\.\.4, got 7/);
    assert.match(await page.textContent('#error'), /rings/);
    await page.close();
  });

  // recompute(rings, {order, fit}) passes the fit through the worker to the core: the values equal
  // `brainforest curvature --rings 2 --order N --fit F` on the decoded mesh; the panel's order and
  // fit controls do the same; a combination the CLI refuses is refused with the core's words.
  test('recompute(2, {order, fit}) and the order / fit controls give the native CLI values', async (t) => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    const mesh = await readMesh(page, 'dented');
    const ply = path.join(suite.dir, 'dented-decoded-fit.ply');
    writePly(ply, { positions: Float32Array.from(mesh.positions), indices: Uint32Array.from(mesh.indices) });
    const listed = (worst) =>
      Object.entries(worst)
        .map(([k, x]) => `${k} ${x.toExponential(2)}`)
        .join(', ');
    // -> {key: worst relative difference} (over values above 1e-6 of the column's largest).
    const compare = (values, native, what) => {
      const worst = {};
      for (const [key, column] of Object.entries(kColumns)) {
        const w = values[key];
        const n = native[column];
        assert.equal(w.length, n.length, `${what} ${key}`);
        const scale = Math.max(...n.map(Math.abs));
        worst[key] = 0;
        for (let v = 0; v < n.length; ++v) {
          const err = Math.abs(w[v] - n[v]);
          // The CSV holds 17 significant digits (%.17g: the exact double), so what differs is the two
          // builds' rounding (Emscripten's libm and code generation): 1e-9 relative as the WASM layer's
          // test (tests/wasm/features.test.mjs), with a floor for values near zero.
          assert.ok(
            err <= 1e-9 * Math.abs(n[v]) + 1e-12 * scale,
            `${what} ${key}[${v}]: page ${w[v]}, native ${n[v]}`,
          );
          if (Math.abs(n[v]) > 1e-6 * scale) worst[key] = Math.max(worst[key], err / Math.abs(n[v]));
        }
      }
      assert.deepEqual(values.region, Array.from(native.region), `${what}: region`);
      return worst;
    };
    // Typed arrays do not survive page.evaluate: plain arrays made in the page.
    const recompute = (options) =>
      page.evaluate(
        (o) =>
          window.brainforest.recompute(2, o).then((r) => ({
            rings: r.rings,
            order: r.order,
            fit: r.fit,
            surfaces: r.surfaces.map((x) => ({ fit: x.fit, fitOrder: x.fitOrder, noiseSigma: x.noiseSigma })),
            values: Object.fromEntries(
              Object.entries(r.values).map(([k, v]) => [k, ArrayBuffer.isView(v) ? Array.from(v) : v]),
            ),
          })),
        options,
      );
    for (const [options, flags] of [
      [{ order: 4 }, ['--order', '4']],
      [{ fit: 'approximate' }, ['--fit', 'approximate']],
    ]) {
      const native = nativeCurvatureCsv(
        ply,
        path.join(suite.dir, `dented-decoded-${flags[1]}.csv`),
        2,
        flags,
      );
      const r = await recompute(options);
      const worst = compare(r.values, native, JSON.stringify(options));
      assert.deepEqual([r.rings, r.order, r.fit], [2, options.order ?? 2, options.fit ?? 'interpolate']);
      assert.deepEqual(r.surfaces[0], {
        fit: options.fit ?? 'interpolate',
        fitOrder: options.order ?? 2,
        noiseSigma: 0,
      });
      const label = flags[1] === '4' ? 'rings 2, order 4' : 'rings 2, approximate';
      assert.match(
        await page.textContent('#recompute-status'),
        new RegExp(`done in [\\d.]+ s \\(${label}\\)`),
      );
      assert.match(await page.textContent('#glyph-label'), new RegExp(`recomputed, ${label}`));
      t.diagnostic(
        `recompute(2, ${JSON.stringify(options)}): worst relative difference to the CLI: ${listed(worst)}`,
      );
    }

    // {order: 4, fit: 'approximate'}: the CLI refuses --order 4 --fit approximate (the
    // approximating fit is order 2), and so does the page, saying which option.
    const cli = spawnSync(
      cliPath(),
      [
        'curvature',
        '--smooth',
        '0',
        '--mesh',
        ply,
        '--order',
        '4',
        '--fit',
        'approximate',
        '--out',
        path.join(suite.dir, 'refused.csv'),
        '--quiet',
      ],
      { encoding: 'utf8' },
    );
    assert.notEqual(cli.status, 0);
    assert.match(cli.stderr, /--fit approximate fits order 2/);
    for (const [options, message] of [
      [{ order: 4, fit: 'approximate' }, /recompute: fit 'approximate' fits order 2 .*got order 4/],
      [{ order: 5 }, /recompute: order must be 2, 3 or 4, got 5/],
      [{ fit: 'jet' }, /recompute: fit must be 'interpolate', 'approximate' or 'auto', got "jet"/],
      [{ rings: 3 }, /recompute: unknown option "rings" \(known: order, fit\)/],
    ]) {
      const bad = await page.evaluate(
        (o) =>
          window.brainforest.recompute(2, o).then(
            () => null,
            (e) => e.message,
          ),
        options,
      );
      assert.match(bad ?? 'no error', message, JSON.stringify(options));
      assert.match(await page.textContent('#error'), /recompute: /);
    }

    // The panel: fit auto (the order select goes to 2 and is disabled), rings 3, Recompute.
    assert.equal(await page.isDisabled('#order-select'), true); // auto, the default
    await page.selectOption('#fit-select', 'interpolate');
    await page.selectOption('#order-select', '3');
    await page.selectOption('#fit-select', 'auto');
    assert.equal(await page.inputValue('#order-select'), '2');
    assert.equal(await page.isDisabled('#order-select'), true);
    await page.selectOption('#rings-select', '3');
    await page.click('#recompute-button');
    await page.waitForFunction(() => /done in/.test(document.getElementById('recompute-status').textContent));
    const status = await page.textContent('#recompute-status');
    const summary = JSON.parse(
      runCli([
        'curvature',
        '--smooth',
        '0',
        '--mesh',
        ply,
        '--rings',
        '3',
        '--fit',
        'auto',
        '--out',
        path.join(suite.dir, 'dented-auto.csv'),
        '--quiet',
      ]),
    );
    const native = nativeCurvatureCsv(ply, path.join(suite.dir, 'dented-auto.csv'), 3, ['--fit', 'auto']);
    const chosen =
      summary.fit === 'approximate' ? 'order 2 approximating' : `order ${summary.fit_order} interpolating`;
    assert.match(
      status,
      new RegExp(`\\(rings 3, auto; auto chose ${chosen}, noise [\\d.e+-]+ mm \\(dented\\)\\)`),
    );
    const shown = await page.evaluate(() => {
      const d = window.brainforest.meshData('dented');
      return Object.fromEntries(
        Object.entries(d.values).map(([k, v]) => [k, ArrayBuffer.isView(v) ? Array.from(v) : v]),
      );
    });
    const worst = compare(shown, native, 'panel rings 3 auto');
    assert.deepEqual([shown.fit, shown.fitOrder], [summary.fit, summary.fit_order]);
    // The summary's JSON number reads back as the exact double (core/json.cpp formatNumber); 1e-9 relative
    // is for the two builds' rounding of auto's pooled residuals (tests/wasm/features.test.mjs).
    assert.ok(
      Math.abs(shown.noiseSigma - summary.noise_sigma_mm) <= 1e-9 * summary.noise_sigma_mm,
      `noise sigma: page ${shown.noiseSigma}, native ${summary.noise_sigma_mm}`,
    );
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(
      [s.surfaces[0].rings, s.surfaces[0].fit, s.surfaces[0].fitOrder],
      [3, summary.fit, summary.fit_order],
    );
    t.diagnostic(
      `panel rings 3, fit auto: ${status}; worst relative difference to the CLI: ${listed(worst)}`,
    );
    await page.close();
  });

  test('recompute(k) redraws the glyphs at the native CLI crest/valley points for k rings', async (t) => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    const glyphs = () =>
      page.evaluate(() => {
        const d = window.brainforest.meshData('dented');
        const { crest, valley } = window.brainforest.stats().glyphs;
        return {
          crest,
          valley,
          at: { crest: Array.from(d.glyphs.crest), valley: Array.from(d.glyphs.valley) },
        };
      });
    // Before any recompute: the file's points (rings 2), drawn where the file says.
    const mesh = await readMesh(page, 'dented');
    const file = { crest: mesh.extras.crest_points, valley: mesh.extras.valley_points };
    assert.equal(mesh.extras.rings, 2);
    assert.deepEqual(await glyphs(), { crest: file.crest.length, valley: file.valley.length, at: file });
    // The native CLI on the positions the page decoded (Draco-quantized, maybe reordered), for
    // each k: the points recompute(k) must draw.
    const ply = path.join(suite.dir, 'dented-glyphs.ply');
    writePly(ply, { positions: Float32Array.from(mesh.positions), indices: Uint32Array.from(mesh.indices) });
    const native = Object.fromEntries(
      [1, 2, 3].map((k) => [
        k,
        nativeExtremalPoints(ply, path.join(suite.dir, `dented-glyphs-r${k}.csv`), k),
      ]),
    );
    const count = (p) => `${p.crest.length}/${p.valley.length}`;
    t.diagnostic(
      `dented sphere crest/valley points: file (rings 2) ${count(file)}; native on the decoded mesh ` +
        [1, 2, 3].map((k) => `rings ${k} ${count(native[k])}`).join(', '),
    );
    // A k whose points differ in number from the file's, so glyphs left from the file fail below.
    const k = [1, 3].find((k) => count(native[k]) !== count(file));
    assert.ok(k, 'the fixture has rings that change the number of crest/valley points');
    for (const rings of [k, 2]) {
      const r = await page.evaluate(
        (rings) =>
          window.brainforest.recompute(rings).then((r) => ({
            crestPoints: r.crestPoints,
            valleyPoints: r.valleyPoints,
            crest: Array.from(r.values.crest),
            valley: Array.from(r.values.valley),
          })),
        rings,
      );
      // The returned indices are the native CLI's, and the glyphs drawn are exactly those.
      assert.deepEqual({ crest: r.crest, valley: r.valley }, native[rings], `rings ${rings}: indices`);
      assert.equal(r.crestPoints, r.crest.length);
      assert.equal(r.valleyPoints, r.valley.length);
      assert.deepEqual(
        await glyphs(),
        { crest: r.crestPoints, valley: r.valleyPoints, at: { crest: r.crest, valley: r.valley } },
        `rings ${rings}: glyphs drawn`,
      );
      if (rings === k)
        assert.notEqual(count(r), count(file), `rings ${k}: the glyph count changed from the file's`);
      assert.match(await page.textContent('#glyph-label'), new RegExp(`recomputed, rings ${rings}`));
    }
    // The toggle still hides the rebuilt glyphs.
    await page.click('#glyph-toggle');
    assert.equal((await page.evaluate(() => window.brainforest.stats().glyphs)).visible, false);
    await page.close();
  });
});
