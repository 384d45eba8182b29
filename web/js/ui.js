// The page around the views: status line, error banner, section slider and readout, the table of
// loaded stacks, and file choosing / dropping.  No rendering and no parsing here.

const $ = (id) => document.getElementById(id);

export class Ui {
  constructor() {
    this.status = $('status');
    this.error = $('error');
    this.slider = $('section-slider');
    this.index = $('section-index');
    this.offset = $('section-offset');
    this.contours = $('section-contours');
    this.breakdown = $('section-breakdown');
    this.statsBody = $('stats-body');
    this.fileInput = $('file-input');
  }

  setStatus(text) {
    this.status.textContent = text;
  }

  showError(message) {
    this.error.textContent = message;
    this.error.hidden = false;
  }

  clearError() {
    this.error.textContent = '';
    this.error.hidden = true;
  }

  setStacks(stacks) {
    const rows = stacks.map((s) => {
      const tr = document.createElement('tr');
      const name = document.createElement('td');
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = s.color;
      name.append(swatch, s.label);
      tr.append(name);
      for (const n of [s.sectionCount, s.contourCount, s.pointCount]) {
        const td = document.createElement('td');
        td.textContent = n.toLocaleString('en-US');
        tr.append(td);
      }
      return tr;
    });
    if (!rows.length) {
      const tr = document.createElement('tr');
      tr.innerHTML = '<td colspan="4">No contour stack loaded yet.</td>';
      rows.push(tr);
    }
    this.statsBody.replaceChildren(...rows);
    const n = stacks.length ? stacks[0].sectionCount : 0;
    this.slider.min = 0;
    this.slider.max = Math.max(0, n - 1);
    this.slider.disabled = n === 0;
  }

  // section: {index, offset, contours} or null.
  setSection(section) {
    if (!section) {
      this.index.textContent = '–';
      this.offset.textContent = '–';
      this.contours.textContent = '0';
      this.breakdown.textContent = '';
      return;
    }
    this.slider.value = String(section.index);
    this.index.textContent = `${section.index + 1} / ${section.count}`;
    this.offset.textContent = section.offset.toFixed(2);
    this.contours.textContent = String(section.contours);
    // Per stack when there are several ("pial 7, white 8"; "white –" when it has no section here).
    this.breakdown.textContent =
      section.perStack.length > 1
        ? `(${section.perStack.map((p) => `${p.name} ${p.index >= 0 ? p.contours : '–'}`).join(', ')})`
        : '';
  }

  onSection(callback) {
    this.slider.addEventListener('input', () => callback(Number(this.slider.value)));
    window.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLInputElement && e.target !== this.slider) return;
      if (e.key === 'PageUp' || e.key === 'PageDown') {
        e.preventDefault();
        callback(Number(this.slider.value) + (e.key === 'PageUp' ? 1 : -1));
      }
    });
  }

  // callback(files: File[]) for chosen or dropped files.
  onFiles(callback) {
    this.fileInput.addEventListener('change', () => {
      const files = [...this.fileInput.files];
      this.fileInput.value = '';
      if (files.length) callback(files);
    });
    const body = document.body;
    body.addEventListener('dragover', (e) => {
      e.preventDefault();
      body.classList.add('dragging');
    });
    body.addEventListener('dragleave', () => body.classList.remove('dragging'));
    body.addEventListener('drop', (e) => {
      e.preventDefault();
      body.classList.remove('dragging');
      const files = [...(e.dataTransfer?.files ?? [])];
      if (files.length) callback(files);
    });
  }
}
