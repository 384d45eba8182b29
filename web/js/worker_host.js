// The worker side of the viewer's module workers (file_worker.js, surface_worker.js,
// model_worker.js): the message loop, the worker's one copy of the WASM core, and what to do when
// that core dies.  Issue 19.
//
// The web build cannot catch a C++ exception and aborts on a failed check: after an abort, a trap
// (WebAssembly.RuntimeError), or a throw that escaped the core (a bare number, or coreCall's
// BrainForestError marked `fatal`: std::bad_alloc when the heap is full), the module's state is
// undefined and every later call may answer wrong.  So the worker does not answer with an ordinary
// error then: it says {id, crashed: message} and closes itself, and the page (worker_client.js)
// shows the message and starts a fresh worker with a fresh module.
//
// Messages in:  {id, op, ...args} for the worker's `handle`, and {id, op: 'debugKill', how} (tests
//               only, through window.brainforest.debug): how 'abort' calls abort() inside the
//               module, 'error' throws an uncaught error in the worker (its error event).
// Messages out: {id, progress: {...}}, {id, ok: true, result} (typed arrays transferred),
//               {id, ok: false, error: message, name}, or {id, crashed: message} before the worker
//               closes.
let corePromise = null;
let aborted = null; // once the module aborted: {what} (what abort() said; often nothing in -O3)

// The worker's WASM core (the ES6 web,worker build), loaded on first use.
export function core() {
  corePromise ??= import('/wasm/brainforest.mjs').then((m) =>
    m.loadBrainForest({ onAbort: (what) => (aborted = { what: what ? String(what) : '' }) }),
  );
  return corePromise;
}

// Every ArrayBuffer under a result (typed arrays in nested plain objects), to transfer, not copy:
// the arrays of a big surface or stack are MBs.
export function buffersOf(obj) {
  const out = new Set();
  const visit = (x) => {
    if (ArrayBuffer.isView(x)) out.add(x.buffer);
    else if (x && typeof x === 'object' && !Array.isArray(x)) Object.values(x).forEach(visit);
  };
  visit(obj);
  return [...out];
}

// Why the module is dead after `e`, or null when `e` is an ordinary error (a bad file, a bad
// argument: the module is fine and the next request may go on).
function deathOf(e) {
  if (aborted) return `the WASM core aborted${aborted.what ? ` (${aborted.what})` : ''}`;
  if (typeof WebAssembly !== 'undefined' && e instanceof WebAssembly.RuntimeError)
    return `the WASM core crashed (${e.message})`;
  if (typeof e === 'number') return `the WASM core threw a C++ exception (${e})`;
  if (e?.fatal) return e.message;
  return null;
}

async function debugKill(how) {
  if (how === 'error') {
    // Outside any handler, so that it reaches the page as the worker's error event.
    setTimeout(() => {
      throw new Error('debugKill: an uncaught error in the worker');
    });
    return new Promise(() => {});
  }
  if (how !== 'abort') throw new Error(`debugKill: unknown way "${how}" (abort, error)`);
  const bf = await core();
  bf.raw.debugAbort();
  throw new Error('debugKill: abort() returned');
}

// Runs the worker: `handle({op, ...args}, progress)` answers one request (its result, or throws).
export function serve(handle) {
  self.onmessage = async (event) => {
    const { id, op, ...args } = event.data;
    const progress = (p) => postMessage({ id, progress: p });
    try {
      const result = op === 'debugKill' ? await debugKill(args.how) : await handle({ op, ...args }, progress);
      postMessage({ id, ok: true, result }, buffersOf(result));
    } catch (e) {
      const death = deathOf(e);
      // The error's name too (BrainForestError for the core's refusals), as the page's callers saw
      // it when the core ran on the page.
      if (!death) return postMessage({ id, ok: false, error: e?.message ?? String(e), name: e?.name });
      postMessage({ id, crashed: `${death} in ${op}` });
      self.close();
    }
  };
}
