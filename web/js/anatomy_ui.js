// The gyrus list: gyri grouped by lobe, each with its colour (color_maps.js gyrusColor, the label
// files' colours), a checkbox to show or hide it and its name as a button that frames it in the 3D
// view, and the lines toggle.  DOM only.
import { css, gyrusColor } from './color_maps.js';

const $ = (id) => document.getElementById(id);

export class AnatomyPanel {
  constructor() {
    this.panel = $('anatomy-panel');
    this.lobes = $('anatomy-lobes');
    this.summary = $('anatomy-summary');
    this.lines = $('anatomy-lines');
    this.rows = new Map(); // gyrus id -> {row, box}
    this.onToggle = () => {};
    this.onFind = () => {};
  }

  // anatomy: AnatomyController.anatomy() or null; hidden: Set of gyrus ids.
  setAnatomy(anatomy, hidden) {
    this.panel.hidden = !anatomy;
    this.rows.clear();
    if (!anatomy) return this.lobes.replaceChildren();
    const byId = new Map(anatomy.gyri.map((g) => [g.id, g]));
    this.summary.textContent = `(${anatomy.gyri.length} in ${anatomy.lobes.length} lobes)`;
    this.lobes.replaceChildren(
      ...anatomy.lobes.map((lobe) => {
        const details = document.createElement('details');
        details.open = true;
        details.dataset.lobe = lobe.name;
        const summary = document.createElement('summary');
        summary.textContent = lobe.name;
        const list = document.createElement('ul');
        list.className = 'gyrus-list';
        for (const id of lobe.gyri) {
          const g = byId.get(id);
          if (!g) continue;
          const li = document.createElement('li');
          li.dataset.gyrus = String(id);
          const box = document.createElement('input');
          box.type = 'checkbox';
          box.checked = !hidden.has(id);
          box.title = `show ${g.name}`;
          box.addEventListener('change', () => this.onToggle(id, box.checked));
          const swatch = document.createElement('span');
          swatch.className = 'swatch';
          swatch.style.background = css(gyrusColor(id));
          const find = document.createElement('button');
          find.type = 'button';
          find.className = 'gyrus-name';
          find.textContent = g.name;
          find.title = `${g.name}: pial ${g.area_mm2.pial.toFixed(0)} mm², white ${g.area_mm2.white.toFixed(0)} mm² (click to find it)`;
          find.addEventListener('click', () => this.onFind(id));
          li.append(box, swatch, find);
          list.append(li);
          this.rows.set(id, { row: li, box });
        }
        details.append(summary, list);
        return details;
      }),
    );
  }

  setVisible(id, visible) {
    const r = this.rows.get(id);
    if (r) r.box.checked = visible;
  }

  setFound(id) {
    for (const [k, r] of this.rows) r.row.classList.toggle('found', k === id);
  }

  // callbacks: toggle(id, visible), find(id), lines(visible)
  wire({ toggle, find, lines }) {
    this.onToggle = toggle;
    this.onFind = find;
    this.lines.addEventListener('change', () => lines(this.lines.checked));
  }
}
