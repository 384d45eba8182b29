// Module worker that parses the files the page opens as text, off the page's thread (issue 19): a
// contour stack of a hemisphere is tens of MB and the core parses it for seconds; Colin27's
// macro_elements.json is ~94 MB and JSON.parse alone takes over a second.  Meanwhile the page must
// keep drawing and answering.  Contour stacks are parsed and checked by its own copy of the WASM core
// (parseContours), SPLINE.json by the JS layer (splineFromJson), anatomy.json and
// macro_elements.json by JSON.parse and the viewer's checks (anatomy_file.js,
// macro_elements_file.js; no WASM core needed).  A URL or a File is read here too, so the text of a
// big file never passes through the page; the page gets only what it uses, its big arrays flat and
// transferred, not copied (worker_host.js).
//
// Messages in:  {id, op: 'contours', source: {url} | {file: File} | {text}, label}
//               {id, op: 'spline', source: {url} | {file: File} | {text}, label}
//               (label names the file in a parse error; a read error names the URL itself)
//               {id, op: 'anatomy' | 'macroElements', source: {url}, label} (url absolute; label:
//               the URL as the page was given it, which every message of that file starts with)
// Messages out: {id, progress: {stage, bytes}}, then {id, ok: true, result: {parsed, bytes, ms,
//               scope}} (parsed: parseContours', splineFromJson's, packAnatomy's or
//               packMacroElements' result; scope: the global scope the parse ran in, for the tests)
//               or {id, ok: false, error: message}.
import { checkAnatomy, packAnatomy } from './anatomy_file.js';
import { checkMacroElements, packMacroElements } from './macro_elements_file.js';
import { core, serve } from './worker_host.js';

// The JSON files read without the core: the check (its messages name `label`), then what the page keeps.
const kJsonFiles = {
  anatomy: (json, label) => packAnatomy(checkAnatomy(json, label)),
  macroElements: (json, label) => packMacroElements(checkMacroElements(json, label)),
};

// The text of a source; a failure names the URL ("/x.json: HTTP 404 Not Found").
async function textOf(source) {
  if (typeof source.text === 'string') return source.text;
  if (source.file) return source.file.text();
  let response;
  try {
    response = await fetch(source.url, { cache: 'no-cache' });
  } catch (e) {
    throw new Error(`${source.url}: could not fetch (${e.message})`);
  }
  if (!response.ok) throw new Error(`${source.url}: HTTP ${response.status} ${response.statusText}`.trim());
  return response.text();
}

// The text of anatomy.json or macro_elements.json, with the messages the page gave when it read
// them itself: "/out/anatomy/anatomy.json: could not fetch (HTTP 404)".
async function jsonTextOf(url, label) {
  try {
    const r = await fetch(url, { cache: 'no-cache' });
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    return await r.text();
  } catch (e) {
    throw new Error(`${label}: could not fetch (${e.message})`);
  }
}

async function parseJsonFile(op, { url }, label, progress) {
  progress({ stage: 'reading' });
  const text = await jsonTextOf(url, label);
  progress({ stage: 'parsing', bytes: text.length });
  const t0 = performance.now();
  let json;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw new Error(`${label}: not JSON (${e.message})`);
  }
  const parsed = kJsonFiles[op](json, label);
  return { parsed, bytes: text.length, ms: performance.now() - t0, scope: self.constructor.name };
}

serve(async ({ op, source, label }, progress) => {
  if (Object.hasOwn(kJsonFiles, op)) return parseJsonFile(op, source, label, progress);
  if (op !== 'contours' && op !== 'spline') throw new Error(`unknown operation "${op}"`);
  progress({ stage: 'reading' });
  const text = await textOf(source);
  progress({ stage: 'parsing', bytes: text.length });
  const bf = await core();
  const t0 = performance.now();
  let parsed;
  try {
    parsed = op === 'contours' ? bf.parseContours(text) : bf.splineFromJson(text);
  } catch (e) {
    // The file named in the message, as the page did: "pial: line 3: ...".
    if (e instanceof Error) e.message = `${label}: ${e.message}`;
    throw e;
  }
  return { parsed, bytes: text.length, ms: performance.now() - t0, scope: self.constructor.name };
});
