// Module worker that runs the feature stage of the WASM core off the page's thread: curvature of a
// ~240K-vertex surface takes seconds, and the page must keep orbiting, hovering and answering
// meanwhile.  It loads its own copy of the web ES6 build (/wasm/brainforest.mjs ->
// brainforest_core.mjs, linked with ENVIRONMENT=web,worker) and keeps each surface's arrays, so a
// mesh crosses to the worker once and later requests name it by key.
//
// Messages in:  {id, op: 'setMesh', key, positions: Float32Array, indices: Uint32Array}
//               {id, op: 'curvature', key, rings, order, fit}   (order 2|3|4, fit 'interpolate' |
//                 'approximate' | 'auto'; either may be left out: the core's defaults)
//               {id, op: 'slice', key, point: [3], normal: [3]}
//               {id, op: 'forget', keep: [keys]}   (drops every other mesh)
// Messages out: {id, progress: {stage, ...}} while working, then {id, ok: true, result} or
//               {id, ok: false, error: message}; {id, crashed} when the core died (worker_host.js:
//               the page then starts a new worker and sends it the meshes again).
import { core, serve } from './worker_host.js';

const meshes = new Map();

async function handle({ op, key, ...args }, progress) {
  const say = (stage, extra = {}) => progress({ stage, ...extra });
  if (op === 'setMesh') {
    meshes.set(key, { positions: args.positions, indices: args.indices });
    return { vertices: args.positions.length / 3 };
  }
  if (op === 'forget') {
    for (const k of [...meshes.keys()]) if (!args.keep.includes(k)) meshes.delete(k);
    return { meshes: meshes.size };
  }
  const mesh = meshes.get(key);
  if (!mesh) throw new Error(`${op}: no mesh "${key}" in the worker`);
  say('loading the WASM core');
  const bf = await core();
  if (op === 'curvature') {
    const options = { rings: args.rings };
    if (args.order !== undefined) options.order = args.order;
    if (args.fit !== undefined) options.fit = args.fit;
    say('computing curvature', { vertices: mesh.positions.length / 3, ...options });
    const t0 = performance.now();
    const values = bf.computeCurvature(mesh.positions, mesh.indices, options);
    return { values, ms: performance.now() - t0 };
  }
  if (op === 'slice') {
    const t0 = performance.now();
    const cut = bf.sliceMesh(mesh.positions, mesh.indices, args.point, args.normal);
    return { ...cut, ms: performance.now() - t0 };
  }
  throw new Error(`unknown operation "${op}"`);
}

serve(handle);
