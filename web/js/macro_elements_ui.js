// The macro-element panel: a summary (MEs, sides), the sides toggle, and the picked macro
// element: its name and id, gyrus and lobe, the neighbour across each side, the fit of its patch
// on each surface and the alignment of its parameterization before and after.  DOM only.
const $ = (id) => document.getElementById(id);

const mm = (x) => `${x.toFixed(2)} mm`;

export class MacroElementPanel {
  constructor() {
    this.panel = $('macro-panel');
    this.summary = $('macro-summary');
    this.sides = $('macro-sides');
    this.pick = $('macro-pick');
  }

  // stats: MacroElementController.stats() or null (no file: the panel is not offered).
  setMacroElements(stats) {
    this.panel.hidden = !stats;
    if (!stats) return;
    this.summary.textContent = `(${stats.macroElements} MEs, ${stats.sides} sides)`;
    this.sides.checked = stats.sidesVisible;
  }

  setSidesVisible(visible) {
    this.sides.checked = visible;
  }

  setMessage(text) {
    delete this.pick.dataset.id;
    this.pick.replaceChildren(text);
  }

  // info: MacroElementController.describe(id) or null.
  setPicked(info) {
    if (!info) return this.setMessage('Click the surface to pick a macro element.');
    this.pick.dataset.id = String(info.id);
    const row = (key, text) => {
      const div = document.createElement('div');
      div.dataset.key = key;
      const b = document.createElement('b');
      b.textContent = `${key}: `;
      div.append(b, text);
      return div;
    };
    const neighbours = info.neighbours
      .map((n, i) => `${i}: ${n === null ? 'border' : `${info.neighbourNames[i]} (${n})`}`)
      .join(', ');
    const fit = ['pial', 'white']
      .map(
        (s) =>
          `${s} ${mm(info.fit[s].p95_mm)} / ${mm(info.fit[s].max_mm)} (${info.fit[s].vertices} vertices)`,
      )
      .join('; ');
    this.pick.replaceChildren(
      row('macro element', `${info.name} (id ${info.id})`),
      row('gyrus', `${info.gyrusName ?? `gyrus ${info.gyrus}`} (${info.gyrus})`),
      row('lobe', `${info.lobeName ?? `lobe ${info.lobe}`} (${info.lobe})`),
      row('neighbours', neighbours),
      row('fit p95 / max', fit),
      row(
        'alignment',
        `${info.alignment_deg.before.toFixed(1)}° before, ${info.alignment_deg.after.toFixed(1)}° after`,
      ),
    );
  }

  // callbacks: sides(visible)
  wire({ sides }) {
    this.sides.addEventListener('change', () => sides(this.sides.checked));
  }
}
