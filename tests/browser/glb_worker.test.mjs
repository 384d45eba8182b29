// Surface glbs are read in the viewer's glb workers (web/js/glb_worker.js, glb_file.js; issues 17
// and 19), in headless Chromium: the fetch, the container, the JSON chunk and the Draco decode run
// in a worker, shown by what ran where (the worker's global scope and the sizes it read against
// the file's, read here; the page's thread JSON.parsed no JSON chunk and started no DRACOLoader blob
// worker), not by durations, which are printed; the arrays the page got equal those of an
// independent decode of the same Draco bitstream by Debian's native draco_decoder
// (tests/support/draco_peer.mjs); broken files inside a well-formed container give errors that name
// the file and the problem.  With BF_BUILD_OUT holding `brainforest build`'s pial.glb and
// white.glb, the same on them, both loaded by default.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { launchBrowser, openViewer, startServer } from '../support/browser.mjs';
import { decodeWithDracoCli, dracoDecoderCli, readGlb, writeGlb } from '../support/draco_peer.mjs';
import { dentedSphere, icosphere, kDent, makeSurfaceGlb } from '../support/surface_fixtures.mjs';
import { builtSurfaceGlbs, expectRefusedGlb } from '../support/surface_viewer.mjs';

// With ?watchGlb in the URL: what the page's own thread does while glbs load, in window.__glbPage:
// the start and length of every text it JSON.parses, the workers it starts, and its long tasks.
function watchGlbPage() {
  if (typeof window === 'undefined' || !new URLSearchParams(location.search).has('watchGlb')) return;
  const w = (window.__glbPage = { parsed: [], workers: [], longTasks: [] });
  const parse = JSON.parse;
  JSON.parse = function (text, reviver) {
    w.parsed.push({ start: String(text).slice(0, 60), length: String(text).length });
    return parse.call(this, text, reviver);
  };
  const NativeWorker = window.Worker;
  window.Worker = class extends NativeWorker {
    constructor(url, options) {
      w.workers.push(String(url));
      super(url, options);
    }
  };
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) w.longTasks.push({ at: e.startTime, ms: e.duration });
  }).observe({ type: 'longtask', buffered: true });
}

// What ran where while `load` (run in the page) loaded glbs: window.__glbPage and the glb stats.
const watchedLoad = (page, load, names) =>
  page.evaluate(
    async ([load, names]) => {
      const before = window.__glbPage.longTasks.length;
      if (load) await window.brainforest.loadModel(load);
      await new Promise((done) => setTimeout(done, 100)); // the long-task entries come after
      const s = window.brainforest.stats();
      return {
        parsing: s.glbParsing,
        surfaces: s.surfaces.map(({ name, vertices, triangles }) => ({ name, vertices, triangles })),
        workers: window.__glbPage.workers,
        parsed: window.__glbPage.parsed,
        longest: Math.max(0, ...window.__glbPage.longTasks.slice(load ? before : 0).map((x) => x.ms)),
        // Every 997th vertex and triangle (all of them for a small mesh): a 1 M-vertex surface's
        // arrays are too big for page.evaluate.
        samples: Object.fromEntries(
          names.map((name) => {
            const d = window.brainforest.meshData(name);
            const step = d.positions.length > 3e5 ? 997 : 1;
            const pick = (a, k) => {
              const out = [];
              for (let i = 0; i < a.length / k; i += step) for (let c = 0; c < k; ++c) out.push(a[k * i + c]);
              return out;
            };
            return [
              name,
              {
                step,
                positions: pick(d.positions, 3),
                normals: pick(d.normals, 3),
                indices: pick(d.indices, 3),
              },
            ];
          }),
        ),
      };
    },
    [load, names],
  );

// Asserts that `file` (a glb on disk, `label` on the server) was read in a worker and that the page's
// thread never parsed its JSON chunk.
function assertParsedInWorker(r, file, label, names) {
  const bytes = fs.readFileSync(file);
  const glb = readGlb(bytes);
  const p = r.parsing.last.find((x) => x.label === label);
  assert.ok(p, `${label} in stats().glbParsing.last`);
  assert.deepEqual(
    { scope: p.scope, bytes: p.bytes, jsonBytes: p.jsonBytes, surfaces: p.surfaces },
    { scope: 'DedicatedWorkerGlobalScope', bytes: bytes.length, jsonBytes: glb.jsonLength, surfaces: names },
  );
  const chunkStart = glb.jsonText.slice(0, 60);
  assert.deepEqual(
    r.parsed.filter((x) => x.start === chunkStart || x.length >= glb.jsonLength - 3),
    [],
    `the page's thread never JSON.parsed the JSON chunk of ${label}`,
  );
  return p;
}

// The sampled arrays against draco_decoder's decode of the same bitstream.
function assertPeerDecode(sample, file, dir) {
  const peer = decodeWithDracoCli(file, dir);
  const { step } = sample;
  const pick = (a) => {
    const out = [];
    for (let i = 0; i < a.length / 3; i += step) out.push(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
    return out;
  };
  assert.deepEqual(sample.indices, pick(peer.indices), 'triangles');
  const [pp, pn] = [pick(peer.positions), pick(peer.normals)];
  assert.equal(sample.positions.length, pp.length);
  let [dp, dn] = [0, 0];
  for (let i = 0; i < pp.length; ++i) {
    dp = Math.max(dp, Math.abs(sample.positions[i] - pp[i]));
    dn = Math.max(dn, Math.abs(sample.normals[i] - pn[i]));
  }
  // The same bitstream dequantized by two builds of libdraco: float32 rounding apart at most.
  assert.ok(dp <= 1e-5 && dn <= 1e-6, `positions ${dp} mm, normals ${dn} apart`);
  return peer;
}

describe('viewer: surface glbs are read in glb workers', () => {
  let server;
  let browser;
  let dir;
  let fixtures;
  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-glb-worker-'));
    fixtures = {
      sphere: makeSurfaceGlb(dir, 'sphere', icosphere(20, 5)),
      dented: makeSurfaceGlb(dir, 'dented', dentedSphere(kDent, 4)),
    };
    // Broken inside a well-formed container (only for the CLI's Draco glb): the Draco bitstream
    // overwritten, a bufferView reaching past the BIN chunk, a scene without meshes.
    if (fixtures.sphere.native) {
      const { json, bin } = readGlb(fs.readFileSync(fixtures.sphere.glb));
      const view =
        json.bufferViews[json.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView];
      const noise = Buffer.from(bin);
      for (let i = 0; i < view.byteLength; ++i) noise[(view.byteOffset ?? 0) + i] = (i * 97 + 13) & 0xff;
      fs.writeFileSync(path.join(dir, 'noise.glb'), writeGlb(json, noise));
      const long = structuredClone(json);
      long.bufferViews[0].byteLength = bin.length + 1000;
      fs.writeFileSync(path.join(dir, 'overlong.glb'), writeGlb(long, bin));
      const empty = structuredClone(json);
      empty.nodes = empty.nodes.map(({ mesh, ...node }) => node);
      fs.writeFileSync(path.join(dir, 'nomesh.glb'), writeGlb(empty, bin));
    }
    [server, browser] = await Promise.all([startServer({ outDir: dir }), launchBrowser()]);
    await browser.context.addInitScript(watchGlbPage);
  });
  after(async () => {
    await Promise.all([server?.close(), browser?.close()]);
    fs.rmSync(dir, { recursive: true, force: true });
  });

  test('the glb is fetched, parsed and Draco-decoded in a glb worker, not on the page', async (t) => {
    const { page, problems } = await openViewer(browser.context, `${server.url}?watchGlb`);
    const r = await watchedLoad(page, '/out/sphere.glb', ['sphere']);
    const p = assertParsedInWorker(r, fixtures.sphere.glb, '/out/sphere.glb', ['sphere']);
    t.diagnostic(
      `parsed in the worker in ${p.ms.toFixed(0)} ms; longest page task meanwhile ${r.longest.toFixed(0)} ms`,
    );
    // Icosphere of level 5: 10 * 4^5 + 2 vertices, 20 * 4^5 triangles.
    assert.deepEqual(r.surfaces, [{ name: 'sphere', vertices: 10242, triangles: 20480 }]);
    assert.equal(p.draco, fixtures.sphere.native);
    assert.ok(
      r.workers.some((u) => /\/glb_worker\.js$/.test(u)),
      `the page started a glb worker: ${r.workers}`,
    );
    assert.deepEqual(
      r.workers.filter((u) => u.startsWith('blob:')),
      [],
      'no DRACOLoader worker on the page',
    );
    assert.deepEqual(problems, []);
    if (!fixtures.sphere.native || !dracoDecoderCli())
      t.diagnostic('no Draco glb or no draco_decoder: the peer decode is skipped');
    else assertPeerDecode(r.samples.sphere, fixtures.sphere.glb, dir);
    await page.close();
  });

  test('a broken Draco bitstream, a bufferView past the BIN chunk and no mesh: errors that name the file', async (t) => {
    if (!fixtures.sphere.native) return t.skip('the CLI writes no Draco glb');
    const { page } = await openViewer(browser.context, server.url);
    await page.evaluate(() => window.brainforest.loadModel('/out/sphere.glb'));
    for (const [file, words] of [
      ['noise.glb', /^\/out\/noise\.glb: corrupt glb \(Draco: /],
      [
        'overlong.glb',
        /^\/out\/overlong\.glb: corrupt glb \(bufferView 0 ends 1000 bytes past the BIN chunk\)$/,
      ],
      ['nomesh.glb', /^\/out\/nomesh\.glb: the glb holds no mesh$/],
    ]) {
      await expectRefusedGlb(page, `/out/${file}`, words);
    }
    // The glb workers survived the bad files: the next good one loads.
    const r = await page.evaluate(() => window.brainforest.loadModel('/out/dented.glb'));
    assert.equal(r.surfaces[0].name, 'dented');
    await page.close();
  });
});

// `brainforest build`'s surfaces (tools/test.sh runs it into $BF_BUILD_OUT), loaded by default.
const { buildOut, builtGlbs, skip } = builtSurfaceGlbs();
describe(
  'viewer: out/{pial,white}.glb of `brainforest build` read in glb workers',
  {
    skip,
  },
  () => {
    let server;
    let browser;
    let dir;
    before(async () => {
      dir = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-glb-worker-built-'));
      [server, browser] = await Promise.all([startServer({ outDir: buildOut }), launchBrowser()]);
      await browser.context.addInitScript(watchGlbPage);
    });
    after(async () => {
      await Promise.all([server?.close(), browser?.close()]);
      fs.rmSync(dir, { recursive: true, force: true });
    });

    test("both parsed in workers at start; their arrays are draco_decoder's", async (t) => {
      const { page, problems } = await openViewer(browser.context, `${server.url}?watchGlb`);
      const r = await watchedLoad(page, null, builtGlbs);
      assert.deepEqual(problems, []);
      const ms = [];
      for (const name of builtGlbs) {
        const file = path.join(buildOut, `${name}.glb`);
        const p = assertParsedInWorker(r, file, `/out/${name}.glb`, [name]);
        assert.equal(p.draco, true);
        ms.push(`${name} ${p.ms.toFixed(0)} ms (Draco ${p.steps.dracoMs.toFixed(0)})`);
        if (!dracoDecoderCli()) continue;
        const peer = assertPeerDecode(r.samples[name], file, dir);
        const s = r.surfaces.find((x) => x.name === name);
        assert.deepEqual([s.vertices, s.triangles], [peer.positions.length / 3, peer.indices.length / 3]);
      }
      t.diagnostic(
        `parsed in the glb workers: ${ms.join(', ')}; longest page task during the whole start ${r.longest.toFixed(0)} ms`,
      );
      assert.deepEqual(
        r.workers.filter((u) => u.startsWith('blob:')),
        [],
        'no DRACOLoader worker on the page',
      );
      await page.close();
    });
  },
);
