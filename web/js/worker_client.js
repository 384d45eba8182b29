// The page side of the viewer's module workers (worker_host.js is the other side): requests answered
// by id, progress to the request's callback, and a worker that dies replaced by a fresh one.
// Issue 19.
//
// A worker dies when its WASM core aborts or crashes (it answers {crashed} and closes), or with an
// error event (an uncaught error, a worker that could not start).  Then every pending request fails
// with an error saying which worker stopped and why, `onDied(message)` lets the page show it, and
// a new worker is started at once (not when it could not even start: that one is retried by the
// next request, so a missing build does not restart in a loop) and handed to `onRestart(client)`
// to get back the state the old one held (the meshes, the model), so that the next request works.
export class WorkerClient {
  // url: the module worker; name: how messages name it ("the curvature worker").
  constructor(url, { name, onDied = () => {}, onRestart = () => {} }) {
    this.url = url;
    this.name = name;
    this.onDied = onDied;
    this.onRestart = onRestart;
    this.worker = null;
    this.pending = new Map();
    this.next = 1;
    this.starts = 0;
    this.deaths = [];
  }

  #start() {
    const worker = new Worker(this.url, { type: 'module' });
    const life = { worker, answered: false };
    worker.onmessage = ({ data }) => {
      life.answered = true;
      if (data.crashed !== undefined) return this.#died(life, data.crashed);
      const p = this.pending.get(data.id);
      if (!p) return;
      if (data.progress) return p.onProgress?.(data.progress);
      this.pending.delete(data.id);
      if (data.ok) p.resolve(data.result);
      else p.reject(Object.assign(new Error(data.error), data.name ? { name: data.name } : {}));
    };
    worker.onerror = (e) => {
      e.preventDefault(); // handled here, not an uncaught error of the page
      this.#died(life, e.message || (life.answered ? 'an error event' : 'it could not start'));
    };
    this.life = life;
    this.starts += 1;
    this.worker = worker;
    return worker;
  }

  #died(life, reason) {
    if (this.life !== life) return; // an old worker's late message
    life.worker.terminate();
    this.worker = null;
    this.life = null;
    const error = new Error(`${this.name} stopped: ${reason}`);
    const restart = life.answered;
    error.message += restart ? '. A new one was started; try again.' : '.';
    this.deaths.push({ reason, at: performance.now() });
    for (const p of this.pending.values()) p.reject(error);
    this.pending.clear();
    this.onDied(error.message);
    if (restart) {
      this.#start();
      this.onRestart(this);
    }
  }

  // Sends {op, ...} and resolves to the worker's result (rejects with its error message).
  request(message, { transfer = [], onProgress } = {}) {
    const worker = this.worker ?? this.#start();
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      worker.postMessage({ id, ...message }, transfer);
    });
  }

  // Tests only (window.brainforest.debug): kills the worker's module ('abort') or the worker
  // ('error'), and resolves once the death was handled and the new worker is started.
  async kill(how = 'abort') {
    const before = this.deaths.length;
    await this.request({ op: 'debugKill', how }).catch(() => {});
    if (this.deaths.length === before)
      throw new Error(`${this.name}: debugKill ${how}: the worker did not die`);
    return this.stats();
  }

  stats() {
    return {
      name: this.name,
      running: Boolean(this.worker),
      starts: this.starts,
      deaths: this.deaths.length,
      lastDeath: this.deaths.at(-1)?.reason ?? null,
    };
  }
}
