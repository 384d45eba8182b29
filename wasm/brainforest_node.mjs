// Node loader of the BrainForest WASM core (the CommonJS build), for tests and scripts:
//   import { loadBrainForest } from './wasm/brainforest_node.mjs';
//   const bf = await loadBrainForest();           // build/wasm/wasm, or $BF_WASM_DIR, or {dir}
// The .wasm bytes are read here and handed over, since the generated loader's own fetch of a
// file path fails under Node 18+ (toolchain note 3).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { wrapCore } from './brainforest_api.mjs';
import { BrainForestError } from './errors.mjs';

export { BrainForestError };

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const defaultWasmDir = () =>
  path.resolve(process.env.BF_WASM_DIR ?? path.join(repo, 'build/wasm/wasm'));

export async function loadBrainForest({ dir = defaultWasmDir() } = {}) {
  const js = path.join(dir, 'brainforest_core_node.js');
  const wasm = path.join(dir, 'brainforest_core_node.wasm');
  for (const f of [js, wasm])
    if (!fs.existsSync(f)) throw new BrainForestError(`${f} is missing: build it with tools/build.sh wasm`);
  const createBrainForest = createRequire(import.meta.url)(js);
  return wrapCore(await createBrainForest({ wasmBinary: fs.readFileSync(wasm) }));
}
