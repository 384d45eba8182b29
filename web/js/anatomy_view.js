// The gyral anatomy in the 3D view (thesis V-B/C/D, VI-A/B; docs/formats.md "Gyral anatomy"): per
// surface, each gyrus's line of symmetry and ribs, and the sulcal boundaries between gyri (fundus
// borders solid white, borders kept from the atlas where no sulcus runs dashed-looking orange), as
// line overlays; hidden gyri drop their triangles from the surface mesh (and so from raycasts) and
// their lines.  Draws on SurfaceLayer's meshes (surface_view.js); knows nothing of the page.
import * as THREE from 'three';

const kSymmetryColor = 0x111111;
const kRibColor = 0x3b2bd9;
const kFundusColor = 0xffffff;
const kBorderColor = 0xff9a1f;

// Polyline i of `set` (a flat polyline set, polylines.js) as line segments.  `split`: break where a
// step is far longer than the polyline's median step (sulcal boundaries concatenate their pieces;
// docs/formats.md).
function appendPolyline(set, i, split, positions, pairs) {
  const { points, starts } = set;
  const first = starts[i];
  const n = starts[i + 1] - first;
  const base = positions.length / 3;
  for (let k = 3 * first; k < 3 * (first + n); ++k) positions.push(points[k]);
  const step = (v) =>
    Math.hypot(
      points[3 * v] - points[3 * v - 3],
      points[3 * v + 1] - points[3 * v - 2],
      points[3 * v + 2] - points[3 * v - 1],
    );
  let limit = Infinity;
  if (split && n > 2) {
    const steps = [];
    for (let v = first + 1; v < first + n; ++v) steps.push(step(v));
    steps.sort((a, b) => a - b);
    limit = 5 * steps[Math.floor(steps.length / 2)];
  }
  for (let j = 1; j < n; ++j) {
    if (step(first + j) > limit) continue;
    pairs.push(base + j - 1, base + j);
  }
}

// The polylines `indices` of `set` as one LineSegments.
function lineObject(set, indices, color, name, split = false) {
  const positions = [];
  const pairs = [];
  for (const i of indices) appendPolyline(set, i, split, positions, pairs);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  g.setIndex(pairs);
  const line = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color }));
  line.name = name;
  line.renderOrder = 2;
  line.userData.points = positions.length / 3;
  return line;
}

const range = (begin, end) => Array.from({ length: end - begin }, (_, k) => begin + k);

export class AnatomyLayer {
  constructor(surfaceLayer) {
    this.surfaceLayer = surfaceLayer;
    this.scene = surfaceLayer.scene;
    this.group = new THREE.Group();
    this.group.name = 'anatomy';
    this.scene.scene.add(this.group);
    this.perGyrus = new Map(); // gyrus id -> [LineSegments] (symmetry and ribs on every surface)
    this.boundaries = []; // LineSegments of the sulcal boundaries, {userData: {surface, fundus}}
    this.hidden = new Set();
    this.linesVisible = true;
  }

  clear() {
    this.group.traverse((o) => {
      o.geometry?.dispose();
      o.material?.dispose();
    });
    this.group.clear();
    this.perGyrus.clear();
    this.boundaries = [];
  }

  // The lines of `anatomy` (anatomy.json as the file worker packed it: anatomy_file.js) on the
  // surfaces shown whose name is a surface of the file (pial, white), with the gyri of `hidden`
  // hidden; one redraw, none if no line was or is drawn and no triangle changes (no surfaces shown
  // yet).
  setAnatomy(anatomy, hidden = []) {
    const drawn = this.group.children.length > 0;
    this.clear();
    this.hidden = new Set(hidden);
    if (anatomy) this.addLines(anatomy);
    const triangles = this.applyTriangles();
    if (drawn || this.group.children.length || triangles) this.redraw({ triangles: false });
  }

  addLines(anatomy) {
    const names = this.surfaceLayer.entries
      .map((e) => e.model.name)
      .filter((n) => n === 'pial' || n === 'white');
    if (!names.length) return;
    anatomy.gyri.forEach((gyrus, i) => {
      const lines = [];
      for (const s of names) {
        const { symmetry, ribs } = anatomy.lines[s];
        const l = lineObject(symmetry, [i], kSymmetryColor, `symmetry:${s}:${gyrus.id}`);
        Object.assign(l.userData, { surface: s, kind: 'symmetry', gyrus: gyrus.id });
        const r = lineObject(
          ribs,
          range(anatomy.ribStarts[i], anatomy.ribStarts[i + 1]),
          kRibColor,
          `ribs:${s}:${gyrus.id}`,
        );
        Object.assign(r.userData, { surface: s, kind: 'ribs', gyrus: gyrus.id });
        lines.push(l, r);
      }
      this.perGyrus.set(gyrus.id, lines);
      this.group.add(...lines);
    });
    for (const s of names)
      for (const fundus of [true, false]) {
        const list = range(0, anatomy.boundaries.length).filter(
          (j) => anatomy.boundaries[j].onFundus === fundus,
        );
        const l = lineObject(
          anatomy.lines[s].boundaries,
          list,
          fundus ? kFundusColor : kBorderColor,
          `${fundus ? 'fundus' : 'border'}:${s}`,
          true,
        );
        Object.assign(l.userData, {
          surface: s,
          kind: fundus ? 'fundus' : 'border',
          pairs: list.map((j) => anatomy.boundaries[j].gyri),
        });
        this.boundaries.push(l);
        this.group.add(l);
      }
  }

  setLinesVisible(visible) {
    this.linesVisible = Boolean(visible);
    this.redraw({ triangles: false });
  }

  // Hide (or show) the gyri of `ids`.
  setHidden(ids) {
    this.hidden = new Set(ids);
    this.redraw({ triangles: true });
  }

  // One frame after a change: lines of hidden gyri go (the sulcal boundaries, one object per surface
  // and kind, stay while the lines are on), and with `triangles` the surfaces drop the triangles
  // with a vertex in a hidden gyrus.
  redraw({ triangles }) {
    if (triangles) this.applyTriangles();
    for (const [id, lines] of this.perGyrus)
      for (const l of lines) l.visible = this.linesVisible && !this.hidden.has(id);
    for (const l of this.boundaries) l.visible = this.linesVisible;
    this.scene.render();
  }

  // The index buffer of each surface without the triangles of hidden gyri.  Replaced (so uploaded
  // again: 25 MB for a Colin27 surface) only when the triangles to draw change; says whether one was.
  applyTriangles() {
    let changed = false;
    for (const entry of this.surfaceLayer.entries) {
      const { model, mesh } = entry;
      const ids = model.gyrusIds;
      let index = model.indices;
      if (ids && this.hidden.size) {
        const t = model.indices;
        const keep = new Uint32Array(t.length);
        let k = 0;
        for (let i = 0; i < t.length; i += 3)
          if (
            !this.hidden.has(ids[t[i]]) &&
            !this.hidden.has(ids[t[i + 1]]) &&
            !this.hidden.has(ids[t[i + 2]])
          ) {
            keep[k++] = t[i];
            keep[k++] = t[i + 1];
            keep[k++] = t[i + 2];
          }
        index = keep.subarray(0, k);
      }
      if (mesh.geometry.getIndex().array === index) continue;
      mesh.geometry.setIndex(new THREE.BufferAttribute(index, 1));
      changed = true;
    }
    return changed;
  }

  // Vertices and triangles drawn per surface (a vertex is drawn unless its gyrus is hidden), and the
  // points of the line overlays per surface and kind ({symmetry, ribs, fundus, border}, all lines,
  // shown or not; `shown`: of those visible).
  counts() {
    const surfaces = this.surfaceLayer.entries.map(({ model, mesh }) => {
      let visible = model.vertexCount;
      if (model.gyrusIds && this.hidden.size) {
        visible = 0;
        for (const id of model.gyrusIds) if (!this.hidden.has(id)) ++visible;
      }
      return {
        name: model.name,
        vertices: model.vertexCount,
        visibleVertices: visible,
        triangles: mesh.geometry.getIndex().count / 3,
      };
    });
    const lines = {};
    const shown = {};
    this.group.traverse((o) => {
      if (!o.isLineSegments) return;
      const { surface, kind, points } = o.userData;
      lines[surface] ??= { symmetry: 0, ribs: 0, fundus: 0, border: 0 };
      shown[surface] ??= { symmetry: 0, ribs: 0, fundus: 0, border: 0 };
      lines[surface][kind] += points;
      if (o.visible) shown[surface][kind] += points;
    });
    return { surfaces, lines, shown };
  }

  // Look at gyrus `id` on the first surface that has it: the camera fits its vertices' box, from
  // the side its centroid lies on.  Returns {surface, vertices, center} or null.
  frame(id) {
    for (const { model } of this.surfaceLayer.entries) {
      const ids = model.gyrusIds;
      if (!ids) continue;
      const box = new THREE.Box3();
      const p = model.positions;
      const c = new THREE.Vector3();
      const v3 = new THREE.Vector3();
      let n = 0;
      for (let v = 0; v < ids.length; ++v)
        if (ids[v] === id) {
          v3.set(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
          box.expandByPoint(v3);
          c.add(v3);
          ++n;
        }
      if (!n) continue;
      c.divideScalar(n);
      const direction = c.clone().sub(this.surfaceLayer.box.getCenter(new THREE.Vector3()));
      if (direction.lengthSq() === 0) direction.set(1, -0.9, 0.6);
      // fit() redraws through the orbit controls' change event; one frame for both.
      this.scene.batch(() => {
        this.scene.fit(box, direction.normalize().toArray());
        this.scene.render();
      });
      return { surface: model.name, vertices: n, center: c.toArray() };
    }
    return null;
  }
}
