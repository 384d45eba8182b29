// The 2D section view (the thesis's sectional viewing): the contours of the current section of
// every stack, drawn in the first stack's section coordinates (u right, v up, millimetres) with
// even-odd filling so that holes show as holes, and a 10 mm scale bar.  The scale is fixed for a
// stack set, so sizes compare between sections while the slider moves.

export class SectionView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.stacks = [];
    this.projected = [];
    this.bounds = null;
    this.section = null;
    new ResizeObserver(() => this.draw()).observe(canvas);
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
    if (!this.bounds || !this.section) {
      ctx.fillStyle = '#9aa3ad';
      ctx.fillText('No section to show.', 10 * dpr, 20 * dpr);
      return;
    }
    const b = this.bounds;
    const margin = 24 * dpr;
    const scale = Math.min(
      (w - 2 * margin) / Math.max(b.umax - b.umin, 1e-6),
      (h - 2 * margin) / Math.max(b.vmax - b.vmin, 1e-6),
    );
    const ox = (w - scale * (b.umax - b.umin)) / 2 - scale * b.umin;
    const oy = (h + scale * (b.vmax - b.vmin)) / 2 + scale * b.vmin;
    const X = (u) => ox + scale * u;
    const Y = (v) => oy - scale * v;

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

    // 10 mm scale bar and the section's offset.
    ctx.fillStyle = '#e4e7eb';
    ctx.strokeStyle = '#e4e7eb';
    ctx.lineWidth = 2 * dpr;
    ctx.beginPath();
    ctx.moveTo(margin, h - margin / 2);
    ctx.lineTo(margin + 10 * scale, h - margin / 2);
    ctx.stroke();
    ctx.fillText('10 mm', margin, h - margin / 2 - 4 * dpr);
    ctx.fillText(`offset ${this.section.offset.toFixed(2)} mm`, margin, margin - 6 * dpr);
  }
}
