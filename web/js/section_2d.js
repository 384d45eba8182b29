// The 2-D side-by-side view of a section of the finite-element model (issue 17 item 5; the thesis's
// serial sections of the chest of drawers, Figure 33): the cut's polygons (one loop or more per element,
// from the model worker's ElementModel.section, the numbers of `brainforest section`) filled in the
// plane's own 2-D coordinates, coloured by gyrus (the colours of the 3-D section) or by element, with mm
// axes, a 10 mm scale bar and the plane's description ("coronal y = 12.0 mm").  A canvas 2D: a section
// of the whole model is ~10^3 loops of ~50 points, one path each, drawn in milliseconds.
//
// Plane coordinates: the frame of section_view.js's cutFrame about the plane's point nearest the world
// origin (offset x normal): for a coronal plane (normal +y) u = x (right) and v = z (up), so the axes
// read world x and z in mm.  The scale is fixed by the model's bounding box seen in that frame, so that
// stepping the plane keeps sizes comparable, as the contour section view does.
import { gyrusRgb } from './fe_model_geometry.js';
import { cutFrame } from './section_view.js';

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

// three.js draws the 3-D section's vertex colours (gyrusRgb, linear) encoded to sRGB on output; the
// canvas takes sRGB, so the same encoding gives the same colours on screen.
const srgb = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);
const cssOf = (rgb) => `rgb(${rgb.map((c) => Math.round(255 * srgb(c))).join(', ')})`;

// "coronal y = 12.0 mm" for the planes normal to an axis, else the plane's equation.
export function describePlane(normal, offset) {
  const names = [
    ['sagittal', 'x'],
    ['coronal', 'y'],
    ['axial', 'z'],
  ];
  for (let a = 0; a < 3; ++a)
    if (Math.abs(Math.abs(normal[a]) - 1) < 1e-12)
      return `${names[a][0]} ${names[a][1]} = ${(normal[a] * offset).toFixed(1)} mm`;
  const n = normal.map((x) => x.toFixed(3)).join(', ');
  return `plane n · x = ${offset.toFixed(2)} mm, n = (${n})`;
}

// Axis names of the 2-D frame: world axes when u and v are ones.
function axisName(axis, fallback) {
  for (let a = 0; a < 3; ++a)
    if (Math.abs(Math.abs(axis[a]) - 1) < 1e-12) return `${axis[a] < 0 ? '−' : ''}${'xyz'[a]}`;
  return fallback;
}

// A tick step of 1, 2 or 5 x 10^k mm giving about `count` ticks over `span` mm.
function tickStep(span, count) {
  const raw = span / count;
  const k = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * k >= raw) return m * k;
  return 10 * k;
}

export class ModelSection2d {
  // canvas: the view's <canvas>; title: an element for the plane's description; onPick(pick): a click,
  // with {u, v, point: [x, y, z]} in plane and world mm.
  constructor({ canvas, title, onPick = () => {} }) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.title = title;
    this.onPick = onPick;
    this.box = null; // the model's {min, max}
    this.gyrusOf = () => 0;
    this.colorBy = 'gyrus';
    this.cut = null; // {frame, normal, offset, polygons: [{element, gyrus, points (u v ...)}], area_mm2, ...}
    this.marker = null; // the last pick's {u, v}
    this.transform = null; // plane mm -> canvas CSS px: x = x0 + s u, y = y0 - s v
    this.drawMs = 0;
    new ResizeObserver(() => this.draw()).observe(canvas);
    canvas.addEventListener('click', (e) => {
      const p = this.fromClient(e.clientX, e.clientY);
      if (p) this.onPick(p);
    });
  }

  setModel(box, gyrusOf) {
    this.box = box;
    this.gyrusOf = gyrusOf;
    this.cut = null;
    this.marker = null;
    this.draw();
  }

  setColorBy(by) {
    if (by !== 'gyrus' && by !== 'element')
      throw new Error(`sectionView: colour by 'gyrus' or 'element', got ${JSON.stringify(by)}`);
    this.colorBy = by;
    this.draw();
  }

  // section: the worker's cut {polygons: {points, starts, element}, normal (unit), offset, area_mm2,
  // elements}.  The polygons are projected once here.
  set(section) {
    const { points, starts, element } = section.polygons;
    const normal = section.normal;
    const frame = cutFrame({ point: normal.map((x) => x * section.offset), normal });
    // The frame and the points as scalars and one array of plane coordinates for the whole cut (each polygon's
    // a view of it): on a 10^5-element model's ~3,600 polygons the per-point arrays of a first version made
    // this, with the garbage they left, the largest part of the page's task for a slice step
    // (tools/bench/drawers.mjs, a CPU profile).
    const [ox, oy, oz] = frame.origin,
      [ux, uy, uz] = frame.u,
      [vx, vy, vz] = frame.v;
    const total = starts[element.length] ?? 0;
    const all = new Float64Array(2 * total);
    for (let i = 0; i < total; ++i) {
      const dx = points[3 * i] - ox,
        dy = points[3 * i + 1] - oy,
        dz = points[3 * i + 2] - oz;
      all[2 * i] = dx * ux + dy * uy + dz * uz;
      all[2 * i + 1] = dx * vx + dy * vy + dz * vz;
    }
    const polygons = new Array(element.length);
    let area = 0;
    for (let p = 0; p < element.length; ++p) {
      const a = starts[p],
        n = starts[p + 1] - a;
      const uv = all.subarray(2 * a, 2 * (a + n));
      // Shoelace.  The loops are counter-clockwise seen from the normal's side; the frame has u x v = -n
      // (coronal: x right, z up, seen from behind), so they run clockwise in (u, v).
      let twice = 0;
      for (let i = 0; i < n; ++i) {
        const j = i + 1 < n ? i + 1 : 0;
        twice += uv[2 * i] * uv[2 * j + 1] - uv[2 * j] * uv[2 * i + 1];
      }
      area -= twice / 2;
      polygons[p] = { element: element[p], gyrus: this.gyrusOf(element[p]), points: uv };
    }
    this.cut = {
      frame,
      normal: [...normal],
      offset: section.offset,
      description: describePlane(normal, section.offset),
      polygons,
      area_mm2: area,
      coreArea_mm2: section.area_mm2,
      elements: section.elements.length,
    };
    this.marker = null;
    this.draw();
  }

  clear() {
    this.cut = null;
    this.marker = null;
    this.draw();
  }

  // The 3-D point of plane coordinates (u, v).
  toWorld(u, v) {
    const { origin: o, u: U, v: V } = this.cut.frame;
    return [0, 1, 2].map((a) => o[a] + u * U[a] + v * V[a]);
  }

  // Plane mm -> client px, and back (null without a section).
  toClient(u, v) {
    if (!this.cut || !this.transform) return null;
    const r = this.canvas.getBoundingClientRect();
    const t = this.transform;
    return { x: r.left + t.x0 + t.s * u, y: r.top + t.y0 - t.s * v };
  }

  fromClient(clientX, clientY) {
    if (!this.cut || !this.transform) return null;
    const r = this.canvas.getBoundingClientRect();
    const t = this.transform;
    const u = (clientX - r.left - t.x0) / t.s,
      v = -(clientY - r.top - t.y0) / t.s;
    return { u, v, point: this.toWorld(u, v) };
  }

  setMarker(uv) {
    this.marker = uv;
    this.draw();
  }

  // The plane-frame bounds the scale is fixed by: the model's box corners, else the polygons'.
  #extent() {
    const { frame } = this.cut;
    let [umin, vmin, umax, vmax] = [Infinity, Infinity, -Infinity, -Infinity];
    const add = (u, v) => {
      umin = Math.min(umin, u);
      umax = Math.max(umax, u);
      vmin = Math.min(vmin, v);
      vmax = Math.max(vmax, v);
    };
    if (this.box) {
      for (let k = 0; k < 8; ++k) {
        const c = [0, 1, 2].map((a) => ((k >> a) & 1 ? this.box.max[a] : this.box.min[a]) - frame.origin[a]);
        add(dot(c, frame.u), dot(c, frame.v));
      }
    } else {
      for (const p of this.cut.polygons)
        for (let i = 0; i < p.points.length; i += 2) add(p.points[i], p.points[i + 1]);
    }
    if (!(umax > umin)) [umin, umax] = [umin - 1, umin + 1];
    if (!(vmax > vmin)) [vmin, vmax] = [vmin - 1, vmin + 1];
    return { umin, umax, vmin, vmax };
  }

  // What the panel shows, for the test API (main.js sectionView()).
  view() {
    if (!this.cut) return null;
    const c = this.cut;
    return {
      description: c.description,
      normal: [...c.normal],
      offset: c.offset,
      frame: { origin: [...c.frame.origin], u: [...c.frame.u], v: [...c.frame.v] },
      axes: { u: axisName(c.frame.u, 'u'), v: axisName(c.frame.v, 'v') },
      colorBy: this.colorBy,
      polygons: c.polygons.map((p) => ({ element: p.element, gyrus: p.gyrus, points: Array.from(p.points) })),
      area_mm2: c.area_mm2,
      coreArea_mm2: c.coreArea_mm2,
      elements: c.elements,
      marker: this.marker ? { ...this.marker } : null,
      pxPerMm: this.transform?.s ?? null,
      drawMs: this.drawMs,
    };
  }

  draw() {
    const t0 = performance.now();
    const { canvas, ctx } = this;
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth,
      h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#000';
    ctx.fillRect(0, 0, w, h);
    if (this.title) this.title.textContent = this.cut ? this.cut.description : 'No section yet';
    if (!this.cut || w < 40 || h < 40) {
      this.transform = null;
      return;
    }
    const e = this.#extent();
    const margin = { left: 48, right: 16, top: 28, bottom: 36 };
    const s = Math.min(
      (w - margin.left - margin.right) / (e.umax - e.umin),
      (h - margin.top - margin.bottom) / (e.vmax - e.vmin),
    );
    // Centred in the drawing area.
    const x0 = margin.left + (w - margin.left - margin.right - s * (e.umax - e.umin)) / 2 - s * e.umin;
    const y0 = margin.top + (h - margin.top - margin.bottom - s * (e.vmax - e.vmin)) / 2 + s * e.vmax;
    this.transform = { x0, y0, s };
    const X = (u) => x0 + s * u,
      Y = (v) => y0 - s * v;
    // One path per colour filled once, then every outline stroked once: a fill and a stroke per polygon were
    // ~7,000 canvas calls for a 10^5-element model's section, a large part of the page's task for a slice
    // step (tools/bench/drawers.mjs, a CPU profile).  The polygons do not overlap, so a colour's union fills
    // as its polygons one by one did; the outlines now lie wholly over the fills.
    const byColor = new Map();
    for (const p of this.cut.polygons) {
      const key = this.colorBy === 'element' ? p.element : p.gyrus;
      let c = byColor.get(key);
      if (!c) byColor.set(key, (c = []));
      c.push(p.points);
    }
    // Each loop closed by a line back to its first point, not closePath: in a path of thousands of loops
    // Chromium's closePath took time growing with the path (~1 s a section in a CPU profile); a fill closes
    // its subpaths by itself.
    const trace = (pts) => {
      ctx.moveTo(X(pts[0]), Y(pts[1]));
      for (let i = 2; i < pts.length; i += 2) ctx.lineTo(X(pts[i]), Y(pts[i + 1]));
      ctx.lineTo(X(pts[0]), Y(pts[1]));
    };
    for (const [key, list] of byColor) {
      ctx.beginPath();
      for (const pts of list) if (pts.length) trace(pts);
      ctx.fillStyle = cssOf(gyrusRgb(key));
      ctx.fill();
    }
    ctx.beginPath();
    for (const p of this.cut.polygons) if (p.points.length) trace(p.points);
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 0.75;
    ctx.stroke();
    this.#axes(ctx, e, X, Y, w, h);
    if (this.marker) {
      const mx = X(this.marker.u),
        my = Y(this.marker.v);
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(mx - 7, my);
      ctx.lineTo(mx + 7, my);
      ctx.moveTo(mx, my - 7);
      ctx.lineTo(mx, my + 7);
      ctx.stroke();
    }
    this.drawMs = performance.now() - t0;
  }

  // mm ticks along the bottom (u) and left (v) of the model's extent, and a 10 mm scale bar.
  #axes(ctx, e, X, Y, w, h) {
    const axes = { u: axisName(this.cut.frame.u, 'u'), v: axisName(this.cut.frame.v, 'v') };
    ctx.strokeStyle = '#888';
    ctx.fillStyle = '#bbb';
    ctx.lineWidth = 1;
    ctx.font = '11px sans-serif';
    const bottom = Y(e.vmin) + 6,
      left = X(e.umin) - 6;
    ctx.beginPath();
    ctx.moveTo(X(e.umin), bottom);
    ctx.lineTo(X(e.umax), bottom);
    ctx.moveTo(left, Y(e.vmin));
    ctx.lineTo(left, Y(e.vmax));
    ctx.stroke();
    const du = tickStep(e.umax - e.umin, 6);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (let u = Math.ceil(e.umin / du) * du; u <= e.umax + 1e-9; u += du) {
      ctx.beginPath();
      ctx.moveTo(X(u), bottom);
      ctx.lineTo(X(u), bottom + 4);
      ctx.stroke();
      ctx.fillText(String(Math.round(u * 100) / 100), X(u), bottom + 5);
    }
    ctx.fillText(`${axes.u} (mm)`, Math.min(w - 30, X(e.umax)), bottom + 17);
    const dv = tickStep(e.vmax - e.vmin, 6);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let v = Math.ceil(e.vmin / dv) * dv; v <= e.vmax + 1e-9; v += dv) {
      ctx.beginPath();
      ctx.moveTo(left, Y(v));
      ctx.lineTo(left - 4, Y(v));
      ctx.stroke();
      ctx.fillText(String(Math.round(v * 100) / 100), left - 6, Y(v));
    }
    ctx.textAlign = 'left';
    ctx.textBaseline = 'top';
    ctx.fillText(`${axes.v} (mm)`, 4, 4);
    // Scale bar, top right.
    const bar = 10 * (X(1) - X(0));
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(w - 12 - bar, 14);
    ctx.lineTo(w - 12, 14);
    ctx.stroke();
    ctx.fillStyle = '#fff';
    ctx.textAlign = 'right';
    ctx.fillText('10 mm', w - 12, 18);
  }
}
