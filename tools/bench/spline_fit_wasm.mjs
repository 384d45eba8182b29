// WASM counterpart of spline_fit_bench: the core grid smoothing fit (fitGridSurface through the
// JS layer) timed inside Node, the module loaded once and the grid read once, then `--runs N`
// fits.  Prints one JSON line like spline_fit_bench (median and minimum wall time, knots, residual).
// V8 first runs WASM from its baseline compiler (Liftoff) and swaps in optimised code (TurboFan)
// in the background, so the first ~15 fits of this grid are 2-10x slower than the rest: those are
// `--warmup W` untimed fits (default 20) before the timed ones, and the very first (cold) fit is
// reported on its own as first_s.
// Build settings measured with this script on the 200 x 200 d = 3 S' = 1 grid (2 cores, shared):
// -O3 with -msimd128 on bf_core (shared/CMakeLists.txt, as built) 1.55 ms median, without
// -msimd128 2.14 ms, native 1.31 ms: SIMD stays on (WASM / native 1.19 instead of 1.64).
// Driven by tools/bench/splines.py for its WASM row.
//
// usage: node tools/bench/spline_fit_wasm.mjs GRID.json (--smoothing S | --relative-smoothing S')
//        [--runs N] [--warmup W] [--wasm-dir DIR]
import fs from 'node:fs';
import { performance } from 'node:perf_hooks';

import { loadBrainForest } from '../../wasm/brainforest_node.mjs';

const argv = process.argv.slice(2);
const usage = () => {
  console.error(
    "usage: spline_fit_wasm.mjs GRID.json (--smoothing S | --relative-smoothing S') [--runs N] [--warmup W] [--wasm-dir DIR]",
  );
  process.exit(2);
};
if (!argv.length) usage();
const gridPath = argv[0];
const options = {};
let runs = 5;
let warmup = 20;
let dir;
for (let i = 1; i < argv.length; ++i) {
  const a = argv[i];
  if (a === '--smoothing' && i + 1 < argv.length) options.smoothing = Number(argv[++i]);
  else if (a === '--relative-smoothing' && i + 1 < argv.length) options.relativeSmoothing = Number(argv[++i]);
  else if (a === '--runs' && i + 1 < argv.length) runs = Math.max(1, Number.parseInt(argv[++i], 10));
  else if (a === '--warmup' && i + 1 < argv.length) warmup = Math.max(0, Number.parseInt(argv[++i], 10));
  else if (a === '--wasm-dir' && i + 1 < argv.length) dir = argv[++i];
  else usage();
}

const grid = JSON.parse(fs.readFileSync(gridPath, 'utf8'));
const u = Float64Array.from(grid.u);
const v = Float64Array.from(grid.v);
const firstValue = grid.values[0][0];
const dim = typeof firstValue === 'number' ? 1 : firstValue.length;
const values = Float64Array.from(grid.values.flat(2));
Object.assign(options, { periodicU: Boolean(grid.periodic_u), periodicV: Boolean(grid.periodic_v) });

const bf = await loadBrainForest(dir ? { dir } : {});
let t0 = performance.now();
let fit = bf.fitGridSurface(u, v, values, dim, options);
const first = (performance.now() - t0) / 1e3;
for (let r = 1; r < warmup; ++r) fit = bf.fitGridSurface(u, v, values, dim, options);
const times = [];
for (let r = 0; r < runs; ++r) {
  t0 = performance.now();
  fit = bf.fitGridSurface(u, v, values, dim, options);
  times.push((performance.now() - t0) / 1e3);
}
times.sort((a, b) => a - b);
const median = runs % 2 ? times[(runs - 1) / 2] : (times[runs / 2 - 1] + times[runs / 2]) / 2;
console.log(
  JSON.stringify({
    runs,
    warmup,
    first_s: first,
    median_s: median,
    min_s: times[0],
    knots_u: fit.knotsU.length,
    knots_v: fit.knotsV.length,
    residual: fit.residual,
    heap_mib: bf.raw.HEAP8.length / (1024 * 1024),
  }),
);
