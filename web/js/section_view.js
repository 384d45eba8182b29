// The 2D section view (the thesis's sectional viewing): the contours of the current section of
// every stack, drawn in the first stack's section coordinates (u right, v up, millimetres) with
// even-odd filling so that holes show as holes, and a 10 mm scale bar.  The scale is fixed for a
// stack set, so sizes compare between sections while the slider moves.
//
// A cut of the surfaces (surfaces.js slice) is drawn here too: over the stacks' section when its
// plane is the stacks' section plane (the contours a surface was rebuilt from lie on its cut), or
// alone, in its own plane's coordinates at a scale fixed by the surfaces' bounding box, when no
// stack is shown.
const kCutColors = { pial: '#f0a35e', white: '#8fc7ff' };
const kCutPalette = ['#e38ad6', '#9be07b', '#f5e26b', '#7fe0d8'];

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (a) => {
  const l = Math.hypot(...a);
  return a.map((x) => x / l);
};

// In-plane axes of a cut with unit normal n: for a coronal cut (n = y) u = x (right) and v = z (up).
export function cutFrame({ point, normal }) {
  const helper = Math.abs(normal[2]) < 0.9 ? [0, 0, 1] : [0, 1, 0];
  const u = normalize(cross(normal, helper));
  const v = cross(u, normal);
  return { origin: point, u, v, normal };
}

export class SectionView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.stacks = [];
    this.projected = [];
    this.bounds = null;
    this.section = null;
    this.cut = null;
    this.cutBox = null;
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  // cut: {plane: {point, normal}, polylines: [{surface, closed, points: [[x, y, z]...]}]} or null;
  // box: {min: [3], max: [3]} of the surfaces (fixes the scale of a cut shown alone).
  setCut(cut, box) {
    this.cut = cut;
    this.cutBox = box;
    this.draw();
  }

  cutColor(name) {
    if (kCutColors[name]) return kCutColors[name];
    const names = [...new Set(this.cut.polylines.map((p) => p.surface))];
    return kCutPalette[names.indexOf(name) % kCutPalette.length];
  }

  drawCut(ctx, frame, X, Y, dpr) {
    const { origin: o, u, v } = frame;
    for (const p of this.cut.polylines) {
      ctx.beginPath();
      p.points.forEach((q, i) => {
        const d = [q[0] - o[0], q[1] - o[1], q[2] - o[2]];
        const [x, y] = [X(dot(d, u)), Y(dot(d, v))];
        if (i === 0) ctx.moveTo(x, y);
        else ctx.lineTo(x, y);
      });
      if (p.closed) ctx.closePath();
      ctx.strokeStyle = this.cutColor(p.surface);
      ctx.lineWidth = 1.5 * dpr;
      ctx.setLineDash(this.bounds && this.section ? [4 * dpr, 3 * dpr] : []);
      ctx.stroke();
      ctx.setLineDash([]);
    }
  }

  // The cut shown alone: its plane's frame, bounds of the surfaces' box corners in it.
  cutAlone() {
    const frame = cutFrame(this.cut.plane);
    const b = this.cutBox;
    let [umin, vmin, umax, vmax] = [Infinity, Infinity, -Infinity, -Infinity];
    for (let k = 0; k < 8; ++k) {
      const c = [0, 1, 2].map((a) => ((k >> a) & 1 ? b.max[a] : b.min[a]) - frame.origin[a]);
      const [pu, pv] = [dot(c, frame.u), dot(c, frame.v)];
      [umin, umax, vmin, vmax] = [
        Math.min(umin, pu),
        Math.max(umax, pu),
        Math.min(vmin, pv),
        Math.max(vmax, pv),
      ];
    }
    return { frame, bounds: { umin, umax, vmin, vmax } };
  }

  setStacks(stacks) {
    this.stacks = stacks;
    this.projected = [];
    this.bounds = null;
    if (!stacks.length) return this.draw();
    const f = stacks[0].frame;
    let [umin, vmin, umax, vmax] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const stack of stacks) {
      const p = stack.geometry.points;
      const uv = new Float32Array((p.length / 3) * 2);
      for (let i = 0, j = 0; i < p.length; i += 3, j += 2) {
        const dx = p[i] - f.origin[0];
        const dy = p[i + 1] - f.origin[1];
        const dz = p[i + 2] - f.origin[2];
        const u = dx * f.u[0] + dy * f.u[1] + dz * f.u[2];
        const v = dx * f.v[0] + dy * f.v[1] + dz * f.v[2];
        uv[j] = u;
        uv[j + 1] = v;
        if (u < umin) umin = u;
        if (u > umax) umax = u;
        if (v < vmin) vmin = v;
        if (v > vmax) vmax = v;
      }
      this.projected.push(uv);
    }
    if (umin <= umax) this.bounds = { umin, umax, vmin, vmax };
    this.draw();
  }

  setSection(section) {
    this.section = section;
    this.draw();
  }

  draw() {
    const canvas = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) [canvas.width, canvas.height] = [w, h];
    const ctx = this.ctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#000';
    ctx.fillRect(0, 0, w, h);
    ctx.font = `${12 * dpr}px system-ui, sans-serif`;
    const stacksShown = Boolean(this.bounds && this.section);
    if (!stacksShown && !(this.cut && this.cutBox)) {
      ctx.fillStyle = '#9aa3ad';
      ctx.fillText('No section to show.', 10 * dpr, 20 * dpr);
      return;
    }
    const alone = stacksShown ? null : this.cutAlone();
    const b = alone ? alone.bounds : this.bounds;
    const margin = 24 * dpr;
    const scale = Math.min(
      (w - 2 * margin) / Math.max(b.umax - b.umin, 1e-6),
      (h - 2 * margin) / Math.max(b.vmax - b.vmin, 1e-6),
    );
    const ox = (w - scale * (b.umax - b.umin)) / 2 - scale * b.umin;
    const oy = (h + scale * (b.vmax - b.vmin)) / 2 + scale * b.vmin;
    const X = (u) => ox + scale * u;
    const Y = (v) => oy - scale * v;

    if (alone) {
      this.drawCut(ctx, alone.frame, X, Y, dpr);
      const n = this.cut.plane.normal;
      const offset = dot(n, this.cut.plane.point);
      this.drawScale(
        ctx,
        w,
        h,
        margin,
        scale,
        dpr,
        `cut ${offset.toFixed(2)} mm along (${n.map((c) => c.toFixed(2)).join(', ')})`,
      );
      return;
    }
    this.stacks.forEach((stack, s) => {
      const k = this.section.perStack[s]?.index ?? -1;
      if (k < 0) return;
      const uv = this.projected[s];
      const start = stack.geometry.contourStart;
      const [first, last] = stack.contoursOf(k);
      ctx.beginPath();
      for (let c = first; c < last; ++c) {
        for (let i = start[c]; i < start[c + 1]; ++i) {
          if (i === start[c]) ctx.moveTo(X(uv[2 * i]), Y(uv[2 * i + 1]));
          else ctx.lineTo(X(uv[2 * i]), Y(uv[2 * i + 1]));
        }
        ctx.closePath();
      }
      ctx.globalAlpha = 0.25;
      ctx.fillStyle = stack.color;
      ctx.fill('evenodd');
      ctx.globalAlpha = 1;
      ctx.strokeStyle = stack.color;
      ctx.lineWidth = 1.5 * dpr;
      ctx.stroke();
    });

    // The surfaces' cut (dashed) when it is parallel to the sections and nearer this section than
    // any other (within half the section spacing).
    const f = this.stacks[0].frame;
    let caption = `offset ${this.section.offset.toFixed(2)} mm`;
    if (this.cut && Math.abs(dot(this.cut.plane.normal, f.normal)) > 1 - 1e-9) {
      const offset = dot(
        [0, 1, 2].map((a) => this.cut.plane.point[a] - f.origin[a]),
        f.normal,
      );
      if (Math.abs(offset - this.section.offset) <= this.stacks[0].matchTolerance()) {
        this.drawCut(ctx, f, X, Y, dpr);
        caption += `, surface cut at ${offset.toFixed(2)} mm (dashed)`;
      }
    }
    this.drawScale(ctx, w, h, margin, scale, dpr, caption);
  }

  // 10 mm scale bar and a caption (the section's offset).
  drawScale(ctx, w, h, margin, scale, dpr, caption) {
    ctx.fillStyle = '#e4e7eb';
    ctx.strokeStyle = '#e4e7eb';
    ctx.lineWidth = 2 * dpr;
    ctx.beginPath();
    ctx.moveTo(margin, h - margin / 2);
    ctx.lineTo(margin + 10 * scale, h - margin / 2);
    ctx.stroke();
    ctx.fillText('10 mm', margin, h - margin / 2 - 4 * dpr);
    ctx.fillText(caption, margin, margin - 6 * dpr);
  }
}
