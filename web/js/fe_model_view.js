// The finite-element model in the 3D view (issue 17): the elements' boundary faces (white, pial and
// border faces: the faces no two elements share; a large model's in the overview level of detail,
// model_worker.js) coloured by gyrus, the selected part highlighted,
// an open drawer (the element and its rings) drawn whole and pulled out along its outward direction
// with the rest dimmed, and the current section as filled polygons with their outlines.  Geometry
// comes from the model worker (model_worker.js: ElementModel.surface / section); this file only
// draws.  Lives in the ContourScene (scene.js) and renders on demand as it does.
import * as THREE from 'three';

import { gyrusRgb } from './fe_model_geometry.js';

const kSelectColor = new THREE.Color(1.0, 0.1, 0.85); // magenta, as surface_view.js's highlight
const kDrawerColor = new THREE.Color(1.0, 0.78, 0.2);

// A categorical colour per gyrus id: golden-ratio hues, so neighbouring ids differ.
export function gyrusColor(id) {
  return new THREE.Color(...gyrusRgb(id));
}

// The faces as a BufferGeometry.  The worker sends their normals, colours and bounds ready
// (fe_model_geometry.js) so that none of the passes over the vertices runs here; without them they are
// computed here.
function facesGeometry(surface, colorOf) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(surface.positions, 3));
  g.setIndex(new THREE.BufferAttribute(surface.indices, 1));
  if (surface.normals && surface.bounds) {
    if (surface.colors) g.setAttribute('color', new THREE.BufferAttribute(surface.colors, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(surface.normals, 3));
    const b = surface.bounds;
    g.boundingBox = new THREE.Box3(new THREE.Vector3(...b.min), new THREE.Vector3(...b.max));
    g.boundingSphere = new THREE.Sphere(new THREE.Vector3(...b.center), b.radius);
    return g;
  }
  if (colorOf) {
    const colors = new Float32Array(surface.positions.length);
    const cache = new Map();
    for (let v = 0; v < surface.element.length; ++v) {
      const e = surface.element[v];
      let c = cache.get(e);
      if (!c) cache.set(e, (c = colorOf(e)));
      colors[3 * v] = c.r;
      colors[3 * v + 1] = c.g;
      colors[3 * v + 2] = c.b;
    }
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  }
  g.computeVertexNormals();
  g.computeBoundingBox();
  g.computeBoundingSphere();
  return g;
}

export class FeModelLayer {
  constructor(scene) {
    this.scene = scene; // ContourScene
    this.group = new THREE.Group();
    this.group.name = 'fe-model';
    this.light = new THREE.HemisphereLight(0xffffff, 0x30303a, 1.2);
    this.sun = new THREE.DirectionalLight(0xffffff, 1.2);
    this.sun.position.set(0.3, 0.5, 1);
    scene.camera.add(this.sun);
    scene.scene.add(scene.camera);
    scene.scene.add(this.group);
    this.boundary = null;
    this.highlight = null;
    this.drawer = null;
    this.section = null;
    this.raycaster = new THREE.Raycaster();
    // Materials kept for the layer's life: disposing a section's material with its geometry let three.js
    // free the shader program it was the last user of, and SwiftShader compiled and linked it again in the
    // GPU process at the next section's frame (~0.2 s a slice step).
    this.materials = {
      highlight: new THREE.MeshLambertMaterial({
        color: kSelectColor,
        side: THREE.DoubleSide,
        depthTest: true,
      }),
      drawer: new THREE.MeshLambertMaterial({ color: kDrawerColor, side: THREE.DoubleSide }),
      drawerEdges: new THREE.LineBasicMaterial({ color: 0x222222 }),
      sectionFill: new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide }),
      sectionLines: new THREE.LineBasicMaterial({ color: 0x111111 }),
    };
    this.kept = new Set(Object.values(this.materials));
    this.timings = {}; // the last draw's {geometryMs, renderMs}
  }

  // The frame after a change (a section step, a highlight, a drawer) is drawn at the next animation frame, once
  // however many changes came before it: on SwiftShader a frame of the model costs the GPU process hundreds of
  // ms, and a frame drawn from the worker's message handler made the page's next commit wait for the previous
  // one (the long tasks of tools/bench/drawers.mjs during slicing).  timings: {geometryMs} of the change, then
  // {renderMs} of the frame when it has been drawn.
  #render(t0 = performance.now()) {
    this.timings = { geometryMs: performance.now() - t0 };
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      const t1 = performance.now();
      this.scene.render();
      this.timings.renderMs = performance.now() - t1;
    });
  }

  #dispose(object) {
    if (!object) return;
    object.traverse((o) => {
      o.geometry?.dispose();
      if (o.material && !this.kept.has(o.material)) o.material.dispose();
    });
    object.removeFromParent();
  }

  clear() {
    for (const k of ['boundary', 'highlight', 'drawer', 'section']) {
      this.#dispose(this[k]);
      this[k] = null;
    }
    this.group.clear();
  }

  // surface: {positions, element, indices} of the boundary faces; gyrusOf(element id) -> gyrus id.
  setModel(surface, gyrusOf) {
    const t0 = performance.now();
    this.clear();
    this.group.add(this.light);
    const g = facesGeometry(surface, (e) => gyrusColor(gyrusOf(e)));
    this.boundary = new THREE.Mesh(
      g,
      new THREE.MeshLambertMaterial({
        vertexColors: true,
        // The overview is closed and faces outward (model_overview.h): its back faces, half the fragments
        // SwiftShader shades, are culled.  The full-resolution faces are not oriented consistently.
        side: surface.grid ? THREE.FrontSide : THREE.DoubleSide,
        transparent: true,
        opacity: 1,
        polygonOffset: true,
        polygonOffsetFactor: 1,
        polygonOffsetUnits: 1,
      }),
    );
    this.boundary.name = 'fe-model:boundary';
    this.elementIds = surface.element;
    // The overview (model_worker.js: a large model's boundary on a coarse grid, model_overview.h): each quad's
    // vertices carry their grid position in elements and the id steps, so that a hit names the element under
    // it; null for the full-resolution boundary (one element per face).
    this.overviewGrid = surface.grid && surface.step ? { grid: surface.grid, step: surface.step } : null;
    this.group.add(this.boundary);
    this.box = g.boundingBox.clone();
    const t1 = performance.now();
    this.scene.fit(this.box); // draws the frame (the controls' change event)
    this.#warmUp();
    this.timings = { geometryMs: t1 - t0, renderMs: performance.now() - t1 };
  }

  // The shader programs of the section, highlight and drawer, compiled once the model is shown (three.js's
  // compileAsync, KHR_parallel_shader_compile where there is one) instead of in the GPU process during the
  // first slice or drawer's frame, which the page's commit then waited for (~0.1 s on SwiftShader).  The
  // stand-ins are one degenerate triangle each: nothing to see if a frame is drawn meanwhile.
  #warmUp() {
    const r = this.scene.renderer;
    if (!r?.compileAsync && !r?.compile) return;
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(9), 3));
    g.setAttribute('normal', new THREE.BufferAttribute(new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1]), 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(9), 3));
    g.setIndex([0, 1, 2]);
    const m = this.materials;
    const warm = new THREE.Group();
    warm.add(
      new THREE.Mesh(g, m.sectionFill),
      new THREE.LineSegments(g, m.sectionLines),
      new THREE.Mesh(g, m.highlight),
      new THREE.Mesh(g, m.drawer),
      new THREE.LineSegments(g, m.drawerEdges),
    );
    this.group.add(warm);
    const done = () => {
      warm.removeFromParent();
      g.dispose();
    };
    const compiled = r.compileAsync
      ? r.compileAsync(this.scene.scene, this.scene.camera)
      : Promise.resolve(r.compile(this.scene.scene, this.scene.camera));
    compiled.then(done, done);
  }

  // All faces of the selected elements, drawn over the boundary (null: none).
  setHighlight(surface) {
    this.#dispose(this.highlight);
    this.highlight = null;
    if (surface && surface.indices.length) {
      this.highlight = new THREE.Mesh(facesGeometry(surface), this.materials.highlight);
      this.highlight.renderOrder = 1;
      this.group.add(this.highlight);
    }
    this.#render();
  }

  // The open drawer: its elements' faces moved out along the direction from the model's centre to the
  // drawer's, by one drawer size; the rest of the model dimmed.  null closes it.
  setDrawer(surface) {
    this.#dispose(this.drawer);
    this.drawer = null;
    if (this.boundary) this.boundary.material.opacity = surface ? 0.25 : 1;
    if (this.boundary) this.boundary.material.depthWrite = !surface;
    if (surface && surface.indices.length) {
      const g = facesGeometry(surface);
      const drawerBox = g.boundingBox;
      const out = drawerBox.getCenter(new THREE.Vector3()).sub(this.box.getCenter(new THREE.Vector3()));
      if (out.lengthSq() === 0) out.set(0, 0, 1);
      out.normalize().multiplyScalar(drawerBox.getSize(new THREE.Vector3()).length());
      this.drawer = new THREE.Mesh(g, this.materials.drawer);
      this.drawer.position.copy(out);
      this.drawer.add(new THREE.LineSegments(new THREE.EdgesGeometry(g, 1), this.materials.drawerEdges));
      this.group.add(this.drawer);
    }
    this.#render();
  }

  // section: {polygons: {points, starts, element}}; colorOf(element id) -> THREE.Color.  Each polygon is
  // filled as a fan from its first point (an element's section is a convex-ish quadrilateral-like loop).
  setSection(section, colorOf) {
    const t0 = performance.now();
    this.#dispose(this.section);
    this.section = null;
    if (section?.drawing && section.polygons.element.length) {
      // Made by the worker (fe_model_geometry.js sectionDrawing): wrapped, not walked, here.
      const d = section.drawing;
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(d.positions, 3));
      g.setAttribute('color', new THREE.BufferAttribute(d.colors, 3));
      g.setIndex(new THREE.BufferAttribute(d.fill, 1));
      if (d.bounds) {
        const b = d.bounds;
        g.boundingBox = new THREE.Box3(new THREE.Vector3(...b.min), new THREE.Vector3(...b.max));
        g.boundingSphere = new THREE.Sphere(new THREE.Vector3(...b.center), b.radius);
      }
      const lg = new THREE.BufferGeometry();
      lg.setAttribute('position', g.getAttribute('position'));
      lg.setIndex(new THREE.BufferAttribute(d.lines, 1));
      this.section = new THREE.Group();
      this.section.add(new THREE.Mesh(g, this.materials.sectionFill));
      if (d.lines.length) this.section.add(new THREE.LineSegments(lg, this.materials.sectionLines));
      this.group.add(this.section);
    } else if (section && section.polygons.element.length) {
      const { points, starts, element } = section.polygons;
      const positions = new Float32Array(points);
      const colors = new Float32Array(points.length);
      const tris = [];
      const lines = [];
      for (let p = 0; p < element.length; ++p) {
        const a = starts[p],
          b = starts[p + 1];
        const c = colorOf(element[p]);
        for (let i = a; i < b; ++i) {
          colors.set([c.r, c.g, c.b], 3 * i);
          lines.push(i, i + 1 < b ? i + 1 : a);
        }
        for (let i = a + 1; i + 1 < b; ++i) tris.push(a, i, i + 1);
      }
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
      g.setIndex(tris);
      const fill = new THREE.Mesh(g, this.materials.sectionFill);
      const lg = new THREE.BufferGeometry();
      lg.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      lg.setIndex(lines);
      const outline = new THREE.LineSegments(lg, this.materials.sectionLines);
      this.section = new THREE.Group();
      this.section.add(fill, outline);
      this.group.add(this.section);
    }
    this.#render(t0);
  }

  // The element id under client (x, y), or 0: a ray against the boundary faces.
  pick(clientX, clientY) {
    if (!this.boundary) return 0;
    const rect = this.scene.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.scene.camera);
    const hit = this.raycaster.intersectObject(this.boundary, false)[0];
    if (!hit) return 0;
    return { element: this.#elementAt(hit), point: hit.point.toArray() };
  }

  // The element under a ray hit of the boundary: its face's, or in the overview the element of the coarse
  // quad's grid at the hit's barycentric position (model_overview.h: origin + min(floor(s), S - 1) step_s +
  // min(floor(t), T - 1) step_t, S and T the quad's sides, the largest s, t of either of its triangles).
  #elementAt(hit) {
    const { a, b, c } = hit.face;
    if (!this.overviewGrid) return this.elementOfVertex(a);
    const { grid, step } = this.overviewGrid;
    let bary = hit.barycoord;
    if (!bary) {
      const p = this.boundary.geometry.getAttribute('position');
      const corner = (v) =>
        new THREE.Vector3().fromBufferAttribute(p, v).applyMatrix4(this.boundary.matrixWorld);
      bary = THREE.Triangle.getBarycoord(hit.point, corner(a), corner(b), corner(c), new THREE.Vector3());
    }
    const w = [bary.x, bary.y, bary.z];
    const vs = [a, b, c];
    let s = 0,
      t = 0,
      S = 0,
      T = 0;
    vs.forEach((v, i) => {
      s += w[i] * grid[2 * v];
      t += w[i] * grid[2 * v + 1];
      S = Math.max(S, grid[2 * v]);
      T = Math.max(T, grid[2 * v + 1]);
    });
    const i = Math.min(Math.max(Math.floor(s), 0), S - 1),
      j = Math.min(Math.max(Math.floor(t), 0), T - 1);
    return this.elementIds[a] + i * step[2 * a] + j * step[2 * a + 1];
  }

  elementOfVertex(v) {
    return this.elementIds?.[v] ?? 0;
  }

  // Frames the part whose faces are `positions`, with at least a quarter of the model around it for context.
  // bounds: the worker's {min, max} of them, when sent (fe_model_geometry.js), saves a pass here.
  frameOn(positions, bounds = null) {
    if (!this.box || !positions.length) return;
    const box = bounds
      ? new THREE.Box3(new THREE.Vector3(...bounds.min), new THREE.Vector3(...bounds.max))
      : new THREE.Box3().setFromArray(positions);
    const least = 0.25 * this.box.getSize(new THREE.Vector3()).length();
    const size = box.getSize(new THREE.Vector3()).length();
    if (size < least) box.expandByScalar((least - size) / 2);
    this.scene.fit(box);
    this.#render();
  }
}
