#!/usr/bin/env node
// Benchmark of a drawer's neurons in the viewer (issue 18: "a drawer's file loads in the browser in <= 200
// ms"; web/js/drawer_neurons.js, neuron_worker.js) in Debian's headless Chromium (SwiftShader): the analytic
// shell-sector model (tests/browser/model_fixture.mjs, --spans knot spans) with a population of --cell (default:
// Debian's traced pyramidal cell, /usr/share/nrn/demo/pyramid.nrn, converted by tools/nrn_to_swc.py) placed by
// `brainforest neurons place --density D`, written once into --dir (not timed) and reused.  Measures, as medians
// over --repeats distinct elements: drawerNeurons(fe) (fetch of fe-NNNNNN.swc, parse in the neuron worker,
// transfer, line segments drawn), next to `brainforest inspect` of the same files (the native reader, run in
// the same invocation: the ratio says what the page's path costs over reading the file natively).
// Usage: node tools/bench/drawer_neurons.mjs [--dir DIR] [--spans N] [--density PER_MM3] [--repeats N]
//                                            [--cell CELL.swc]
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { launchBrowser, openViewer, repo, startServer } from '../../tests/support/browser.mjs';
import { cli, makeSectorModel } from '../../tests/browser/model_fixture.mjs';

function parseArgs(argv) {
  const o = {
    dir: path.join(os.tmpdir(), 'bf-bench-drawer-neurons'),
    spans: 16,
    density: 1,
    repeats: 9,
    cell: null,
  };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a.startsWith('--') && a.slice(2) in o && i + 1 < argv.length)
      o[a.slice(2)] = ['--dir', '--cell'].includes(a) ? argv[++i] : Number(argv[++i]);
    else
      throw new Error(
        `unknown argument '${a}' (usage: drawer_neurons.mjs [--dir DIR] [--spans N] [--density PER_MM3] [--repeats N] [--cell CELL.swc])`,
      );
  }
  if (!Number.isInteger(o.spans) || o.spans < 1) throw new Error(`--spans: expected a positive integer`);
  if (!(o.density > 0)) throw new Error(`--density: expected a positive number`);
  if (!Number.isInteger(o.repeats) || o.repeats < 1)
    throw new Error(`--repeats: expected a positive integer`);
  return o;
}

function run(program, args) {
  const r = spawnSync(program, args, { encoding: 'utf8', maxBuffer: 1 << 30 });
  if (r.status !== 0)
    throw new Error(`${path.basename(program)} ${args[0]}: ${(r.stderr || r.error?.message || '').trim()}`);
  return r.stdout;
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const out = path.join(o.dir, `out-${o.spans}-${o.density}${o.cell ? '-' + path.basename(o.cell) : ''}`);
  const index = path.join(out, 'neurons', 'index.json');
  if (!fs.existsSync(index)) {
    fs.mkdirSync(out, { recursive: true });
    process.stderr.write(`drawer_neurons: writing the model and the population into ${out} (not timed)…\n`);
    const model = makeSectorModel(out, { spans: o.spans });
    let cell = o.cell;
    if (!cell) {
      cell = path.join(out, 'pyramid.swc');
      run('/usr/bin/python3', [
        path.join(repo, 'tools/nrn_to_swc.py'),
        '--apical',
        'dendrite_1',
        '/usr/share/nrn/demo/pyramid.nrn',
        cell,
      ]);
    }
    run(cli, [
      'neurons',
      'place',
      '--model',
      path.join(model, 'model.json'),
      '--cell',
      cell,
      '--density',
      String(o.density),
      '--seed',
      '1',
      '--out',
      path.join(out, 'neurons'),
    ]);
  }
  const tree = JSON.parse(fs.readFileSync(index, 'utf8'));
  const picks = Array.from(
    { length: Math.min(o.repeats, tree.elements.length) },
    (_, r) => tree.elements[Math.floor(((r + 0.37) / o.repeats) * tree.elements.length)],
  );
  const native = picks.map((e) => {
    const t0 = process.hrtime.bigint();
    const j = JSON.parse(run(cli, ['inspect', path.join(out, 'neurons', e.file)]));
    return { ms: Number(process.hrtime.bigint() - t0) / 1e6, points: j.points };
  });
  const [server, browser] = await Promise.all([startServer({ outDir: out }), launchBrowser()]);
  let page, rows;
  try {
    ({ page } = await openViewer(browser.context, server.url + '?mode=model'));
    const s = await page.evaluate(() => window.brainforest.stats());
    if (!s.neurons?.index) throw new Error(`the drawer tree did not load: ${s.error}`);
    rows = [];
    for (const [k, e] of picks.entries()) {
      const r = await page.evaluate((fe) => window.brainforest.drawerNeurons(fe), e.id);
      if (r.points !== native[k].points)
        throw new Error(`element ${e.id}: ${r.points} points, inspect read ${native[k].points}`);
      rows.push({
        fe: e.id,
        cells: r.neurons,
        points: r.points,
        bytes: fs.statSync(path.join(out, 'neurons', e.file)).size,
        ms: r.ms,
        nativeMs: native[k].ms,
      });
    }
    await page.close();
  } finally {
    await Promise.all([server.close(), browser.close()]);
  }
  const ms = median(rows.map((r) => r.ms)),
    nativeMs = median(rows.map((r) => r.nativeMs));
  console.log(
    `BrainForest viewer, neurons in a drawer: ${tree.cells.toLocaleString('en-US')} cells in ${tree.elements.length} drawer files ` +
      `(analytic shell sector, ${o.spans} spans, density ${o.density}/mm3); load ${os.loadavg()[0].toFixed(1)}`,
  );
  console.log(
    `${'element'.padStart(8)} ${'cells'.padStart(6)} ${'points'.padStart(8)} ${'MB'.padStart(6)} ${'page ms'.padStart(8)} ${'inspect ms'.padStart(10)}`,
  );
  for (const r of rows)
    console.log(
      `${String(r.fe).padStart(8)} ${String(r.cells).padStart(6)} ${String(r.points).padStart(8)} ${(r.bytes / 1e6).toFixed(2).padStart(6)} ${r.ms.toFixed(1).padStart(8)} ${r.nativeMs.toFixed(1).padStart(10)}`,
    );
  console.log(
    `median: drawerNeurons ${ms.toFixed(1)} ms (target <= 200: ${ms <= 200 ? 'ok' : 'OVER'}), ` +
      `brainforest inspect ${nativeMs.toFixed(1)} ms (a process each), ratio ${(ms / nativeMs).toFixed(2)}`,
  );
}

main().catch((e) => {
  console.error(`drawer_neurons: ${e.message}`);
  process.exit(1);
});
