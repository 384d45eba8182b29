// The spline part of the JS face of the WASM core (wasm/splines_bindings.cpp), spread into the
// object wrapCore (brainforest_api.mjs) returns.  Arguments are checked here before entering WASM:
// typed array types and lengths (n*m*d), integer counts, finite options; a bad argument is a
// BrainForestError naming the function and the argument.
//
// A surface spline is the plain object fitGridSurface returns (FITPACK layout, docs/formats.md
// SPLINE.json with camelCase keys and typed arrays):
//   {degree: [ku, kv], degreeU, degreeV, dim, knotsU: Float64Array, knotsV: Float64Array,
//    coefficients: Float64Array ((nu-ku-1)(nv-kv-1) dim, u-major), periodicU, periodicV,
//    residual, smoothingP (Infinity for a least-squares spline)}
// splineFromJson / splineToJson convert from and to SPLINE.json itself.
import { BrainForestError, options, typeName, unwrap } from './errors.mjs';

function float64(x, what, length) {
  if (!(x instanceof Float64Array))
    throw new BrainForestError(`${what} must be a Float64Array, got ${typeName(x)}`);
  if (length !== undefined && x.length !== length)
    throw new BrainForestError(`${what} has ${x.length} numbers, expected ${length}`);
  return x;
}

function integer(x, what, min, max = Number.MAX_SAFE_INTEGER) {
  if (!Number.isInteger(x) || x < min || x > max)
    throw new BrainForestError(
      `${what} must be an integer in ${min}..${max === Number.MAX_SAFE_INTEGER ? '' : max}, got ${x}`,
    );
  return x;
}

function boolOption(x, what) {
  if (x === undefined) return false;
  if (typeof x !== 'boolean') throw new BrainForestError(`${what} must be true or false, got ${typeName(x)}`);
  return x;
}

// {smoothing: S} or {relativeSmoothing: S'}: exactly one, finite and >= 0.
function smoothingOf(o, what) {
  const hasS = o.smoothing !== undefined;
  const hasR = o.relativeSmoothing !== undefined;
  if (hasS === hasR)
    throw new BrainForestError(
      `${what}: give exactly one of the options smoothing (S) and relativeSmoothing (S')`,
    );
  const s = hasS ? o.smoothing : o.relativeSmoothing;
  const name = hasS ? 'smoothing' : 'relativeSmoothing';
  if (typeof s !== 'number' || !Number.isFinite(s) || s < 0)
    throw new BrainForestError(`${what}: option ${name} must be a finite number >= 0, got ${s}`);
  return { s, relative: hasR };
}

// Checks a surface spline's shape (the core checks knot order and finiteness again).
function checkSurface(spline, what) {
  if (spline === null || typeof spline !== 'object')
    throw new BrainForestError(`${what}: spline must be an object, got ${typeName(spline)}`);
  const [ku, kv] = Array.isArray(spline.degree) ? spline.degree : [spline.degreeU, spline.degreeV];
  integer(ku, `${what}: spline degree u`, 1, 5);
  integer(kv, `${what}: spline degree v`, 1, 5);
  if (spline.dim !== 1 && spline.dim !== 3)
    throw new BrainForestError(`${what}: spline.dim must be 1 or 3, got ${spline.dim}`);
  const knotsU = float64(spline.knotsU, `${what}: spline.knotsU`);
  const knotsV = float64(spline.knotsV, `${what}: spline.knotsV`);
  for (const [knots, k, name] of [
    [knotsU, ku, 'knotsU'],
    [knotsV, kv, 'knotsV'],
  ])
    if (knots.length < 2 * (k + 1))
      throw new BrainForestError(
        `${what}: spline.${name} has ${knots.length} knots, a degree ${k} spline needs at least ${2 * (k + 1)}`,
      );
  const n = (knotsU.length - ku - 1) * (knotsV.length - kv - 1) * spline.dim;
  float64(spline.coefficients, `${what}: spline.coefficients`, n);
  return {
    degreeU: ku,
    degreeV: kv,
    dim: spline.dim,
    knotsU,
    knotsV,
    coefficients: spline.coefficients,
    periodicU: boolOption(spline.periodicU, `${what}: spline.periodicU`),
    periodicV: boolOption(spline.periodicV, `${what}: spline.periodicV`),
  };
}

function surfaceResult(r) {
  return {
    degree: [r.degreeU, r.degreeV],
    degreeU: r.degreeU,
    degreeV: r.degreeV,
    dim: r.dim,
    knotsU: r.knotsU,
    knotsV: r.knotsV,
    coefficients: r.coefficients,
    periodicU: r.periodicU,
    periodicV: r.periodicV,
    residual: r.residual,
    smoothingP: r.smoothingP,
  };
}

function numberArray(j, what) {
  if (!Array.isArray(j)) throw new BrainForestError(`${what}: expected an array of numbers`);
  const out = new Float64Array(j.length);
  j.forEach((x, i) => {
    if (typeof x !== 'number' || !Number.isFinite(x))
      throw new BrainForestError(`${what}[${i}]: expected a finite number`);
    out[i] = x;
  });
  return out;
}

// SPLINE.json (text or parsed object) of a surface -> spline object.  Errors name the key.
export function splineFromJson(input) {
  let j = input;
  if (typeof input === 'string') {
    try {
      j = JSON.parse(input);
    } catch (e) {
      throw new BrainForestError(`SPLINE.json: not valid JSON (${e.message})`);
    }
  }
  if (j === null || typeof j !== 'object' || Array.isArray(j))
    throw new BrainForestError('SPLINE.json: the top level must be a JSON object');
  for (const key of ['degree', 'knots_u', 'knots_v', 'dim', 'coefficients'])
    if (!(key in j))
      throw new BrainForestError(
        `SPLINE.json: missing key "${key}" (a surface spline needs degree, knots_u, knots_v, dim, coefficients)`,
      );
  if (!Array.isArray(j.degree) || j.degree.length !== 2)
    throw new BrainForestError('SPLINE.json: key "degree" must be [ku, kv] for a surface');
  const spline = {
    degree: j.degree,
    degreeU: j.degree[0],
    degreeV: j.degree[1],
    dim: j.dim,
    knotsU: numberArray(j.knots_u, 'SPLINE.json: key "knots_u"'),
    knotsV: numberArray(j.knots_v, 'SPLINE.json: key "knots_v"'),
    coefficients: numberArray(j.coefficients, 'SPLINE.json: key "coefficients"'),
    periodicU: boolOption(j.periodic_u, 'SPLINE.json: key "periodic_u"'),
    periodicV: boolOption(j.periodic_v, 'SPLINE.json: key "periodic_v"'),
    residual: typeof j.residual === 'number' ? j.residual : NaN,
    smoothingP: j.smoothing_p === null || j.smoothing_p === undefined ? Infinity : j.smoothing_p,
  };
  checkSurface(spline, 'SPLINE.json');
  return spline;
}

// Spline object -> SPLINE.json object (JSON.stringify it to write the file).
export function splineToJson(spline) {
  const s = checkSurface(spline, 'splineToJson');
  return {
    degree: [s.degreeU, s.degreeV],
    knots_u: Array.from(s.knotsU),
    knots_v: Array.from(s.knotsV),
    periodic_u: s.periodicU,
    periodic_v: s.periodicV,
    dim: s.dim,
    coefficients: Array.from(s.coefficients),
    residual: spline.residual,
    smoothing_p: Number.isFinite(spline.smoothingP) ? spline.smoothingP : null,
  };
}

export function splineApi(raw) {
  return {
    splineFromJson,
    splineToJson,

    // Smoothing tensor spline of grid data (shared/splines/grid_surface_fit.h, FITPACK
    // regrid/parsur): u (n), v (m) Float64Array strictly increasing; values Float64Array
    // (n*m*dim, u-major: values[(i*m + j)*dim + d]); options {smoothing: S | relativeSmoothing: S',
    // periodicU, periodicV}.  Returns a spline object (above).
    fitGridSurface(u, v, values, dim, opts) {
      const what = 'fitGridSurface';
      float64(u, `${what}: u`);
      float64(v, `${what}: v`);
      integer(dim, `${what}: dim`, 1, 16);
      float64(values, `${what}: values`, u.length * v.length * dim);
      const o = options(opts, what, ['smoothing', 'relativeSmoothing', 'periodicU', 'periodicV']);
      const { s, relative } = smoothingOf(o, what);
      const pu = boolOption(o.periodicU, `${what}: option periodicU`);
      const pv = boolOption(o.periodicV, `${what}: option periodicV`);
      return surfaceResult(unwrap(raw.fitGridSurface(u, v, values, dim, s, relative, pu, pv)));
    },

    // A_R of thesis IV-C (S = S' A_R) of the same grid data as fitGridSurface.
    approximateGridArea(u, v, values, dim) {
      const what = 'approximateGridArea';
      float64(u, `${what}: u`);
      float64(v, `${what}: v`);
      integer(dim, `${what}: dim`, 1, 16);
      float64(values, `${what}: values`, u.length * v.length * dim);
      return raw.approximateGridArea(u, v, values, dim);
    },

    // nu x nv samples over the domain, ends included: {positions: Float32Array (nu*nv*3),
    // normals: Float32Array (nu*nv*3, unit s_u x s_v), uv: Float32Array (nu*nv*2), indices:
    // Uint32Array (6 (nu-1)(nv-1), triangles)}; sample (i, j) at index i*nv + j; d = 1 as (u, v, z).
    evaluateSurfaceGrid(spline, nu, nv) {
      const what = 'evaluateSurfaceGrid';
      const s = checkSurface(spline, what);
      integer(nu, `${what}: nu`, 2, 4096);
      integer(nv, `${what}: nv`, 2, 4096);
      const r = unwrap(raw.evaluateSurfaceGrid(s, nu, nv));
      return { positions: r.positions, normals: r.normals, uv: r.uv, indices: r.indices };
    },

    // Iso-parametric polylines: countU lines u = const (evenly spaced, ends included), then countV
    // lines v = const, `samples` points each: {points: Float32Array (3 per point), offsets:
    // Uint32Array (countU + countV + 1)}.
    isoLines(spline, countU, countV, samples) {
      const what = 'isoLines';
      const s = checkSurface(spline, what);
      integer(countU, `${what}: countU`, 0, 4096);
      integer(countV, `${what}: countV`, 0, 4096);
      if (countU + countV < 1) throw new BrainForestError(`${what}: countU + countV must be at least 1`);
      integer(samples, `${what}: samples`, 2, 4096);
      const r = unwrap(raw.isoLines(s, countU, countV, samples));
      return { points: r.points, offsets: r.offsets };
    },

    // The spline's own coordinates (dim per point, Float64Array) at (u, v) pairs (Float64Array).
    evaluateSurface(spline, uv) {
      const what = 'evaluateSurface';
      const s = checkSurface(spline, what);
      float64(uv, `${what}: uv`);
      if (uv.length % 2)
        throw new BrainForestError(`${what}: uv must hold (u, v) pairs, got ${uv.length} numbers`);
      return unwrap(raw.evaluateSurfacePoints(s, uv)).points;
    },

    // Smoothing spline curve (shared/splines/curve_fit.h, FITPACK curfit/percur/parcur/clocur):
    // t (m) strictly increasing, values (m*dim, point-major), options {smoothing | relativeSmoothing
    // (S = S' L, L the data polyline length), periodic, weights: Float64Array (m)}.
    // Returns {degree, dim, periodic, knots, coefficients, residual, smoothingP}.
    fitCurve(t, values, dim, opts) {
      const what = 'fitCurve';
      float64(t, `${what}: t`);
      integer(dim, `${what}: dim`, 1, 16);
      float64(values, `${what}: values`, t.length * dim);
      const o = options(opts, what, ['smoothing', 'relativeSmoothing', 'periodic', 'weights']);
      const { s, relative } = smoothingOf(o, what);
      const periodic = boolOption(o.periodic, `${what}: option periodic`);
      const w =
        o.weights === undefined
          ? new Float64Array(0)
          : float64(o.weights, `${what}: option weights`, t.length);
      const r = unwrap(raw.fitCurve(t, values, dim, w, s, relative, periodic));
      return {
        degree: r.degree,
        dim: r.dim,
        periodic: r.periodic,
        knots: r.knots,
        coefficients: r.coefficients,
        residual: r.residual,
        smoothingP: r.smoothingP,
      };
    },

    // Curve values (dim per parameter, Float64Array) at parameters t (Float64Array).
    evaluateCurve(curve, t) {
      const what = 'evaluateCurve';
      if (curve === null || typeof curve !== 'object')
        throw new BrainForestError(`${what}: curve must be an object, got ${typeName(curve)}`);
      integer(curve.degree, `${what}: curve.degree`, 1, 5);
      integer(curve.dim, `${what}: curve.dim`, 1, 16);
      float64(curve.knots, `${what}: curve.knots`);
      float64(curve.coefficients, `${what}: curve.coefficients`);
      float64(t, `${what}: t`);
      const periodic = boolOption(curve.periodic, `${what}: curve.periodic`);
      return unwrap(raw.evaluateCurve(curve.knots, curve.coefficients, curve.degree, curve.dim, periodic, t))
        .points;
    },
  };
}
