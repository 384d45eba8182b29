// The idiomatic JS face of the BrainForest WASM core, shared by the web and Node loaders.
//
// As in elalish/manifold: arguments are checked here, before entering WASM (types and sizes), and
// the core's error values ({ok: false, error}) become BrainForestError exceptions carrying the
// core's message unchanged, so that JS callers see the same words as the native CLI prints.
//
// This module assembles the stage modules (splines_api, features_api, elements_api); they and it
// take the error class and unwrap from errors.mjs, so the imports run one way, with no cycle.

import { BrainForestError, unwrap } from './errors.mjs';
import { elementsApi } from './elements_api.mjs';
import { featuresApi } from './features_api.mjs';
import { splineApi } from './splines_api.mjs';

// Re-exported, so that imports from here keep working (the README names BrainForestError here;
// tests and tools import splineFromJson / splineToJson and kMaxTextBytes from this module).
export { BrainForestError };
export { splineFromJson, splineToJson } from './splines_api.mjs';

// Largest text accepted by parseContours.  The text is copied into the WASM heap (2 GiB at most)
// and parsed into a JSON tree several times its size; 256 MiB stays clear of that, and a contour
// stack of a whole hemisphere at 0.7 mm is ~10 MB.
export const kMaxTextBytes = 256 * 1024 * 1024;

const decoder = new TextDecoder('utf-8', { fatal: true });

// Text from a string, ArrayBuffer or byte view; anything else is a BrainForestError.
function toText(input, what) {
  if (typeof input === 'string') return input;
  let bytes = null;
  if (input instanceof ArrayBuffer) bytes = new Uint8Array(input);
  else if (ArrayBuffer.isView(input))
    bytes = new Uint8Array(input.buffer, input.byteOffset, input.byteLength);
  if (!bytes) {
    const type = input === null ? 'null' : Array.isArray(input) ? 'array' : typeof input;
    throw new BrainForestError(`${what}: expected a string or bytes, got ${type}`);
  }
  if (bytes.byteLength > kMaxTextBytes)
    throw new BrainForestError(
      `${what}: ${bytes.byteLength} bytes is more than the ${kMaxTextBytes} accepted`,
    );
  try {
    return decoder.decode(bytes);
  } catch {
    throw new BrainForestError(`${what}: not valid UTF-8 text`);
  }
}

// Wrap the raw embind module into the public API.
export function wrapCore(raw) {
  return Object.freeze({
    raw,
    version: () => raw.version(),
    ...splineApi(raw),
    ...featuresApi(raw),
    ...elementsApi(raw),
    // Parse and validate a contour stack (format v1, shared/contours/contour_stack_io.h).
    // Returns {name, summary (object, as `brainforest inspect` prints it), sections
    // (Float64Array offsets), frame (Float64Array 12), geometry: {points, uv, contourStart,
    // contourSection, contourDepth, sectionStart}}; see wasm/bindings.cpp for the shapes.
    parseContours(input) {
      const text = toText(input, 'parseContours');
      if (text.length > kMaxTextBytes)
        throw new BrainForestError(`parseContours: text longer than the ${kMaxTextBytes} accepted`);
      const r = unwrap(raw.parseContours(text));
      return {
        name: r.name,
        summary: JSON.parse(r.summary),
        sections: r.sections,
        frame: r.frame,
        geometry: r.geometry,
      };
    },
  });
}
