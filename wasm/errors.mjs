// How the JS face of the WASM core fails: the one error class, BrainForestError, the turning of a
// binding's result value into a value or that error, and the argument checks every api module
// (brainforest_api.mjs, features_api.mjs, splines_api.mjs, elements_api.mjs) makes the same way.
//
// A module of its own, importing nothing, so that the api modules import it and not each other:
// brainforest_api.mjs assembles the others, and they must not import it back for the error class.
//
// The bindings return errors as values ({ok: false, error}, wasm/binding_helpers.h says why); unwrap
// throws them as BrainForestError with the core's message unchanged, so that JS callers see the same
// words as the native CLI prints.

export class BrainForestError extends Error {
  constructor(message, options) {
    super(message, options);
    this.name = 'BrainForestError';
  }
}

// A binding's result object, or its error as a BrainForestError.
export function unwrap(result) {
  if (!result || typeof result !== 'object')
    throw new BrainForestError('internal: the WASM core returned no result');
  if (!result.ok) throw new BrainForestError(String(result.error || 'unknown error'));
  return result;
}

// A C++ exception escaping the core (std::bad_alloc when the 2 GiB heap is full; built with
// -sDISABLE_EXCEPTION_CATCHING=1 it reaches JS as a bare number) as a BrainForestError marked
// `fatal`: the throw unwound no C++ frame, so the module's state is undefined afterwards and its
// host must replace it (the viewer's workers do: web/js/worker_host.js).
export function coreCall(what, f) {
  try {
    return f();
  } catch (e) {
    if (e instanceof Error) throw e;
    const error = new BrainForestError(
      `${what}: the WASM core failed (out of memory?): C++ exception ${String(e)}`,
    );
    error.fatal = true;
    throw error;
  }
}

// The type of a bad argument as an error message names it.
export function typeName(x) {
  if (x === null) return 'null';
  if (Array.isArray(x)) return 'an Array';
  if (ArrayBuffer.isView(x)) return `a ${x.constructor.name}`;
  if (x instanceof ArrayBuffer) return 'an ArrayBuffer';
  return typeof x;
}

// An options argument: undefined (no options) or a plain object with only the `allowed` keys, so
// that a misspelt option is an error rather than silently ignored.
export function options(given, what, allowed) {
  if (given === undefined) given = {};
  if (given === null || typeof given !== 'object' || Array.isArray(given))
    throw new BrainForestError(`${what}: options must be an object, got ${typeName(given)}`);
  for (const key of Object.keys(given))
    if (!allowed.includes(key))
      throw new BrainForestError(`${what}: unknown option "${key}" (known: ${allowed.join(', ')})`);
  return given;
}
