// A synthetic macro-element layout for the viewer's tests (docs/formats.md "Macro elements"): a
// cube-sphere (each face of a cube a k x k grid of cells, projected onto a sphere) whose faces are
// gyri and whose face quadrants are macro elements, on two concentric surfaces (white inside pial,
// the same vertices and triangles).  The face -z is non-neocortex (ME id 0).  Everything the
// viewer reads is made here from the construction, not from the viewer's code: the surfaces'
// glbs (uncompressed, with _GYRUS_ID and _MACRO_ELEMENT_ID), anatomy.json, macro_elements.json
// (layout.sides included), and the expected counts.
import fs from 'node:fs';
import path from 'node:path';

import { writeSurfaceGlb } from './surface_fixtures.mjs';

// Faces: outward normal n, in-face axes a, b with a x b = n (so (i, j) counter-clockwise seen from
// outside).  The last is the non-neocortex face.
const kFaces = [
  { name: 'PX', n: [1, 0, 0], a: [0, 1, 0], b: [0, 0, 1] },
  { name: 'NX', n: [-1, 0, 0], a: [0, 0, 1], b: [0, 1, 0] },
  { name: 'PY', n: [0, 1, 0], a: [0, 0, 1], b: [1, 0, 0] },
  { name: 'NY', n: [0, -1, 0], a: [1, 0, 0], b: [0, 0, 1] },
  { name: 'PZ', n: [0, 0, 1], a: [1, 0, 0], b: [0, 1, 0] },
  { name: 'NZ', n: [0, 0, -1], a: [0, 1, 0], b: [1, 0, 0] },
];
export const kLobes = [
  { id: 1, name: 'frontal', gyri: [1, 3] },
  { id: 2, name: 'temporal', gyri: [2, 4, 5] },
];

// The layout on a cube-sphere of `cells` cells per face edge (even), white radius rWhite, pial
// rPial (mm).  Returns {mesh: {white, pial} ({positions: Float32Array, indices: Uint32Array}),
// vertexMacroElement, vertexGyrus (Int32Array #V), gyri, macroElements (the json entries), sides,
// centreVertex (ME id -> its middle grid vertex, inside it), json, anatomy}.
export function cubeSphereLayout({ cells = 16, rWhite = 27, rPial = 30 } = {}) {
  const h = cells / 2;
  const index = new Map(); // integer cube point -> vertex id
  const cube = [];
  const grid = kFaces.map((f) => {
    const ids = [];
    for (let i = 0; i <= cells; ++i) {
      ids.push([]);
      for (let j = 0; j <= cells; ++j) {
        const p = [0, 1, 2].map((c) => f.n[c] * h + f.a[c] * (i - h) + f.b[c] * (j - h));
        const key = p.join(',');
        if (!index.has(key)) {
          index.set(key, cube.length);
          cube.push(p);
        }
        ids[i].push(index.get(key));
      }
    }
    return ids;
  });
  const onSphere = (r) =>
    Float32Array.from(
      cube.flatMap((p) => {
        const l = Math.hypot(...p);
        return p.map((x) => (r * x) / l);
      }),
    );
  const triangles = [];
  grid.forEach((ids) => {
    for (let i = 0; i < cells; ++i)
      for (let j = 0; j < cells; ++j) {
        const [v00, v10, v11, v01] = [ids[i][j], ids[i + 1][j], ids[i + 1][j + 1], ids[i][j + 1]];
        triangles.push(v00, v10, v11, v00, v11, v01);
      }
  });
  const mesh = {
    white: { positions: onSphere(rWhite), indices: Uint32Array.from(triangles) },
    pial: { positions: onSphere(rPial), indices: Uint32Array.from(triangles) },
  };
  const point = (surface, v) => [...mesh[surface].positions.subarray(3 * v, 3 * v + 3)];

  // MEs: quadrant (qi, qj) of face f (f < 5), id by gyrus then quadrant.
  const gyri = kFaces.slice(0, 5).map((f, k) => ({
    id: k + 1,
    name: `Face_${f.name}_R`,
    lobe: kLobes.find((l) => l.gyri.includes(k + 1)).id,
  }));
  const quads = [];
  kFaces.forEach((f, fi) => {
    for (let qj = 0; qj < 2; ++qj)
      for (let qi = 0; qi < 2; ++qi) {
        const [i0, i1, j0, j1] = [qi * h, (qi + 1) * h, qj * h, (qj + 1) * h];
        const ids = grid[fi];
        const corners = [ids[i0][j0], ids[i1][j0], ids[i1][j1], ids[i0][j1]];
        // Side s: corner s to corner s + 1, as grid vertices.
        const run = (at) => Array.from({ length: h + 1 }, (_, t) => at(t));
        const sides = [
          run((t) => ids[i0 + t][j0]),
          run((t) => ids[i1][j0 + t]),
          run((t) => ids[i1 - t][j1]),
          run((t) => ids[i0][j1 - t]),
        ];
        const id = fi < 5 ? fi * 4 + qj * 2 + qi + 1 : 0;
        const inside = [];
        for (let i = i0; i <= i1; ++i) for (let j = j0; j <= j1; ++j) inside.push(ids[i][j]);
        quads.push({
          id,
          gyrus: fi < 5 ? fi + 1 : 0,
          corners,
          sides,
          inside,
          centre: ids[i0 + h / 2][j0 + h / 2],
        });
      }
  });
  const mes = quads.filter((q) => q.id > 0);
  // A vertex in several MEs takes the smallest id (formats.md); 0 where none.
  const nv = cube.length;
  const vertexMacroElement = new Int32Array(nv);
  const vertexGyrus = new Int32Array(nv);
  for (const q of [...mes].reverse())
    for (const v of q.inside) {
      vertexMacroElement[v] = q.id;
      vertexGyrus[v] = q.gyrus;
    }
  // Sides keyed by their vertices (either direction).
  const sideKey = (vs) => [...vs].sort((x, y) => x - y).join(',');
  const byKey = new Map();
  for (const q of quads)
    q.sides.forEach((vs, s) => {
      const key = sideKey(vs);
      if (!byKey.has(key)) byKey.set(key, { vertices: vs, members: [] });
      byKey.get(key).members.push({ id: q.id, side: s });
    });
  const sides = [];
  for (const { vertices, members } of byKey.values()) {
    const real = members
      .map((m) => m.id)
      .filter((id) => id > 0)
      .sort((x, y) => x - y);
    if (!real.length) continue;
    sides.push({
      macro_elements: [real[0], real[1] ?? null],
      white: vertices.map((v) => point('white', v)),
      pial: vertices.map((v) => point('pial', v)),
    });
  }
  const counts = new Map();
  for (const id of vertexMacroElement) counts.set(id, (counts.get(id) ?? 0) + 1);
  const perGyrus = new Map();
  const macroElements = mes.map((q) => {
    const n = (perGyrus.get(q.gyrus) ?? 0) + 1;
    perGyrus.set(q.gyrus, n);
    const g = gyri[q.gyrus - 1];
    return {
      id: q.id,
      gyrus: q.gyrus,
      lobe: g.lobe,
      name: `${g.name}.${n}`,
      corners: {
        pial: q.corners.map((v) => point('pial', v)),
        white: q.corners.map((v) => point('white', v)),
      },
      neighbours: q.sides.map((vs) => {
        const other = byKey.get(sideKey(vs)).members.find((m) => m.id !== q.id);
        return other && other.id > 0 ? other.id : null;
      }),
      patch: { pial: null, white: null }, // not read by the viewer
      fit: {
        pial: { p95_mm: 0.01 * q.id, max_mm: 0.1 + 0.02 * q.id, vertices: counts.get(q.id) },
        white: { p95_mm: 0.005 * q.id, max_mm: 0.05 + 0.03 * q.id, vertices: counts.get(q.id) },
      },
      alignment_deg: { before: 10 + q.id / 4, after: 1 + q.id / 8 },
    };
  });
  const json = {
    format: 'brainforest-macro-elements',
    version: 1,
    hemisphere: 'right',
    relative_smoothing: 0.01,
    macro_elements: macroElements,
    layout: {
      macro_elements: macroElements.length,
      corners: new Set(mes.flatMap((q) => q.corners)).size,
      irregular_corners: 8, // the cube's corners: valence 3 (those of the -z face are on the border)
      t_junctions: 0,
      sides,
    },
    report: {},
  };
  const gyrusOf = new Map(macroElements.map((e) => [e.id, e.gyrus]));
  const neighbourGyri = (id) =>
    macroElements
      .filter((e) => e.gyrus === id)
      .flatMap((e) => e.neighbours.filter((x) => x !== null).map((x) => gyrusOf.get(x)))
      .filter((g) => g !== id);
  const anatomy = {
    format: 'brainforest-anatomy',
    version: 1,
    hemisphere: 'right',
    lobes: kLobes,
    gyri: gyri.map((g) => ({
      id: g.id,
      name: g.name,
      lobe: g.lobe,
      area_mm2: { pial: (4 * Math.PI * rPial ** 2) / 6, white: (4 * Math.PI * rWhite ** 2) / 6 },
      neighbours: [...new Set(neighbourGyri(g.id))].sort((x, y) => x - y),
    })),
    sulcal_boundaries: [],
  };
  const centreVertex = new Map(mes.map((q) => [q.id, q.centre]));
  return { mesh, vertexMacroElement, vertexGyrus, gyri, macroElements, sides, centreVertex, json, anatomy };
}

// Line segments per surface the sides make.
export const sideSegmentCount = (layout) => layout.sides.reduce((n, s) => n + s.white.length - 1, 0);

// The glb of one surface of the layout: the contract's attributes with a sphere's analytic
// curvature (k1 = k2 = 1/R; a protrusion), plus _GYRUS_ID and _MACRO_ELEMENT_ID.
function writeLayoutGlb(file, name, mesh, r, layout) {
  const n = mesh.positions.length / 3;
  const constant = (x) => new Float32Array(n).fill(x);
  const metrics = {
    _SHAPE_INDEX: constant(1),
    _CURVEDNESS: constant(1 / r),
    _MEAN: constant(1 / r),
    _GAUSS: constant(1 / r ** 2),
    _K1: constant(1 / r),
    _K2: constant(1 / r),
    _E_MAX: constant(0),
    _E_MIN: constant(0),
    _REGION_TYPE: constant(1),
    _REGION_ID: constant(0),
    _GYRUS_ID: Float32Array.from(layout.vertexGyrus),
    _MACRO_ELEMENT_ID: Float32Array.from(layout.vertexMacroElement),
  };
  const metricRanges = Object.fromEntries(
    Object.entries(metrics).map(([k, v]) => [k, [Math.min(...v), Math.max(...v)]]),
  );
  const extras = {
    surface: name,
    rings: 2,
    flatness: 0,
    regions: [{ id: 0, type: 'protrusion', area_mm2: 4 * Math.PI * r * r, vertices: n }],
    crest_points: [],
    valley_points: [],
    metric_ranges: metricRanges,
    gyri: true,
    macro_elements: true,
  };
  writeSurfaceGlb(file, [{ name, mesh, metrics, extras }]);
}

// An out/ folder as `brainforest build` writes it, for the layout: pial.glb, white.glb,
// anatomy/anatomy.json, macro_elements/macro_elements.json.  Returns the layout.
export function writeLayoutOut(out, options = {}) {
  const layout = cubeSphereLayout(options);
  fs.mkdirSync(path.join(out, 'anatomy'), { recursive: true });
  fs.mkdirSync(path.join(out, 'macro_elements'), { recursive: true });
  writeLayoutGlb(path.join(out, 'pial.glb'), 'pial', layout.mesh.pial, options.rPial ?? 30, layout);
  writeLayoutGlb(path.join(out, 'white.glb'), 'white', layout.mesh.white, options.rWhite ?? 27, layout);
  fs.writeFileSync(path.join(out, 'anatomy', 'anatomy.json'), JSON.stringify(layout.anatomy));
  fs.writeFileSync(path.join(out, 'macro_elements', 'macro_elements.json'), JSON.stringify(layout.json));
  return layout;
}
