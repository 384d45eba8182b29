// The finite-element model mode of the viewer (issue 17, "the chest of drawers"): loads model.json +
// model.geometry.bin into the WASM core of a worker (model_worker.js), draws the elements' boundary
// (fe_model_view.js), lists the hierarchy hemisphere -> lobe -> gyrus -> ME -> FE in a panel
// (fe_model_ui.js), and answers the test API of main.js: load, hierarchy, select, neighbours,
// openDrawer, locate, sliceModel, stats.  The selection is mirrored in the URL hash
// (#gyrus=NAME&me=K&fe=J) so that a reload or a shared link restores it.
//
// Paths (select): {fe: id} an element by id; {me: id} a macro element by id, {me: id, fe: j} its j-th
// element; {gyrus: name | id}, {gyrus, me: k} its k-th ME, {gyrus, me: k, fe: j} that ME's j-th
// element; {lobe: name | id}.  Positions k, j count from 1 in the order of model.json (the MEs of a
// gyrus by id; the elements of an ME by id, u fastest, then v, then w).
import { gyrusColor } from './fe_model_view.js';
import { WorkerClient } from './worker_client.js';

const kHashKeys = ['lobe', 'gyrus', 'me', 'fe'];

export class FeModelController {
  constructor({ layer, panel, ui, runQueued, workerDied = () => {} }) {
    this.workerDied = workerDied; // (message): the page shows what failed
    this.layer = layer; // FeModelLayer or null (no WebGL)
    this.panel = panel;
    this.ui = ui;
    this.runQueued = runQueued;
    this.worker = null;
    this.model = null; // {url, summary, parents, volume, scaledJacobian}
    this.selection = null;
    this.drawer = null;
    this.section = null;
    this.timings = {};
  }

  #call(op, args = {}, transfer = []) {
    // A worker whose core died is replaced (worker_client.js) and loads the model shown again, so
    // that the next request answers as before.
    this.worker ??= new WorkerClient(new URL('./model_worker.js', import.meta.url), {
      name: 'the model worker',
      onDied: (message) => this.workerDied(message),
      onRestart: (worker) => {
        if (this.model) worker.request({ op: 'load', url: this.model.url }).catch(() => {});
      },
    });
    return this.worker.request(
      { op, ...args },
      { transfer, onProgress: (p) => this.ui.setStatus(`Model: ${p.stage}…`) },
    );
  }

  // A request to the model worker for the viewer's add-ons (drawer_curvature.js): {op, ...args} as
  // model_worker.js lists them.
  request(op, args = {}) {
    this.#need(op);
    return this.#call(op, args);
  }

  #need(what) {
    if (!this.model) throw new Error(`${what}: no finite-element model loaded (loadModel('…/model.json'))`);
    return this.model;
  }

  // Loads url (model.json) and resolves to its counts {lobes, gyri, macroElements, elements, nodes, ms}.
  // On failure the model shown before stays and the page shows the message.
  load(url) {
    return this.runQueued(async () => {
      const t0 = performance.now();
      const absolute = new URL(url, location.href).href;
      let r;
      try {
        r = await this.#call('load', { url: absolute });
        this.timings.loadParts = { ...r.ms, workerCallMs: performance.now() - t0 };
      } catch (e) {
        this.ui.setStatus('The finite-element model could not be loaded.');
        if (this.model) await this.#call('load', { url: this.model.url }).catch(() => {});
        throw e;
      }
      this.model = {
        url: absolute,
        summary: r.summary,
        parents: r.parents,
        volume: r.volume,
        scaledJacobian: r.scaledJacobian,
        detail: r.surface.detail,
        faces: r.surface.indices.length / 3,
      };
      const t1 = performance.now();
      this.#index();
      this.selection = this.drawer = this.section = null;
      this.layer?.setModel(r.surface, (e) => this.model.parents.gyrus[e - 1]);
      this.timings.loadParts.draw = { ...this.layer?.timings };
      const t2 = performance.now();
      this.panel.setHierarchy(this.hierarchy());
      this.timings.loadParts.panelMs = performance.now() - t2;
      this.timings.loadParts.pageMs = performance.now() - t1;
      if (r.summary.bbox) this.panel.setBounds(r.summary.bbox.min[1], r.summary.bbox.max[1], r.summary.bbox);
      this.timings.loadMs = performance.now() - t0;
      this.timings.indexMs = r.indexMs;
      const c = r.summary.counts;
      this.ui.setStatus(
        `Model: ${c.elements.toLocaleString('en-US')} elements in ${c.macroElements} macro elements, ${c.gyri} gyri, ${c.lobes} lobes (${Math.round(this.timings.loadMs)} ms).`,
      );
      return {
        lobes: c.lobes,
        gyri: c.gyri,
        macroElements: c.macroElements,
        elements: c.elements,
        nodes: c.nodes,
        ms: this.timings.loadMs,
      };
    });
  }

  #index() {
    const s = this.model.summary;
    this.lobeById = new Map(s.lobes.map((l) => [l.id, l]));
    this.gyrusById = new Map(s.gyri.map((g) => [g.id, g]));
    this.meById = new Map(s.macroElements.map((m) => [m.id, m]));
  }

  // {hemisphere, counts, lobes: [{id, name, elements, gyri: [{id, name, elements, macroElements: [{id, name,
  // elements, firstElement, grid: [nu, nv, nw]}]}]}]}: the tree the panel shows, with element counts.
  hierarchy() {
    const s = this.#need('hierarchy').summary;
    const meNode = (id) => {
      const m = this.meById.get(id);
      const [nu, nv, nw] = m.elements;
      return { id, name: m.name, elements: nu * nv * nw, firstElement: m.firstElement, grid: [nu, nv, nw] };
    };
    const gyrusNode = (id) => {
      const g = this.gyrusById.get(id);
      const macroElements = g.macroElements.map(meNode);
      return { id, name: g.name, elements: macroElements.reduce((n, m) => n + m.elements, 0), macroElements };
    };
    return {
      hemisphere: s.hemisphere,
      counts: { ...s.counts },
      lobes: s.lobes.map((l) => {
        const gyri = l.gyri.map(gyrusNode);
        return { id: l.id, name: l.name, elements: gyri.reduce((n, g) => n + g.elements, 0), gyri };
      }),
    };
  }

  #byNameOrId(map, key, what) {
    if (typeof key === 'number') {
      const x = map.get(key);
      if (!x) throw new Error(`select: no ${what} with id ${key}`);
      return x;
    }
    const want = String(key).toLowerCase();
    for (const x of map.values()) if (x.name.toLowerCase() === want) return x;
    throw new Error(`select: no ${what} named "${key}"`);
  }

  #position(list, k, what, parent) {
    if (!Number.isInteger(k) || k < 1 || k > list.length)
      throw new Error(`select: ${what} ${k} of ${parent}: expected 1..${list.length}`);
    return list[k - 1];
  }

  // The selection a path names: {level, lobe, gyrus, me, fe} (see the file comment).
  #resolve(path) {
    if (!path || typeof path !== 'object')
      throw new Error('select: expected a path such as {fe: 12} or {gyrus: "…", me: 3}');
    for (const k of Object.keys(path))
      if (!kHashKeys.includes(k))
        throw new Error(`select: unknown key "${k}" (known: ${kHashKeys.join(', ')})`);
    const s = this.model.summary;
    const num = (x) => (typeof x === 'string' && /^\d+$/.test(x) ? Number(x) : x);
    const [lobeKey, gyrusKey, meKey, feKey] = kHashKeys.map((k) => num(path[k]));
    let me = null;
    let gyrus = null;
    let fe = null;
    if (gyrusKey !== undefined) {
      gyrus = this.#byNameOrId(this.gyrusById, gyrusKey, 'gyrus');
      if (meKey !== undefined)
        me = this.meById.get(this.#position(gyrus.macroElements, meKey, 'macro element', gyrus.name));
    } else if (meKey !== undefined) {
      me = this.#byNameOrId(this.meById, meKey, 'macro element');
    }
    if (feKey !== undefined) {
      if (me) {
        const [nu, nv, nw] = me.elements;
        fe =
          me.firstElement +
          this.#position(
            Array.from({ length: nu * nv * nw }, (_, i) => i),
            feKey,
            'element',
            me.name,
          );
      } else if (gyrus) {
        throw new Error('select: an element of a gyrus needs its macro element (me)');
      } else {
        if (!Number.isInteger(feKey) || feKey < 1 || feKey > s.counts.elements)
          throw new Error(`select: ${feKey} is not an element id (1..${s.counts.elements})`);
        fe = feKey;
        me = this.meById.get(this.model.parents.macroElement[fe - 1]);
      }
    }
    if (me) gyrus = this.gyrusById.get(me.gyrus);
    let lobe = null;
    if (gyrus) lobe = this.lobeById.get(gyrus.lobe);
    else if (lobeKey !== undefined) lobe = this.#byNameOrId(this.lobeById, lobeKey, 'lobe');
    if (!lobe) throw new Error('select: the path names nothing (keys: lobe, gyrus, me, fe)');
    return { lobe, gyrus, me, fe };
  }

  #elementsOf({ lobe, gyrus, me, fe }) {
    if (fe) return [fe];
    const mes = me
      ? [me]
      : (gyrus ? [gyrus] : lobe.gyri.map((g) => this.gyrusById.get(g))).flatMap((g) =>
          g.macroElements.map((m) => this.meById.get(m)),
        );
    const ids = [];
    for (const m of mes) {
      const n = m.elements[0] * m.elements[1] * m.elements[2];
      for (let i = 0; i < n; ++i) ids.push(m.firstElement + i);
    }
    return ids;
  }

  #describe(sel) {
    const { lobe, gyrus, me, fe } = sel;
    const meIndex = me ? this.gyrusById.get(me.gyrus).macroElements.indexOf(me.id) + 1 : null;
    const out = {
      level: fe ? 'fe' : me ? 'me' : gyrus ? 'gyrus' : 'lobe',
      hemisphere: this.model.summary.hemisphere,
      lobe: { id: lobe.id, name: lobe.name },
      gyrus: gyrus ? { id: gyrus.id, name: gyrus.name } : null,
      me: me ? { id: me.id, name: me.name, index: meIndex } : null,
      fe: fe ? { id: fe, index: fe - me.firstElement + 1 } : null,
    };
    if (fe) {
      out.fe.volume_mm3 = this.model.volume?.[fe - 1] ?? null;
      out.fe.scaledJacobian = this.model.scaledJacobian?.[fe - 1] ?? null;
    }
    const hash = new URLSearchParams();
    if (gyrus) hash.set('gyrus', gyrus.name);
    else hash.set('lobe', lobe.name);
    if (me) hash.set('me', String(meIndex));
    if (fe) hash.set('fe', String(out.fe.index));
    out.hash = `#${hash.toString()}`;
    return out;
  }

  // Selects and highlights the part `path` names (see the file comment); resolves to its description
  // {level, lobe, gyrus, me, fe, hash} and writes the hash into the URL.
  select(path, { frame = true, writeHash = true } = {}) {
    return this.runQueued(async () => {
      this.#need('select');
      const sel = this.#resolve(path);
      const ids = this.#elementsOf(sel);
      const { surface } = await this.#call('faces', { elements: Int32Array.from(ids) });
      this.selection = { ...this.#describe(sel), elements: ids.length };
      this.layer?.setHighlight(surface);
      if (frame) this.layer?.frameOn(surface.positions, surface.bounds);
      this.panel.setSelection(this.selection);
      if (writeHash)
        history.replaceState(null, '', `${location.pathname}${location.search}${this.selection.hash}`);
      return structuredClone(this.selection);
    });
  }

  // A selection from the URL hash (#gyrus=…&me=…&fe=…), if it has one.
  selectFromHash() {
    const params = new URLSearchParams(location.hash.slice(1));
    const path = {};
    for (const k of kHashKeys) if (params.has(k)) path[k] = params.get(k);
    if (!Object.keys(path).length || !this.model) return Promise.resolve(null);
    return this.select(path, { writeHash: false });
  }

  // Face neighbours of element fe: {neighbours: [6], faces: [6], byDirection: {'-u', '+u', ...}}.
  neighbours(fe) {
    return this.runQueued(async () => {
      this.#need('neighbours');
      return this.#call('neighbours', { fe });
    });
  }

  // Step the selected element to its face neighbour in a direction ('-u' ... '+w'); null at a boundary.
  async step(direction) {
    const fe = this.selection?.fe?.id;
    if (!fe) return null;
    const nb = await this.neighbours(fe);
    const next = nb.byDirection[direction];
    return next ? this.select({ fe: next }) : null;
  }

  // Opens the drawer of element fe with `rings` rings of face neighbours: {elements: [ids], ms}.
  openDrawer(fe, { rings = 0 } = {}) {
    return this.runQueued(async () => {
      this.#need('openDrawer');
      const t0 = performance.now();
      const r = await this.#call('drawer', { fe, rings });
      this.layer?.setDrawer(r.surface);
      const ms = performance.now() - t0;
      this.drawer = { fe, rings, elements: Array.from(r.elements), ms };
      this.timings.lastDrawerMs = ms;
      this.panel.setDrawer(this.drawer);
      return { elements: Array.from(r.elements), ms };
    });
  }

  closeDrawer() {
    this.drawer = null;
    this.layer?.setDrawer(null);
    this.panel.setDrawer(null);
  }

  // The element holding a point [x, y, z] (or each of an array of points): {fe, me, gyrus, lobe, uvw, ms}
  // with ids (and names), fe 0 and uvw null outside the model; the numbers of `brainforest locate`.
  locate(point) {
    return this.runQueued(async () => {
      const m = this.#need('locate');
      const many = Array.isArray(point) && Array.isArray(point[0]);
      const list = many ? point : [point];
      const flat = new Float64Array(3 * list.length);
      list.forEach((p, i) => {
        if (!Array.isArray(p) || p.length !== 3) throw new Error(`locate: point ${i} must be [x, y, z]`);
        flat.set(p, 3 * i);
      });
      const t0 = performance.now();
      const r = await this.#call('locate', { points: flat }, [flat.buffer]);
      const ms = performance.now() - t0;
      this.timings.lastLocateMs = ms;
      const out = list.map((_, i) => {
        const fe = r.element[i];
        if (!fe) return { fe: 0, me: 0, gyrus: 0, lobe: 0, uvw: null };
        const me = m.parents.macroElement[fe - 1],
          gyrus = m.parents.gyrus[fe - 1],
          lobe = m.parents.lobe[fe - 1];
        return {
          fe,
          me,
          gyrus,
          lobe,
          uvw: [r.local[3 * i], r.local[3 * i + 1], r.local[3 * i + 2]],
          names: {
            me: this.meById.get(me)?.name,
            gyrus: this.gyrusById.get(gyrus)?.name,
            lobe: this.lobeById.get(lobe)?.name,
          },
        };
      });
      return many ? { points: out, ms } : { ...out[0], ms };
    });
  }

  // Cuts the model by the plane normal . x = offset: {polygons: [{element, points: [x, y, z, ...]}],
  // area_mm2, elements: [ids], normal, offset, ms}; the section is drawn coloured by gyrus.  resolution: the
  // sub-grid of each element, 1..32 as `brainforest section --resolution R`, or 'auto' (the default): each
  // element's sized from its bending for a relative area error of tolerance (default 1e-3), as `brainforest
  // section --resolution auto --tolerance T`.
  sliceModel({ normal = [0, 1, 0], offset = 0, resolution = 'auto', tolerance } = {}) {
    return this.runQueued(async () => {
      const r = await this.#cut({ normal, offset, resolution, tolerance });
      const { points, starts, element } = r.polygons;
      // The polygon lists are made at the first read of .polygons, not in the task that draws the cut: for a
      // 10^5-element model's ~3,600 polygons they were ~40 ms of it (tools/bench/drawers.mjs, a CPU profile),
      // and a caller that wants the area or the element ids only never pays for them.
      let polygons = null;
      const out = {
        area_mm2: r.area_mm2,
        elements: Array.from(r.elements),
        normal: r.normal,
        offset: r.offset,
        ms: r.ms,
      };
      return Object.defineProperty(out, 'polygons', {
        enumerable: true,
        get: () =>
          (polygons ??= Array.from(element, (e, i) => ({
            element: e,
            points: Array.from(points.subarray(3 * starts[i], 3 * starts[i + 1])),
          }))),
      });
    });
  }

  // The slider's section: drawn and summarized only (no polygon lists built for a caller), on a coarser
  // sub-grid (2: the area within ~1e-4 of the default's on the tests' sector, a third of the time).
  showSection(plane) {
    return this.runQueued(() => this.#cut({ resolution: 2, ...plane }));
  }

  async #cut({ normal, offset, resolution, tolerance }) {
    const m = this.#need('sliceModel');
    const t0 = performance.now();
    const r = await this.#call('section', { normal, offset, resolution, tolerance });
    const t1 = performance.now();
    this.layer?.setSection(r, (e) => gyrusColor(m.parents.gyrus[e - 1]));
    const ms = performance.now() - t0;
    this.timings.sliceParts = {
      workerMs: r.workerMs,
      callMs: t1 - t0,
      drawMs: ms - (t1 - t0),
      draw: { ...this.layer?.timings },
    };
    this.timings.lastSliceMs = ms;
    this.section = {
      normal: r.normal,
      offset: r.offset,
      resolution,
      area_mm2: r.area_mm2,
      elements: r.elements.length,
      polygons: r.polygons.element.length,
      ms,
    };
    // The cut itself too: the 2-D section view (section_2d.js) draws its polygons.
    this.panel.setSection(this.section, r);
    return { ...r, ms };
  }

  // Clicked element: selects it.
  async pickAt(clientX, clientY) {
    const hit = this.layer?.pick(clientX, clientY);
    if (!hit || !hit.element) return null;
    return this.select({ fe: hit.element }, { frame: false });
  }

  stats() {
    if (!this.model) return null;
    return {
      url: this.model.url,
      counts: { ...this.model.summary.counts },
      detail: this.model.detail,
      boundaryTriangles: this.model.faces,
      selection: this.selection ? structuredClone(this.selection) : null,
      drawer: this.drawer ? { ...this.drawer, elements: this.drawer.elements.length } : null,
      section: this.section ? { ...this.section } : null,
      timings: { ...this.timings },
    };
  }
}
