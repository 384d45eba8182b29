// Loads the BrainForest WASM core (wasm/brainforest.mjs, served under /wasm/).  A dynamic import,
// so that a missing or broken build becomes a readable error in the page instead of a dead page.
export async function loadCore() {
  let loader;
  try {
    loader = await import('/wasm/brainforest.mjs');
  } catch (e) {
    throw new Error(
      `could not load /wasm/brainforest.mjs (is the WASM core built? tools/build.sh wasm): ${e.message}`,
    );
  }
  return loader.loadBrainForest();
}
