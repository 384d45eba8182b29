// Module worker that reads a drawer tree (`brainforest neurons assign|place --out DIR4`; docs/formats.md
// "Drawer tree") for the viewer (issue 18): DIR4/index.json once, then an element's drawer file
// (fe-NNNNNN.swc) when its drawer is opened.  Both are fetched and parsed here, off the page's thread
// (issue 19: index.json of a million cells is tens of MB); the page gets flat typed arrays, transferred.
//
// Messages in:  {id, op: 'index', url}             (url absolute)
//               {id, op: 'drawer', url, label}     (the drawer file of one element)
// Messages out: index:  {elements: Int32Array (element ids with a file), cells: Int32Array (per file),
//                        files: [path relative to index.json], counts: {cells, elements, points, lobes,
//                        gyri, macroElements}, command}
//               drawer: parseDrawerSwc's result (swc_lines.js) and {bytes, ms}
import { parseDrawerSwc } from './swc_lines.js';
import { serve } from './worker_host.js';

async function fetchText(url, label) {
  let r;
  try {
    r = await fetch(url, { cache: 'no-cache' });
  } catch (e) {
    throw new Error(`${label}: could not fetch (${e.message})`);
  }
  if (!r.ok) throw new Error(`${label}: could not fetch (HTTP ${r.status})`);
  return r.text();
}

function checkIndex(json, label) {
  if (!json || json.format !== 'brainforest-drawers')
    throw new Error(`${label}: not a drawer index (format "brainforest-drawers" expected)`);
  if (json.version !== 1)
    throw new Error(`${label}: drawer index version ${json.version} (this viewer reads 1)`);
  if (!Array.isArray(json.elements)) throw new Error(`${label}: "elements" is not an array`);
  const n = json.elements.length;
  const elements = new Int32Array(n);
  const cells = new Int32Array(n);
  const files = new Array(n);
  json.elements.forEach((e, k) => {
    if (!Number.isInteger(e?.id) || typeof e.file !== 'string' || !Number.isInteger(e.cells))
      throw new Error(`${label}: elements[${k}] needs an integer id and cells and a file`);
    elements[k] = e.id;
    cells[k] = e.cells;
    files[k] = e.file;
  });
  return {
    elements,
    cells,
    files,
    command: json.command ?? null,
    counts: {
      cells: json.cells ?? 0,
      elements: n,
      points: json.points ?? 0,
      lobes: json.lobes?.length ?? 0,
      gyri: json.gyri?.length ?? 0,
      macroElements: json.macro_elements?.length ?? 0,
    },
  };
}

serve(async ({ op, url, label }) => {
  if (op === 'index') {
    const text = await fetchText(url, label ?? url);
    let json;
    try {
      json = JSON.parse(text);
    } catch (e) {
      throw new Error(`${label ?? url}: not JSON (${e.message})`);
    }
    return checkIndex(json, label ?? url);
  }
  if (op === 'drawer') {
    const t0 = performance.now();
    const text = await fetchText(url, label ?? url);
    const parsed = parseDrawerSwc(text, label ?? url);
    return { ...parsed, bytes: text.length, ms: performance.now() - t0 };
  }
  throw new Error(`neuron worker: unknown op ${op}`);
});
