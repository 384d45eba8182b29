// The feature part of the JS face of the WASM core (wasm/features_bindings.cpp), spread into the
// object wrapCore (brainforest_api.mjs) returns.  Arguments are checked here before entering WASM:
// typed array types, lengths (multiples of 3), vertex index range, options; a bad argument is a
// BrainForestError naming the function and the argument.  Errors of the core (e.g. a triangle with
// a repeated vertex) come back as values and become BrainForestError with the core's message.
//
// A mesh is positions (Float32Array, 3 #V: x0 y0 z0 x1 ...) and indices (Uint32Array, 3 #T),
// triangles counter-clockwise seen from outside (the signs of curvature assume it).
import { BrainForestError, options, typeName, unwrap } from './errors.mjs';

// Checks positions and indices; returns the vertex count.
function checkMesh(positions, indices, what) {
  if (!(positions instanceof Float32Array))
    throw new BrainForestError(`${what}: positions must be a Float32Array, got ${typeName(positions)}`);
  if (!(indices instanceof Uint32Array))
    throw new BrainForestError(`${what}: indices must be a Uint32Array, got ${typeName(indices)}`);
  if (positions.length % 3 !== 0)
    throw new BrainForestError(`${what}: positions has ${positions.length} numbers, not a multiple of 3`);
  if (indices.length % 3 !== 0)
    throw new BrainForestError(`${what}: indices has ${indices.length} numbers, not a multiple of 3`);
  const nv = positions.length / 3;
  if (nv === 0) throw new BrainForestError(`${what}: the mesh has no vertices`);
  for (let i = 0; i < positions.length; ++i)
    if (!Number.isFinite(positions[i]))
      throw new BrainForestError(`${what}: positions[${i}] is ${positions[i]}, coordinates must be finite`);
  for (let i = 0; i < indices.length; ++i)
    if (indices[i] >= nv)
      throw new BrainForestError(
        `${what}: indices[${i}] = ${indices[i]} is out of range (${nv} vertices, triangle ${Math.floor(i / 3)})`,
      );
  return nv;
}

function vector3(x, what) {
  const ok =
    (Array.isArray(x) || x instanceof Float32Array || x instanceof Float64Array) &&
    x.length === 3 &&
    Array.from(x).every((a) => typeof a === 'number' && Number.isFinite(a));
  if (!ok) throw new BrainForestError(`${what} must be 3 finite numbers, got ${typeName(x)}`);
  return Float64Array.from(x);
}

export function featuresApi(raw) {
  return {
    // Principal curvatures and the feature stage of shared/features/surface_features.h, the same
    // as `brainforest curvature [--rings K | --radius R] [--order N] [--fit F]`: options {rings:
    // 1..4 (default 2) | radius: mm > 0 (the vertices within R, connected through such vertices;
    // not both), order: 2 | 3 | 4 (default 2: degree of the height function fitted), fit:
    // 'interpolate' (the default with an order) | 'approximate' | 'auto' (the default without one;
    // the last two with order 2 only; auto fits order 4 interpolating and order 2 approximating and
    // keeps the one with the smoother mean curvature)}; a number is taken as
    // {rings}.  Returns {k1, k2, mean, gauss, curvedness, shapeIndex, eMax, eMin: Float64Array
    // (#V, 1/mm, 1/mm^2 for gauss and e*), region: Int32Array (#V, vertex region type as the
    // CLI's `region` column), regionId: Int32Array (#V), d1, d2, normal: Float32Array (3 #V,
    // unit), crest, valley: Uint32Array (one vertex index per crest / valley point, thesis III-D:
    // the vertices the CLI's --extremal-points lists as `crest` / `valley`, in its order, and a
    // glb's crest_points / valley_points before Draco's renumbering), fit: 'interpolate' |
    // 'approximate' and fitOrder: 2 | 3 | 4 (what was fitted, auto's choice included), noiseSigma
    // (mm: auto's pooled noise estimate, else 0), lowerOrderFits, grownNeighbourhoods (vertex
    // counts)}: the last five are the CLI summary's fit, fit_order, noise_sigma_mm,
    // lower_order_fits and grown_neighbourhoods.
    computeCurvature(positions, indices, opts) {
      const what = 'computeCurvature';
      checkMesh(positions, indices, what);
      const o =
        typeof opts === 'number' ? { rings: opts } : options(opts, what, ['rings', 'radius', 'order', 'fit']);
      if (o.rings !== undefined && o.radius !== undefined)
        throw new BrainForestError(`${what}: give option rings or radius, not both`);
      const given = {};
      if (o.radius !== undefined) {
        if (typeof o.radius !== 'number' || !Number.isFinite(o.radius) || !(o.radius > 0))
          throw new BrainForestError(
            `${what}: option radius must be a finite number > 0 (mm), got ${o.radius}`,
          );
        given.radius = o.radius;
      } else {
        const rings = o.rings === undefined ? 2 : o.rings;
        if (!Number.isInteger(rings) || rings < 1 || rings > 4)
          throw new BrainForestError(`${what}: option rings must be an integer in 1..4, got ${rings}`);
        given.rings = rings;
      }
      const order = o.order === undefined ? 2 : o.order;
      if (![2, 3, 4].includes(order))
        throw new BrainForestError(`${what}: option order must be 2, 3 or 4, got ${JSON.stringify(order)}`);
      const fit = o.fit === undefined ? (o.order === undefined ? 'auto' : 'interpolate') : o.fit;
      if (!['interpolate', 'approximate', 'auto'].includes(fit))
        throw new BrainForestError(
          `${what}: option fit must be 'interpolate', 'approximate' or 'auto', got ${JSON.stringify(fit)}`,
        );
      if (fit !== 'interpolate' && order !== 2)
        throw new BrainForestError(
          `${what}: option fit '${fit}' fits order 2 (auto: 2 or 4 itself); leave order out (got order ${order})`,
        );
      given.order = order;
      given.fit = fit;
      const r = unwrap(raw.computeCurvature(positions, indices, given));
      return {
        k1: r.k1,
        k2: r.k2,
        mean: r.mean,
        gauss: r.gauss,
        curvedness: r.curvedness,
        shapeIndex: r.shapeIndex,
        eMax: r.eMax,
        eMin: r.eMin,
        region: r.region,
        regionId: r.regionId,
        d1: r.d1,
        d2: r.d2,
        normal: r.normal,
        crest: r.crest,
        valley: r.valley,
        fit: r.fit,
        fitOrder: r.fitOrder,
        noiseSigma: r.noiseSigma,
        lowerOrderFits: r.lowerOrderFits,
        grownNeighbourhoods: r.grownNeighbourhoods,
      };
    },

    // The polylines where the plane through `point` with normal `normal` (3 numbers each; the
    // normal need not be unit) cuts the mesh (shared/surfaces/mesh_plane_section.h).  Returns
    // {points: Float32Array (3 #points), offsets: Uint32Array (#polylines + 1), closed: Uint8Array
    // (#polylines)}: polyline i is points offsets[i] .. offsets[i+1]-1, and closed[i] = 1 for a
    // closed loop (its first point is not repeated).
    sliceMesh(positions, indices, point, normal) {
      const what = 'sliceMesh';
      checkMesh(positions, indices, what);
      const p = vector3(point, `${what}: point`);
      const n = vector3(normal, `${what}: normal`);
      if (n[0] === 0 && n[1] === 0 && n[2] === 0)
        throw new BrainForestError(`${what}: normal must not be the zero vector`);
      const r = unwrap(raw.sliceMesh(positions, indices, p, n));
      return { points: r.points, offsets: r.offsets, closed: r.closed };
    },
  };
}
