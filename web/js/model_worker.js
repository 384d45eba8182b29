// Module worker that holds the finite-element model (docs/formats.md "Finite-element model") in its
// own copy of the WASM core (/wasm/brainforest.mjs, the ES6 web,worker build), off the page's thread:
// model.json and model.geometry.bin are fetched, parsed and indexed here (the point locator's grid
// is built once), and stay resident in the WASM heap, so that a slice, a pick or a drawer is one
// message with a few numbers in and typed arrays out (transferred, not copied).  Issue 17.
//
// Messages in:  {id, op: 'load', url}                       (url of model.json; the geometry file is
//                                                             the one its "geometry" key names, beside it)
//               {id, op: 'section', normal: [3], offset, resolution (1..32 or 'auto'), tolerance}
//               {id, op: 'locate', points: Float64Array}
//               {id, op: 'neighbours', fe}
//               {id, op: 'drawer', fe, rings}              (the element and k rings, and their faces)
//               {id, op: 'faces', elements: Int32Array}     (all faces of those elements, for highlights)
//               {id, op: 'drawerCurvature', fe, rings, curvatureRings}  (the drawer's white and pial
//                                                             faces welded and their curvature: drawer_curvature.js)
// Messages out: {id, progress: {stage}} while loading, then {id, ok: true, result} or
//               {id, ok: false, error: message}; {id, crashed} when the core died (worker_host.js:
//               the page then starts a new worker and loads the model into it again).
import { bounds, gyrusRgb, sectionDrawing, vertexColors, vertexNormals } from './fe_model_geometry.js';
import { drawerBoundaryMeshes } from './drawer_curvature_mesh.js';
import { core, serve } from './worker_host.js';

let model = null;

async function fetchBytes(url, what) {
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`${what}: could not fetch ${url}: ${e.message}`);
  }
  if (!response.ok) throw new Error(`${what}: ${url}: HTTP ${response.status} ${response.statusText}`);
  return new Uint8Array(await response.arrayBuffer());
}

// Levels of detail: a model of up to kFullDetailElements elements is drawn whole, each boundary face
// through its 4 x 4 nodes (18 triangles); a larger one in the overview (ElementModel.overview,
// shared/elements/model_overview.h): each macro element's boundary sheets on a coarse grid of element
// corners, at most kOverviewQuads quads (~7,500 instead of the ~2 10^5 faces, 4 10^5 triangles, of a
// 10^5-element model that SwiftShader took ~1 s a frame to draw; at 16,384 quads the boundary still cost
// ~0.08 s of GPU time a frame on the loaded 2-core machine).  An open drawer, a highlight and a section
// are always drawn at full resolution.
const kFullDetailElements = 20000;
const kOverviewQuads = 8192;

// The file name that model.json's "geometry" key gives (docs/formats.md: written near the top), read from
// the text's head rather than by a JSON.parse of the whole file in JS: the core parses model.json once
// (loadModel), and the geometry is fetched while model.json still comes (the default name first).
function geometryName(jsonBytes) {
  const head = new TextDecoder().decode(jsonBytes.subarray(0, 4096));
  const m = head.match(/"geometry"\s*:\s*"((?:[^"\\]|\\.)*)"/);
  if (!m) return 'model.geometry.bin';
  try {
    return JSON.parse(`"${m[1]}"`);
  } catch {
    return m[1];
  }
}

async function load(url, progress) {
  model?.delete();
  model = null;
  // Where the load's time goes (stats().feModel.timings.worker, tools/bench/drawers.mjs's breakdown).
  const ms = {};
  let mark = performance.now();
  const lap = (key) => {
    const now = performance.now();
    ms[key] = now - mark;
    mark = now;
  };
  const base = new URL(url, self.location.href);
  const name = decodeURIComponent(base.pathname.split('/').pop() || 'model.json');
  // The core compiles while the files come (both take seconds on a busy machine).
  const corePending = core();
  corePending.catch(() => {});
  progress('fetching the model');
  // Both files at once: the geometry under its usual name, fetched again below only if model.json names
  // another file.
  const guess = 'model.geometry.bin';
  const geometryGuess = fetchBytes(new URL(guess, base).href, guess);
  geometryGuess.catch(() => {});
  const jsonBytes = await fetchBytes(url, name);
  lap('fetchJson');
  const geometryFile = geometryName(jsonBytes);
  if (!/^[^/\\]+$/.test(geometryFile))
    throw new Error(`${name}: geometry: expected a file name beside model.json, got "${geometryFile}"`);
  const geometryPending =
    geometryFile === guess ? geometryGuess : fetchBytes(new URL(geometryFile, base).href, geometryFile);
  geometryPending.catch(() => {});
  progress('loading the WASM core');
  const bf = await corePending;
  lap('core');
  // model.json is parsed while the geometry still comes (the network fills its body meanwhile).
  progress('reading model.json');
  const t0 = performance.now();
  const pending = bf.beginModel(jsonBytes, { jsonName: name });
  lap('parseJson');
  progress('fetching the geometry');
  let geometry;
  try {
    geometry = await geometryPending;
  } catch (e) {
    pending.cancel();
    throw e;
  }
  lap('fetchGeometry');
  progress('indexing the elements');
  model = pending.finish(geometry, { geometryName: geometryFile });
  lap('loadModel');
  const parents = model.parents();
  const columns = model.columns();
  lap('parents');
  const full = model.summary.counts.elements <= kFullDetailElements;
  const colorOf = (e) => gyrusRgb(parents.gyrus[e - 1]);
  const surface = full
    ? { ...drawable(model.surface({ detail: 3 }), colorOf), detail: 3 }
    : { ...drawable(model.overview(kOverviewQuads), colorOf), detail: 'overview' };
  lap('surface');
  return {
    ms,
    summary: model.summary,
    parents: {
      macroElement: parents.macroElement.slice(),
      gyrus: parents.gyrus.slice(),
      lobe: parents.lobe.slice(),
    },
    volume: columns.volume.slice(),
    scaledJacobian: columns.scaledJacobian.slice(),
    surface,
    indexMs: performance.now() - t0,
  };
}

// A surface of ElementModel.surface with what the page draws it with (fe_model_geometry.js): normals,
// bounds and, given colorOf(element id) -> [r, g, b], per-vertex colours.
function drawable(surface, colorOf) {
  const out = {
    ...surface,
    normals: vertexNormals(surface.positions, surface.indices),
    bounds: bounds(surface.positions),
  };
  if (colorOf) out.colors = vertexColors(surface.element, colorOf);
  return out;
}

function loaded(op) {
  if (!model) throw new Error(`${op}: no model loaded`);
  return model;
}

// The load in progress: requests that come during it (a restarted worker reloads the model while
// the page may already ask for a section) wait for it rather than find no model.
let loading = Promise.resolve();

async function handle({ op, ...args }, progress) {
  const say = (stage) => progress({ stage });
  if (op === 'load') {
    loading = load(args.url, say);
    // Once the model is sent, the sections' per-element data is built while the page draws it (a section
    // asked for before then builds it itself).
    loading.then(
      () =>
        setTimeout(() => {
          try {
            model?.prepareSections();
          } catch {
            // the next section builds it and reports what failed
          }
        }),
      () => {},
    );
    return loading;
  }
  await loading.catch(() => {});
  const m = loaded(op);
  const t0 = performance.now();
  let result;
  if (op === 'section') {
    const opts = { resolution: args.resolution ?? 4 };
    if (args.tolerance !== undefined) opts.tolerance = args.tolerance;
    const cut = m.section(args.normal, args.offset, opts);
    const parents = m.parents();
    // Drawn as it comes (fe_model_view.js setSection): the page only wraps these arrays.
    const drawing = sectionDrawing(cut.polygons, (e) => gyrusRgb(parents.gyrus[e - 1]));
    // Its bounds too: three.js's bounding sphere of the section (for culling) was a pass over its points in
    // the page's frame task.
    drawing.bounds = bounds(drawing.positions);
    result = { ...cut, drawing };
  } else if (op === 'locate') {
    const { element, local } = m.locate(args.points);
    result = { element, local };
  } else if (op === 'neighbours') {
    result = m.neighbours(args.fe);
  } else if (op === 'drawer') {
    const elements = m.rings(args.fe, args.rings);
    result = { elements, surface: drawable(m.surface({ elements: elements.slice(), boundaryOnly: false })) };
  } else if (op === 'drawerCurvature') {
    // Issue 17 item 6: the open drawer's white and pial faces, welded into two meshes, and the feature
    // stage's curvature of each (the Hamann fit of issue 4, computeCurvature as surface_worker.js runs it).
    const bf = await core();
    const elements = m.rings(args.fe, args.rings);
    const all = m.surface({ elements: elements.slice(), boundaryOnly: false, detail: 3 });
    const kinds = Array.from(elements, (e) => m.neighbours(e).faces);
    const meshes = drawerBoundaryMeshes(all, elements, kinds);
    const surfaces = {};
    for (const [name, mesh] of Object.entries(meshes)) {
      if (!mesh.indices.length) {
        surfaces[name] = { ...mesh, values: null, ms: 0 };
        continue;
      }
      const t1 = performance.now();
      const values = bf.computeCurvature(mesh.positions, mesh.indices, {
        rings: args.curvatureRings ?? 2,
        order: 2,
        fit: 'interpolate',
      });
      surfaces[name] = {
        ...mesh,
        values: {
          k1: values.k1,
          k2: values.k2,
          mean: values.mean,
          gauss: values.gauss,
          shapeIndex: values.shapeIndex,
          curvedness: values.curvedness,
        },
        ms: performance.now() - t1,
      };
    }
    result = { elements, surfaces };
  } else if (op === 'faces') {
    result = { surface: drawable(m.surface({ elements: args.elements, boundaryOnly: false })) };
  } else {
    throw new Error(`unknown operation "${op}"`);
  }
  return { ...result, workerMs: performance.now() - t0 };
}

serve(handle);
