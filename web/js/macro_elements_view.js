// The macro-element layout in the 3D view (thesis V-C/D, VI-B; docs/formats.md "Macro elements"):
// per surface (pial, white), every side of layout.sides as a line overlay, and the picked macro
// element highlighted: its triangles (all three vertices of that _MACRO_ELEMENT_ID) tinted white
// over the surface and its sides redrawn yellow.  Draws on SurfaceLayer's meshes
// (surface_view.js); knows nothing of the page.
import * as THREE from 'three';

const kSideColor = 0xd61f9e;
const kPickedColor = 0xfff04d;
const kTintColor = 0xffffff; // over any gyrus colour
const kSurfaces = ['pial', 'white'];

// The polylines `indices` of `set` (a flat polyline set, polylines.js) as one LineSegments.
function segmentsObject(set, indices, color, name) {
  const { points, starts } = set;
  const positions = [];
  const pairs = [];
  for (const i of indices) {
    const base = positions.length / 3;
    for (let k = 3 * starts[i]; k < 3 * starts[i + 1]; ++k) positions.push(points[k]);
    for (let j = 1; j < starts[i + 1] - starts[i]; ++j) pairs.push(base + j - 1, base + j);
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  g.setIndex(pairs);
  const line = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color }));
  line.name = name;
  line.renderOrder = 3;
  return line;
}

export class MacroElementLayer {
  constructor(surfaceLayer) {
    this.surfaceLayer = surfaceLayer;
    this.scene = surfaceLayer.scene;
    this.group = new THREE.Group();
    this.group.name = 'macro_elements';
    this.scene.scene.add(this.group);
    this.sides = []; // LineSegments per surface {userData: {surface}}
    this.picked = []; // the highlight's meshes and lines
    this.data = null;
    this.pickedId = null;
    this.sidesVisible = true;
  }

  clear(list) {
    for (const o of list) {
      // A tint shares its surface's position buffer: let go of it before disposing the rest.
      if (o.userData.sharesPosition) o.geometry.deleteAttribute('position');
      o.geometry?.dispose();
      o.material?.dispose();
      this.group.remove(o);
    }
    list.length = 0;
  }

  // Surfaces shown that the file has sides of.
  entries() {
    return this.surfaceLayer.entries.filter((e) => kSurfaces.includes(e.model.name));
  }

  // The sides of `data` (macro_elements.json as the file worker packed it: macro_elements_file.js)
  // on the surfaces shown, ME `picked` (or null) highlighted; one frame, none if nothing was or is
  // drawn (no surfaces shown yet: main.js loads the file before the surfaces, whose one frame then
  // draws the sides too).
  setMacroElements(data, picked = null) {
    this.data = data;
    const drawn = this.group.children.length > 0;
    this.scene.batch(() => {
      this.clear(this.sides);
      for (const { model } of this.entries()) {
        const l = segmentsObject(
          data.sides[model.name],
          Array.from({ length: data.sides.count }, (_, i) => i),
          kSideColor,
          `sides:${model.name}`,
        );
        l.userData.surface = model.name;
        l.visible = this.sidesVisible;
        this.sides.push(l);
        this.group.add(l);
      }
      this.setPicked(picked, { render: false });
      if (drawn || this.group.children.length) this.scene.render();
    });
  }

  setSidesVisible(visible) {
    this.sidesVisible = Boolean(visible);
    for (const l of this.sides) l.visible = this.sidesVisible;
    this.scene.render();
  }

  // Highlight ME `id` (null: none) on every surface shown; one frame.
  setPicked(id, { render = true } = {}) {
    this.pickedId = id;
    this.clear(this.picked);
    if (id !== null && this.data) {
      for (const { model, mesh } of this.entries()) {
        const ids = model.macroElementIds;
        if (ids) {
          const t = model.indices;
          const keep = [];
          for (let i = 0; i < t.length; i += 3)
            if (ids[t[i]] === id && ids[t[i + 1]] === id && ids[t[i + 2]] === id)
              keep.push(t[i], t[i + 1], t[i + 2]);
          // The surface's own positions, a subset of its triangles, in front of it (the surface
          // is drawn with a polygon offset of 1).
          const g = new THREE.BufferGeometry();
          g.setAttribute('position', mesh.geometry.getAttribute('position'));
          g.setIndex(keep);
          const tint = new THREE.Mesh(
            g,
            new THREE.MeshBasicMaterial({
              color: kTintColor,
              transparent: true,
              opacity: 0.6,
              side: THREE.DoubleSide,
              depthWrite: false,
            }),
          );
          tint.name = `picked:${model.name}`;
          tint.renderOrder = 2;
          tint.userData = { surface: model.name, sharesPosition: true };
          this.picked.push(tint);
          this.group.add(tint);
        }
        const { count, macroElements: pairs } = this.data.sides;
        const own = [];
        for (let i = 0; i < count; ++i) if (pairs[2 * i] === id || pairs[2 * i + 1] === id) own.push(i);
        const l = segmentsObject(
          this.data.sides[model.name],
          own,
          kPickedColor,
          `picked-sides:${model.name}`,
        );
        l.renderOrder = 4;
        l.userData.surface = model.name;
        l.userData.pickedSides = own.length;
        this.picked.push(l);
        this.group.add(l);
      }
    }
    if (render) this.scene.render();
  }

  // Line segments of the sides per surface shown ({pial, white}: drawn; shown: those visible),
  // and the picked ME's triangles per surface.
  counts() {
    const drawn = {};
    const shown = {};
    for (const l of this.sides) {
      const segments = l.geometry.getIndex().count / 2;
      drawn[l.userData.surface] = segments;
      shown[l.userData.surface] = l.visible ? segments : 0;
    }
    const highlighted = {};
    for (const o of this.picked)
      if (o.isMesh) highlighted[o.userData.surface] = o.geometry.getIndex().count / 3;
    return { drawn, shown, highlighted };
  }
}
