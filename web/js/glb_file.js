// Reading a surface glb without three.js, for the glb worker (glb_worker.js, issue 19: a Colin27
// hemisphere is ~13 MB of glb whose JSON chunk alone is ~2.7 MB, and parsing it on the page's thread
// stalled the page for seconds).  The container (header, JSON chunk, BIN chunk), the scene's nodes
// and their world transforms, plain and sparse accessors, KHR_draco_mesh_compression primitives
// (through a `decodeDraco` the worker supplies), and the surface contract of docs/formats.md
// "Surface glb", with the messages surface_loading.js gave when GLTFLoader parsed the file on the
// page.  What comes out is what SurfaceModel keeps: flat typed arrays, each owning its buffer so
// the worker can transfer it, and the userData GLTFLoader would have given the mesh.
//
// GLTFLoader's ways that the viewer saw and that are kept here: custom attributes lower-cased
// (_SHAPE_INDEX -> _shape_index), a one-primitive mesh's userData = mesh.extras + {name: node name}
// + node.extras (a mesh of several primitives: each gets mesh.extras), TRIANGLE_STRIP and
// TRIANGLE_FAN turned into triangles, points and lines not surfaces, node transforms applied to
// POSITION (only: as before, the normals are the file's).
import { kMetricAttributes } from './color_maps.js';

const kMagic = 0x46546c67; // 'glTF'
const kJsonChunk = 0x4e4f534a;
const kBinChunk = 0x004e4942;
const kComponents = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const kComponentTypes = {
  5120: Int8Array,
  5121: Uint8Array,
  5122: Int16Array,
  5123: Uint16Array,
  5125: Uint32Array,
  5126: Float32Array,
};

// A problem of the file (not of the code): its message becomes "LABEL: corrupt glb (...)".
class Corrupt extends Error {}
const corrupt = (message) => new Corrupt(message);

// {json, bin, jsonBytes} of the glb `bytes` (an ArrayBuffer).  Throws with the label's messages.
export function readGlbContainer(bytes, label) {
  const head = new Uint8Array(bytes, 0, Math.min(4, bytes.byteLength));
  if (bytes.byteLength < 12 || String.fromCharCode(...head) !== 'glTF')
    throw new Error(`${label}: not a glb file (no 'glTF' magic; ${bytes.byteLength} bytes)`);
  try {
    const dv = new DataView(bytes);
    const [magic, version, length] = [dv.getUint32(0, true), dv.getUint32(4, true), dv.getUint32(8, true)];
    if (magic !== kMagic) throw corrupt('bad magic');
    if (version !== 2) throw corrupt(`glb version ${version}, 2 expected`);
    if (length > bytes.byteLength)
      throw corrupt(`truncated: the header says ${length} bytes, the file has ${bytes.byteLength}`);
    let json = null;
    let jsonBytes = 0;
    let bin = null;
    for (let at = 12; at < length;) {
      if (at + 8 > length) throw corrupt(`truncated chunk header at byte ${at}`);
      const [chunkLength, type] = [dv.getUint32(at, true), dv.getUint32(at + 4, true)];
      const start = at + 8;
      if (start + chunkLength > length)
        throw corrupt(`chunk at byte ${at} runs ${start + chunkLength - length} bytes past the end`);
      if (type === kJsonChunk && json === null) {
        const text = new TextDecoder().decode(new Uint8Array(bytes, start, chunkLength));
        jsonBytes = chunkLength;
        try {
          json = JSON.parse(text);
        } catch (e) {
          throw corrupt(`JSON chunk: ${e.message}`);
        }
      } else if (type === kBinChunk && bin === null) {
        bin = new Uint8Array(bytes, start, chunkLength);
      }
      at = start + chunkLength;
    }
    if (!json || typeof json !== 'object') throw corrupt('no JSON chunk');
    const version2 = Number(String(json.asset?.version ?? '').split('.')[0]);
    if (!(version2 >= 2)) throw corrupt(`asset.version "${json.asset?.version}": glTF 2.0 expected`);
    return { json, bin, jsonBytes };
  } catch (e) {
    if (e instanceof Corrupt) throw new Error(`${label}: corrupt glb (${e.message})`);
    throw e;
  }
}

// The bytes of bufferView `i` (a view into the BIN chunk) and its stride.
function bufferViewOf(json, bin, i) {
  const bv = json.bufferViews?.[i];
  if (!bv) throw corrupt(`no bufferView ${i}`);
  const buffer = json.buffers?.[bv.buffer ?? 0];
  if (!buffer) throw corrupt(`bufferView ${i}: no buffer ${bv.buffer}`);
  if (buffer.uri !== undefined)
    throw corrupt(`buffer ${bv.buffer}: an external buffer (uri), not the BIN chunk`);
  if (!bin) throw corrupt('no BIN chunk');
  const offset = bv.byteOffset ?? 0;
  if (offset + bv.byteLength > bin.byteLength)
    throw corrupt(`bufferView ${i} ends ${offset + bv.byteLength - bin.byteLength} bytes past the BIN chunk`);
  return { bytes: bin.subarray(offset, offset + bv.byteLength), stride: bv.byteStride ?? 0 };
}

// Accessor `i` as a tight typed array of its component type (count x components), its own copy:
// interleaved views de-interleaved, sparse values applied.
export function readAccessor(json, bin, i) {
  const a = json.accessors?.[i];
  if (!a) throw corrupt(`no accessor ${i}`);
  const Type = kComponentTypes[a.componentType];
  const k = kComponents[a.type];
  if (!Type || !k) throw corrupt(`accessor ${i}: componentType ${a.componentType} / type ${a.type}`);
  const n = a.count;
  const out = new Type(n * k);
  if (a.bufferView !== undefined) {
    const { bytes, stride } = bufferViewOf(json, bin, a.bufferView);
    const size = Type.BYTES_PER_ELEMENT;
    const step = stride || k * size;
    const offset = a.byteOffset ?? 0;
    if (n > 0 && offset + (n - 1) * step + k * size > bytes.byteLength)
      throw corrupt(`accessor ${i} (${n} x ${a.type}) does not fit in bufferView ${a.bufferView}`);
    if (step === k * size) {
      // Copied through bytes: the view's offset need not be a multiple of the element size.
      new Uint8Array(out.buffer).set(bytes.subarray(offset, offset + n * k * size));
    } else {
      const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
      const get = {
        1: (o) => (Type === Int8Array ? dv.getInt8(o) : dv.getUint8(o)),
        2: (o) => (Type === Int16Array ? dv.getInt16(o, true) : dv.getUint16(o, true)),
        4: (o) => (Type === Float32Array ? dv.getFloat32(o, true) : dv.getUint32(o, true)),
      }[size];
      for (let v = 0; v < n; ++v)
        for (let c = 0; c < k; ++c) out[v * k + c] = get(offset + v * step + c * size);
    }
  }
  if (a.sparse) {
    const { count, indices, values } = a.sparse;
    const which = readAccessor(
      {
        accessors: [{ ...indices, count, type: 'SCALAR' }],
        bufferViews: json.bufferViews,
        buffers: json.buffers,
      },
      bin,
      0,
    );
    const v = readAccessor(
      {
        accessors: [{ ...values, count, type: a.type, componentType: a.componentType }],
        bufferViews: json.bufferViews,
        buffers: json.buffers,
      },
      bin,
      0,
    );
    for (let s = 0; s < count; ++s) for (let c = 0; c < k; ++c) out[which[s] * k + c] = v[s * k + c];
  }
  return out;
}

// 4x4 column-major products and a node's local matrix (matrix, or T * R * S).
function multiply(a, b) {
  const out = new Array(16).fill(0);
  for (let c = 0; c < 4; ++c)
    for (let r = 0; r < 4; ++r) for (let k = 0; k < 4; ++k) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return out;
}
const kIdentity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
function localMatrix(node) {
  if (Array.isArray(node.matrix) && node.matrix.length === 16) return node.matrix.map(Number);
  const [tx, ty, tz] = node.translation ?? [0, 0, 0];
  const [x, y, z, w] = node.rotation ?? [0, 0, 0, 1];
  const [sx, sy, sz] = node.scale ?? [1, 1, 1];
  return [
    (1 - 2 * (y * y + z * z)) * sx,
    2 * (x * y + z * w) * sx,
    2 * (x * z - y * w) * sx,
    0,
    2 * (x * y - z * w) * sy,
    (1 - 2 * (x * x + z * z)) * sy,
    2 * (y * z + x * w) * sy,
    0,
    2 * (x * z + y * w) * sz,
    2 * (y * z - x * w) * sz,
    (1 - 2 * (x * x + y * y)) * sz,
    0,
    tx,
    ty,
    tz,
    1,
  ];
}

// Indices of a primitive as triangles (GLTFLoader's toTrianglesDrawMode for strips and fans), or
// null when TRIANGLES has none.
function triangleIndices(mode, index, vertexCount) {
  if (mode === 4) return index;
  const idx = index ?? Uint32Array.from({ length: vertexCount }, (_, i) => i);
  const out = [];
  if (mode === 5)
    for (let i = 0; i + 2 < idx.length; ++i)
      if (i % 2 === 0) out.push(idx[i], idx[i + 1], idx[i + 2]);
      else out.push(idx[i + 2], idx[i + 1], idx[i]);
  else for (let i = 1; i + 1 < idx.length; ++i) out.push(idx[0], idx[i], idx[i + 1]);
  return Uint32Array.from(out);
}

// One primitive's attributes (GLTFLoader's names: POSITION -> position, _X -> _x) and index, read
// plainly or through `decodeDraco(bytes, {name: uniqueId}, {name: TypedArray}) -> {attributes:
// {name: array}, index: Uint32Array}`.
function primitiveData(json, bin, primitive, decodeDraco) {
  const nameOf = (semantic) => semantic.toLowerCase();
  const attributes = {};
  const counts = {};
  let index = null;
  const draco = primitive.extensions?.KHR_draco_mesh_compression;
  if (draco) {
    const ids = {};
    const types = {};
    for (const [semantic, id] of Object.entries(draco.attributes ?? {})) {
      const accessor = json.accessors?.[primitive.attributes?.[semantic]];
      if (!accessor) continue;
      ids[nameOf(semantic)] = id;
      types[nameOf(semantic)] = kComponentTypes[accessor.componentType] ?? Float32Array;
    }
    const { bytes } = bufferViewOf(json, bin, draco.bufferView);
    const decoded = decodeDraco(bytes, ids, types);
    Object.assign(attributes, decoded.attributes);
    index = decoded.index;
  }
  for (const [semantic, i] of Object.entries(primitive.attributes ?? {})) {
    const name = nameOf(semantic);
    const accessor = json.accessors?.[i];
    if (!accessor) throw corrupt(`no accessor ${i} (attribute ${semantic})`);
    if (!attributes[name]) attributes[name] = readAccessor(json, bin, i);
    // The count is the data's (Draco's points), as three.js's BufferAttribute had it.
    const components = kComponents[accessor.type];
    counts[name] = { count: attributes[name].length / components, components, accessor };
  }
  if (!draco && primitive.indices !== undefined) index = readAccessor(json, bin, primitive.indices);
  return { attributes, counts, index };
}

// The surfaces of a glb's parsed JSON and BIN chunk, checked against the contract: [{name,
// positions, indices, normals, metrics, gyrusIds, macroElementIds, extras}].  Throws with messages
// that start with `label`.
export function surfacesOfGlb(json, bin, label, decodeDraco) {
  try {
    return surfaces(json, bin, label, decodeDraco);
  } catch (e) {
    if (e instanceof Corrupt) throw new Error(`${label}: corrupt glb (${e.message})`);
    throw e;
  }
}

function surfaces(json, bin, label, decodeDraco) {
  const nodes = json.nodes ?? [];
  const scene = json.scenes?.[json.scene ?? 0];
  const roots = scene
    ? (scene.nodes ?? [])
    : nodes.map((_, i) => i).filter((i) => !nodes.some((n) => n.children?.includes(i)));
  const found = []; // {node, world, meshIndex, primitive, primitives}
  const visit = (i, parent, depth) => {
    const node = nodes[i];
    if (!node || depth > 64) throw corrupt(`no node ${i}`);
    const world = multiply(parent, localMatrix(node));
    if (node.mesh !== undefined) {
      const meshDef = json.meshes?.[node.mesh];
      if (!meshDef) throw corrupt(`node ${i}: no mesh ${node.mesh}`);
      for (const primitive of meshDef.primitives ?? [])
        if ([undefined, 4, 5, 6].includes(primitive.mode))
          found.push({ node, world, meshDef, meshIndex: node.mesh, primitive });
    }
    for (const c of node.children ?? []) visit(c, world, depth + 1);
  };
  for (const r of roots) visit(r, kIdentity, 0);
  if (!found.length) throw new Error(`${label}: the glb holds no mesh`);
  return found.map(({ node, world, meshDef, meshIndex, primitive }) => {
    const single = meshDef.primitives.length === 1;
    // GLTFLoader's userData: a one-primitive mesh is the node itself (its name and extras too).
    const userData = { ...(isObject(meshDef.extras) ? meshDef.extras : {}) };
    if (single && node.name) userData.name = node.name;
    if (single && isObject(node.extras)) Object.assign(userData, node.extras);
    const meshName = single && node.name ? node.name : meshDef.name || `mesh_${meshIndex}`;
    const name = String(userData.surface || userData.name || meshName || 'surface');
    const where = `${label}: mesh "${name}"`;
    if (node.skin !== undefined || node.extensions?.EXT_mesh_gpu_instancing)
      throw new Error(`${where}: not a plain mesh`);
    const { attributes, counts, index } = primitiveData(json, bin, primitive, decodeDraco);
    const position = counts.position;
    if (!position || position.components !== 3) throw new Error(`${where}: no POSITION attribute`);
    if (
      !(attributes.position instanceof Float32Array) ||
      position.accessor.normalized ||
      isInterleaved(json, position.accessor)
    )
      throw new Error(`${where}: POSITION must be float32 (not quantized or interleaved)`);
    const n = position.count;
    const positions = attributes.position.subarray(0, 3 * n);
    if (world.some((x, k) => x !== kIdentity[k])) {
      const e = world;
      for (let i = 0; i < positions.length; i += 3) {
        const [x, y, z] = [positions[i], positions[i + 1], positions[i + 2]];
        positions[i] = e[0] * x + e[4] * y + e[8] * z + e[12];
        positions[i + 1] = e[1] * x + e[5] * y + e[9] * z + e[13];
        positions[i + 2] = e[2] * x + e[6] * y + e[10] * z + e[14];
      }
    }
    const triangles = triangleIndices(primitive.mode ?? 4, index, n);
    if (!triangles)
      throw new Error(`${where}: the primitive has no indices (TRIANGLES with indices expected)`);
    if (triangles.length % 3 !== 0 || triangles.length === 0)
      throw new Error(`${where}: ${triangles.length} indices is not a positive multiple of 3`);
    const indices = triangles instanceof Uint32Array ? triangles : Uint32Array.from(triangles);
    for (let i = 0; i < indices.length; ++i)
      if (indices[i] >= n) throw new Error(`${where}: index ${indices[i]} is out of range (${n} vertices)`);
    const metrics = {};
    const missing = [];
    for (const attribute of Object.keys(kMetricAttributes)) {
      const a = attributes[attribute];
      if (!a) {
        missing.push(attribute.toUpperCase());
        continue;
      }
      if (counts[attribute].components !== 1 || counts[attribute].count !== n)
        throw new Error(`${where}: ${attribute.toUpperCase()} must be one float per vertex`);
      metrics[attribute] = a instanceof Float32Array ? a : Float32Array.from(a);
    }
    if (missing.length) throw new Error(`${where}: missing attribute(s) ${missing.join(', ')}`);
    // Optional _GYRUS_ID (extras.gyri) and _MACRO_ELEMENT_ID (extras.macro_elements): integers,
    // exact in the file.
    const ids = (attribute, what) => {
      const a = attributes[attribute.toLowerCase()];
      if (!a) return null;
      const c = counts[attribute.toLowerCase()];
      if (c.components !== 1 || c.count !== n)
        throw new Error(`${where}: ${attribute} must be one float per vertex`);
      const out = new Int32Array(n);
      for (let v = 0; v < n; ++v) {
        const id = a[v];
        if (!Number.isInteger(id) || id < 0)
          throw new Error(`${where}: ${attribute} of vertex ${v} is ${id}, not a ${what} id (integer >= 0)`);
        out[v] = id;
      }
      return out;
    };
    const normal = attributes.normal;
    return {
      name,
      positions,
      indices,
      normals: normal ? (normal instanceof Float32Array ? normal : Float32Array.from(normal)) : null,
      metrics,
      gyrusIds: ids('_GYRUS_ID', 'gyrus'),
      macroElementIds: ids('_MACRO_ELEMENT_ID', 'macro element'),
      extras: userData,
    };
  });
}

const isObject = (x) => x !== null && typeof x === 'object' && !Array.isArray(x);

// An accessor read from a bufferView with a stride wider than its element (three.js made an
// InterleavedBufferAttribute of it, which the viewer refused for POSITION).
function isInterleaved(json, accessor) {
  if (accessor.bufferView === undefined) return false;
  const stride = json.bufferViews?.[accessor.bufferView]?.byteStride;
  const size = (kComponentTypes[accessor.componentType]?.BYTES_PER_ELEMENT ?? 4) * kComponents[accessor.type];
  return Boolean(stride) && stride !== size;
}
