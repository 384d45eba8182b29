// The neurons in the drawers (issue 18; thesis I, "a drawer ... can be opened as a file and its population
// of neurons visualized"): the drawer tree of `brainforest neurons assign|place` (DIR4/index.json and one
// fe-NNNNNN.swc per element; docs/formats.md "Drawer tree") read on demand by the neuron worker, and the
// cells of an open drawer drawn in it as line segments coloured by SWC type, moved with the drawer when
// the model view pulls it out (fe_model_view.js).  Only the open drawer's files are fetched: a tree of a
// million cells is never loaded whole.
//
// API (window.brainforest, main.js): drawerNeurons(fe) -> {neurons, points, segments, ms} (ms: fetch,
// parse and draw of that element's file; {neurons: 0, ...} for an element without one), and
// stats().neurons.
import * as THREE from 'three';

import { WorkerClient } from './worker_client.js';

// SWC types: 1 soma, 2 axon, 3 basal dendrite, 4 apical dendrite, others (custom) grey.
const kTypeColors = {
  1: new THREE.Color(1.0, 1.0, 1.0),
  2: new THREE.Color(0.3, 0.55, 1.0),
  3: new THREE.Color(0.2, 0.9, 0.35),
  4: new THREE.Color(1.0, 0.35, 0.3),
};
const kOtherColor = new THREE.Color(0.6, 0.6, 0.6);

export class DrawerNeurons {
  // layer: FeModelLayer or null (no WebGL); workerDied(message): the page shows it.
  constructor({ layer, ui, workerDied = () => {} }) {
    this.layer = layer;
    this.ui = ui;
    this.workerDied = workerDied;
    this.worker = null;
    this.index = null; // {url, elements, cells, files, counts, fileOf: Map}
    this.shown = null; // {elements, neurons, points, segments}
    this.lines = null;
    this.cache = new Map(); // element id -> parsed drawer file (the open drawer's)
    this.lastMs = null;
  }

  #call(op, args) {
    this.worker ??= new WorkerClient(new URL('./neuron_worker.js', import.meta.url), {
      name: 'the neuron worker',
      onDied: (message) => this.workerDied(message),
    });
    return this.worker.request({ op, ...args });
  }

  // Reads DIR4/index.json (url); resolves to its counts.  A failure leaves no index and rejects.
  async setIndex(url) {
    const absolute = new URL(url, location.href).href;
    this.index = null;
    this.cache.clear();
    this.show([]);
    const r = await this.#call('index', { url: absolute, label: url });
    this.index = { url: absolute, ...r, fileOf: new Map() };
    r.elements.forEach((fe, k) => this.index.fileOf.set(fe, k));
    return r.counts;
  }

  async #file(fe) {
    if (!this.index)
      throw new Error('drawerNeurons: no drawer tree loaded (out/neurons/index.json, or ?neurons=URL)');
    const k = this.index.fileOf.get(fe);
    if (k === undefined) return null;
    if (!this.cache.has(fe)) {
      const url = new URL(this.index.files[k], this.index.url).href;
      this.cache.set(fe, await this.#call('drawer', { url, label: this.index.files[k] }));
    }
    return this.cache.get(fe);
  }

  // The cells of element fe, fetched if needed and drawn (they replace what was shown).
  async drawerNeurons(fe) {
    const t0 = performance.now();
    for (const k of [...this.cache.keys()]) if (k !== fe) this.cache.delete(k);
    const f = await this.#file(fe);
    this.show(f ? [fe] : []);
    this.lastMs = performance.now() - t0;
    return {
      fe,
      neurons: f?.neurons ?? 0,
      points: f?.points ?? 0,
      segments: f?.segments ?? 0,
      typeCounts: f?.typeCounts ?? {},
      ms: this.lastMs,
    };
  }

  // The drawer's elements opened: their cells drawn in it; the files of other elements are forgotten.
  async openDrawer(elements) {
    if (!this.index) return null;
    const t0 = performance.now();
    const withFiles = elements.filter((fe) => this.index.fileOf.has(fe));
    for (const fe of [...this.cache.keys()]) if (!withFiles.includes(fe)) this.cache.delete(fe);
    for (const fe of withFiles) await this.#file(fe);
    this.show(withFiles);
    // Frame the pulled-out drawer with its cells: a drawer is millimetres across in a model of centimetres.
    if (this.lines) {
      const box = new THREE.Box3().setFromObject(this.lines);
      if (this.layer.drawer) box.union(new THREE.Box3().setFromObject(this.layer.drawer));
      this.layer.scene.fit(box);
      this.layer.scene.render();
    }
    this.lastMs = performance.now() - t0;
    return { ...this.shown, ms: this.lastMs };
  }

  closeDrawer() {
    this.show([]);
  }

  // Draws the cached files of `elements` as one LineSegments, at the open drawer's offset.
  show(elements) {
    const files = elements.map((fe) => this.cache.get(fe)).filter(Boolean);
    const segments = files.reduce((n, f) => n + f.segments, 0);
    this.shown = {
      elements: [...elements],
      neurons: files.reduce((n, f) => n + f.neurons, 0),
      points: files.reduce((n, f) => n + f.points, 0),
      segments,
    };
    if (this.lines) {
      this.lines.geometry.dispose();
      this.lines.material.dispose();
      this.lines.removeFromParent();
      this.lines = null;
    }
    if (!this.layer || !segments) {
      this.layer?.scene.render();
      return;
    }
    const positions = new Float32Array(6 * segments);
    const colors = new Float32Array(6 * segments);
    let s = 0;
    for (const f of files) {
      positions.set(f.positions, 6 * s);
      for (let i = 0; i < f.segments; ++i) {
        const c = kTypeColors[f.types[i]] ?? kOtherColor;
        colors.set([c.r, c.g, c.b, c.r, c.g, c.b], 6 * (s + i));
      }
      s += f.segments;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    this.lines = new THREE.LineSegments(
      g,
      new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false }),
    );
    this.lines.name = 'fe-model:neurons';
    this.lines.renderOrder = 3;
    // In the pulled-out drawer when one is open, else where the cells are.
    if (this.layer.drawer) this.lines.position.copy(this.layer.drawer.position);
    this.layer.group.add(this.lines);
    this.layer.scene.render();
  }

  stats() {
    return {
      index: this.index
        ? { url: this.index.url, command: this.index.command, counts: this.index.counts }
        : null,
      shown: this.shown,
      drawn: this.lines ? this.lines.geometry.getAttribute('position').count / 2 : 0,
      lastMs: this.lastMs,
    };
  }
}

// The drawer tree beside a model (DIR/model/model.json -> DIR/neurons/index.json), if the server has it.
export async function findNeuronsNextTo(modelUrl) {
  const url = new URL('../neurons/index.json', new URL(modelUrl, location.href)).href;
  try {
    const r = await fetch(url, { method: 'HEAD', cache: 'no-cache' });
    return r.ok ? url : null;
  } catch {
    return null; // unreachable: no drawer tree
  }
}
