// Module worker that reads surface glbs (out/pial.glb, out/white.glb, `brainforest curvature --out
// X.glb`) off the page's thread (issues 17 and 19): fetching the file, its container and ~2.7 MB
// JSON chunk, the Draco decode of ~1 M vertices, the contract checks (glb_file.js) and the node
// transforms all run here, so the page only receives flat typed arrays (transferred, not copied)
// and builds its meshes from them.  The Draco decoder is three.js's own wasm build, the one
// DRACOLoader used, served by the viewer's server (/three/examples/jsm/libs/draco/): nothing is
// fetched from elsewhere.  The page keeps a few of these workers so that pial and white decode at
// the same time, as DRACOLoader's worker pool did (surface_loading.js).
//
// Messages in:  {id, op: 'glb', source: {url} | {file: File} | {bytes: ArrayBuffer}, label}
//               (url absolute; label: the file as the page was given it, which every message of
//               that file starts with)
// Messages out: {id, progress: {stage, bytes}}, then {id, ok: true, result: {surfaces: {0: s, 1:
//               ...}, count, bytes, jsonBytes, draco, ms, steps, scope}} (s: glb_file.js
//               surfacesOfGlb's, with workerCopy: {positions, indices} for the curvature worker;
//               an object, not an array, so that worker_host.js transfers the arrays in it; scope:
//               the global scope the parse ran in, for the tests) or {id, ok: false, error}.
import { readGlbContainer, surfacesOfGlb } from './glb_file.js';
import { serve } from './worker_host.js';

const kDracoPath = '/three/examples/jsm/libs/draco/';
let dracoPromise = null;

// three.js's Draco decoder module, the wasm one DRACOLoader picks (draco_wasm_wrapper.js +
// draco_decoder.wasm; draco_decoder.js is the ~50x slower asm.js fallback): an Emscripten script (not an ES module) that defines
// DracoDecoderModule; a module worker has no importScripts, so its text is run as a function body.
function dracoModule() {
  dracoPromise ??= (async () => {
    const get = async (file, as) => {
      const r = await fetch(new URL(kDracoPath + file, self.location.href));
      if (!r.ok) throw new Error(`the Draco decoder ${kDracoPath}${file}: HTTP ${r.status}`);
      return r[as]();
    };
    const [js, wasmBinary] = await Promise.all([
      get('draco_wasm_wrapper.js', 'text'),
      get('draco_decoder.wasm', 'arrayBuffer'),
    ]);
    const factory = new Function(`${js}\n;return DracoDecoderModule;`)();
    // The module is "thenable": wrapped, or awaiting it would loop.
    return new Promise((resolve) => factory({ wasmBinary, onModuleLoaded: (draco) => resolve({ draco }) }));
  })();
  dracoPromise.catch(() => (dracoPromise = null));
  return dracoPromise;
}

const kDracoTypes = (draco) =>
  new Map([
    [Float32Array, draco.DT_FLOAT32],
    [Int8Array, draco.DT_INT8],
    [Int16Array, draco.DT_INT16],
    [Int32Array, draco.DT_INT32],
    [Uint8Array, draco.DT_UINT8],
    [Uint16Array, draco.DT_UINT16],
    [Uint32Array, draco.DT_UINT32],
  ]);

// The Draco bitstream `bytes` as {attributes: {name: TypedArray}, index: Uint32Array}: the
// attributes by their glTF unique ids (KHR_draco_mesh_compression), each copied out of the
// decoder's heap into an array of its own (transferable), as DRACOLoader's worker decodes them.
function decodeDraco(draco, bytes, ids, types) {
  const decoder = new draco.Decoder();
  const mesh = new draco.Mesh();
  try {
    const array = new Int8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    if (decoder.GetEncodedGeometryType(array) !== draco.TRIANGULAR_MESH)
      throw new Error('Draco: not a triangular mesh');
    const status = decoder.DecodeArrayToMesh(array, array.byteLength, mesh);
    if (!status.ok() || mesh.ptr === 0) throw new Error(`Draco: decoding failed: ${status.error_msg()}`);
    const count = mesh.num_points();
    const attributes = {};
    for (const [name, id] of Object.entries(ids)) {
      const attribute = decoder.GetAttributeByUniqueId(mesh, id);
      if (!attribute || attribute.ptr === 0)
        throw new Error(`Draco: no attribute ${id} (${name.toUpperCase()})`);
      const Type = types[name];
      const length = count * attribute.num_components();
      const byteLength = length * Type.BYTES_PER_ELEMENT;
      const ptr = draco._malloc(byteLength);
      try {
        decoder.GetAttributeDataArrayForAllPoints(
          mesh,
          attribute,
          kDracoTypes(draco).get(Type),
          byteLength,
          ptr,
        );
        attributes[name] = new Type(draco.HEAPF32.buffer, ptr, length).slice();
      } finally {
        draco._free(ptr);
      }
    }
    const indexLength = mesh.num_faces() * 3;
    const ptr = draco._malloc(indexLength * 4);
    let index;
    try {
      decoder.GetTrianglesUInt32Array(mesh, indexLength * 4, ptr);
      index = new Uint32Array(draco.HEAPF32.buffer, ptr, indexLength).slice();
    } finally {
      draco._free(ptr);
    }
    return { attributes, index };
  } finally {
    draco.destroy(mesh);
    draco.destroy(decoder);
  }
}

// The bytes of a source; a failure names the file as today ("/out/x.glb: HTTP 404 Not Found").
async function bytesOf(source, label) {
  if (source.bytes) return source.bytes;
  if (source.file) return source.file.arrayBuffer();
  let response;
  try {
    response = await fetch(source.url, { cache: 'no-cache' });
  } catch (e) {
    throw new Error(`${label}: could not fetch (${e.message})`);
  }
  if (!response.ok) throw new Error(`${label}: HTTP ${response.status} ${response.statusText}`.trim());
  return response.arrayBuffer();
}

serve(async ({ op, source, label }, progress) => {
  if (op !== 'glb') throw new Error(`unknown operation "${op}"`);
  progress({ stage: 'reading' });
  const bytes = await bytesOf(source, label);
  progress({ stage: 'parsing', bytes: bytes.byteLength });
  const t0 = performance.now();
  const { json, bin, jsonBytes } = readGlbContainer(bytes, label);
  const steps = { containerMs: performance.now() - t0, decoderMs: 0, dracoMs: 0 };
  const usesDraco = (json.meshes ?? []).some((m) =>
    (m.primitives ?? []).some((p) => p.extensions?.KHR_draco_mesh_compression),
  );
  const t1 = performance.now();
  let draco = null;
  if (usesDraco)
    try {
      ({ draco } = await dracoModule());
    } catch (e) {
      throw new Error(`${label}: cannot decode its Draco geometry (${e.message})`);
    }
  steps.decoderMs = performance.now() - t1;
  const decode = (dracoBytes, ids, types) => {
    const t2 = performance.now();
    try {
      return decodeDraco(draco, dracoBytes, ids, types);
    } catch (e) {
      // A trap inside the decoder leaves its heap undefined: the next file gets a fresh module.
      if (e instanceof WebAssembly.RuntimeError) dracoPromise = null;
      throw new Error(`${label}: corrupt glb (${e.message})`);
    } finally {
      steps.dracoMs += performance.now() - t2;
    }
  };
  const list = surfacesOfGlb(json, bin, label, decode);
  // A second copy of positions and indices, made here: the page passes it on to the curvature
  // worker (surfaces.js sendMesh) instead of copying ~40 MB per hemisphere on its own thread.
  for (const s of list) s.workerCopy = { positions: s.positions.slice(), indices: s.indices.slice() };
  return {
    surfaces: Object.fromEntries(list.map((s, i) => [i, s])),
    count: list.length,
    bytes: bytes.byteLength,
    jsonBytes,
    draco: usesDraco,
    ms: performance.now() - t0,
    steps, // containerMs (header and JSON chunk), decoderMs (loading the Draco module), dracoMs
    scope: self.constructor.name,
  };
});
