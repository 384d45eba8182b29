// WASM counterpart of locate_bench: point location in a finite-element model (bf.loadModel, then
// ElementModel.locate through the JS layer) timed inside Node, the module loaded once and the files
// read once.  Points: raw little-endian float64, x y z per point (what locate.py writes).  V8 first
// runs WASM from its baseline compiler (Liftoff) and swaps in optimised code (TurboFan) in the
// background: `--warmup N` points (default 50000) are located untimed first, the very first call
// (on up to 1000 points) is timed on its own as first_s.  Then `--runs R` passes over all points.
// Prints one JSON line: load_s (parse + locator), median_s / min_s, inside, heap_mib (the WASM
// heap after the passes); --out writes the answers as locate_bench does (int32 elements, then
// float64 u v w, NaN where element is 0).  Driven by tools/bench/locate.py.
//
// usage: node tools/bench/locate_wasm.mjs MODEL.json POINTS.f64 [--runs N] [--warmup N] [--out F]
//        [--wasm-dir DIR]
import fs from 'node:fs';
import path from 'node:path';
import { performance } from 'node:perf_hooks';

import { loadBrainForest } from '../../wasm/brainforest_node.mjs';

const argv = process.argv.slice(2);
const usage = () => {
  console.error(
    'usage: locate_wasm.mjs MODEL.json POINTS.f64 [--runs N] [--warmup N] [--out F] [--wasm-dir DIR]',
  );
  process.exit(2);
};
if (argv.length < 2) usage();
const [modelPath, pointsPath] = argv;
let runs = 3;
let warmup = 50000;
let out;
let dir;
for (let i = 2; i < argv.length; ++i) {
  const a = argv[i];
  if (a === '--runs' && i + 1 < argv.length) runs = Math.max(1, Number.parseInt(argv[++i], 10));
  else if (a === '--warmup' && i + 1 < argv.length) warmup = Math.max(0, Number.parseInt(argv[++i], 10));
  else if (a === '--out' && i + 1 < argv.length) out = argv[++i];
  else if (a === '--wasm-dir' && i + 1 < argv.length) dir = argv[++i];
  else usage();
}

const bf = await loadBrainForest(dir ? { dir } : {});
const json = fs.readFileSync(modelPath);
const geometry = fs.readFileSync(path.join(path.dirname(modelPath), 'model.geometry.bin'));
const raw = fs.readFileSync(pointsPath);
if (raw.length % 24) throw new Error(`${pointsPath}: expected float64 x y z triples`);
const points = new Float64Array(raw.length / 8);
new Uint8Array(points.buffer).set(raw);

let t0 = performance.now();
const model = bf.loadModel(json, geometry, { jsonName: modelPath });
const load = (performance.now() - t0) / 1e3;

t0 = performance.now();
model.locate(points.subarray(0, Math.min(points.length, 3000)));
const first = (performance.now() - t0) / 1e3;
for (let done = 0; done < Math.min(warmup, points.length / 3); done += 10000)
  model.locate(points.subarray(3 * done, 3 * Math.min(done + 10000, warmup, points.length / 3)));

const times = [];
let found;
for (let r = 0; r < runs; ++r) {
  t0 = performance.now();
  found = model.locate(points);
  times.push((performance.now() - t0) / 1e3);
}
times.sort((a, b) => a - b);
const median = runs % 2 ? times[(runs - 1) / 2] : (times[runs / 2 - 1] + times[runs / 2]) / 2;
let inside = 0;
for (const e of found.element) inside += e !== 0;
if (out) {
  const fd = fs.openSync(out, 'w');
  fs.writeSync(fd, new Uint8Array(found.element.buffer, found.element.byteOffset, found.element.byteLength));
  fs.writeSync(fd, new Uint8Array(found.local.buffer, found.local.byteOffset, found.local.byteLength));
  fs.closeSync(fd);
}
console.log(
  JSON.stringify({
    points: points.length / 3,
    elements: model.summary.counts.elements,
    runs,
    warmup,
    load_s: load,
    first_s: first,
    median_s: median,
    min_s: times[0],
    inside,
    heap_mib: bf.raw.HEAP8.length / (1024 * 1024),
  }),
);
model.delete();
