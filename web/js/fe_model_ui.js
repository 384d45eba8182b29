// The finite-element model's panel (issue 17): the hierarchy hemisphere -> lobe -> gyrus -> macro
// element -> element as a tree of <details> with element counts (a gyrus's MEs and an ME's elements
// are listed when opened: a whole model has ~10^5 elements), a search box over lobe, gyrus and ME
// names, the selection's path, volume and quality, the drawer (rings, open / close) and the coronal
// section in the thesis's 2 mm steps.  DOM only: the controller (fe_model.js) does the work.
const $ = (id) => document.getElementById(id);
const kMaxResults = 50;

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  Object.assign(e, props);
  e.append(...children);
  return e;
}

export class FeModelPanel {
  constructor() {
    this.root = $('fe-panel');
    this.summary = $('fe-summary');
    this.tree = $('fe-tree');
    this.search = $('fe-search');
    this.results = $('fe-search-results');
    this.info = $('fe-selection');
    this.rings = $('fe-rings');
    this.drawerButton = $('fe-open-drawer');
    this.closeButton = $('fe-close-drawer');
    this.drawerInfo = $('fe-drawer');
    this.slider = $('fe-slice');
    this.sliceOffset = $('fe-slice-offset');
    this.sectionInfo = $('fe-section-readout');
    this.hierarchy = null;
  }

  // handlers: {select(path), openDrawer(rings), closeDrawer(), slice(y), step(direction)}
  wire(handlers) {
    this.handlers = handlers;
    this.search.addEventListener('input', () => this.#search(this.search.value));
    this.drawerButton.addEventListener('click', () => handlers.openDrawer(Number(this.rings.value)));
    this.closeButton.addEventListener('click', () => handlers.closeDrawer());
    this.slider.addEventListener('input', () => handlers.slice(Number(this.slider.value)));
    $('fe-slice-prev').addEventListener('click', () => this.#nudge(-1));
    $('fe-slice-next').addEventListener('click', () => this.#nudge(1));
    // Sequential access: arrows step across the u and v faces, [ and ] across w (white / pial).
    const keys = { ArrowLeft: '-u', ArrowRight: '+u', ArrowDown: '-v', ArrowUp: '+v', '[': '-w', ']': '+w' };
    window.addEventListener('keydown', (e) => {
      if (this.root.hidden || e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement)
        return;
      const d = keys[e.key];
      if (!d) return;
      e.preventDefault();
      handlers.step(d);
    });
  }

  #nudge(steps) {
    this.slider.value = String(Number(this.slider.value) + steps * Number(this.slider.step));
    this.handlers.slice(Number(this.slider.value));
  }

  setHierarchy(h) {
    this.hierarchy = h;
    this.root.hidden = false;
    const c = h.counts;
    this.summary.textContent = `(${h.hemisphere}: ${c.lobes} lobes, ${c.gyri} gyri, ${c.macroElements} MEs, ${c.elements.toLocaleString('en-US')} elements)`;
    const hemisphere = el(
      'details',
      { open: true, className: 'fe-node' },
      el('summary', {}, `${h.hemisphere} hemisphere `, el('span', { className: 'count' }, `${c.elements}`)),
    );
    for (const lobe of h.lobes) {
      const lobeNode = el(
        'details',
        { className: 'fe-node' },
        this.#summary(lobe.name, lobe.elements, { lobe: lobe.name }),
      );
      for (const gyrus of lobe.gyri) {
        const gyrusNode = el(
          'details',
          { className: 'fe-node' },
          this.#summary(gyrus.name, gyrus.elements, { gyrus: gyrus.name }),
        );
        gyrusNode.addEventListener('toggle', () => this.#fillGyrus(gyrusNode, gyrus), { once: true });
        lobeNode.append(gyrusNode);
      }
      hemisphere.append(lobeNode);
    }
    this.tree.replaceChildren(hemisphere);
    this.#search(this.search.value);
  }

  setBounds(min, max) {
    // 2 mm coronal steps (the thesis's Figure 33), over the model's y extent.
    const lo = Math.floor(min / 2) * 2,
      hi = Math.ceil(max / 2) * 2;
    this.slider.min = String(lo);
    this.slider.max = String(hi);
    this.slider.step = '2';
    this.slider.value = String(Math.round((lo + hi) / 4) * 2);
    this.slider.disabled = false;
  }

  #summary(name, count, path) {
    const s = el(
      'summary',
      {},
      el('button', { type: 'button', className: 'link', textContent: name }),
      ' ',
      el('span', { className: 'count', textContent: String(count) }),
    );
    s.querySelector('button').addEventListener('click', (e) => {
      e.preventDefault();
      this.handlers.select(path);
    });
    return s;
  }

  #fillGyrus(node, gyrus) {
    gyrus.macroElements.forEach((me, k) => {
      const meNode = el(
        'details',
        { className: 'fe-node' },
        this.#summary(me.name, me.elements, { gyrus: gyrus.name, me: k + 1 }),
      );
      meNode.addEventListener(
        'toggle',
        () => {
          const list = el('div', { className: 'fe-elements' });
          for (let j = 1; j <= me.elements; ++j) {
            const b = el('button', {
              type: 'button',
              className: 'link',
              textContent: String(me.firstElement + j - 1),
              title: `element ${j} of ${me.name}`,
            });
            b.addEventListener('click', () => this.handlers.select({ gyrus: gyrus.name, me: k + 1, fe: j }));
            list.append(b, ' ');
          }
          meNode.append(list);
        },
        { once: true },
      );
      node.append(meNode);
    });
  }

  #search(text) {
    const q = text.trim().toLowerCase();
    if (!q || !this.hierarchy) return this.results.replaceChildren();
    const hits = [];
    for (const lobe of this.hierarchy.lobes) {
      if (lobe.name.toLowerCase().includes(q)) hits.push([`lobe ${lobe.name}`, { lobe: lobe.name }]);
      for (const g of lobe.gyri) {
        if (g.name.toLowerCase().includes(q)) hits.push([`gyrus ${g.name}`, { gyrus: g.name }]);
        g.macroElements.forEach((me, k) => {
          if (me.name.toLowerCase().includes(q)) hits.push([`ME ${me.name}`, { gyrus: g.name, me: k + 1 }]);
        });
      }
    }
    const items = hits.slice(0, kMaxResults).map(([label, path]) => {
      const b = el('button', { type: 'button', className: 'link', textContent: label });
      b.addEventListener('click', () => this.handlers.select(path));
      return el('li', {}, b);
    });
    if (hits.length > kMaxResults)
      items.push(el('li', { textContent: `… ${hits.length - kMaxResults} more` }));
    if (!hits.length) items.push(el('li', { textContent: 'no match' }));
    this.results.replaceChildren(...items);
  }

  setSelection(s) {
    if (!s) return (this.info.textContent = 'Select a part in the tree or click the model.');
    const parts = [`${s.hemisphere}`, s.lobe.name];
    if (s.gyrus) parts.push(s.gyrus.name);
    if (s.me) parts.push(`${s.me.name} (ME ${s.me.id})`);
    if (s.fe) parts.push(`FE ${s.fe.id} (#${s.fe.index} of the ME)`);
    let text = parts.join(' → ');
    if (s.fe && s.fe.volume_mm3 != null)
      text += ` · ${s.fe.volume_mm3.toFixed(2)} mm³, scaled Jacobian ${s.fe.scaledJacobian?.toFixed(3) ?? '–'}`;
    else text += ` · ${s.elements} elements`;
    this.info.textContent = text;
    this.drawerButton.disabled = !s.fe;
  }

  setDrawer(d) {
    this.drawerInfo.textContent = d
      ? `Drawer of FE ${d.fe}, ${d.rings} ring(s): ${d.elements.length} elements (${d.ms.toFixed(0)} ms)`
      : '';
  }

  setSection(s) {
    // The readout names y: show it for coronal planes only (sliceModel takes any normal).
    const coronal = s && Math.abs(s.normal[1]) === 1 && s.normal[0] === 0 && s.normal[2] === 0;
    this.sliceOffset.textContent = coronal ? (s.normal[1] * s.offset).toFixed(1) : '–';
    this.sectionInfo.textContent = s
      ? `Section: ${s.area_mm2.toFixed(2)} mm² in ${s.elements} elements (${s.ms.toFixed(0)} ms)`
      : '';
  }
}
