// The gyral anatomy behind window.brainforest (main.js): loadAnatomy(url), anatomy(),
// setGyrusVisible(id, visible), findGyrus(id | name), and the gyrus / lobe of a vertex for the
// hover readout.  anatomy.json (docs/formats.md "Gyral anatomy", written by `brainforest anatomy`
// and by `build` as out/anatomy/anatomy.json) gives names, lobes, areas and lines; the surfaces'
// own _GYRUS_ID attribute (surface_loading.js) says which vertex is in which gyrus.  The file is
// read, parsed and checked in the file worker (anatomy_file.js, issue 19); the page gets the names
// and areas, and the lines as flat polyline sets.
import { AnatomyLayer } from './anatomy_view.js';

export const kDefaultAnatomySource = '/out/anatomy/anatomy.json';

// anatomy.json next to the glbs `urls` (a directory's anatomy/anatomy.json), if the server has it.
export async function findAnatomyNextTo(urls) {
  const dirs = [...new Set(urls.filter((u) => typeof u === 'string').map((u) => u.replace(/[^/]*$/, '')))];
  for (const dir of dirs) {
    const url = `${dir}anatomy/anatomy.json`;
    try {
      const r = await fetch(url, { method: 'HEAD', cache: 'no-cache' });
      if (r.ok) return url;
    } catch {
      // unreachable: no anatomy
    }
  }
  return null;
}

export class AnatomyController {
  // readInWorker(kind, url) -> the file worker's result for that file (main.js parseInWorker).
  constructor({ surfaces, panel, runQueued, readInWorker }) {
    this.surfaces = surfaces; // SurfaceController
    this.layer = null; // AnatomyLayer, made by the first anatomy.json (none without a 3D view)
    this.panel = panel; // AnatomyPanel or null
    this.runQueued = runQueued;
    this.readInWorker = readInWorker;
    this.data = null; // packAnatomy's result (anatomy_file.js)
    this.source = null;
    this.gyrusById = new Map();
    this.lobeById = new Map();
    this.hidden = new Set();
    this.linesVisible = true;
    surfaces.describeGyrus = (model, vertex) => this.describe(model, vertex);
    // New surfaces: draw the lines on them again and keep the hidden gyri hidden.
    surfaces.onSurfacesShown = () => {
      if (this.data) this.show();
    };
  }

  loadAnatomy(url) {
    return this.runQueued(async () => {
      if (typeof url !== 'string') throw new Error('loadAnatomy: expected the URL of anatomy.json');
      // Fetched, parsed and checked in the file worker, with the messages the page gave.
      this.data = await this.readInWorker('anatomy', url);
      this.source = url;
      this.gyrusById = new Map(this.data.gyri.map((g) => [g.id, g]));
      this.lobeById = new Map(this.data.lobes.map((l) => [l.id, l]));
      this.hidden.clear();
      this.show();
      return this.anatomy();
    });
  }

  // The lines of the loaded anatomy.json on the surfaces shown, the hidden gyri hidden, and the
  // list; one frame, none while no surface is shown (main.js loads anatomy.json before the
  // surfaces, whose one frame then has the lines too).
  show() {
    const surfaceLayer = this.surfaces.layer;
    if (surfaceLayer) {
      if (!this.layer) {
        this.layer = new AnatomyLayer(surfaceLayer);
        this.layer.linesVisible = this.linesVisible;
      }
      surfaceLayer.scene.batch(() => {
        this.layer.setAnatomy(this.data, this.hidden);
        // Crest glyphs sit on the crowns, right on the lines of symmetry: off while the lines are
        // drawn (the checkbox turns them back on).
        if (surfaceLayer.entries.length && surfaceLayer.glyphsVisible) {
          surfaceLayer.setGlyphsVisible(false);
          if (this.surfaces.panel?.glyphToggle) this.surfaces.panel.glyphToggle.checked = false;
        }
      });
    }
    this.panel?.setAnatomy(this.anatomy(), this.hidden);
  }

  // {gyri: [{id, name, lobe, lobeId, area_mm2: {pial, white}, neighbours}], lobes: [{id, name,
  // gyri}], source} or null before an anatomy.json was loaded.
  anatomy() {
    if (!this.data) return null;
    return {
      source: this.source,
      hemisphere: this.data.hemisphere,
      gyri: this.data.gyri.map((g) => ({
        id: g.id,
        name: g.name,
        lobe: this.lobeById.get(g.lobe)?.name ?? null,
        lobeId: g.lobe,
        area_mm2: { pial: g.area_mm2.pial, white: g.area_mm2.white },
        neighbours: [...(g.neighbours ?? [])],
        visible: !this.hidden.has(g.id),
      })),
      lobes: this.data.lobes.map((l) => ({ id: l.id, name: l.name, gyri: [...l.gyri] })),
    };
  }

  gyrusOf(idOrName) {
    const g =
      typeof idOrName === 'string'
        ? this.data?.gyri.find((x) => x.name === idOrName)
        : this.gyrusById.get(idOrName);
    if (!g)
      throw new Error(`no gyrus ${JSON.stringify(idOrName)}${this.data ? '' : ' (no anatomy.json loaded)'}`);
    return g;
  }

  setGyrusVisible(idOrName, visible) {
    const g = this.gyrusOf(idOrName);
    if (visible) this.hidden.delete(g.id);
    else this.hidden.add(g.id);
    this.layer?.setHidden(this.hidden);
    this.panel?.setVisible(g.id, Boolean(visible));
    return this.stats();
  }

  // Frame the gyrus in the 3D view: {id, name, lobe, surface, vertices, center}.
  findGyrus(idOrName) {
    const g = this.gyrusOf(idOrName);
    const framed = this.layer?.frame(g.id) ?? null;
    this.panel?.setFound(g.id);
    return { id: g.id, name: g.name, lobe: this.lobeById.get(g.lobe)?.name ?? null, ...(framed ?? {}) };
  }

  // The gyrus of a vertex for the hover readout: {id, name, lobe} (id 0: non-neocortex).
  describe(model, vertex) {
    const id = model.gyrusIds?.[vertex];
    if (id === undefined) return null;
    if (id === 0) return { id: 0, name: 'non-neocortex', lobe: '–' };
    const g = this.gyrusById.get(id);
    return g
      ? { id, name: g.name, lobe: this.lobeById.get(g.lobe)?.name ?? '?' }
      : { id, name: `gyrus ${id}`, lobe: '?' };
  }

  setLinesVisible(visible) {
    this.linesVisible = Boolean(visible);
    this.layer?.setLinesVisible(visible);
  }

  stats() {
    if (!this.data) return null;
    return {
      source: this.source,
      gyri: this.data.gyri.length,
      hidden: [...this.hidden].sort((a, b) => a - b),
      linesVisible: this.linesVisible,
      ...(this.layer?.counts() ?? {}),
    };
  }
}
