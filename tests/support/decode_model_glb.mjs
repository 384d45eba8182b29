// Decodes a model .glb (native/io/model_glb_writer.h) independently of the C++ side: glb chunks
// and JSON parsed here, each primitive decoded by the Draco decoder three.js ships
// (node_modules/three/examples/jsm/libs/draco/draco_decoder.js, the asm.js build) the way
// three's DRACOLoader reads it (accessor componentType -> typed array), property tables read
// from their buffer views (EXT_structural_metadata binary table format).
// Prints one JSON line: {file, root, extensionsUsed, extensionsRequired, gyri: [{node, mesh,
// triangles, points, elements (distinct element ids, sorted), macroElements, gyrusIds, lobeIds,
// trianglesPerElement {id: count}, consistent, signedVolume, surface}], tables {class: {property:
// [values]}}, signedVolume (over all gyri), problems: [...]}.  A signed volume is the sum over the
// triangles of det(p0, p1, p2) / 6, mm^3.  Element (macro element, gyrus, lobe) ids are the tables'
// `id` values at the feature IDs.
// `surface`, the gyrus's triangles with their vertices welded by position (within 1e-3 mm):
// {vertices (welded), edges, paired (edges used by exactly two triangles in opposite directions),
// open (used once), misoriented (twice in the same direction), nonManifold (more than twice),
// unbalanced (used more often in one direction than in the other), degenerate (triangles with two
// welded corners the same), euler (vertices - edges + triangles), closed (no unbalanced edge, no
// degenerate triangle: the model glb's contract), manifold (closed and every edge paired)}.
// Exit 0 when every triangle's three vertices carry the same four feature IDs, every feature ID is
// a row of its table and every gyrus surface is closed, 1 otherwise, 2 on bad usage or an
// unreadable file.
// Usage: node tests/support/decode_model_glb.mjs FILE.glb
import fs from 'node:fs';
import path from 'node:path';
import vm from 'node:vm';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const file = process.argv[2];
if (!file || process.argv.length > 3) {
  console.error('usage: node tests/support/decode_model_glb.mjs FILE.glb');
  process.exit(2);
}
let bytes;
try {
  bytes = fs.readFileSync(file);
} catch (e) {
  console.error(`decode_model_glb: ${file}: ${e.message}`);
  process.exit(2);
}

// The decoder is a classic script inside an ES-module package: run it with CommonJS shims.
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const decoderPath = path.join(root, 'node_modules/three/examples/jsm/libs/draco/draco_decoder.js');
const shim = { exports: {} };
vm.runInThisContext(
  `(function (module, exports, require, __filename, __dirname) {${fs.readFileSync(decoderPath, 'utf8')}\n})`,
)(shim, shim.exports, createRequire(decoderPath), decoderPath, path.dirname(decoderPath));
const draco = await shim.exports();

const problems = [];
const u32 = (at) => bytes.readUInt32LE(at);
if (bytes.length < 28 || bytes.toString('latin1', 0, 4) !== 'glTF' || u32(16) !== 0x4e4f534a) {
  console.error(`decode_model_glb: ${file}: not a glb`);
  process.exit(2);
}
const jsonLength = u32(12);
const gltf = JSON.parse(bytes.toString('utf8', 20, 20 + jsonLength));
const binStart = 20 + jsonLength + 8;
const bin = bytes.subarray(binStart, binStart + u32(20 + jsonLength));
const view = (i) => {
  const v = gltf.bufferViews[i];
  return bin.subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength);
};

// What the Khronos validator (2.0.0-dev.3.10) does not check, it reports these extensions as
// unsupported: EXT_structural_metadata's 8-byte chunk padding and buffer views aligned to their
// component size, property tables' classes and value lengths, EXT_mesh_features' labels and counts.
if (jsonLength % 8 !== 0) problems.push(`JSON chunk length ${jsonLength} not a multiple of 8`);
if (u32(20 + jsonLength) % 8 !== 0) problems.push(`BIN chunk length not a multiple of 8`);
const componentSize = { UINT8: 1, UINT16: 2, UINT32: 4, UINT64: 8, INT32: 4, FLOAT32: 4, FLOAT64: 8 };
const checkView = (what, index, size, minLength) => {
  const v = gltf.bufferViews[index];
  if (!v) return problems.push(`${what}: no buffer view ${index}`);
  if ((v.byteOffset ?? 0) % size !== 0)
    problems.push(`${what}: buffer view ${index} at ${v.byteOffset} not aligned to ${size}`);
  if (v.byteLength < minLength)
    problems.push(`${what}: buffer view ${index} has ${v.byteLength} bytes, needs ${minLength}`);
};

// Property tables, one object of columns per class.
const meta = gltf.extensions?.EXT_structural_metadata;
const tables = {};
const tableClass = [];
for (const t of meta?.propertyTables ?? []) {
  const cls = meta.schema.classes[t.class];
  const columns = {};
  if (!cls) {
    problems.push(`property table ${t.name}: class ${t.class} not in the schema`);
    continue;
  }
  if (!(t.count >= 1)) problems.push(`property table ${t.name}: count ${t.count}`);
  for (const [name, p] of Object.entries(t.properties)) {
    const def = cls.properties[name];
    if (!def) {
      problems.push(`${t.class}.${name}: not a property of the class`);
      continue;
    }
    if (def.type === 'STRING') {
      checkView(`${t.class}.${name} offsets`, p.stringOffsets, 4, 4 * (t.count + 1));
      checkView(`${t.class}.${name}`, p.values, 1, 0);
    } else
      checkView(
        `${t.class}.${name}`,
        p.values,
        componentSize[def.componentType] ?? 1,
        (componentSize[def.componentType] ?? 1) * t.count,
      );
    const data = view(p.values);
    const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
    const values = [];
    if (def.type === 'STRING') {
      if ((p.stringOffsetType ?? 'UINT32') !== 'UINT32') problems.push(`${t.class}.${name}: offset type`);
      const off = view(p.stringOffsets);
      const odv = new DataView(off.buffer, off.byteOffset, off.byteLength);
      for (let r = 0; r < t.count; ++r)
        values.push(data.toString('utf8', odv.getUint32(4 * r, true), odv.getUint32(4 * r + 4, true)));
    } else {
      const read = { UINT32: [4, 'getUint32'], FLOAT64: [8, 'getFloat64'], FLOAT32: [4, 'getFloat32'] }[
        def.componentType
      ];
      if (!read) problems.push(`${t.class}.${name}: component type ${def.componentType} not read here`);
      else for (let r = 0; r < t.count; ++r) values.push(dv[read[1]](read[0] * r, true));
    }
    columns[name] = values;
  }
  tables[t.class] = columns;
  tableClass.push({ cls: t.class, count: t.count });
}

const typed = { 5121: Uint8Array, 5123: Uint16Array, 5126: Float32Array };
const dracoType = { 5121: draco.DT_UINT8, 5123: draco.DT_UINT16, 5126: draco.DT_FLOAT32 };
const decoder = new draco.Decoder();

function decodePrimitive(prim) {
  const ext = prim.extensions.KHR_draco_mesh_compression;
  const data = view(ext.bufferView);
  const mesh = new draco.Mesh();
  const status = decoder.DecodeArrayToMesh(
    new Int8Array(data.buffer, data.byteOffset, data.byteLength),
    data.byteLength,
    mesh,
  );
  if (!status.ok()) throw new Error(`Draco: ${status.error_msg()}`);
  const numFaces = mesh.num_faces(),
    numPoints = mesh.num_points();
  const ptr = draco._malloc(numFaces * 12);
  decoder.GetTrianglesUInt32Array(mesh, numFaces * 12, ptr);
  const index = new Uint32Array(draco.HEAPF32.buffer, ptr, numFaces * 3).slice();
  draco._free(ptr);
  const attribute = (name) => {
    const accessor = gltf.accessors[prim.attributes[name]];
    const T = name === 'POSITION' ? Float32Array : typed[accessor.componentType];
    if (!T) throw new Error(`${name}: component type ${accessor.componentType}`);
    const att = decoder.GetAttributeByUniqueId(mesh, ext.attributes[name]);
    const n = numPoints * att.num_components();
    const p = draco._malloc(n * T.BYTES_PER_ELEMENT);
    decoder.GetAttributeDataArrayForAllPoints(
      mesh,
      att,
      name === 'POSITION' ? draco.DT_FLOAT32 : dracoType[accessor.componentType],
      n * T.BYTES_PER_ELEMENT,
      p,
    );
    const out = new T(draco.HEAPF32.buffer, p, n).slice();
    draco._free(p);
    return out;
  };
  const position = attribute('POSITION');
  const features = prim.extensions.EXT_mesh_features.featureIds.map((f) => ({
    label: f.label,
    table: f.propertyTable,
    featureCount: f.featureCount,
    values: attribute(`_FEATURE_ID_${f.attribute}`),
  }));
  draco.destroy(mesh);
  return { index, position, features, numFaces, numPoints };
}

// Welds the positions (within `tol` mm, Euclidean, to the first point of a cluster seen) and counts
// the triangles' edges by their welded ends.
function surfaceOf(index, position, numFaces, tol = 1e-3) {
  const n = position.length / 3;
  const cell = (x) => Math.floor(x / tol);
  let lo = [Infinity, Infinity, Infinity];
  for (let i = 0; i < n; ++i) for (let c = 0; c < 3; ++c) lo[c] = Math.min(lo[c], cell(position[3 * i + c]));
  lo = lo.map((x) => x - 1);
  const span = [0, 0, 0];
  for (let i = 0; i < n; ++i)
    for (let c = 0; c < 3; ++c) span[c] = Math.max(span[c], cell(position[3 * i + c]) - lo[c] + 2);
  const key = (i, j, k) => i + span[0] * (j + span[1] * k);
  const grid = new Map(); // cell key -> welded vertices whose representative lies in the cell
  const reps = []; // welded vertex -> its representative point
  const weld = new Int32Array(n);
  for (let p = 0; p < n; ++p) {
    const x = position[3 * p],
      y = position[3 * p + 1],
      z = position[3 * p + 2];
    const ci = cell(x) - lo[0],
      cj = cell(y) - lo[1],
      ck = cell(z) - lo[2];
    let found = -1;
    for (let dk = -1; dk <= 1 && found < 0; ++dk)
      for (let dj = -1; dj <= 1 && found < 0; ++dj)
        for (let di = -1; di <= 1 && found < 0; ++di)
          for (const w of grid.get(key(ci + di, cj + dj, ck + dk)) ?? []) {
            const q = reps[w];
            if (Math.hypot(position[3 * q] - x, position[3 * q + 1] - y, position[3 * q + 2] - z) <= tol) {
              found = w;
              break;
            }
          }
    if (found < 0) {
      found = reps.length;
      reps.push(p);
      const k = key(ci, cj, ck);
      if (!grid.has(k)) grid.set(k, []);
      grid.get(k).push(found);
    }
    weld[p] = found;
  }
  const used = new Set();
  const edges = new Map(); // smaller * V + larger -> [walks smaller -> larger, walks larger -> smaller]
  const V = reps.length;
  let degenerate = 0;
  for (let t = 0; t < numFaces; ++t) {
    const w = [weld[index[3 * t]], weld[index[3 * t + 1]], weld[index[3 * t + 2]]];
    if (w[0] === w[1] || w[1] === w[2] || w[0] === w[2]) {
      ++degenerate;
      continue;
    }
    for (let c = 0; c < 3; ++c) {
      const a = w[c],
        b = w[(c + 1) % 3];
      used.add(a);
      const k = Math.min(a, b) * V + Math.max(a, b);
      if (!edges.has(k)) edges.set(k, [0, 0]);
      ++edges.get(k)[a < b ? 0 : 1];
    }
  }
  const s = { vertices: used.size, edges: edges.size, paired: 0, open: 0, misoriented: 0, nonManifold: 0 };
  s.unbalanced = 0;
  for (const [f, b] of edges.values()) {
    if (f === 1 && b === 1) ++s.paired;
    else if (f + b === 1) ++s.open;
    else if (f + b === 2) ++s.misoriented;
    else ++s.nonManifold;
    if (f !== b) ++s.unbalanced;
  }
  s.degenerate = degenerate;
  s.euler = s.vertices - s.edges + (numFaces - degenerate);
  s.closed = s.unbalanced === 0 && degenerate === 0;
  s.manifold = s.closed && s.paired === s.edges;
  return s;
}

const sceneRoots = gltf.scenes[gltf.scene ?? 0].nodes;
const rootNode = gltf.nodes[sceneRoots[0]];
const gyri = [];
let signedVolume = 0;
for (const ni of rootNode.children ?? []) {
  const node = gltf.nodes[ni];
  const entry = {
    node: node.name,
    mesh: null,
    triangles: 0,
    points: 0,
    elements: [],
    macroElements: [],
    gyrusIds: [],
    lobeIds: [],
    trianglesPerElement: {},
    consistent: true,
    signedVolume: 0,
    surface: null,
  };
  gyri.push(entry);
  if (node.mesh === undefined) continue;
  const meshDef = gltf.meshes[node.mesh];
  entry.mesh = meshDef.name;
  for (const prim of meshDef.primitives) {
    const d = decodePrimitive(prim);
    entry.triangles += d.numFaces;
    entry.points += d.numPoints;
    for (const f of d.features)
      if (!/^[a-zA-Z_][a-zA-Z0-9_]*$/.test(f.label ?? ''))
        problems.push(`${node.name}: feature ID label ${f.label}`);
    const byLabel = Object.fromEntries(d.features.map((f) => [f.label, f]));
    const sets = ['element', 'macro_element', 'gyrus', 'lobe'].map((l) => byLabel[l]);
    if (sets.some((s) => !s)) {
      problems.push(`${node.name}: missing a feature ID set`);
      continue;
    }
    const idOf = (s, row) => {
      const cls = tableClass[s.table];
      if (!cls || row >= cls.count || row < 0 || !Number.isInteger(row)) {
        problems.push(`${node.name}: ${s.label} feature ID ${row} not a row of its table`);
        return -1;
      }
      return tables[cls.cls].id[row];
    };
    const distinct = sets.map(() => new Set());
    const p = d.position;
    for (let t = 0; t < d.numFaces; ++t) {
      const [a, b, c] = [d.index[3 * t], d.index[3 * t + 1], d.index[3 * t + 2]];
      for (const s of sets)
        if (s.values[a] !== s.values[b] || s.values[a] !== s.values[c]) {
          if (entry.consistent) problems.push(`${node.name}: triangle ${t}: ${s.label} IDs differ`);
          entry.consistent = false;
        }
      sets.forEach((s, k) => distinct[k].add(s.values[a]));
      const e = idOf(sets[0], sets[0].values[a]);
      entry.trianglesPerElement[e] = (entry.trianglesPerElement[e] ?? 0) + 1;
      const [ax, ay, az, bx, by, bz, cx, cy, cz] = [
        p[3 * a],
        p[3 * a + 1],
        p[3 * a + 2],
        p[3 * b],
        p[3 * b + 1],
        p[3 * b + 2],
        p[3 * c],
        p[3 * c + 1],
        p[3 * c + 2],
      ];
      entry.signedVolume +=
        (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6;
    }
    sets.forEach((s, k) => {
      if (s.featureCount !== distinct[k].size)
        problems.push(
          `${node.name}: ${s.label} featureCount ${s.featureCount}, ${distinct[k].size} distinct`,
        );
    });
    const ids = (k) => [...distinct[k]].map((row) => idOf(sets[k], row)).sort((x, y) => x - y);
    entry.elements = ids(0);
    entry.macroElements = ids(1);
    entry.gyrusIds = ids(2);
    entry.lobeIds = ids(3);
    // The node's one primitive (the writer's contract) is its gyrus's closed surface.
    entry.surface = surfaceOf(d.index, d.position, d.numFaces);
    if (!entry.surface.closed)
      problems.push(
        `${node.name}: not a closed surface (${entry.surface.unbalanced} unbalanced edges, ` +
          `${entry.surface.open} open, ${entry.surface.misoriented} misoriented, ` +
          `${entry.surface.degenerate} degenerate triangles)`,
      );
  }
  if (meshDef.primitives.length !== 1) problems.push(`${node.name}: ${meshDef.primitives.length} primitives`);
  signedVolume += entry.signedVolume;
}
console.log(
  JSON.stringify({
    file,
    root: rootNode.name,
    extensionsUsed: gltf.extensionsUsed ?? [],
    extensionsRequired: gltf.extensionsRequired ?? [],
    gyri,
    tables,
    signedVolume,
    problems,
  }),
);
// exitCode, not exit(): a large report on a pipe would be cut off.
process.exitCode = problems.length === 0 && gyri.every((g) => g.consistent) ? 0 : 1;
