// A drawer file (docs/formats.md "SWC cells and drawer trees") read into what the viewer draws: one
// line segment per non-root point (from its parent), with the point's SWC type, in the file's units
// (a drawer file is in mm, world coordinates: it overlays the model as it is).  Runs in the neuron
// worker (neuron_worker.js), so a drawer of thousands of cells never parses on the page's thread.
//
// It checks what the drawing relies on (seven numeric columns, finite numbers, integer ids and types,
// unique ids, parents before children) and refuses anything else with one line naming the file and
// the line, as the native reader does (shared/neurons/swc.h); it is a reader of our own output, not a
// validator of arbitrary SWC (`brainforest inspect` is that).
const kTypeNames = { 0: 'undefined', 1: 'soma', 2: 'axon', 3: 'basal', 4: 'apical' };

export function typeName(code) {
  return kTypeNames[code] ?? 'custom';
}

// text -> {neurons, points, segments, positions: Float32Array (6 per segment: parent then child),
// types: Uint8Array (the child's type per segment), somata: Float32Array (3 per cell), typeCounts}.
export function parseDrawerSwc(text, label) {
  const ids = new Map(); // SWC id -> point index
  const xyz = [];
  const parents = [];
  const types = [];
  let line = 0;
  let start = 0;
  const fail = (problem) => {
    throw new Error(`${label}: line ${line}: ${problem}`);
  };
  while (start <= text.length) {
    let end = text.indexOf('\n', start);
    if (end < 0) end = text.length;
    const raw = text.slice(start, end);
    start = end + 1;
    ++line;
    const hash = raw.indexOf('#');
    const body = (hash >= 0 ? raw.slice(0, hash) : raw).trim();
    if (!body) {
      if (end === text.length) break;
      continue;
    }
    const f = body.split(/\s+/);
    if (f.length !== 7) fail(`expected 7 columns (id type x y z radius parent), found ${f.length}`);
    const n = f.map(Number);
    for (let k = 0; k < 7; ++k)
      if (!Number.isFinite(n[k])) fail(`column ${k + 1}: not a finite number '${f[k]}'`);
    const [id, type, x, y, z, , parent] = n;
    if (!Number.isInteger(id) || id < 1) fail(`id ${f[0]} is not a positive integer`);
    if (!Number.isInteger(type) || type < 0 || type > 255) fail(`unknown type code ${f[1]}`);
    if (ids.has(id)) fail(`duplicate id ${id}`);
    let p = -1;
    if (parent !== -1) {
      p = ids.get(parent);
      if (p === undefined) fail(`parent ${f[6]} is not an earlier point`);
    }
    ids.set(id, xyz.length / 3);
    xyz.push(x, y, z);
    parents.push(p);
    types.push(type);
    if (end === text.length) break;
  }
  const points = parents.length;
  if (!points) throw new Error(`${label}: empty file: no points`);
  let neurons = 0;
  for (const p of parents) if (p < 0) ++neurons;
  const segments = points - neurons;
  const positions = new Float32Array(6 * segments);
  const segmentTypes = new Uint8Array(segments);
  const somata = new Float32Array(3 * neurons);
  const typeCounts = {};
  for (let i = 0, s = 0, c = 0; i < points; ++i) {
    typeCounts[types[i]] = (typeCounts[types[i]] ?? 0) + 1;
    const p = parents[i];
    if (p < 0) {
      somata.set(xyz.slice(3 * i, 3 * i + 3), 3 * c++);
      continue;
    }
    positions.set(xyz.slice(3 * p, 3 * p + 3), 6 * s);
    positions.set(xyz.slice(3 * i, 3 * i + 3), 6 * s + 3);
    segmentTypes[s++] = types[i];
  }
  return { neurons, points, segments, positions, types: segmentTypes, somata, typeCounts };
}
