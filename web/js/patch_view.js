// A fitted B-spline patch in the 3D view: the surface mesh sampled by the WASM core
// (evaluateSurfaceGrid -> three.js BufferGeometry with the spline's own normals) and its
// iso-parametric lines (isoLines -> LineSegments).  The patch comes either from SPLINE.json
// (docs/formats.md, `brainforest fit-surface` output) or from grid data fitted in WASM
// (fitGridSurface, FITPACK regrid/parsur).  Thesis Chapter IV.
import * as THREE from 'three';

export const kPatchSamples = 65; // mesh samples per direction
export const kIsoLines = 11; // iso-lines per direction (domain ends included)
export const kIsoSamples = 129; // points per iso-line

// A spline evaluated for drawing.  `core` is the wrapped WASM core (wasm/brainforest_api.mjs).
export class PatchModel {
  constructor(
    core,
    spline,
    { name = 'patch', isoLines = [kIsoLines, kIsoLines], samples = kPatchSamples } = {},
  ) {
    const [countU, countV] = Array.isArray(isoLines) ? isoLines : [isoLines, isoLines];
    this.name = name;
    this.spline = spline;
    this.samples = samples;
    this.grid = core.evaluateSurfaceGrid(spline, samples, samples);
    this.lines = core.isoLines(spline, countU, countV, kIsoSamples);
    this.countU = countU;
    this.countV = countV;
  }

  summary() {
    const s = this.spline;
    return {
      name: this.name,
      degree: [s.degreeU ?? s.degree[0], s.degreeV ?? s.degree[1]],
      dim: s.dim,
      knotsU: s.knotsU.length,
      knotsV: s.knotsV.length,
      coefficients: s.coefficients.length / s.dim,
      periodicU: Boolean(s.periodicU),
      periodicV: Boolean(s.periodicV),
      residual: Number.isFinite(s.residual) ? s.residual : null,
      smoothingP: Number.isFinite(s.smoothingP) ? s.smoothingP : null,
      vertices: this.grid.positions.length / 3,
      triangles: this.grid.indices.length / 3,
      isoLines: {
        u: this.countU,
        v: this.countV,
        total: this.lines.offsets.length - 1,
        samples: kIsoSamples,
      },
    };
  }
}

// Index pairs (i, i+1) along each open polyline of the offsets array.
function polylineIndices(offsets) {
  const last = offsets[offsets.length - 1];
  const idx = new Uint32Array(2 * Math.max(0, last - (offsets.length - 1)));
  let k = 0;
  for (let l = 0; l + 1 < offsets.length; ++l)
    for (let i = offsets[l]; i + 1 < offsets[l + 1]; ++i) {
      idx[k++] = i;
      idx[k++] = i + 1;
    }
  return idx;
}

// The three.js side: one group in the scene holding the mesh, the iso-lines and their lights.
export class PatchLayer {
  constructor(scene) {
    this.scene = scene; // a ContourScene (scene.js)
    this.group = new THREE.Group();
    this.group.name = 'patch';
    const hemi = new THREE.HemisphereLight(0xffffff, 0x404050, 1.2);
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, -1, 2);
    this.lights = [hemi, sun];
    this.mesh = null;
    this.isoLines = null;
    scene.scene.add(this.group);
  }

  clear() {
    for (const o of [this.mesh, this.isoLines]) {
      if (!o) continue;
      o.geometry.dispose();
      o.material.dispose();
    }
    this.group.clear();
    this.mesh = null;
    this.isoLines = null;
  }

  set(model) {
    this.clear();
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(model.grid.positions, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(model.grid.normals, 3));
    g.setAttribute('uv', new THREE.BufferAttribute(model.grid.uv, 2));
    g.setIndex(new THREE.BufferAttribute(model.grid.indices, 1));
    g.computeBoundingBox();
    g.computeBoundingSphere();
    this.mesh = new THREE.Mesh(
      g,
      new THREE.MeshLambertMaterial({
        color: 0x6fa8dc,
        side: THREE.DoubleSide,
        polygonOffset: true, // the iso-lines on the surface stay visible
        polygonOffsetFactor: 1,
        polygonOffsetUnits: 1,
      }),
    );
    this.mesh.name = 'patch-surface';
    const lg = new THREE.BufferGeometry();
    lg.setAttribute('position', new THREE.BufferAttribute(model.lines.points, 3));
    lg.setIndex(new THREE.BufferAttribute(polylineIndices(model.lines.offsets), 1));
    this.isoLines = new THREE.LineSegments(lg, new THREE.LineBasicMaterial({ color: 0xffffff }));
    this.isoLines.name = 'patch-iso-lines';
    this.isoLines.userData.offsets = model.lines.offsets;
    this.group.add(this.mesh, this.isoLines, ...this.lights);
    this.scene.fit(g.boundingBox);
    this.scene.render();
  }

  // Vertex i of the drawn mesh, read back from the BufferGeometry (what the GPU was given).
  vertex(i) {
    const p = this.mesh?.geometry.getAttribute('position');
    if (!p || !Number.isInteger(i) || i < 0 || i >= p.count) return null;
    return { position: [p.getX(i), p.getY(i), p.getZ(i)], uv: this.uvOf(i) };
  }

  uvOf(i) {
    const uv = this.mesh.geometry.getAttribute('uv');
    return [uv.getX(i), uv.getY(i)];
  }

  drawn() {
    if (!this.mesh) return null;
    return {
      vertices: this.mesh.geometry.getAttribute('position').count,
      triangles: this.mesh.geometry.getIndex().count / 3,
      isoLines: this.isoLines.userData.offsets.length - 1,
      isoSegments: this.isoLines.geometry.getIndex().count / 2,
    };
  }
}

// grid data {u, v, values, dim, smoothing | relativeSmoothing, periodicU, periodicV} (arrays or
// Float64Arrays; values n*m*dim u-major, or nested [n][m][dim] as in GRID.json) -> fitted spline.
export function fitPatch(core, data) {
  if (!data || typeof data !== 'object')
    throw new Error('showPatch: expected {u, v, values, dim, smoothing}');
  const f64 = (x, what) => {
    if (x instanceof Float64Array) return x;
    if (Array.isArray(x)) return Float64Array.from(x.flat(2));
    throw new Error(`showPatch: ${what} must be an array or a Float64Array`);
  };
  const u = f64(data.u, 'u');
  const v = f64(data.v, 'v');
  const values = f64(data.values, 'values');
  const dim = data.dim ?? (u.length * v.length ? values.length / (u.length * v.length) : 0);
  const options = {};
  for (const key of ['smoothing', 'relativeSmoothing', 'periodicU', 'periodicV'])
    if (data[key] !== undefined) options[key] = data[key];
  return core.fitGridSurface(u, v, values, dim, options);
}
