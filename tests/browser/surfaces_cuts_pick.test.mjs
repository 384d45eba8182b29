// The surface viewer's cuts, pick and glyphs (tests/support/surface_viewer.mjs makes the glbs): cuts
// against the analytic circles (equator length 2 pi r within 0.5 %, oblique planes), the 2 mm coronal
// stepper and the section view, pick against the analytic region types of a dented sphere, and the
// file's crest/valley glyphs with their toggle.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { countNonBackground, decodePng } from '../support/png.mjs';
import { kDent } from '../support/surface_fixtures.mjs';
import { frames, kRadius, makeSphereAndDent, readMesh, viewerSuite } from '../support/surface_viewer.mjs';

describe('viewer: surfaces', () => {
  const suite = viewerSuite({ make: makeSphereAndDent });

  test('cuts: the equator is one closed polyline of length 2 pi r; oblique planes; 2 mm coronal steps', async (t) => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    const plain = (r) => ({ ...r, polylines: r.polylines.map((p) => ({ ...p })) });
    const equator = plain(await page.evaluate(() => window.brainforest.slice('z', 0)));
    assert.equal(equator.polylines.length, 1);
    const [loop] = equator.polylines;
    assert.equal(loop.closed, true);
    const truth = 2 * Math.PI * kRadius;
    const error = Math.abs(loop.length - truth) / truth;
    t.diagnostic(
      `equator: ${loop.points.length} points, length ${loop.length.toFixed(4)} mm vs 2 pi r = ${truth.toFixed(4)} (${(100 * error).toFixed(3)} %), ${equator.ms.toFixed(1)} ms`,
    );
    assert.ok(error < 0.005, `equator length off by ${(100 * error).toFixed(3)} %`);
    for (const [x, y, z] of loop.points) {
      assert.ok(Math.abs(z) < 1e-5, `point off the plane: z = ${z}`);
      assert.ok(Math.abs(Math.hypot(x, y) - kRadius) < 0.05, `point off the circle: r = ${Math.hypot(x, y)}`);
    }
    // The polyline's length is that of its points, closed.
    let length = 0;
    loop.points.forEach(
      (p, i) => (length += Math.hypot(...p.map((c, k) => c - loop.points[(i + 1) % loop.points.length][k]))),
    );
    assert.ok(Math.abs(length - loop.length) < 1e-6 * length);
    assert.equal((await page.evaluate(() => window.brainforest.stats().cut)).segments, loop.points.length);

    // Oblique plane n.x = 10 with n = (1, 1, 1)/sqrt(3): a circle of radius sqrt(r^2 - 10^2).
    const oblique = await page.evaluate(() => window.brainforest.slice({ normal: [1, 1, 1], offset: 10 }));
    assert.equal(oblique.polylines.length, 1);
    const small = 2 * Math.PI * Math.sqrt(kRadius ** 2 - 100);
    assert.ok(
      Math.abs(oblique.polylines[0].length - small) / small < 0.005,
      `${oblique.polylines[0].length} vs ${small}`,
    );
    // A plane that misses the sphere cuts nothing.
    assert.deepEqual((await page.evaluate(() => window.brainforest.slice('x', 25))).polylines, []);

    // The coronal stepper: 2 mm steps along y, each a circle of radius sqrt(r^2 - y^2).
    const start = await page.evaluate(() => window.brainforest.slice('coronal', 0));
    assert.equal(start.polylines.length, 1);
    assert.equal(await page.getAttribute('#slice-slider', 'step'), '2');
    for (const y of [2, 4]) {
      await page.click('#slice-next');
      await page.waitForFunction((y) => window.brainforest.stats().cut?.plane.point[1] === y, y);
      assert.equal(await page.textContent('#slice-offset'), y.toFixed(1));
      const readout = await page.textContent('#slice-readout');
      const mm = Number(readout.match(/([\d.]+) mm in all/)[1]);
      const c = 2 * Math.PI * Math.sqrt(kRadius ** 2 - y * y);
      assert.ok(Math.abs(mm - c) / c < 0.005, `coronal y = ${y}: ${readout} vs ${c.toFixed(1)}`);
    }
    await page.click('#slice-prev');
    await page.waitForFunction(() => window.brainforest.stats().cut?.plane.point[1] === 2);
    // Dragging the slider over 20 steps at once makes the last cut, not 20 queued ones.
    const before = (await page.evaluate(() => window.brainforest.stats().cut)).count;
    await page.evaluate(() => {
      const slider = document.getElementById('slice-slider');
      for (let i = 0; i < 20; ++i) {
        slider.value = String(-18 + 2 * i);
        slider.dispatchEvent(new Event('input'));
      }
    });
    await page.waitForFunction(() => window.brainforest.stats().cut?.plane.point[1] === 20);
    await page.evaluate(() => new Promise((r) => setTimeout(r, 300)));
    const made = (await page.evaluate(() => window.brainforest.stats().cut)).count - before;
    assert.ok(made >= 1 && made <= 3, `${made} cuts made for 20 slider moves`);
    assert.equal((await page.evaluate(() => window.brainforest.stats().cut)).plane.point[1], 20);
    await page.click('#slice-prev');
    await page.waitForFunction(() => window.brainforest.stats().cut?.plane.point[1] === 18);
    // With no contour stack, the section view draws the cut (a circle) in its own plane.
    const section = decodePng(await page.locator('#canvas2d').screenshot());
    const drawn = countNonBackground(section) / (section.width * section.height);
    assert.ok(drawn > 0.003 && drawn < 0.2, `section view: ${(100 * drawn).toFixed(2)} % drawn`);
    const bad = await page.evaluate(() =>
      window.brainforest.slice('w', 1).then(
        () => null,
        (e) => e.message,
      ),
    );
    assert.match(bad, /unknown axis "w"/);
    await page.close();
  });

  test('pick: the dent centre is a depression, the far side a protrusion, with the region highlighted', async () => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    const mesh = await readMesh(page, 'dented');
    const regions = new Map(mesh.extras.regions.map((r) => [r.id, r]));
    // The vertex whose direction is nearest `dir` (the analytic centre of the dent, or its antipode).
    const nearest = (dir) => {
      let best = 0;
      let bestCos = -2;
      for (let v = 0; v < mesh.positions.length / 3; ++v) {
        const p = mesh.positions.slice(3 * v, 3 * v + 3);
        const cos = (p[0] * dir[0] + p[1] * dir[1] + p[2] * dir[2]) / Math.hypot(...p);
        if (cos > bestCos) [best, bestCos] = [v, cos];
      }
      return best;
    };
    for (const [dir, type, name] of [
      [kDent.at, 2, 'depression'],
      [kDent.far, 1, 'protrusion'],
    ]) {
      await page.evaluate((d) => window.brainforest.view(d), dir);
      const v = nearest(dir);
      const at = await page.evaluate(
        (p) => window.brainforest.project(p),
        mesh.positions.slice(3 * v, 3 * v + 3),
      );
      const pick = await page.evaluate(([x, y]) => window.brainforest.pick(x, y), [at.x, at.y]);
      assert.ok(pick, `nothing picked at the ${name}`);
      const d = Math.hypot(...pick.position.map((x, c) => x - mesh.positions[3 * v + c]));
      assert.ok(d < 1, `picked vertex ${pick.vertex} is ${d} mm from vertex ${v}`);
      assert.equal(pick.regionType, type, `${name}: ${JSON.stringify(pick)}`);
      assert.equal(pick.regionTypeName, name);
      assert.equal(pick.regionId, mesh.metrics._region_id[pick.vertex]);
      const region = regions.get(pick.regionId);
      assert.equal(pick.areaMm2, region.area_mm2);
      assert.equal(pick.highlighted, region.vertices);
      assert.match(await page.textContent('#pick-info'), new RegExp(`region ${pick.regionId}, ${name}`));
      // A mouse click at the same place picks the same.
      await page.mouse.click(at.x, at.y);
      assert.equal((await page.evaluate(() => window.brainforest.stats().pick)).regionId, pick.regionId);
    }
    // Off the surface nothing is picked.
    assert.equal(await page.evaluate(() => window.brainforest.pick(2, 2)), null);
    await page.close();
  });

  test('crest and valley points are drawn as glyphs and toggled', async () => {
    const { page } = await suite.open();
    await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    const mesh = await readMesh(page, 'dented');
    let g = await page.evaluate(() => window.brainforest.stats().glyphs);
    assert.deepEqual(g, {
      crest: mesh.extras.crest_points.length,
      valley: mesh.extras.valley_points.length,
      visible: true,
    });
    assert.ok(g.crest + g.valley > 0, 'the dent has extremal points');
    await frames(page);
    const on = decodePng(await page.locator('#canvas3d').screenshot());
    await page.click('#glyph-toggle');
    g = await page.evaluate(() => window.brainforest.stats().glyphs);
    assert.equal(g.visible, false);
    await frames(page);
    const off = decodePng(await page.locator('#canvas3d').screenshot());
    let diff = 0;
    for (let i = 0; i < on.data.length; i += on.channels)
      if (on.data[i] !== off.data[i] || on.data[i + 2] !== off.data[i + 2]) ++diff;
    assert.ok(diff > 20, `hiding the glyphs changed ${diff} pixels`);
    await page.close();
  });
});
