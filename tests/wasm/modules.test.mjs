// The JS layer's module graph (wasm/*.mjs), read as text: no import cycle (issue 19: the api
// modules once imported each other for the error class), errors.mjs at the bottom importing
// nothing, and one BrainForestError class whichever module a caller takes it from.  Needs no build.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

const wasmDir = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../wasm');

// file -> the wasm/ modules it imports or re-exports from (relative './x.mjs' specifiers only:
// the generated brainforest_core.mjs lives in the build folder, not here).
function importGraph() {
  const graph = new Map();
  for (const file of fs.readdirSync(wasmDir).filter((f) => f.endsWith('.mjs'))) {
    const text = fs.readFileSync(path.join(wasmDir, file), 'utf8');
    const targets = [...text.matchAll(/^\s*(?:import|export)\b[^'"]*?from\s*'\.\/([\w.]+\.mjs)'/gm)]
      .map((m) => m[1])
      .filter((t) => fs.existsSync(path.join(wasmDir, t)));
    graph.set(file, [...new Set(targets)]);
  }
  return graph;
}

test('wasm/*.mjs import each other without a cycle', () => {
  const graph = importGraph();
  assert.ok(graph.size >= 7, `read ${graph.size} modules`);
  const state = new Map(); // file -> 'open' while on the path, 'done' after
  const visit = (file, trail) => {
    if (state.get(file) === 'done') return;
    assert.notEqual(state.get(file), 'open', `import cycle: ${[...trail, file].join(' -> ')}`);
    state.set(file, 'open');
    for (const next of graph.get(file) ?? []) visit(next, [...trail, file]);
    state.set(file, 'done');
  };
  for (const file of graph.keys()) visit(file, []);
  assert.deepEqual(graph.get('errors.mjs'), []);
  for (const api of ['features_api.mjs', 'splines_api.mjs', 'elements_api.mjs'])
    assert.deepEqual(graph.get(api), ['errors.mjs'], `${api} imports only errors.mjs`);
});

test('BrainForestError is one class, re-exported under its old names', async () => {
  const { BrainForestError } = await import('../../wasm/errors.mjs');
  const api = await import('../../wasm/brainforest_api.mjs');
  const node = await import('../../wasm/brainforest_node.mjs');
  assert.equal(api.BrainForestError, BrainForestError);
  assert.equal(node.BrainForestError, BrainForestError);
  assert.equal(typeof api.splineFromJson, 'function');
  assert.equal(typeof api.splineToJson, 'function');
  assert.equal(typeof api.wrapCore, 'function');
});
