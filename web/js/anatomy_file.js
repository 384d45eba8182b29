// anatomy.json (docs/formats.md "Gyral anatomy") as the viewer reads it, in the file worker
// (file_worker.js, issue 19: ~8 MB on Colin27, never parsed on the page's thread): the viewer's
// check of the file, and what the page keeps of it (anatomy.js, anatomy_view.js): the names,
// lobes, areas and neighbours as small objects, the lines as flat polyline sets (polylines.js)
// whose buffers are transferred.  No three.js and no DOM.
import { packPolylines } from './polylines.js';

const kSurfaces = ['pial', 'white'];

// The keys the viewer uses, checked so that a wrong file fails with a message naming the place
// (shared/anatomy/anatomy_json.h checks the whole contract; this is the viewer's part of it).
export function checkAnatomy(a, label) {
  const fail = (what) => {
    throw new Error(`${label}: ${what}`);
  };
  if (!a || typeof a !== 'object') fail('not a JSON object');
  if (a.format !== 'brainforest-anatomy')
    fail(`format: expected "brainforest-anatomy", got ${JSON.stringify(a.format)}`);
  if (a.version !== 1) fail(`version: ${a.version} is not supported (this viewer reads version 1)`);
  for (const key of ['lobes', 'gyri', 'sulcal_boundaries'])
    if (!Array.isArray(a[key])) fail(`missing array "${key}"`);
  const lobes = new Map(a.lobes.map((l) => [l.id, l]));
  a.gyri.forEach((g, i) => {
    if (!Number.isInteger(g.id) || g.id < 1) fail(`gyri[${i}].id: expected an integer >= 1`);
    if (typeof g.name !== 'string') fail(`gyri[${i}]: missing "name"`);
    if (!lobes.has(g.lobe)) fail(`gyri[${i}].lobe: lobe ${g.lobe} does not exist`);
    if (!g.area_mm2 || !Number.isFinite(g.area_mm2.pial) || !Number.isFinite(g.area_mm2.white))
      fail(`gyri[${i}].area_mm2: expected {pial, white}`);
  });
  return a;
}

// What the page keeps of a checked anatomy.json:
//   {hemisphere, lobes: [{id, name, gyri}], gyri: [{id, name, lobe, area_mm2: {pial, white},
//    neighbours}], boundaries: [{gyri, onFundus}] (sulcal_boundaries in file order),
//    ribStarts: Uint32Array (gyri + 1: the ribs of gyri[i] are ribs ribStarts[i] .. ribStarts[i + 1] - 1),
//    lines: {pial, white: {symmetry (one polyline per gyrus), ribs, boundaries: polyline sets}}}
// A line a gyrus or boundary lacks on a surface is an empty polyline, as the page drew it before.
export function packAnatomy(a) {
  const ribStarts = new Uint32Array(a.gyri.length + 1);
  a.gyri.forEach((g, i) => (ribStarts[i + 1] = ribStarts[i] + (g.ribs ?? []).length));
  const lines = {};
  for (const s of kSurfaces)
    lines[s] = {
      symmetry: packPolylines(a.gyri.map((g) => g.line_of_symmetry?.[s] ?? [])),
      ribs: packPolylines(a.gyri.flatMap((g) => (g.ribs ?? []).map((r) => r[s] ?? []))),
      boundaries: packPolylines(a.sulcal_boundaries.map((b) => b[s] ?? [])),
    };
  return {
    hemisphere: a.hemisphere,
    lobes: a.lobes.map((l) => ({ id: l.id, name: l.name, gyri: l.gyri })),
    gyri: a.gyri.map((g) => ({
      id: g.id,
      name: g.name,
      lobe: g.lobe,
      area_mm2: { pial: g.area_mm2.pial, white: g.area_mm2.white },
      neighbours: g.neighbours,
    })),
    boundaries: a.sulcal_boundaries.map((b) => ({ gyri: b.gyri, onFundus: Boolean(b.on_fundus) })),
    ribStarts,
    lines,
  };
}
