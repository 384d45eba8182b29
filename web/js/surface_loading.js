// Loading surface glbs (docs/formats.md, written by `brainforest curvature --out X.glb` and by
// `brainforest build` as out/pial.glb, out/white.glb).  The whole parse runs in glb workers
// (glb_worker.js, glb_file.js; issues 17 and 19): fetching, the container and its JSON chunk
// (~2.7 MB on Colin27), the Draco decode with three.js's decoder (served locally from
// node_modules/three/examples/jsm/libs/draco/, /three/...), the checks.  The page gets
// transferred typed arrays and only wraps them in SurfaceModels, so it keeps drawing and answering
// while two ~1 M-vertex hemispheres load.
//
// The contract: one node + mesh per surface named after it, one TRIANGLES primitive (Draco
// compressed), POSITION, NORMAL and float scalars _SHAPE_INDEX, _CURVEDNESS, _MEAN, _GAUSS, _K1,
// _K2, _E_MAX, _E_MIN, _REGION_TYPE, _REGION_ID (optional: _GYRUS_ID, _MACRO_ELEMENT_ID, integer
// ids), and mesh.extras {surface, rings, flatness,
// regions: [{id, type, area_mm2, vertices}], crest_points, valley_points, metric_ranges}.
// A file that breaks it is rejected with a message that names the file and what is wrong.
import { kMetricAttributes } from './color_maps.js';
import { WorkerClient } from './worker_client.js';

export const kDefaultModelSources = ['/out/pial.glb', '/out/white.glb'];

// Up to two glb workers (each holds a Draco decoder, whose heap stays grown after a hemisphere):
// pial and white decode side by side, as DRACOLoader's pool of workers did.  A dead one is
// replaced by WorkerClient; the next file goes to it.
const kWorkers = Math.max(1, Math.min(2, globalThis.navigator?.hardwareConcurrency ?? 2));
const workers = [];
let nextWorker = 0;
function glbWorker() {
  const i = nextWorker++ % kWorkers;
  workers[i] ??= new WorkerClient(new URL('./glb_worker.js', import.meta.url), {
    name: 'the glb worker',
  });
  return workers[i];
}

// The glb workers' WorkerClient stats (stats().glbWorkers).
export const glbWorkerStats = () => workers.filter(Boolean).map((w) => w.stats());

// Which default models exist on the server.
export async function findDefaultModels() {
  const found = [];
  for (const url of kDefaultModelSources) {
    try {
      const r = await fetch(url, { method: 'HEAD', cache: 'no-cache' });
      if (r.ok) found.push(url);
    } catch {
      // server unreachable: nothing to load by default
    }
  }
  return found;
}

// One surface of a glb: flat arrays the core and the views share.
export class SurfaceModel {
  constructor({
    name,
    positions,
    indices,
    normals,
    metrics,
    gyrusIds = null,
    macroElementIds = null,
    extras,
    source,
    workerCopy = null,
  }) {
    this.name = name;
    this.positions = positions; // Float32Array 3 #V, mm (world: node transforms applied)
    this.indices = indices; // Uint32Array 3 #T
    this.normals = normals; // Float32Array 3 #V or null
    this.metrics = metrics; // glb attribute (lower case) -> Float32Array #V, as in the file
    this.extras = extras; // mesh.extras of the file
    this.gyrusIds = gyrusIds; // Int32Array #V of the optional _GYRUS_ID (0 = non-neocortex), or null
    this.macroElementIds = macroElementIds; // Int32Array #V of the optional _MACRO_ELEMENT_ID (0 = none), or null
    this.source = source;
    this.values = null; // computeCurvature's result after recompute(), else null
    this.rings = extras?.rings ?? null;
    this.workerCopy = workerCopy; // {positions, indices}: a second copy for the curvature worker
  }
  // The second copy of positions and indices the glb worker made, once (then null): the page hands
  // it on to the curvature worker without copying on its own thread.
  takeWorkerCopy() {
    const copy = this.workerCopy;
    this.workerCopy = null;
    return copy;
  }
  get vertexCount() {
    return this.positions.length / 3;
  }
  get triangleCount() {
    return this.indices.length / 3;
  }
  // The per-vertex value `key` (computeCurvature's field name) now shown: recomputed if a
  // recompute happened, else the file's attribute.
  value(key) {
    if (key === 'gyrusId') return this.gyrusIds;
    if (this.values) return this.values[key];
    const attribute = Object.keys(kMetricAttributes).find((a) => kMetricAttributes[a] === key);
    return this.metrics[attribute] ?? null;
  }
  // Vertex indices of the crest or valley points now shown ('crest' | 'valley'): those of the last
  // recompute (computeCurvature's crest / valley), else the file's extras.crest_points /
  // valley_points.
  extremalVertices(kind) {
    if (this.values) return this.values[kind] ?? [];
    return this.extras?.[`${kind}_points`] ?? [];
  }
}

// Surfaces of the glb at `url` (or of an ArrayBuffer / File, with `label` naming it in errors),
// read and checked in a glb worker.  `parses` (optional array) gets the worker's account of it:
// {label, scope, bytes, jsonBytes, draco, ms (the parse in the worker), steps (its parts), surfaces
// (names)}.
export async function loadSurfaceGlb(source, label, parses = null) {
  let message;
  if (typeof File !== 'undefined' && source instanceof File) {
    label ??= source.name;
    message = { file: source };
  } else if (source instanceof ArrayBuffer) {
    label ??= 'glb';
    // Copied (structured clone), not transferred: the caller keeps its bytes.
    message = { bytes: source };
  } else if (typeof source === 'string') {
    label ??= source;
    // Absolute: the worker would resolve a relative URL against its own script's.
    message = { url: new URL(source, location.href).href };
  } else {
    throw new Error('loadModel: expected the URL of a .glb, its bytes (ArrayBuffer) or a File');
  }
  const r = await glbWorker().request({ op: 'glb', source: message, label });
  const list = Array.from({ length: r.count }, (_, i) => r.surfaces[i]);
  parses?.push({
    label,
    scope: r.scope,
    bytes: r.bytes,
    jsonBytes: r.jsonBytes,
    draco: r.draco,
    ms: r.ms,
    steps: r.steps,
    surfaces: list.map((s) => s.name),
  });
  return list.map((s) => new SurfaceModel({ ...s, source: label }));
}
