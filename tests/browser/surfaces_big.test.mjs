// The surface viewer on surfaces of a cortex's size: a 240,000-vertex bumpy torus made at test time
// (load, colour, recompute, cut and pick times; the page's thread stays free during recompute), and
// the pial.glb and white.glb that `brainforest build` wrote into $BF_BUILD_OUT, when it is set.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { describe, test } from 'node:test';

import { bumpyTorus, makeSurfaceGlb } from '../support/surface_fixtures.mjs';
import { builtSurfaceGlbs, viewerSuite } from '../support/surface_viewer.mjs';

// A surface of a cortex's size: 240,000 vertices, 480,000 triangles.  Measures load, colouring,
// recompute in the worker (with the longest stall of the page's thread meanwhile), a cut and a
// pick; asserts only what holds on any machine: the page's thread stays free during recompute.
describe('viewer: a 240,000-vertex surface', () => {
  const suite = viewerSuite({
    prefix: 'bf-surfaces-big-',
    make: (dir) => {
      makeSurfaceGlb(dir, 'torus', bumpyTorus(40, 15, 600, 400));
    },
  });

  test('load, recompute, cut and pick times; the page stays responsive', async (t) => {
    const { page } = await suite.open();
    const r = await page.evaluate(async () => {
      const frames = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const t0 = performance.now();
      const loaded = await window.brainforest.loadModel('/out/torus.glb');
      const load = performance.now() - t0;
      const { extras } = window.brainforest.meshData('torus');
      const glyphs = {
        shown: window.brainforest.stats().glyphs,
        file: { crest: extras.crest_points.length, valley: extras.valley_points.length },
      };
      await frames();
      const t1 = performance.now();
      window.brainforest.setColorMap('mean');
      const color = performance.now() - t1;
      await frames();
      const t3 = performance.now();
      window.brainforest.view([1, -0.5, 0.8]);
      await frames();
      const frame = performance.now() - t3;
      // A timer every 10 ms on the page's thread; its gaps while the worker computes are the
      // page's stalls.  (The recolouring and drawing afterwards are on the page's thread and on
      // SwiftShader's, which shares the 2 cores; they are measured apart as recolorMs.)
      const gaps = [];
      let last = performance.now();
      let running = true;
      const tick = () => {
        const now = performance.now();
        gaps.push([now, now - last]);
        last = now;
        if (running) setTimeout(tick, 10);
      };
      tick();
      const rc = await window.brainforest.recompute(2);
      running = false;
      const during = gaps.filter(([at]) => at > rc.startedAt && at <= rc.computedAt);
      const maxGap = Math.max(...during.map(([, g]) => g));
      await frames();
      const cut = await window.brainforest.slice('y', 0);
      const p = window.brainforest.project([55, 0, 0]);
      const t2 = performance.now();
      const pick = window.brainforest.pick(p.x, p.y);
      const pickMs = performance.now() - t2;
      return {
        loaded,
        glyphs,
        load,
        color,
        frame,
        recompute: rc.ms,
        computeMs: rc.computeMs,
        recolorMs: rc.recolorMs,
        ticks: during.length,
        maxGap,
        cut: cut.ms,
        cutCompute: cut.computeMs,
        lines: cut.polylines.length,
        pick: pickMs,
        picked: pick !== null,
      };
    });
    t.diagnostic(
      `240K vertices: load ${r.load.toFixed(0)} ms, colour map ${r.color.toFixed(0)} ms, one frame (SwiftShader) ${r.frame.toFixed(0)} ms; ` +
        `recompute(2) ${r.recompute.toFixed(0)} ms (WASM ${r.computeMs.toFixed(0)} ms in the worker, recolour ${r.recolorMs.toFixed(0)} ms), ` +
        `longest page stall while computing ${r.maxGap.toFixed(0)} ms over ${r.ticks} ticks; ` +
        `cut ${r.cut.toFixed(0)} ms (WASM ${r.cutCompute.toFixed(0)} ms); pick ${r.pick.toFixed(0)} ms`,
    );
    assert.deepEqual(r.loaded.surfaces, [{ name: 'torus', vertices: 240000, triangles: 480000 }]);
    // Thousands of extremal points (drawn as points beyond 5000 of a kind), all of the file's.
    const { shown, file } = r.glyphs;
    assert.deepEqual({ crest: shown.crest, valley: shown.valley }, file);
    assert.ok(file.crest + file.valley > 1000, JSON.stringify(file));
    // The plane y = 0 cuts the torus tube twice.
    assert.equal(r.lines, 2);
    assert.equal(r.picked, true);
    // Curvature ran off the page's thread: the timer kept ticking, and no stall came near the length
    // of the compute (on the page's thread the compute would be one stall as long as itself).  How
    // long the stalls are is a figure (printed above), not a bound: receiving the results and the
    // machine's other jobs stretch them, so a fixed bound (it was 250 ms) depends on the load.
    assert.ok(r.ticks > 5, `${r.ticks} ticks during a ${r.computeMs} ms compute`);
    assert.ok(
      r.maxGap < r.computeMs / 2,
      `the page stalled ${r.maxGap} ms while the worker computed for ${r.computeMs} ms`,
    );
    await page.close();
  });
});

// The real thing, when `brainforest build` (tools/test.sh runs it into $BF_BUILD_OUT) wrote
// pial.glb and white.glb: they only exist when every surface guarantee held.  Counts must equal
// those of the PLY surfaces the same run wrote.
const { buildOut, builtGlbs, skip } = builtSurfaceGlbs();
describe(
  'viewer on out/{pial,white}.glb of `brainforest build`',
  {
    skip,
  },
  () => {
    const suite = viewerSuite({ outDir: buildOut });

    test('the built surfaces load by default with the PLY counts, and cut and recolour', async (t) => {
      const expected = builtGlbs.map((name) => {
        const ply = fs.readFileSync(path.join(buildOut, 'surfaces', `${name}.ply`));
        const header = ply.subarray(0, ply.indexOf('end_header')).toString('latin1');
        return {
          name,
          vertices: Number(header.match(/element vertex (\d+)/)[1]),
          triangles: Number(header.match(/element face (\d+)/)[1]),
        };
      });
      const { page, problems, loadMs } = await suite.open();
      const s = await page.evaluate(() => window.brainforest.stats());
      t.diagnostic(
        `${expected.map((e) => `${e.name} ${e.vertices} vertices`).join(', ')}: viewer ready in ${loadMs} ms, ` +
          `glbs loaded in ${s.timings.lastModelLoadMs?.toFixed(0)} ms, shown in ${s.timings.lastModelShowMs?.toFixed(0)} ms`,
      );
      assert.deepEqual(
        s.surfaces.map(({ name, vertices, triangles }) => ({ name, vertices, triangles })),
        expected,
      );
      assert.equal(s.error, null);
      assert.deepEqual(problems, []);
      // A coronal cut through the middle gives closed loops on every surface.
      const y = await page.evaluate(() => Number(document.getElementById('slice-slider').value));
      const cut = await page.evaluate((y) => window.brainforest.slice('coronal', y), y);
      t.diagnostic(`coronal cut at y = ${y}: ${cut.polylines.length} polylines in ${cut.ms.toFixed(0)} ms`);
      for (const e of expected)
        assert.ok(
          cut.polylines.some((p) => p.surface === e.name && p.closed),
          `${e.name}: no closed loop at y = ${y}`,
        );
      const rc = await page.evaluate(() => window.brainforest.recompute(2).then((r) => r.computeMs));
      t.diagnostic(`recompute(2) of the built surfaces in the worker: ${rc.toFixed(0)} ms`);
      await page.close();
    });
  },
);
