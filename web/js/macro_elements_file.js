// macro_elements.json (docs/formats.md "Macro elements") as the viewer reads it, in the file
// worker (file_worker.js, issue 19: ~94 MB on Colin27, never parsed on the page's thread): the
// viewer's check of the file, and what the page keeps of it (macro_elements.js,
// macro_elements_view.js): each ME's ids, name, neighbours, fit, alignment and corners as small
// objects, the layout's sides as flat polyline sets (polylines.js) whose buffers are transferred.
// The patches' coefficients, most of the file, stay in the worker.  No three.js and no DOM: the
// checker runs under plain Node too (tests/browser/macro_elements_checker.test.mjs).
import { packPolylines } from './polylines.js';

const kSurfaces = ['pial', 'white'];

// The keys the viewer uses, checked so that a wrong file fails with a message naming the key
// (`label: macro_elements[3].neighbours[1]: ...`); the native stage checks the whole contract, this
// is the viewer's part of it (the patches' coefficients are not read here).
export function checkMacroElements(m, label) {
  const fail = (what) => {
    throw new Error(`${label}: ${what}`);
  };
  const isObject = (x) => x !== null && typeof x === 'object' && !Array.isArray(x);
  const isPoint = (p) => Array.isArray(p) && p.length === 3 && p.every(Number.isFinite);
  const describe = (x) =>
    Array.isArray(x) ? `an array of ${x.length}` : x === null ? 'null' : JSON.stringify(x);
  const points = (list, where, count) => {
    if (!Array.isArray(list)) fail(`${where}: expected an array of [x, y, z], got ${describe(list)}`);
    if (count !== undefined && list.length !== count)
      fail(`${where}: expected ${count} points [x, y, z], got ${list.length}`);
    list.forEach((p, i) => {
      if (!isPoint(p)) fail(`${where}[${i}]: expected [x, y, z] of finite numbers, got ${describe(p)}`);
    });
  };
  const number = (x, where) => {
    if (!Number.isFinite(x)) fail(`${where}: expected a number, got ${describe(x)}`);
  };
  if (!isObject(m)) fail('not a JSON object');
  if (m.format !== 'brainforest-macro-elements')
    fail(`format: expected "brainforest-macro-elements", got ${JSON.stringify(m.format)}`);
  if (m.version !== 1) fail(`version: ${m.version} is not supported (this viewer reads version 1)`);
  if (m.hemisphere !== 'left' && m.hemisphere !== 'right')
    fail(`hemisphere: expected "left" or "right", got ${JSON.stringify(m.hemisphere)}`);
  if (!Array.isArray(m.macro_elements)) fail('missing array "macro_elements"');
  if (!isObject(m.layout)) fail('missing object "layout"');
  const ids = new Set();
  m.macro_elements.forEach((e, i) => {
    const at = `macro_elements[${i}]`;
    if (!isObject(e)) fail(`${at}: expected an object`);
    if (e.id !== i + 1) fail(`${at}.id: expected ${i + 1} (ids 1..M in order), got ${describe(e.id)}`);
    ids.add(e.id);
    for (const key of ['gyrus', 'lobe'])
      if (!Number.isInteger(e[key]) || e[key] < 1)
        fail(`${at}.${key}: expected an integer >= 1, got ${describe(e[key])}`);
    if (typeof e.name !== 'string' || !e.name) fail(`${at}.name: expected a string`);
    if (!isObject(e.corners)) fail(`${at}: missing object "corners"`);
    for (const s of kSurfaces) points(e.corners[s], `${at}.corners.${s}`, 4);
    if (!Array.isArray(e.neighbours) || e.neighbours.length !== 4)
      fail(`${at}.neighbours: expected 4 entries (an id or null), got ${describe(e.neighbours)}`);
    if (!isObject(e.fit)) fail(`${at}: missing object "fit"`);
    for (const s of kSurfaces) {
      if (!isObject(e.fit[s])) fail(`${at}.fit.${s}: expected {p95_mm, max_mm, vertices}`);
      number(e.fit[s].p95_mm, `${at}.fit.${s}.p95_mm`);
      number(e.fit[s].max_mm, `${at}.fit.${s}.max_mm`);
      if (!Number.isInteger(e.fit[s].vertices) || e.fit[s].vertices < 0)
        fail(`${at}.fit.${s}.vertices: expected an integer >= 0, got ${describe(e.fit[s].vertices)}`);
    }
    if (!isObject(e.alignment_deg)) fail(`${at}: missing object "alignment_deg"`);
    number(e.alignment_deg.before, `${at}.alignment_deg.before`);
    number(e.alignment_deg.after, `${at}.alignment_deg.after`);
  });
  const byId = new Map(m.macro_elements.map((e) => [e.id, e]));
  // Neighbours exist and are symmetric (formats.md: B lists A across exactly one side).
  m.macro_elements.forEach((e, i) =>
    e.neighbours.forEach((n, k) => {
      const at = `macro_elements[${i}].neighbours[${k}]`;
      if (n === null) return;
      if (!ids.has(n)) fail(`${at}: macro element ${describe(n)} does not exist (ids 1..${ids.size})`);
      if (n === e.id) fail(`${at}: macro element ${n} is its own neighbour`);
      const back = byId.get(n).neighbours.filter((x) => x === e.id).length;
      if (back !== 1) fail(`${at}: macro element ${n} lists ${e.id} across ${back} sides, not exactly one`);
    }),
  );
  const sides = m.layout.sides;
  if (!Array.isArray(sides)) fail('layout: missing array "sides"');
  sides.forEach((side, i) => {
    const at = `layout.sides[${i}]`;
    if (!isObject(side)) fail(`${at}: expected an object`);
    const pair = side.macro_elements;
    if (!Array.isArray(pair) || pair.length !== 2)
      fail(`${at}.macro_elements: expected [a, b or null], got ${describe(pair)}`);
    if (!ids.has(pair[0])) fail(`${at}.macro_elements[0]: macro element ${describe(pair[0])} does not exist`);
    if (pair[1] !== null && !ids.has(pair[1]))
      fail(`${at}.macro_elements[1]: macro element ${describe(pair[1])} does not exist (null: the border)`);
    for (const s of kSurfaces) {
      points(side[s], `${at}.${s}`);
      if (side[s].length < 2) fail(`${at}.${s}: a side needs at least 2 points, got ${side[s].length}`);
    }
  });
  return m;
}

// What the page keeps of a checked macro_elements.json:
//   {hemisphere, macro_elements: [{id, name, gyrus, lobe, neighbours, fit: {pial, white: {p95_mm,
//    max_mm, vertices}}, alignment_deg: {before, after}, corners: {pial, white}}] (no patch),
//    sides: {count, macroElements: Int32Array (2 per side: a, b; 0 for null, the border),
//    pial, white: polyline sets (one polyline per side, in layout.sides order)}}
export function packMacroElements(m) {
  const sides = m.layout.sides;
  const pairs = new Int32Array(2 * sides.length);
  sides.forEach((side, i) => {
    pairs[2 * i] = side.macro_elements[0];
    pairs[2 * i + 1] = side.macro_elements[1] ?? 0;
  });
  return {
    hemisphere: m.hemisphere,
    macro_elements: m.macro_elements.map((e) => ({
      id: e.id,
      name: e.name,
      gyrus: e.gyrus,
      lobe: e.lobe,
      neighbours: e.neighbours,
      fit: Object.fromEntries(
        kSurfaces.map((s) => [
          s,
          { p95_mm: e.fit[s].p95_mm, max_mm: e.fit[s].max_mm, vertices: e.fit[s].vertices },
        ]),
      ),
      alignment_deg: { before: e.alignment_deg.before, after: e.alignment_deg.after },
      corners: Object.fromEntries(kSurfaces.map((s) => [s, e.corners[s]])),
    })),
    sides: {
      count: sides.length,
      macroElements: pairs,
      ...Object.fromEntries(kSurfaces.map((s) => [s, packPolylines(sides.map((side) => side[s]))])),
    },
  };
}
