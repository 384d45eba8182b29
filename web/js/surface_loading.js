// Loading surface glbs (docs/formats.md, written by `brainforest curvature --out X.glb` and by
// `brainforest build` as out/pial.glb, out/white.glb): three.js GLTFLoader with DRACOLoader, the
// Draco decoder served locally from node_modules/three/examples/jsm/libs/draco/ (/three/...), so
// nothing is fetched beyond the viewer's own server.
//
// The contract: one node + mesh per surface named after it, one TRIANGLES primitive (Draco
// compressed), POSITION, NORMAL and float scalars _SHAPE_INDEX, _CURVEDNESS, _MEAN, _GAUSS, _K1,
// _K2, _E_MAX, _E_MIN, _REGION_TYPE, _REGION_ID (optional: _GYRUS_ID, _MACRO_ELEMENT_ID, integer
// ids), and mesh.extras {surface, rings, flatness,
// regions: [{id, type, area_mm2, vertices}], crest_points, valley_points, metric_ranges}.
// A file that breaks it is rejected with a message that names the file and what is wrong.
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';

import { kMetricAttributes } from './color_maps.js';

export const kDefaultModelSources = ['/out/pial.glb', '/out/white.glb'];

let loader = null;
function gltfLoader() {
  if (!loader) {
    const draco = new DRACOLoader();
    // DRACOLoader picks the wasm decoder of that folder (the viewer needs WebAssembly anyway).
    draco.setDecoderPath('/three/examples/jsm/libs/draco/');
    loader = new GLTFLoader();
    loader.setDRACOLoader(draco);
  }
  return loader;
}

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

async function fetchBytes(url) {
  let response;
  try {
    response = await fetch(url, { cache: 'no-cache' });
  } catch (e) {
    throw new Error(`${url}: could not fetch (${e.message})`);
  }
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status} ${response.statusText}`.trim());
  return response.arrayBuffer();
}

function parseGltf(bytes, label) {
  const view = new Uint8Array(bytes, 0, Math.min(4, bytes.byteLength));
  if (bytes.byteLength < 12 || String.fromCharCode(...view) !== 'glTF')
    throw new Error(`${label}: not a glb file (no 'glTF' magic; ${bytes.byteLength} bytes)`);
  return new Promise((resolve, reject) => {
    try {
      gltfLoader().parse(bytes, '', resolve, (e) =>
        reject(new Error(`${label}: corrupt glb (${e?.message ?? e})`)),
      );
    } catch (e) {
      reject(new Error(`${label}: corrupt glb (${e?.message ?? e})`));
    }
  });
}

// The surfaces of a parsed glTF, checked against the contract.
function surfacesOf(gltf, label) {
  const meshes = [];
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((o) => {
    if (o.isMesh) meshes.push(o);
  });
  if (!meshes.length) throw new Error(`${label}: the glb holds no mesh`);
  return meshes.map((mesh) => {
    const g = mesh.geometry;
    // GLTFLoader puts mesh.extras (and the node's raw name) in userData; mesh.name may carry a
    // '_1' suffix that makes names unique across meshes and nodes.
    const extras = mesh.userData ?? {};
    const name = String(extras.surface || extras.name || mesh.name || 'surface');
    const where = `${label}: mesh "${name}"`;
    if (mesh.isSkinnedMesh || mesh.isInstancedMesh) throw new Error(`${where}: not a plain mesh`);
    const position = g.getAttribute('position');
    if (!position || position.itemSize !== 3) throw new Error(`${where}: no POSITION attribute`);
    if (
      !(position.array instanceof Float32Array) ||
      position.isInterleavedBufferAttribute ||
      position.normalized
    )
      throw new Error(`${where}: POSITION must be float32 (not quantized or interleaved)`);
    const n = position.count;
    let positions = position.array.slice(0, 3 * n);
    if (!mesh.matrixWorld.equals(mesh.matrixWorld.clone().identity())) {
      const e = mesh.matrixWorld.elements;
      for (let i = 0; i < positions.length; i += 3) {
        const [x, y, z] = [positions[i], positions[i + 1], positions[i + 2]];
        positions[i] = e[0] * x + e[4] * y + e[8] * z + e[12];
        positions[i + 1] = e[1] * x + e[5] * y + e[9] * z + e[13];
        positions[i + 2] = e[2] * x + e[6] * y + e[10] * z + e[14];
      }
    }
    const index = g.getIndex();
    if (!index) throw new Error(`${where}: the primitive has no indices (TRIANGLES with indices expected)`);
    if (index.count % 3 !== 0 || index.count === 0)
      throw new Error(`${where}: ${index.count} indices is not a positive multiple of 3`);
    const indices = Uint32Array.from(index.array);
    for (let i = 0; i < indices.length; ++i)
      if (indices[i] >= n) throw new Error(`${where}: index ${indices[i]} is out of range (${n} vertices)`);
    const normal = g.getAttribute('normal');
    const metrics = {};
    const missing = [];
    for (const attribute of Object.keys(kMetricAttributes)) {
      const a = g.getAttribute(attribute);
      if (!a) {
        missing.push(attribute.toUpperCase());
        continue;
      }
      if (a.itemSize !== 1 || a.count !== n)
        throw new Error(`${where}: ${attribute.toUpperCase()} must be one float per vertex`);
      metrics[attribute] = a.array instanceof Float32Array ? a.array.slice(0, n) : Float32Array.from(a.array);
    }
    if (missing.length) throw new Error(`${where}: missing attribute(s) ${missing.join(', ')}`);
    // Optional _GYRUS_ID (extras.gyri) and _MACRO_ELEMENT_ID (extras.macro_elements): integers,
    // exact in the file.
    const ids = (attribute, what) => {
      const a = g.getAttribute(attribute.toLowerCase());
      if (!a) return null;
      if (a.itemSize !== 1 || a.count !== n)
        throw new Error(`${where}: ${attribute} must be one float per vertex`);
      const out = new Int32Array(n);
      for (let v = 0; v < n; ++v) {
        const id = a.array[v];
        if (!Number.isInteger(id) || id < 0)
          throw new Error(`${where}: ${attribute} of vertex ${v} is ${id}, not a ${what} id (integer >= 0)`);
        out[v] = id;
      }
      return out;
    };
    const gyrusIds = ids('_GYRUS_ID', 'gyrus');
    const macroElementIds = ids('_MACRO_ELEMENT_ID', 'macro element');
    return new SurfaceModel({
      name,
      positions,
      indices,
      normals: normal ? Float32Array.from(normal.array) : null,
      metrics,
      gyrusIds,
      macroElementIds,
      extras,
      source: label,
    });
  });
}

// Surfaces of the glb at `url` (or of an ArrayBuffer / File, with `label` naming it in errors).
export async function loadSurfaceGlb(source, label) {
  let bytes;
  if (typeof File !== 'undefined' && source instanceof File) {
    label ??= source.name;
    bytes = await source.arrayBuffer();
  } else if (source instanceof ArrayBuffer) {
    label ??= 'glb';
    bytes = source;
  } else if (typeof source === 'string') {
    label ??= source;
    bytes = await fetchBytes(source);
  } else {
    throw new Error('loadModel: expected the URL of a .glb, its bytes (ArrayBuffer) or a File');
  }
  const gltf = await parseGltf(bytes, label);
  return surfacesOf(gltf, label);
}
