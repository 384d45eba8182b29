// The macro elements behind window.brainforest (main.js): loadMacroElements(url), macroElements(),
// pickMacroElement(id), setMacroElementSides(visible), and the macro element of a clicked vertex.
// macro_elements.json (docs/formats.md "Macro elements", written by `brainforest macro-elements`
// and by `build` as out/macro_elements/macro_elements.json; thesis V-C/D, VI-B/C/D) gives the MEs,
// their neighbours, fits and the layout's sides; the surfaces' own _MACRO_ELEMENT_ID attribute
// (surface_loading.js) says which vertex is in which ME; names of gyri and lobes come from
// anatomy.json (anatomy.js).  The file is read, parsed and checked in the file worker
// (macro_elements_file.js, issue 19); the page gets the MEs and the sides as flat polyline sets.
// No three.js here: the drawing is macro_elements_view.js, made by the `makeLayer` main.js
// passes, so the summary runs under plain Node too.
import { pointsOf, polylineCount } from './polylines.js';

const kSurfaces = ['pial', 'white'];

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

// The list window.brainforest.macroElements() returns (the file's numbers as read; no patch
// coefficients): [{id, name, gyrus, gyrusName, lobe, lobeName, neighbours, fit, alignment_deg,
// corners}].  data: packMacroElements' result (or the file itself: the same keys per ME);
// names: {gyrus(id), lobe(id)} -> name or null.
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

// Line segments each surface's sides make: sum over sides of (points - 1).  data: packMacroElements'.
export function sideSegments(data) {
  const out = { pial: 0, white: 0 };
  for (const s of kSurfaces) {
    const set = data.sides[s];
    for (let i = 0; i < polylineCount(set); ++i) out[s] += pointsOf(set, i) - 1;
  }
  return out;
}

export class MacroElementController {
  // surfaces: SurfaceController; anatomy: AnatomyController (names of gyri and lobes); panel:
  // MacroElementPanel or null; makeLayer(surfaceLayer) -> MacroElementLayer; readInWorker(kind,
  // url) -> the file worker's result for that file (main.js parseInWorker).
  constructor({ surfaces, anatomy, panel, runQueued, makeLayer, readInWorker }) {
    this.surfaces = surfaces;
    this.anatomy = anatomy;
    this.panel = panel;
    this.runQueued = runQueued;
    this.makeLayer = makeLayer;
    this.readInWorker = readInWorker;
    this.layer = null;
    this.data = null; // packMacroElements' result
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
      // Fetched, parsed and checked in the file worker, with the messages the page gave.
      this.data = await this.readInWorker('macroElements', url);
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
      sides: this.data.sides.count,
      sidesVisible: this.sidesVisible,
      picked: this.picked,
      segments: sideSegments(this.data),
      ...(this.layer?.counts() ?? { drawn: {}, shown: {}, highlighted: {} }),
    };
  }
}
