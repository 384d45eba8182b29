// Surfaces in the 3D view (thesis Chapter III, Mesh Viewer): each SurfaceModel as a lit mesh
// coloured per vertex by the current colour map, its crest/valley points as small spheres (the
// file's, then those of the last recompute), the polylines of the current cut, and a picked region
// highlighted.  Lives in the ContourScene (scene.js) next to the contour stacks and the spline
// patch, and renders on demand as it does.
import * as THREE from 'three';

import { colorOf, kColorMaps, rangeKeyOf, rangeOf } from './color_maps.js';

const kHighlight = [1.0, 0.1, 0.85]; // magenta: in none of the maps
const kHighlightMix = 0.65;
const kCrestColor = 0xffe14d;
const kValleyColor = 0x27e0ff;
const kMaxGlyphSpheres = 5000; // per kind and surface; more are drawn as points
const kMaxGlyphsShown = 20000; // over all surfaces; more start hidden

// Index pairs along each polyline (closed ones back to their first point).
function polylineSegments(offsets, closed) {
  const pairs = [];
  for (let l = 0; l + 1 < offsets.length; ++l) {
    const [a, b] = [offsets[l], offsets[l + 1]];
    for (let i = a; i + 1 < b; ++i) pairs.push(i, i + 1);
    if (closed[l] && b - a > 2) pairs.push(b - 1, a);
  }
  return new Uint32Array(pairs);
}

export class SurfaceLayer {
  constructor(scene) {
    this.scene = scene; // ContourScene
    this.group = new THREE.Group();
    this.group.name = 'surfaces';
    const hemi = new THREE.HemisphereLight(0xffffff, 0x30303a, 1.1);
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    // The key light follows the camera, so the side one looks at is always lit.
    scene.camera.add(sun);
    sun.position.set(0.3, 0.5, 1);
    scene.scene.add(scene.camera);
    this.lights = [hemi];
    this.sun = sun;
    this.entries = []; // {model, mesh, colors, glyphs}
    this.map = 'shape_index';
    this.range = [0, 1];
    this.rangeMode = 'full';
    this.highlight = null; // {surface, regionId, vertices}
    this.cut = null;
    this.glyphsVisible = true;
    this.raycaster = new THREE.Raycaster();
    scene.scene.add(this.group);
  }

  clear() {
    this.group.traverse((o) => {
      o.geometry?.dispose();
      o.material?.dispose();
    });
    this.group.clear();
    this.entries = [];
    this.highlight = null;
    this.cut = null;
  }

  setSurfaces(models) {
    this.clear();
    this.sun.visible = models.length > 0;
    if (!models.length) return this.scene.render();
    this.group.add(...this.lights);
    const box = new THREE.Box3();
    for (const model of models) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(model.positions, 3));
      if (model.normals) g.setAttribute('normal', new THREE.BufferAttribute(model.normals, 3));
      g.setIndex(new THREE.BufferAttribute(model.indices, 1));
      if (!model.normals) g.computeVertexNormals();
      const colors = new Float32Array(model.positions.length);
      g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
      g.computeBoundingBox();
      g.computeBoundingSphere();
      box.union(g.boundingBox);
      const mesh = new THREE.Mesh(
        g,
        new THREE.MeshLambertMaterial({
          vertexColors: true,
          side: THREE.DoubleSide,
          polygonOffset: true, // cut lines on the surface stay visible
          polygonOffsetFactor: 1,
          polygonOffsetUnits: 1,
        }),
      );
      mesh.name = `surface:${model.name}`;
      this.group.add(mesh);
      this.entries.push({ model, mesh, colors, glyphs: null });
    }
    this.box = box;
    this.glyphRadius = 0.006 * box.getSize(new THREE.Vector3()).length();
    // Tens of thousands of glyphs hide the surface they mark: start with them off then.
    const glyphs = models.reduce(
      (n, m) => n + m.extremalVertices('crest').length + m.extremalVertices('valley').length,
      0,
    );
    this.glyphsVisible = glyphs <= kMaxGlyphsShown;
    for (const entry of this.entries) this.makeGlyphs(entry);
    this.scene.fit(box);
    this.recolor();
  }

  // Crest and valley points of the model (SurfaceModel.extremalVertices: the file's, or the last
  // recompute's vertex indices): small spheres, or points when there are many (a cortex has ~10^5;
  // 10^5 spheres are 10^7 triangles).
  makeGlyphs(entry) {
    const { model } = entry;
    const p = model.positions;
    const make = (vertices, color, name) => {
      const list = Array.from(vertices ?? []).filter(
        (v) => Number.isInteger(v) && v >= 0 && v < model.vertexCount,
      );
      let m;
      if (list.length > kMaxGlyphSpheres) {
        const g = new THREE.BufferGeometry();
        const xyz = new Float32Array(3 * list.length);
        list.forEach((v, i) => xyz.set(p.subarray(3 * v, 3 * v + 3), 3 * i));
        g.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
        m = new THREE.Points(g, new THREE.PointsMaterial({ color, size: this.glyphRadius }));
        m.userData.count = list.length;
      } else {
        const sphere = new THREE.SphereGeometry(this.glyphRadius, 10, 6);
        m = new THREE.InstancedMesh(sphere, new THREE.MeshBasicMaterial({ color }), Math.max(1, list.length));
        m.count = list.length;
        const t = new THREE.Matrix4();
        list.forEach((v, i) => m.setMatrixAt(i, t.makeTranslation(p[3 * v], p[3 * v + 1], p[3 * v + 2])));
        m.instanceMatrix.needsUpdate = true;
        m.computeBoundingSphere();
        m.userData.count = list.length;
      }
      m.userData.vertices = Uint32Array.from(list);
      m.name = name;
      m.visible = this.glyphsVisible;
      return m;
    };
    const crest = make(model.extremalVertices('crest'), kCrestColor, `crest:${model.name}`);
    const valley = make(model.extremalVertices('valley'), kValleyColor, `valley:${model.name}`);
    entry.glyphs = { crest, valley };
    this.group.add(crest, valley);
  }

  // The glyphs again from each model's extremal points (after a recompute); visibility stays as set.
  rebuildGlyphs() {
    for (const entry of this.entries) {
      for (const g of Object.values(entry.glyphs ?? {})) {
        this.group.remove(g);
        g.geometry.dispose();
        g.material.dispose();
      }
      this.makeGlyphs(entry);
    }
    this.scene.render();
  }

  // The vertex indices the glyphs of surface `name` are drawn at: {crest, valley} (Uint32Array) or null.
  glyphVertices(name) {
    const entry = this.entries.find((e) => e.model.name === name);
    if (!entry?.glyphs) return null;
    return { crest: entry.glyphs.crest.userData.vertices, valley: entry.glyphs.valley.userData.vertices };
  }

  setGlyphsVisible(visible) {
    this.glyphsVisible = Boolean(visible);
    for (const e of this.entries)
      for (const g of Object.values(e.glyphs ?? {})) g.visible = this.glyphsVisible;
    this.scene.render();
  }

  glyphCounts() {
    const sum = (k) => this.entries.reduce((n, e) => n + (e.glyphs?.[k].userData.count ?? 0), 0);
    return { crest: sum('crest'), valley: sum('valley'), visible: this.glyphsVisible };
  }

  // The colour range of `map` over every surface shown.  rangeMode 'full': the file's
  // metric_ranges when the values are the file's, else the values' own extremes (after a
  // recompute); 'robust': the 2nd and 98th percentiles, since on a cortex a few vertices at sharp
  // folds stretch the full range of mean and Gaussian curvature until most of the surface looks
  // flat; [lo, hi]: as given.
  rangeFor(map) {
    const def = kColorMaps[map];
    if (def.kind === 'categorical') return [0, 3];
    if (def.kind === 'gyri') {
      let hi = 0;
      for (const { model } of this.entries) {
        if (!model.gyrusIds) throw new Error(`${model.name}: no gyrus ids (the glb has no _GYRUS_ID)`);
        hi = Math.max(hi, rangeOf(model.gyrusIds)[1]);
      }
      return [0, hi];
    }
    if (Array.isArray(this.rangeMode)) return [...this.rangeMode];
    if (this.rangeMode === 'robust') return this.percentiles(def, 0.02, 0.98);
    let [lo, hi] = [Infinity, -Infinity];
    for (const { model } of this.entries) {
      const fileRange = model.values ? null : model.extras?.metric_ranges?.[rangeKeyOf(def.attribute)];
      const values = model.value(def.key);
      if (!values) throw new Error(`${model.name}: no ${def.label} values`);
      const r = Array.isArray(fileRange) && fileRange.length === 2 ? fileRange : rangeOf(values);
      [lo, hi] = [Math.min(lo, r[0]), Math.max(hi, r[1])];
    }
    return [lo, hi];
  }

  // Percentiles of the values of every surface, on an even sample of at most 200K of them.
  percentiles(def, a, b) {
    const total = this.entries.reduce((n, e) => n + e.model.vertexCount, 0);
    const stride = Math.max(1, Math.ceil(total / 200000));
    const sample = [];
    for (const { model } of this.entries) {
      const values = model.value(def.key);
      for (let v = 0; v < values.length; v += stride) if (Number.isFinite(values[v])) sample.push(values[v]);
    }
    if (!sample.length) return [0, 0];
    const sorted = Float64Array.from(sample).sort();
    const at = (q) => sorted[Math.min(sorted.length - 1, Math.max(0, Math.round(q * (sorted.length - 1))))];
    return [at(a), at(b)];
  }

  // rangeMode: 'full' (default), 'robust' or [lo, hi] (see rangeFor).
  setColorMap(map, rangeMode = 'full') {
    this.map = map;
    this.rangeMode = rangeMode;
    this.recolor();
    return this.range;
  }

  recolor() {
    if (!this.entries.length) return;
    const def = kColorMaps[this.map];
    this.range = this.rangeFor(this.map);
    for (const entry of this.entries) {
      const values = entry.model.value(def.key);
      const c = entry.colors;
      for (let v = 0, n = values.length; v < n; ++v) colorOf(this.map, values[v], this.range, c, 3 * v);
      const h = this.highlight;
      if (h && h.surface === entry.model.name)
        for (const v of h.vertices)
          for (let k = 0; k < 3; ++k) c[3 * v + k] += kHighlightMix * (kHighlight[k] - c[3 * v + k]);
      entry.mesh.geometry.getAttribute('color').needsUpdate = true;
    }
    this.scene.render();
  }

  // Highlight region `regionId` of surface `name` (null clears).
  setHighlight(name, regionId) {
    this.highlight = null;
    const entry = this.entries.find((e) => e.model.name === name);
    if (entry && regionId !== null && regionId !== undefined) {
      const ids = entry.model.value('regionId');
      const vertices = [];
      for (let v = 0; v < ids.length; ++v) if (ids[v] === regionId) vertices.push(v);
      this.highlight = { surface: name, regionId, vertices };
    }
    this.recolor();
    return this.highlight ? this.highlight.vertices.length : 0;
  }

  // The surface vertex under client (page CSS pixel) coordinates: {entry, vertex, point} or null.
  // The vertex is the hit triangle's corner nearest the hit point.
  hitAt(clientX, clientY) {
    if (!this.entries.length) return null;
    const rect = this.scene.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    if (Math.abs(ndc.x) > 1 || Math.abs(ndc.y) > 1) return null;
    this.raycaster.setFromCamera(ndc, this.scene.camera);
    const hits = this.raycaster.intersectObjects(
      this.entries.map((e) => e.mesh),
      false,
    );
    if (!hits.length) return null;
    const hit = hits[0];
    const entry = this.entries.find((e) => e.mesh === hit.object);
    const p = entry.model.positions;
    let best = -1;
    let bestD = Infinity;
    for (const v of [hit.face.a, hit.face.b, hit.face.c]) {
      const d =
        (p[3 * v] - hit.point.x) ** 2 + (p[3 * v + 1] - hit.point.y) ** 2 + (p[3 * v + 2] - hit.point.z) ** 2;
      if (d < bestD) [best, bestD] = [v, d];
    }
    return { entry, vertex: best, point: hit.point.toArray() };
  }

  // Look at the surfaces from `direction` (3 numbers, from the centre towards the camera).
  view(direction) {
    if (!this.box) return;
    this.scene.fit(this.box, direction);
    this.scene.render();
  }

  // Client coordinates of a world point (what the tests click on).
  project(point) {
    const rect = this.scene.canvas.getBoundingClientRect();
    const v = new THREE.Vector3(...point).project(this.scene.camera);
    return {
      x: rect.left + ((v.x + 1) / 2) * rect.width,
      y: rect.top + ((1 - v.y) / 2) * rect.height,
      depth: v.z,
    };
  }

  // Draw the cut polylines: [{points: Float32Array, offsets, closed}] per surface.
  setCut(cuts) {
    if (this.cut) {
      this.cut.geometry.dispose();
      this.cut.material.dispose();
      this.group.remove(this.cut);
      this.cut = null;
    }
    const all = [];
    let base = 0;
    const pairs = [];
    for (const c of cuts ?? []) {
      all.push(c.points);
      for (const i of polylineSegments(c.offsets, c.closed)) pairs.push(i + base);
      base += c.points.length / 3;
    }
    if (base > 0) {
      const points = new Float32Array(3 * base);
      let o = 0;
      for (const p of all) {
        points.set(p, o);
        o += p.length;
      }
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(points, 3));
      g.setIndex(new THREE.BufferAttribute(new Uint32Array(pairs), 1));
      this.cut = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0xffffff }));
      this.cut.name = 'surface-cut';
      this.cut.renderOrder = 3;
      this.group.add(this.cut);
    }
    this.scene.render();
  }

  cutSegments() {
    return this.cut ? this.cut.geometry.getIndex().count / 2 : 0;
  }
}
