// Module worker that parses the files the page opens as text, off the page's thread (issue 19): a
// contour stack of a hemisphere is tens of MB and the core parses it for seconds, during which the
// page must keep drawing and answering.  Contour stacks are parsed and checked by its own copy of
// the WASM core (parseContours), SPLINE.json by the JS layer (splineFromJson).  A URL or a File is
// read here too, so the text of a big file never passes through the page; the page gets flat typed
// arrays back, transferred, not copied (worker_host.js).
//
// Messages in:  {id, op: 'contours', source: {url} | {file: File} | {text}, label}
//               {id, op: 'spline', source: {url} | {file: File} | {text}, label}
//               (label names the file in a parse error; a read error names the URL itself)
// Messages out: {id, progress: {stage, bytes}}, then {id, ok: true, result: {parsed, bytes, ms,
//               scope}} (parsed: parseContours' or splineFromJson's result; scope: the global scope
//               the parse ran in, for the tests) or {id, ok: false, error: message}.
import { core, serve } from './worker_host.js';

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

serve(async ({ op, source, label }, progress) => {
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
