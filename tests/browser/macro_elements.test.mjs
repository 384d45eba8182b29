// Macro elements in the viewer (docs/formats.md "Macro elements", docs/architecture.md "Viewer"),
// on the cube-sphere layout of tests/support/macro_element_fixtures.mjs written as `brainforest
// build` writes out/ (pial.glb and white.glb with _GYRUS_ID and _MACRO_ELEMENT_ID, anatomy/,
// macro_elements/).  Checked by numbers: macroElements() has the file's MEs with the anatomy's
// gyrus and lobe names, the decoded _MACRO_ELEMENT_ID equals the fixture's, the sides are drawn on
// both surfaces with the layout's segment count and toggle, a click on the middle of an ME shows
// it in the panel and highlights its triangles, a malformed file is refused with a message
// naming the key (the layer shown stays), no file means no panel and no error, and the file costs
// no frame at start.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { launchBrowser, openViewer, startServer } from '../support/browser.mjs';
import { sideSegmentCount, writeLayoutOut } from '../support/macro_element_fixtures.mjs';

const frames = (page) =>
  page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

describe('macro elements in the viewer (cube-sphere layout)', () => {
  let dir;
  let out;
  let server;
  let browser;
  let page;
  let problems;
  let layout;

  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-macro-view-'));
    out = path.join(dir, 'out');
    layout = writeLayoutOut(out);
    // The same glbs alone (no anatomy/, no macro_elements/), and a malformed file and a non-JSON one.
    fs.mkdirSync(path.join(out, 'bare'));
    for (const s of ['pial', 'white'])
      fs.copyFileSync(path.join(out, `${s}.glb`), path.join(out, 'bare', `${s}.glb`));
    fs.mkdirSync(path.join(out, 'bad'));
    const bad = JSON.parse(JSON.stringify(layout.json));
    bad.macro_elements[2].neighbours.pop();
    fs.writeFileSync(path.join(out, 'bad', 'macro_elements.json'), JSON.stringify(bad));
    fs.writeFileSync(path.join(out, 'bad', 'truncated.json'), JSON.stringify(layout.json).slice(0, 500));
    [server, browser] = await Promise.all([startServer({ outDir: out }), launchBrowser()]);
    ({ page, problems } = await openViewer(browser.context, server.url));
  });
  after(async () => {
    await Promise.all([server?.close(), browser?.close()]);
    if (dir) fs.rmSync(dir, { recursive: true, force: true });
  });

  test('macroElements() has the MEs of macro_elements.json, named from anatomy.json', async () => {
    const list = await page.evaluate(() => window.brainforest.macroElements());
    assert.ok(list, 'macro_elements.json was not loaded by default');
    assert.equal(list.length, layout.macroElements.length);
    const lobeName = new Map(layout.anatomy.lobes.map((l) => [l.id, l.name]));
    const gyrusName = new Map(layout.anatomy.gyri.map((g) => [g.id, g.name]));
    for (const [i, want] of layout.macroElements.entries()) {
      const got = list[i];
      assert.equal(got.id, want.id);
      assert.equal(got.name, want.name);
      assert.equal(got.gyrus, want.gyrus);
      assert.equal(got.lobe, want.lobe);
      assert.equal(got.gyrusName, gyrusName.get(want.gyrus));
      assert.equal(got.lobeName, lobeName.get(want.lobe));
      assert.deepEqual(got.neighbours, want.neighbours);
      assert.deepEqual(got.fit, want.fit);
      assert.deepEqual(got.alignment_deg, want.alignment_deg);
      assert.deepEqual(got.corners, want.corners);
    }
    for (const s of ['pial', 'white']) {
      const ids = await page.evaluate((s) => Array.from(window.brainforest.meshData(s).macroElementIds), s);
      assert.deepEqual(ids, Array.from(layout.vertexMacroElement), s);
    }
    assert.equal(await page.isVisible('#macro-panel'), true);
    assert.equal(await page.textContent('#macro-summary'), '(20 MEs, 44 sides)');
  });

  test('the sides are drawn on both surfaces, and the checkbox hides them', async () => {
    const segments = sideSegmentCount(layout);
    assert.equal(segments, 44 * 8);
    const s = await page.evaluate(() => window.brainforest.stats().macroElements);
    assert.deepEqual(s.segments, { pial: segments, white: segments });
    assert.deepEqual(s.drawn, { pial: segments, white: segments });
    assert.deepEqual(s.shown, { pial: segments, white: segments });
    assert.equal(s.sides, layout.sides.length);
    const before = await page.evaluate(() => window.brainforest.stats().frames);
    await page.click('#macro-sides');
    const off = await page.evaluate(() => window.brainforest.stats());
    assert.equal(off.macroElements.sidesVisible, false);
    assert.deepEqual(off.macroElements.shown, { pial: 0, white: 0 });
    assert.equal(off.frames - before, 1);
    await page.click('#macro-sides');
    const on = await page.evaluate(() => window.brainforest.setMacroElementSides(true));
    assert.deepEqual(on.shown, { pial: segments, white: segments });
    assert.equal(await page.isChecked('#macro-sides'), true);
  });

  test('a click on the middle of an ME shows it in the panel and highlights it', async () => {
    await page.evaluate(() => window.brainforest.view([0.9, 0.5, 0.7]));
    await frames(page);
    // The ME whose middle vertex (on the pial, the outer surface) is nearest the camera.
    const target = await page.evaluate(
      (centres) => {
        const d = window.brainforest.meshData('pial');
        let best = null;
        for (const [id, v] of centres) {
          const p = window.brainforest.project([
            d.positions[3 * v],
            d.positions[3 * v + 1],
            d.positions[3 * v + 2],
          ]);
          if (!best || p.depth < best.depth) best = { ...p, id, vertex: v };
        }
        return best;
      },
      [...layout.centreVertex],
    );
    const want = layout.macroElements[target.id - 1];
    await page.mouse.click(target.x, target.y);
    await page.waitForSelector(`#macro-pick[data-id="${want.id}"]`);
    const rows = await page.$$eval('#macro-pick div', (ds) =>
      Object.fromEntries(ds.map((d) => [d.dataset.key, d.textContent])),
    );
    const gyrus = layout.anatomy.gyri.find((g) => g.id === want.gyrus);
    const lobe = layout.anatomy.lobes.find((l) => l.id === want.lobe);
    assert.equal(rows['macro element'], `macro element: ${want.name} (id ${want.id})`);
    assert.equal(rows.gyrus, `gyrus: ${gyrus.name} (${gyrus.id})`);
    assert.equal(rows.lobe, `lobe: ${lobe.name} (${lobe.id})`);
    const names = want.neighbours.map((n, i) =>
      n === null ? `${i}: border` : `${i}: ${layout.macroElements[n - 1].name} (${n})`,
    );
    assert.equal(rows.neighbours, `neighbours: ${names.join(', ')}`);
    for (const s of ['pial', 'white'])
      assert.ok(
        rows['fit p95 / max'].includes(
          `${s} ${want.fit[s].p95_mm.toFixed(2)} mm / ${want.fit[s].max_mm.toFixed(2)} mm (${want.fit[s].vertices} vertices)`,
        ),
        rows['fit p95 / max'],
      );
    assert.equal(
      rows.alignment,
      `alignment: ${want.alignment_deg.before.toFixed(1)}° before, ${want.alignment_deg.after.toFixed(1)}° after`,
    );
    // Highlighted: the triangles with all three vertices in the ME, on both surfaces.
    const t = layout.mesh.pial.indices;
    const ids = layout.vertexMacroElement;
    let triangles = 0;
    for (let i = 0; i < t.length; i += 3) triangles += [0, 1, 2].every((k) => ids[t[i + k]] === want.id);
    const s = await page.evaluate(() => window.brainforest.stats().macroElements);
    assert.equal(s.picked, want.id);
    assert.deepEqual(s.highlighted, { pial: triangles, white: triangles });
    assert.ok(triangles >= 7 * 7 * 2, `${triangles} triangles`);
    // pickMacroElement(id) picks another one the same way; null clears.
    const other = await page.evaluate(
      (id) => window.brainforest.pickMacroElement(id),
      want.neighbours.find((n) => n),
    );
    assert.equal(other.name, layout.macroElements[other.id - 1].name);
    assert.equal(await page.getAttribute('#macro-pick', 'data-id'), String(other.id));
    await page.evaluate(() => window.brainforest.pickMacroElement(null));
    assert.equal(await page.getAttribute('#macro-pick', 'data-id'), null);
    // A click on the background picks nothing.
    const box = await page.locator('#canvas3d').boundingBox();
    await page.mouse.click(box.x + 5, box.y + 5);
    assert.equal((await page.evaluate(() => window.brainforest.stats().macroElements)).picked, null);
  });

  test('a malformed macro_elements.json is refused with a message naming the key', async () => {
    const source = (await page.evaluate(() => window.brainforest.stats().macroElements)).source;
    const message = await page.evaluate(
      (u) =>
        window.brainforest.loadMacroElements(u).then(
          () => null,
          (e) => e.message,
        ),
      '/out/bad/macro_elements.json',
    );
    assert.equal(
      message,
      '/out/bad/macro_elements.json: macro_elements[2].neighbours: expected 4 entries (an id or null), got an array of 3',
    );
    assert.equal(await page.textContent('#error'), message);
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.equal(s.error, message);
    assert.equal(s.macroElements.source, source); // the layer shown stays
    const truncated = await page.evaluate(
      (u) =>
        window.brainforest.loadMacroElements(u).then(
          () => null,
          (e) => e.message,
        ),
      '/out/bad/truncated.json',
    );
    assert.match(truncated, /^\/out\/bad\/truncated\.json: not JSON \(/);
    // Loading the good one again clears the error.
    await page.evaluate((u) => window.brainforest.loadMacroElements(u), source);
    assert.equal((await page.evaluate(() => window.brainforest.stats())).error, null);
  });

  test('no macro_elements.json: no panel, no error; the file costs no frame at start', async () => {
    const start = async (query) => {
      const { page: p, problems: seen } = await openViewer(browser.context, server.url + query);
      const s = await p.evaluate(() => ({
        ...window.brainforest.stats(),
        list: window.brainforest.macroElements(),
        panel: !document.getElementById('macro-panel').hidden,
        error: document.getElementById('error').textContent,
      }));
      await p.close();
      return { ...s, seen };
    };
    const bare = await start(
      '?model=/out/bare/pial.glb,/out/bare/white.glb&anatomy=/out/anatomy/anatomy.json',
    );
    assert.equal(bare.list, null);
    assert.equal(bare.macroElements, null);
    assert.equal(bare.panel, false);
    assert.equal(bare.error, '');
    assert.deepEqual(bare.seen, []);
    const withFile = await start('');
    assert.equal(withFile.list.length, 20);
    assert.equal(withFile.panel, true);
    assert.equal(withFile.frames, bare.frames);
  });

  test('no page error', async () => {
    assert.deepEqual(problems, []);
  });
});
