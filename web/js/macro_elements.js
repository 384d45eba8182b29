// The macro elements behind window.brainforest (main.js): loadMacroElements(url), macroElements(),
// pickMacroElement(id), setMacroElementSides(visible), and the macro element of a clicked vertex.
// macro_elements.json (docs/formats.md "Macro elements", written by `brainforest macro-elements`
// and by `build` as out/macro_elements/macro_elements.json; thesis V-C/D, VI-B/C/D) gives the MEs,
// their neighbours, fits and the layout's sides; the surfaces' own _MACRO_ELEMENT_ID attribute
// (surface_loading.js) says which vertex is in which ME; names of gyri and lobes come from
// anatomy.json (anatomy.js).  No three.js here: the drawing is macro_elements_view.js, made by
// the `makeLayer` main.js passes, so the file checker runs under plain Node too.

export const kDefaultMacroElementsSource = '/out/macro_elements/macro_elements.json';

// macro_elements/macro_elements.json next to the glbs `urls`, if the server has it.
export async function findMacroElementsNextTo(urls) {
  const dirs = [...new Set(urls.filter((u) => typeof u === 'string').map((u) => u.replace(/[^/]*$/, '')))];
  for (const dir of dirs) {
    const url = `${dir}macro_elements/macro_elements.json`;
    try {
      const r = await fetch(url, { method: 'HEAD', cache: 'no-cache' });
      if (r.ok) return url;
    } catch {
      // unreachable: no macro elements
    }
  }
  return null;
}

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

// The list window.brainforest.macroElements() returns (the file's numbers as read; no patch
// coefficients): [{id, name, gyrus, gyrusName, lobe, lobeName, neighbours, fit, alignment_deg,
// corners}].  names: {gyrus(id), lobe(id)} -> name or null.
export function summarizeMacroElements(data, names = {}) {
  return data.macro_elements.map((e) => ({
    id: e.id,
    name: e.name,
    gyrus: e.gyrus,
    gyrusName: names.gyrus?.(e.gyrus) ?? null,
    lobe: e.lobe,
    lobeName: names.lobe?.(e.lobe) ?? null,
    neighbours: [...e.neighbours],
    fit: Object.fromEntries(
      kSurfaces.map((s) => [
        s,
        { p95_mm: e.fit[s].p95_mm, max_mm: e.fit[s].max_mm, vertices: e.fit[s].vertices },
      ]),
    ),
    alignment_deg: { before: e.alignment_deg.before, after: e.alignment_deg.after },
    corners: Object.fromEntries(kSurfaces.map((s) => [s, e.corners[s].map((p) => [...p])])),
  }));
}

// Line segments each surface's sides make: sum over sides of (points - 1).
export function sideSegments(data) {
  const out = { pial: 0, white: 0 };
  for (const side of data.layout.sides) for (const s of kSurfaces) out[s] += side[s].length - 1;
  return out;
}

export class MacroElementController {
  // surfaces: SurfaceController; anatomy: AnatomyController (names of gyri and lobes); panel:
  // MacroElementPanel or null; makeLayer(surfaceLayer) -> MacroElementLayer.
  constructor({ surfaces, anatomy, panel, runQueued, makeLayer }) {
    this.surfaces = surfaces;
    this.anatomy = anatomy;
    this.panel = panel;
    this.runQueued = runQueued;
    this.makeLayer = makeLayer;
    this.layer = null;
    this.data = null;
    this.source = null;
    this.byId = new Map();
    this.sidesVisible = true;
    this.picked = null; // id
    // New surfaces: draw the sides on them again (after the anatomy's lines, whoever set the hook).
    const previous = surfaces.onSurfacesShown;
    surfaces.onSurfacesShown = (models) => {
      previous?.(models);
      if (this.data) this.show();
    };
  }

  loadMacroElements(url) {
    return this.runQueued(async () => {
      if (typeof url !== 'string')
        throw new Error('loadMacroElements: expected the URL of macro_elements.json');
      let text;
      try {
        const r = await fetch(url, { cache: 'no-cache' });
        if (!r.ok) throw new Error(`HTTP ${r.status}`);
        text = await r.text();
      } catch (e) {
        throw new Error(`${url}: could not fetch (${e.message})`);
      }
      let parsed;
      try {
        parsed = JSON.parse(text);
      } catch (e) {
        throw new Error(`${url}: not JSON (${e.message})`);
      }
      this.data = checkMacroElements(parsed, url);
      this.source = url;
      this.byId = new Map(this.data.macro_elements.map((e) => [e.id, e]));
      this.picked = null;
      this.show();
      return this.macroElements();
    });
  }

  // The sides on the surfaces shown (one frame; none while no surface is shown) and the panel.
  show() {
    const surfaceLayer = this.surfaces.layer;
    if (surfaceLayer) {
      this.layer ??= this.makeLayer(surfaceLayer);
      this.layer.sidesVisible = this.sidesVisible;
      this.layer.setMacroElements(this.data, this.picked);
    }
    this.panel?.setMacroElements(this.stats());
    this.panel?.setPicked(this.picked === null ? null : this.describe(this.picked));
  }

  names() {
    const a = this.anatomy;
    return {
      gyrus: (id) => a?.gyrusById.get(id)?.name ?? null,
      lobe: (id) => a?.lobeById.get(id)?.name ?? null,
    };
  }

  macroElements() {
    return this.data ? summarizeMacroElements(this.data, this.names()) : null;
  }

  // What the panel shows of ME `id`: the summary entry plus the neighbours' names.
  describe(id) {
    const e = this.byId.get(id);
    const [summary] = summarizeMacroElements({ macro_elements: [e] }, this.names());
    return {
      ...summary,
      neighbourNames: e.neighbours.map((n) => (n === null ? null : this.byId.get(n).name)),
    };
  }

  // Highlight ME `id` (null clears) and show it in the panel: describe(id) or null.
  pickMacroElement(id) {
    if (!this.data) throw new Error('pickMacroElement: no macro_elements.json loaded');
    if (id !== null && !this.byId.has(id))
      throw new Error(`pickMacroElement: no macro element ${JSON.stringify(id)} (ids 1..${this.byId.size})`);
    this.picked = id;
    this.layer?.setPicked(id);
    const info = id === null ? null : this.describe(id);
    this.panel?.setPicked(info);
    return info;
  }

  // A click's surface pick ({surface, vertex} or null): the ME of that vertex picked (0 or no
  // attribute: the highlight cleared, the panel says so).  Returns {surface, vertex, id, ...} or null.
  pickVertex(hit) {
    if (!this.data) return null;
    const model = hit && this.surfaces.models.find((m) => m.name === hit.surface);
    const id = model?.macroElementIds?.[hit.vertex];
    if (!id || !this.byId.has(id)) {
      this.pickMacroElement(null);
      const why = !hit
        ? 'Nothing picked.'
        : model?.macroElementIds
          ? `${hit.surface} vertex ${hit.vertex}: no macro element (non-neocortex).`
          : `${hit.surface} has no _MACRO_ELEMENT_ID attribute.`;
      this.panel?.setMessage(why);
      return null;
    }
    return { surface: hit.surface, vertex: hit.vertex, ...this.pickMacroElement(id) };
  }

  setSidesVisible(visible) {
    this.sidesVisible = Boolean(visible);
    this.layer?.setSidesVisible(this.sidesVisible);
    this.panel?.setSidesVisible(this.sidesVisible);
    return this.stats();
  }

  // {source, macroElements: M, sides, sidesVisible, picked, segments: {pial, white} (of the file),
  // drawn: {pial, white} (line segments on the surfaces shown, visible or not), shown (visible)}.
  stats() {
    if (!this.data) return null;
    return {
      source: this.source,
      macroElements: this.data.macro_elements.length,
      sides: this.data.layout.sides.length,
      sidesVisible: this.sidesVisible,
      picked: this.picked,
      segments: sideSegments(this.data),
      ...(this.layer?.counts() ?? { drawn: {}, shown: {}, highlighted: {} }),
    };
  }
}
