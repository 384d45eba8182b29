// Browser loader of the BrainForest WASM core: `const bf = await loadBrainForest()`.
// The ES6 core (brainforest_core.mjs + .wasm) is built by wasm/CMakeLists.txt and served next to
// this file under /wasm/ by tools/serve.mjs.
import createBrainForest from './brainforest_core.mjs';
import { wrapCore } from './brainforest_api.mjs';
import { BrainForestError } from './errors.mjs';

export { BrainForestError };

export async function loadBrainForest(options = {}) {
  try {
    return wrapCore(await createBrainForest(options));
  } catch (e) {
    if (e instanceof BrainForestError) throw e;
    throw new BrainForestError(`could not load the WASM core: ${e?.message ?? e}`, { cause: e });
  }
}
