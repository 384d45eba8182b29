// The surface viewer's actions behind window.brainforest (main.js): loadModel, setColorMap,
// recompute, slice, pick, and the hover readout.  Curvature and cuts run in the WASM core inside a
// module worker (surface_worker.js), so the page keeps drawing and answering while a big surface
// is processed; the results come back as the same typed arrays features_api.mjs documents.  A
// worker whose core dies is replaced (worker_client.js) and given the surfaces shown again.
import { kColorMaps, kRegionTypes } from './color_maps.js';
import { glbWorkerStats, loadSurfaceGlb } from './surface_loading.js';
import { formatValue } from './surface_ui.js';
import { WorkerClient } from './worker_client.js';

export const kSliceStepMm = 2; // the thesis's coronal section spacing for the Mesh Viewer

const kAxes = {
  x: [1, 0, 0],
  y: [0, 1, 0],
  z: [0, 0, 1],
  sagittal: [1, 0, 0],
  coronal: [0, 1, 0],
  axial: [0, 0, 1],
};

// Length of a polyline of points[3a .. 3b), closed back to its start if `closed`.
function polylineLength(points, a, b, closed) {
  let length = 0;
  const d = (i, j) =>
    Math.hypot(
      points[3 * j] - points[3 * i],
      points[3 * j + 1] - points[3 * i + 1],
      points[3 * j + 2] - points[3 * i + 2],
    );
  for (let i = a; i + 1 < b; ++i) length += d(i, i + 1);
  if (closed && b - a > 2) length += d(b - 1, a);
  return length;
}

// Area of every region: one third of each incident triangle per vertex, as the core defines it
// (shared/features/topological_regions.h), for regions of a recompute (the file's come in extras).
function regionAreas(model, regionId) {
  const area = new Map();
  const p = model.positions;
  const t = model.indices;
  for (let i = 0; i < t.length; i += 3) {
    const [a, b, c] = [3 * t[i], 3 * t[i + 1], 3 * t[i + 2]];
    const [ux, uy, uz] = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
    const [vx, vy, vz] = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    const third = Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx) / 6;
    for (const v of [t[i], t[i + 1], t[i + 2]]) {
      const r = regionId[v];
      area.set(r, (area.get(r) ?? 0) + third);
    }
  }
  return area;
}

// recompute's {order, fit}, checked on the page so that a wrong value is refused at once, with the
// words of the core's own check (wasm/features_api.mjs).
function checkFitOptions(given) {
  if (given === undefined || given === null) given = {};
  if (typeof given !== 'object' || Array.isArray(given))
    throw new Error(
      `recompute: the second argument must be an object {order, fit}, got ${JSON.stringify(given)}`,
    );
  for (const key of Object.keys(given))
    if (key !== 'order' && key !== 'fit')
      throw new Error(`recompute: unknown option "${key}" (known: order, fit)`);
  const order = given.order ?? 2;
  const fit = given.fit ?? (given.order === undefined ? 'auto' : 'interpolate'); // the CLI's defaults
  if (![2, 3, 4].includes(order))
    throw new Error(`recompute: order must be 2, 3 or 4, got ${JSON.stringify(given.order)}`);
  if (!['interpolate', 'approximate', 'auto'].includes(fit))
    throw new Error(
      `recompute: fit must be 'interpolate', 'approximate' or 'auto', got ${JSON.stringify(given.fit)}`,
    );
  if (fit !== 'interpolate' && order !== 2)
    throw new Error(
      `recompute: fit '${fit}' fits order 2 (auto: 2 or 4 itself); leave order out (got order ${order})`,
    );
  return { order, fit };
}

// "rings 2", "rings 2, order 4", "rings 3, approximate": the defaults (order 2, interpolate) unsaid.
function describeFit(rings, order, fit) {
  return [
    `rings ${rings}`,
    ...(order !== 2 ? [`order ${order}`] : []),
    ...(fit !== 'interpolate' ? [fit] : []),
  ].join(', ');
}

// What fit 'auto' chose on each surface, with its noise estimate: "order 4 interpolating, noise
// 0.00031 mm (pial); order 2 approximating, noise 0.0060 mm (white)".
function autoChoice(surfaces) {
  return surfaces
    .map((s) => {
      const kind = s.fit === 'approximate' ? 'order 2 approximating' : `order ${s.fitOrder} interpolating`;
      return `${kind}, noise ${s.noiseSigma.toPrecision(2)} mm (${s.name})`;
    })
    .join('; ');
}

export class SurfaceController {
  constructor({ layer, panel, ui, runQueued, timings, sectionView, workerDied = () => {} }) {
    this.workerDied = workerDied; // (message): the page shows what failed
    this.layer = layer; // SurfaceLayer or null (no WebGL)
    this.sectionView = sectionView; // the 2D view shows the cut too
    this.panel = panel;
    this.ui = ui;
    this.runQueued = runQueued;
    this.timings = timings;
    this.models = [];
    this.map = 'shape_index';
    this.rangeMode = 'full';
    this.worker = null;
    this.lastCut = null;
    this.lastPick = null;
    this.areas = new Map(); // surface name -> Map(regionId -> mm^2) of a recompute
    this.hoverPending = false;
    this.glbParsing = { count: 0, last: [] }; // stats().glbParsing: what the glb workers parsed
  }

  ensureWorker() {
    this.worker ??= new WorkerClient(new URL('./surface_worker.js', import.meta.url), {
      name: 'the curvature worker',
      onDied: (message) => this.workerDied(message),
      onRestart: (worker) => this.models.forEach((m) => this.sendMesh(worker, m)),
    });
    return this.worker;
  }

  // The worker gets its own copy of a surface's arrays, transferred: the one the glb worker made
  // (SurfaceModel.takeWorkerCopy; copying ~40 MB of a hemisphere here would hold the page's thread),
  // else a copy made now.  Failures here (a worker that cannot start) reach the user through the
  // next recompute or slice, which fail with its message.
  sendMesh(worker, m) {
    const { positions, indices } = m.takeWorkerCopy() ?? {
      positions: m.positions.slice(),
      indices: m.indices.slice(),
    };
    worker
      .request(
        { op: 'setMesh', key: m.name, positions, indices },
        { transfer: [positions.buffer, indices.buffer] },
      )
      .catch(() => {});
  }

  summary() {
    return this.models.map((m) => ({ name: m.name, vertices: m.vertexCount, triangles: m.triangleCount }));
  }

  // One or more glbs (URLs, ArrayBuffers or Files) replace the surfaces shown; all or nothing.
  loadModel(sources, { append = false } = {}) {
    const list = Array.isArray(sources) ? sources : [sources];
    return this.runQueued(async () => {
      if (!this.layer) throw new Error('loadModel: the 3D view is unavailable (no WebGL)');
      const t0 = performance.now();
      // All files at once: each is read and decoded in a glb worker (pial and white in parallel).
      this.ui.setStatus(
        `Loading ${list.map((x) => (typeof x === 'string' ? x : (x.name ?? 'surface'))).join(', ')}…`,
      );
      const parses = [];
      const loaded = (
        await Promise.all(list.map((source) => loadSurfaceGlb(source, undefined, parses)))
      ).flat();
      this.glbParsing = { count: this.glbParsing.count + parses.length, last: parses };
      // A task of its own for building the meshes: the arrays arrive in the worker's message task,
      // and the page may answer (draw, hover) between the two.
      await new Promise((resolve) => setTimeout(resolve, 0));
      const models = append ? [...this.models, ...loaded] : loaded;
      const names = new Set();
      for (const m of models) {
        // Names key the worker's meshes and the picks: keep them unique.
        let name = m.name;
        for (let k = 2; names.has(name); ++k) name = `${m.name} (${k})`;
        m.name = name;
        names.add(name);
      }
      this.timings.lastModelLoadMs = performance.now() - t0;
      this.models = models;
      this.areas.clear();
      this.lastCut = null;
      this.sectionView?.setCut(null, null);
      this.lastPick = null;
      const worker = this.ensureWorker();
      // The worker keeps only the meshes shown (a replaced hemisphere is tens of MB).
      worker
        .request({ op: 'forget', keep: models.filter((m) => !loaded.includes(m)).map((m) => m.name) })
        .catch(() => {});
      for (const m of loaded) this.sendMesh(worker, m);
      // One frame for the new surfaces: the camera fit, the colours and the anatomy's lines each
      // ask for one, and on a software GPU a frame of two Colin27 surfaces costs seconds.
      this.layer.scene.batch(() => {
        this.layer.setSurfaces(models);
        this.panel.setSurfaces(models);
        this.panel.setGlyphSource(null);
        this.panel.glyphToggle.checked = this.layer.glyphsVisible;
        // Gyri when every surface has them (and by default then), else not the gyri map.
        const gyri = models.every((m) => m.gyrusIds);
        if (gyri && !this.chosenMap) this.map = 'gyri';
        else if (!gyri && this.map === 'gyri') this.map = 'shape_index';
        this.applyColorMap(this.map);
        this.initSliceRange();
        this.panel.setPick('Click the surface to pick a region.');
        this.onSurfacesShown?.(models);
      });
      this.timings.lastModelShowMs = performance.now() - t0;
      const v = models.reduce((n, m) => n + m.vertexCount, 0);
      this.ui.setStatus(
        `${models.length} surface(s), ${v.toLocaleString('en-US')} vertices, loaded in ${(this.timings.lastModelShowMs / 1000).toFixed(2)} s.`,
      );
      return { surfaces: this.summary() };
    });
  }

  initSliceRange() {
    const b = this.layer.box;
    const lo = kSliceStepMm * Math.floor(b.min.y / kSliceStepMm);
    const hi = kSliceStepMm * Math.ceil(b.max.y / kSliceStepMm);
    const mid = kSliceStepMm * Math.round((b.min.y + b.max.y) / 2 / kSliceStepMm);
    this.panel.setSliceRange(lo, hi, mid);
    this.panel.setSliceReadout(mid, null);
  }

  applyColorMap(map, rangeMode = this.rangeMode ?? 'full') {
    const range = this.layer.setColorMap(map, rangeMode);
    this.map = map;
    this.rangeMode = rangeMode;
    let counts = null;
    if (kColorMaps[map].kind === 'categorical') {
      counts = [0, 0, 0, 0];
      for (const m of this.models) for (const t of m.value('region')) ++counts[t & 3];
    }
    const legend = {
      map,
      label: kColorMaps[map].label,
      units: kColorMaps[map].units,
      range: [...range],
      rangeMode: Array.isArray(rangeMode) ? [...rangeMode] : rangeMode,
      counts,
    };
    this.panel.setLegend(legend);
    return legend;
  }

  // setColorMap(map, {range: 'full' | 'robust' | [lo, hi]}); the range stays for later maps until
  // given again.  Synchronous: colouring 240K vertices takes milliseconds.  Unknown names, bad
  // ranges and a viewer without surfaces are errors shown in the page.
  setColorMap(map, { range } = {}) {
    try {
      if (!Object.hasOwn(kColorMaps, map))
        throw new Error(
          `setColorMap: unknown colour map "${map}" (known: ${Object.keys(kColorMaps).join(', ')})`,
        );
      if (!this.models.length) throw new Error('setColorMap: no surface loaded (loadModel first)');
      const ok =
        range === undefined ||
        range === 'full' ||
        range === 'robust' ||
        (Array.isArray(range) && range.length === 2 && range.every(Number.isFinite) && range[0] < range[1]);
      if (!ok)
        throw new Error(
          `setColorMap: range must be 'full', 'robust' or [lo, hi] with lo < hi, got ${JSON.stringify(range)}`,
        );
      const legend = this.applyColorMap(map, range ?? this.rangeMode ?? 'full');
      this.chosenMap = map;
      this.ui.clearError();
      return legend;
    } catch (e) {
      this.ui.showError(e.message);
      throw e;
    }
  }

  // Curvature of every surface again, in the worker, with `rings` (1..4) and the fit {order: 2 | 3
  // | 4 (default 2), fit: 'interpolate' (the default with an order) | 'approximate' | 'auto' (the
  // default without one)} (the core's
  // computeCurvature options, as `brainforest curvature --rings K --order N --fit F`; approximate
  // and auto fit order 2); recolours and redraws the crest/valley glyphs from the new extremal
  // points.  All or nothing: if a surface fails, every surface keeps what it showed.
  recompute(rings = 2, fitOptions = {}) {
    return this.runQueued(async () => {
      if (!this.models.length) throw new Error('recompute: no surface loaded (loadModel first)');
      if (!Number.isInteger(rings) || rings < 1 || rings > 4)
        throw new Error(`recompute: rings must be an integer in 1..4, got ${rings}`);
      const { order, fit } = checkFitOptions(fitOptions);
      const described = describeFit(rings, order, fit);
      const worker = this.ensureWorker();
      const t0 = performance.now();
      let stage = 'starting the worker';
      let current = '';
      this.panel.startProgress(() => `${current}: ${stage}…`);
      const surfaces = [];
      try {
        for (const m of this.models) {
          current = `${m.name} (${m.vertexCount.toLocaleString('en-US')} vertices, ${described})`;
          const r = await worker.request(
            { op: 'curvature', key: m.name, rings, order, fit },
            { onProgress: (p) => (stage = p.stage) },
          );
          surfaces.push({
            name: m.name,
            ms: r.ms,
            values: r.values,
            crestPoints: r.values.crest.length,
            valleyPoints: r.values.valley.length,
            fit: r.values.fit,
            fitOrder: r.values.fitOrder,
            noiseSigma: r.values.noiseSigma,
          });
        }
      } catch (e) {
        this.panel.stopProgress('failed');
        throw e;
      }
      const computedAt = performance.now();
      this.models.forEach((m, i) => {
        m.values = surfaces[i].values;
        m.rings = rings;
        m.fit = surfaces[i].fit; // what the core fitted (auto's choice), and its order
        m.fitOrder = surfaces[i].fitOrder;
        this.areas.set(m.name, regionAreas(m, m.values.regionId));
      });
      this.lastPick = null;
      this.layer.setHighlight(null, null);
      this.applyColorMap(this.map);
      this.layer.rebuildGlyphs();
      this.panel.setSurfaces(this.models);
      this.panel.setGlyphSource(described);
      const end = performance.now();
      const ms = end - t0;
      this.timings.lastRecomputeMs = ms;
      const chosen = fit === 'auto' ? `; auto chose ${autoChoice(surfaces)}` : '';
      this.panel.stopProgress(`done in ${(ms / 1000).toFixed(2)} s (${described}${chosen})`);
      // ms: the whole call; computeMs: inside WASM (sum over surfaces); recolorMs: recolouring and
      // drawing afterwards on the page's thread; startedAt/computedAt: performance.now() stamps.
      // crestPoints/valleyPoints: extremal points over every surface (the glyphs now drawn);
      // values.crest/valley and surfaces[i].values.crest/valley: their vertex indices.
      // order, fit: as asked; surfaces[i].fit / fitOrder / noiseSigma: what the core fitted there
      // (auto's choice per surface, and its noise estimate in mm).
      const computeMs = surfaces.reduce((a, x) => a + x.ms, 0);
      return {
        ms,
        computeMs,
        recolorMs: end - computedAt,
        startedAt: t0,
        computedAt,
        rings,
        order,
        fit,
        crestPoints: surfaces.reduce((n, x) => n + x.crestPoints, 0),
        valleyPoints: surfaces.reduce((n, x) => n + x.valleyPoints, 0),
        values: surfaces[0].values,
        surfaces,
      };
    });
  }

  // slice(axis, offset): the plane axis = offset ('x'|'y'|'z' or sagittal|coronal|axial);
  // slice({normal, offset}) the plane n.x = offset with n normalised, or slice({normal, point}).
  slice(axisOrPlane, offset) {
    return this.runQueued(async () => {
      if (!this.models.length) throw new Error('slice: no surface loaded (loadModel first)');
      let normal;
      let point;
      if (typeof axisOrPlane === 'string') {
        normal = kAxes[axisOrPlane.toLowerCase()];
        if (!normal)
          throw new Error(`slice: unknown axis "${axisOrPlane}" (x, y, z, sagittal, coronal, axial)`);
        if (!Number.isFinite(offset))
          throw new Error(`slice: offset must be a finite number of mm, got ${offset}`);
        point = normal.map((c) => c * offset);
      } else if (axisOrPlane && typeof axisOrPlane === 'object') {
        const n = axisOrPlane.normal;
        if (!Array.isArray(n) || n.length !== 3 || !n.every(Number.isFinite) || Math.hypot(...n) === 0)
          throw new Error('slice: normal must be 3 finite numbers, not all zero');
        const len = Math.hypot(...n);
        normal = n.map((c) => c / len);
        if (axisOrPlane.point !== undefined) {
          point = axisOrPlane.point;
          if (!Array.isArray(point) || point.length !== 3 || !point.every(Number.isFinite))
            throw new Error('slice: point must be 3 finite numbers');
        } else {
          const o = axisOrPlane.offset ?? 0;
          if (!Number.isFinite(o)) throw new Error(`slice: offset must be a finite number of mm, got ${o}`);
          point = normal.map((c) => c * o);
        }
      } else {
        throw new Error('slice: expected (axis, offset) or ({normal, offset | point})');
      }
      const worker = this.ensureWorker();
      const t0 = performance.now();
      const cuts = [];
      const polylines = [];
      let computeMs = 0;
      for (const m of this.models) {
        const r = await worker.request({ op: 'slice', key: m.name, point, normal });
        cuts.push(r);
        computeMs += r.ms;
        for (let l = 0; l + 1 < r.offsets.length; ++l) {
          const [a, b] = [r.offsets[l], r.offsets[l + 1]];
          const closed = r.closed[l] === 1;
          polylines.push({
            surface: m.name,
            closed,
            length: polylineLength(r.points, a, b, closed),
            points: Array.from({ length: b - a }, (_, i) => [
              ...r.points.subarray(3 * (a + i), 3 * (a + i) + 3),
            ]),
          });
        }
      }
      const ms = performance.now() - t0;
      this.timings.lastSliceMs = ms;
      this.layer.setCut(cuts);
      const box = this.layer.box;
      this.sectionView?.setCut(
        { plane: { point, normal }, polylines },
        { min: box.min.toArray(), max: box.max.toArray() },
      );
      // ms: the whole call; computeMs: sliceMesh inside WASM.
      const result = { plane: { point, normal }, polylines, ms, computeMs };
      this.lastCut = result;
      this.cutCount = (this.cutCount ?? 0) + 1;
      const coronal = normal[0] === 0 && normal[1] === 1 && normal[2] === 0;
      this.panel.setSliceReadout(coronal ? point[1] : null, result);
      return result;
    });
  }

  // What the vertex `vertex` of `model` is: region id and type, the region's area.
  describeVertex(model, vertex) {
    const regionId = model.value('regionId')[vertex];
    const regionType = model.value('region')[vertex];
    let areaMm2 = null;
    const recomputed = this.areas.get(model.name);
    if (model.values && recomputed) areaMm2 = recomputed.get(regionId) ?? null;
    else {
      const r = (model.extras?.regions ?? []).find((x) => x.id === regionId);
      areaMm2 = r ? r.area_mm2 : null;
    }
    return { regionId, regionType, regionTypeName: kRegionTypes[regionType]?.name ?? 'unknown', areaMm2 };
  }

  // pick(x, y) at client coordinates: the vertex under the cursor and its region (highlighted),
  // or null (nothing under the cursor; the highlight is cleared).
  pick(x, y) {
    if (!Number.isFinite(x) || !Number.isFinite(y)) throw new Error('pick: x and y must be finite numbers');
    const hit = this.layer?.hitAt(x, y);
    if (!hit) {
      this.layer?.setHighlight(null, null);
      this.lastPick = null;
      this.panel.setPick('Nothing picked.');
      return null;
    }
    const model = hit.entry.model;
    const info = this.describeVertex(model, hit.vertex);
    const p = model.positions;
    const highlighted = this.layer.setHighlight(model.name, info.regionId);
    const result = {
      surface: model.name,
      vertex: hit.vertex,
      position: [p[3 * hit.vertex], p[3 * hit.vertex + 1], p[3 * hit.vertex + 2]],
      ...info,
      highlighted,
    };
    this.lastPick = result;
    this.panel.setPick(
      `${model.name} vertex ${hit.vertex}: region ${info.regionId}, ${info.regionTypeName}, ` +
        `${info.areaMm2 === null ? '?' : info.areaMm2.toFixed(1)} mm², ${highlighted.toLocaleString('en-US')} vertices`,
    );
    return result;
  }

  // The value of the current map under the cursor, at most once per frame; when a raycast is slow
  // (tens of ms on a big surface without a GPU), only once the pointer rests, so moving stays smooth.
  hover(x, y) {
    this.hoverAt = [x, y];
    clearTimeout(this.hoverTimer);
    if (this.slowHover) {
      this.hoverTimer = setTimeout(() => this.hoverNow(), 80);
      return;
    }
    if (this.hoverPending) return;
    this.hoverPending = true;
    requestAnimationFrame(() => {
      this.hoverPending = false;
      this.hoverNow();
    });
  }

  hoverNow() {
    const t0 = performance.now();
    const [hx, hy] = this.hoverAt;
    const hit = this.models.length ? this.layer?.hitAt(hx, hy) : null;
    this.slowHover = performance.now() - t0 > 30;
    if (!hit) return this.panel.setHover(null);
    const def = kColorMaps[this.map];
    const model = hit.entry.model;
    const value = model.value(def.key)[hit.vertex];
    const info = this.describeVertex(model, hit.vertex);
    // The gyrus and its lobe (anatomy.js), when the surface has gyrus ids and anatomy.json is loaded.
    const gyrus = this.describeGyrus?.(model, hit.vertex) ?? null;
    const shown =
      def.kind === 'categorical'
        ? info.regionTypeName
        : def.kind === 'gyri'
          ? (gyrus?.name ?? String(value))
          : `${formatValue(value)}${def.units ? ` ${def.units}` : ''}`;
    this.lastHover = { surface: model.name, vertex: hit.vertex, map: this.map, value, gyrus };
    const anatomy = gyrus ? `${gyrus.name}, ${gyrus.lobe} · ` : '';
    this.panel.setHover(
      def.kind === 'gyri'
        ? `${anatomy || `gyrus ${shown} · `}${model.name} vertex ${hit.vertex}`
        : `${def.label} ${shown} · ${anatomy}${model.name} vertex ${hit.vertex} · ${info.regionTypeName}`,
    );
  }

  // Per-vertex data of a surface for tests and the console: positions, indices, the values shown.
  meshData(name) {
    const m = name === undefined ? this.models[0] : this.models.find((x) => x.name === name);
    if (!m) return null;
    return {
      name: m.name,
      positions: m.positions,
      indices: m.indices,
      normals: m.normals, // the file's NORMAL, or null
      metrics: m.metrics,
      values: m.values,
      extras: m.extras,
      gyrusIds: m.gyrusIds, // Int32Array of _GYRUS_ID or null
      macroElementIds: m.macroElementIds, // Int32Array of _MACRO_ELEMENT_ID or null
      glyphs: this.layer?.glyphVertices(m.name) ?? null, // {crest, valley}: vertices drawn as glyphs
    };
  }

  stats() {
    return {
      surfaces: this.models.map((m) => ({
        name: m.name,
        vertices: m.vertexCount,
        triangles: m.triangleCount,
        rings: m.rings,
        fit: m.fit ?? null, // null until a recompute: the file's own fit is in extras
        fitOrder: m.fitOrder ?? null,
        recomputed: Boolean(m.values),
      })),
      colorMap: this.models.length ? { map: this.map, range: [...this.layer.range] } : null,
      glyphs: this.layer && this.models.length ? this.layer.glyphCounts() : null,
      cut: this.lastCut
        ? {
            count: this.cutCount, // cuts made since the page opened
            polylines: this.lastCut.polylines.length,
            segments: this.layer.cutSegments(),
            plane: this.lastCut.plane,
          }
        : null,
      pick: this.lastPick,
      hover: this.lastHover ?? null,
      // {count, last: [{label, scope, bytes, jsonBytes, draco, ms, surfaces}]}: the files of the
      // last loadModel, parsed in glb workers (scope 'DedicatedWorkerGlobalScope').
      glbParsing: { count: this.glbParsing.count, last: this.glbParsing.last.map((p) => ({ ...p })) },
      glbWorkers: glbWorkerStats(),
    };
  }
}
