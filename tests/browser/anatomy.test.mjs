// The gyral anatomy in the viewer (docs/formats.md "Gyral anatomy", docs/architecture.md "Viewer"),
// on the synthetic phantom of tests/support/make_anatomy_phantom.cpp run through the native CLI:
// bf_anatomy_phantom, `brainforest anatomy`, then `brainforest curvature --gyri` for both surfaces
// into a temporary out/.  Checked by numbers: anatomy() has anatomy.json's gyri and areas, the
// decoded _GYRUS_ID counts per gyrus equal the label files', the gyri map is the default, hiding a
// gyrus removes exactly its vertices (and the triangles touching them) and its lines, hover over a
// vertex of a gyrus names it and its lobe, the line overlays have the polylines' point counts, and
// findGyrus frames the gyrus.  One screenshot (coloured by gyrus, lines drawn) is saved for a look.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { after, before, describe, test } from 'node:test';

import { launchBrowser, openViewer, repo, startServer } from '../support/browser.mjs';
import { decodePng } from '../support/png.mjs';
import { cliPath } from '../support/surface_fixtures.mjs';

const phantomPath = () =>
  process.env.BF_ANATOMY_PHANTOM ?? path.join(repo, 'build/native/tests/bf_anatomy_phantom');

function run(program, args) {
  const r = spawnSync(program, args, { encoding: 'utf8', timeout: 600000 });
  if (r.status !== 0)
    throw new Error(`${program} ${args.join(' ')} failed (${r.status}): ${r.stderr || r.error}`);
  return r.stdout;
}

// The keys of a *.gyri.label.gii (one int32 array, GZipBase64Binary or Base64Binary), read here
// independently of the native reader.
function readLabelKeys(file) {
  const xml = fs.readFileSync(file, 'utf8');
  const encoding = xml.match(/Encoding="([^"]+)"/)[1];
  const data = xml.match(/<Data>\s*([^<]*?)\s*<\/Data>/)[1];
  let bytes = Buffer.from(data, 'base64');
  if (/GZip/i.test(encoding)) bytes = zlib.unzipSync(bytes);
  return new Int32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
}

const countsOf = (ids) => {
  const c = new Map();
  for (const id of ids) c.set(id, (c.get(id) ?? 0) + 1);
  return c;
};

const frames = (page) =>
  page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

const missing = [cliPath(), phantomPath()].filter((p) => !fs.existsSync(p));
describe(
  'gyral anatomy in the viewer (phantom)',
  { skip: missing.length ? `not built: ${missing.join(', ')}` : false },
  () => {
    let dir;
    let out;
    let server;
    let browser;
    let page;
    let problems;
    let anatomyJson;
    const labels = {};

    before(async () => {
      dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-anatomy-view-'));
      out = path.join(dir, 'out');
      run(phantomPath(), [path.join(dir, 'phantom')]);
      const p = (f) => path.join(dir, 'phantom', f);
      run(cliPath(), [
        'anatomy',
        '--pial',
        p('pial.ply'),
        '--white',
        p('white.ply'),
        '--atlas',
        p('atlas.nii.gz'),
        '--atlas-table',
        p('atlas.txt'),
        '--atlas-shift',
        '0,0,0',
        '--out',
        path.join(out, 'anatomy'),
      ]);
      for (const s of ['pial', 'white']) {
        const a = path.join(out, 'anatomy');
        run(cliPath(), [
          'curvature',
          '--quiet',
          '--mesh',
          path.join(a, `${s}.surf.gii`),
          '--gyri',
          path.join(a, `${s}.gyri.label.gii`),
          '--name',
          s,
          '--out',
          path.join(out, `${s}.glb`),
        ]);
        labels[s] = readLabelKeys(path.join(a, `${s}.gyri.label.gii`));
        // Still validator-clean with the new attribute.
        const v = JSON.parse(
          run(process.execPath, [
            path.join(repo, 'tests/support/validate_gltf.mjs'),
            path.join(out, `${s}.glb`),
          ]),
        );
        assert.equal(v.errors, 0, JSON.stringify(v));
        assert.equal(v.warnings, 0, JSON.stringify(v));
      }
      anatomyJson = JSON.parse(fs.readFileSync(path.join(out, 'anatomy', 'anatomy.json'), 'utf8'));
      // The same glbs with no anatomy/ next to them, for a start without anatomy.json.
      fs.mkdirSync(path.join(out, 'bare'));
      for (const s of ['pial', 'white'])
        fs.copyFileSync(path.join(out, `${s}.glb`), path.join(out, 'bare', `${s}.glb`));
      [server, browser] = await Promise.all([startServer({ outDir: out }), launchBrowser()]);
      ({ page, problems } = await openViewer(browser.context, server.url));
    });
    after(async () => {
      await Promise.all([server?.close(), browser?.close()]);
      if (dir) fs.rmSync(dir, { recursive: true, force: true });
    });

    test('anatomy() has the gyri, lobes and areas of anatomy.json, and the gyri map is the default', async () => {
      const a = await page.evaluate(() => window.brainforest.anatomy());
      assert.ok(a, 'anatomy.json was not loaded by default');
      assert.equal(a.gyri.length, anatomyJson.gyri.length);
      const lobeName = new Map(anatomyJson.lobes.map((l) => [l.id, l.name]));
      for (const g of anatomyJson.gyri) {
        const got = a.gyri.find((x) => x.id === g.id);
        assert.ok(got, `gyrus ${g.id}`);
        assert.equal(got.name, g.name);
        assert.equal(got.lobe, lobeName.get(g.lobe));
        assert.equal(got.area_mm2.pial, g.area_mm2.pial);
        assert.equal(got.area_mm2.white, g.area_mm2.white);
        assert.deepEqual(got.neighbours, g.neighbours);
      }
      assert.deepEqual(
        a.lobes.map((l) => [l.id, l.name, l.gyri]),
        anatomyJson.lobes.map((l) => [l.id, l.name, l.gyri]),
      );
      const s = await page.evaluate(() => window.brainforest.stats());
      assert.equal(s.colorMap.map, 'gyri');
      assert.equal(s.glyphs.visible, false); // crest glyphs would cover the lines of symmetry
      // The list: every gyrus once, under its lobe.
      const listed = await page.$$eval('#anatomy-lobes details', (ds) =>
        ds.map((d) => [d.dataset.lobe, [...d.querySelectorAll('li')].map((li) => Number(li.dataset.gyrus))]),
      );
      assert.deepEqual(
        listed,
        anatomyJson.lobes.map((l) => [l.name, l.gyri]),
      );
    });

    test('decoded _GYRUS_ID counts per gyrus equal the label files', async () => {
      for (const s of ['pial', 'white']) {
        const ids = await page.evaluate((s) => Array.from(window.brainforest.meshData(s).gyrusIds), s);
        assert.equal(ids.length, labels[s].length, s);
        const want = countsOf(labels[s]);
        const got = countsOf(ids);
        assert.deepEqual(
          [...got].sort((a, b) => a[0] - b[0]),
          [...want].sort((a, b) => a[0] - b[0]),
          s,
        );
        assert.ok(got.size >= anatomyJson.gyri.length, `${s}: ${got.size} ids`);
      }
    });

    test('the line overlays have the polylines point counts', async () => {
      const s = await page.evaluate(() => window.brainforest.stats().anatomy);
      for (const surface of ['pial', 'white']) {
        const sum = (list) => list.reduce((n, p) => n + p.length, 0);
        const want = {
          symmetry: sum(anatomyJson.gyri.map((g) => g.line_of_symmetry[surface])),
          ribs: sum(anatomyJson.gyri.flatMap((g) => g.ribs.map((r) => r[surface]))),
          fundus: sum(anatomyJson.sulcal_boundaries.filter((b) => b.on_fundus).map((b) => b[surface])),
          border: sum(anatomyJson.sulcal_boundaries.filter((b) => !b.on_fundus).map((b) => b[surface])),
        };
        assert.deepEqual(s.lines[surface], want, surface);
        assert.deepEqual(s.shown[surface], want, surface);
        assert.ok(want.symmetry > 100 && want.fundus > 100, JSON.stringify(want));
      }
    });

    test('hover names the gyrus and lobe; hiding the gyrus hides its vertices and lines', async () => {
      const target = anatomyJson.gyri[2]; // a large gyrus in the middle
      const lobe = anatomyJson.lobes.find((l) => l.id === target.lobe).name;
      const found = await page.evaluate((id) => window.brainforest.findGyrus(id), target.id);
      assert.equal(found.surface, 'pial');
      assert.equal(found.vertices, countsOf(labels.pial).get(target.id));
      await frames(page);
      // The vertex of the gyrus nearest the camera: in view, and nothing in front of it.
      const point = await page.evaluate((id) => {
        const d = window.brainforest.meshData('pial');
        let best = null;
        for (let v = 0; v < d.gyrusIds.length; ++v) {
          if (d.gyrusIds[v] !== id) continue;
          const p = window.brainforest.project([
            d.positions[3 * v],
            d.positions[3 * v + 1],
            d.positions[3 * v + 2],
          ]);
          if (!best || p.depth < best.depth) best = { ...p, vertex: v };
        }
        return best;
      }, target.id);
      await page.mouse.move(point.x, point.y);
      await page.waitForFunction(() => window.brainforest.stats().hover?.gyrus);
      const hover = (await page.evaluate(() => window.brainforest.stats())).hover;
      assert.equal(hover.surface, 'pial');
      assert.equal(hover.gyrus.id, target.id);
      assert.equal(hover.gyrus.name, target.name);
      assert.equal(hover.gyrus.lobe, lobe);
      const text = await page.textContent('#hover-readout');
      assert.ok(text.includes(`${target.name}, ${lobe}`), text);

      const before = await page.evaluate(() => window.brainforest.stats().anatomy);
      const after = await page.evaluate((id) => window.brainforest.setGyrusVisible(id, false), target.id);
      const d = await page.evaluate(() => {
        const m = window.brainforest.meshData('pial');
        return { ids: Array.from(m.gyrusIds), indices: Array.from(m.indices) };
      });
      let triangles = 0;
      for (let i = 0; i < d.indices.length; i += 3)
        triangles += [0, 1, 2].every((k) => d.ids[d.indices[i + k]] !== target.id);
      const pial = after.surfaces.find((x) => x.name === 'pial');
      assert.equal(pial.visibleVertices, labels.pial.length - countsOf(labels.pial).get(target.id));
      assert.equal(pial.triangles, triangles);
      assert.ok(triangles < d.indices.length / 3);
      assert.deepEqual(after.hidden, [target.id]);
      assert.equal(
        before.shown.pial.symmetry - after.shown.pial.symmetry,
        target.line_of_symmetry.pial.length,
      );
      assert.equal(await page.isChecked(`#anatomy-lobes li[data-gyrus="${target.id}"] input`), false);
      // The same point now hits what is behind the hidden gyrus (or nothing), not the gyrus.
      await frames(page);
      const behind = await page.evaluate(({ x, y }) => {
        const hit = window.brainforest.pick(x, y);
        return (
          hit && { surface: hit.surface, id: window.brainforest.meshData(hit.surface).gyrusIds[hit.vertex] }
        );
      }, point);
      assert.notEqual(behind?.id, target.id, JSON.stringify(behind));
      await page.evaluate(() => window.brainforest.pick(-1, -1));
      // The checkbox shows it again.
      await page.click(`#anatomy-lobes li[data-gyrus="${target.id}"] input`);
      const shown = await page.evaluate(() => window.brainforest.stats().anatomy);
      assert.deepEqual(shown.hidden, []);
      assert.equal(shown.surfaces.find((x) => x.name === 'pial').visibleVertices, labels.pial.length);
    });

    test('clicking a gyrus name in the list frames it', async () => {
      const g = anatomyJson.gyri[4];
      const camera = () => page.evaluate(() => window.brainforest.project([0, 0, 0]));
      const before = await camera();
      await page.click(`#anatomy-lobes li[data-gyrus="${g.id}"] .gyrus-name`);
      await frames(page);
      assert.equal(await page.$eval('#anatomy-lobes li.found', (li) => Number(li.dataset.gyrus)), g.id);
      const after = await camera();
      assert.ok(Math.hypot(after.x - before.x, after.y - before.y) > 5, JSON.stringify({ before, after }));
      // The framed gyrus is in the middle of the view: its nearest vertex projects inside the canvas.
      const inside = await page.evaluate((id) => {
        const d = window.brainforest.meshData('pial');
        const r = document.getElementById('canvas3d').getBoundingClientRect();
        let n = 0;
        let total = 0;
        for (let v = 0; v < d.gyrusIds.length; ++v) {
          if (d.gyrusIds[v] !== id) continue;
          ++total;
          const p = window.brainforest.project([
            d.positions[3 * v],
            d.positions[3 * v + 1],
            d.positions[3 * v + 2],
          ]);
          n += p.x >= r.left && p.x <= r.right && p.y >= r.top && p.y <= r.bottom;
        }
        return n / total;
      }, g.id);
      assert.ok(inside > 0.95, `${inside} of the gyrus in view`);
    });

    // Each frame of a cortex costs seconds on SwiftShader: loading anatomy.json (lines, list, glyphs
    // off), every change, and new surfaces under a loaded anatomy draw one frame each.
    // The gyrus list scrolls in the side panel: it neither grows the page nor resizes the 3D view
    // (a resize is one more frame, of more pixels).
    test('anatomy.json costs no frame at start: the surfaces frame draws the lines', async () => {
      const start = async (query) => {
        const { page: p } = await openViewer(browser.context, server.url + query);
        const s = await p.evaluate(() => ({
          ...window.brainforest.stats(),
          canvas: ((c) => [c.clientWidth, c.clientHeight])(document.getElementById('canvas3d')),
          page: [document.documentElement.scrollWidth, document.documentElement.scrollHeight],
          viewport: [innerWidth, innerHeight],
        }));
        await p.close();
        return s;
      };
      const bare = await start('?model=/out/bare/pial.glb,/out/bare/white.glb');
      assert.equal(bare.anatomy, null);
      const withAnatomy = await start('');
      assert.equal(withAnatomy.anatomy.gyri, anatomyJson.gyri.length);
      assert.ok(withAnatomy.anatomy.shown.pial.symmetry > 0, JSON.stringify(withAnatomy.anatomy.shown));
      assert.equal(withAnatomy.frames, bare.frames);
      assert.deepEqual(withAnatomy.canvas, bare.canvas);
      assert.deepEqual(withAnatomy.page, withAnatomy.viewport);
    });

    test('loading anatomy.json, each change and new surfaces draw one frame each', async () => {
      const drawn = async (action, arg) => {
        const before = await page.evaluate(() => window.brainforest.stats().frames);
        await page.evaluate(action, arg);
        return (await page.evaluate(() => window.brainforest.stats().frames)) - before;
      };
      const { source, lines } = await page.evaluate(() => window.brainforest.stats().anatomy);
      const id = anatomyJson.gyri[1].id;
      assert.equal(await drawn((u) => window.brainforest.loadAnatomy(u), source), 1, 'loadAnatomy');
      assert.equal(await drawn((g) => window.brainforest.setGyrusVisible(g, false), id), 1, 'hide');
      assert.equal(await drawn((g) => window.brainforest.setGyrusVisible(g, true), id), 1, 'show');
      assert.equal(await drawn(() => window.brainforest.setAnatomyLines(false)), 1, 'lines off');
      assert.equal(await drawn(() => window.brainforest.setAnatomyLines(true)), 1, 'lines on');
      assert.equal(await drawn((g) => window.brainforest.findGyrus(g), id), 1, 'findGyrus');
      const reload = () => window.brainforest.loadModel(['/out/pial.glb', '/out/white.glb']);
      assert.equal(await drawn(reload), 1, 'loadModel');
      // The lines are drawn again on the new surfaces.
      const s = await page.evaluate(() => window.brainforest.stats().anatomy);
      assert.deepEqual(s.lines, lines);
      assert.deepEqual(s.shown, lines);
    });

    test('screenshot: the phantom coloured by gyrus with its lines; no page error', async () => {
      await page.evaluate(() => window.brainforest.view([1, -0.6, 0.5]));
      await frames(page);
      const png = await page.locator('#canvas3d').screenshot();
      const file = process.env.BF_SCREENSHOT_DIR
        ? path.join(process.env.BF_SCREENSHOT_DIR, 'anatomy.png')
        : path.join(os.tmpdir(), 'bf-anatomy.png');
      fs.writeFileSync(file, png);
      const img = decodePng(png);
      // Distinct gyrus colours on the canvas: at least the gyri's own (grey and background aside).
      const colours = new Set();
      for (let i = 0; i < img.data.length; i += 4 * 7)
        colours.add(((img.data[i] >> 4) << 8) | ((img.data[i + 1] >> 4) << 4) | (img.data[i + 2] >> 4));
      assert.ok(colours.size > 20, `${colours.size} colours`);
      assert.deepEqual(problems, []);
      const s = await page.evaluate(() => window.brainforest.stats());
      assert.equal(s.error, null);
    });
  },
);
