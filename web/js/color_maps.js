// Colour maps of the surface viewer (thesis Chapter III, Mesh Viewer): which per-vertex value each
// map shows, its units, and value -> RGB.  No three.js and no DOM here, so the legend (ui) and
// the vertex colours (surface_view) are computed by the same functions.
//
// Continuous maps colour over the map's range [min, max] (the file's metric_ranges, or the
// values' own extremes after a recompute) and clamp outside it; diverging maps put their neutral
// colour at 0 whenever 0 is inside the range, so the sign of a curvature reads at a glance.

// Koenderink's shape index scale: cup (-1) blue, rut cyan, saddle (0) green, ridge yellow, cap
// (+1) red.  In this project's signs (principal_curvatures.h) +1 is a convex cap (gyral crown).
const kShapeIndexStops = [
  [0.0, [0.13, 0.25, 0.85]],
  [0.25, [0.2, 0.75, 0.9]],
  [0.5, [0.35, 0.8, 0.3]],
  [0.75, [0.95, 0.85, 0.2]],
  [1.0, [0.85, 0.15, 0.12]],
];
// Sequential for curvedness (>= 0): dark blue to yellow (viridis-like).
const kSequentialStops = [
  [0.0, [0.27, 0.0, 0.33]],
  [0.25, [0.23, 0.32, 0.55]],
  [0.5, [0.13, 0.57, 0.55]],
  [0.75, [0.37, 0.79, 0.38]],
  [1.0, [0.99, 0.91, 0.14]],
];
// Diverging for mean and Gaussian curvature: blue (negative), light grey (0), red (positive).
const kNegative = [0.15, 0.35, 0.85];
const kNeutral = [0.86, 0.86, 0.86];
const kPositive = [0.85, 0.2, 0.15];

// Region types as in shared/features/topological_regions.h (RegionType).
export const kRegionTypes = [
  { type: 0, name: 'plain', color: [0.62, 0.62, 0.62] },
  { type: 1, name: 'protrusion', color: [0.88, 0.42, 0.2] },
  { type: 2, name: 'depression', color: [0.22, 0.45, 0.9] },
  { type: 3, name: 'saddle', color: [0.35, 0.78, 0.35] },
];

// name -> {attribute: the glb attribute as three.js names it (GLTFLoader lower-cases custom
// attributes: _SHAPE_INDEX -> _shape_index), key: the field of computeCurvature's result (and of
// recompute().values), label, units, kind}.
export const kColorMaps = {
  shape_index: {
    attribute: '_shape_index',
    key: 'shapeIndex',
    label: 'shape index',
    units: '',
    kind: 'shape',
  },
  curvedness: {
    attribute: '_curvedness',
    key: 'curvedness',
    label: 'curvedness',
    units: '1/mm',
    kind: 'sequential',
  },
  mean: { attribute: '_mean', key: 'mean', label: 'mean curvature', units: '1/mm', kind: 'diverging' },
  gauss: {
    attribute: '_gauss',
    key: 'gauss',
    label: 'Gaussian curvature',
    units: '1/mm²',
    kind: 'diverging',
  },
  region: { attribute: '_region_type', key: 'region', label: 'region type', units: '', kind: 'categorical' },
  // The anatomy stage's gyri (optional _GYRUS_ID of the glb): a colour per gyrus id, grey for 0.
  gyri: { attribute: '_gyrus_id', key: 'gyrusId', label: 'gyrus', units: '', kind: 'gyri' },
};

// The colour of gyrus `id`, as the label files give it (native/io/gifti_io.h labelWithColour):
// 0 (non-neocortex) grey; else hue id x 137.508 degrees (the golden angle), saturation 0.7, value
// 0.95, 0.75, 0.85, 0.65 by id mod 4, so a gyrus has the same colour here and in Workbench.
export function gyrusColor(id, out = [0, 0, 0], o = 0) {
  if (!(id > 0)) {
    out[o] = out[o + 1] = out[o + 2] = 0.6;
    return out;
  }
  const h = ((id * 137.508) % 360) / 60;
  const s = 0.7;
  const v = [0.95, 0.75, 0.85, 0.65][id % 4];
  const i = Math.floor(h);
  const f = h - i;
  const [p, q, t] = [v * (1 - s), v * (1 - s * f), v * (1 - s * (1 - f))];
  const rgb = [
    [v, t, p],
    [q, v, p],
    [p, v, t],
    [p, q, v],
    [t, p, v],
    [v, p, q],
  ][i % 6];
  out[o] = rgb[0];
  out[o + 1] = rgb[1];
  out[o + 2] = rgb[2];
  return out;
}

// Every per-vertex value the viewer keeps: glb attribute -> computeCurvature field.
export const kMetricAttributes = {
  _shape_index: 'shapeIndex',
  _curvedness: 'curvedness',
  _mean: 'mean',
  _gauss: 'gauss',
  _k1: 'k1',
  _k2: 'k2',
  _e_max: 'eMax',
  _e_min: 'eMin',
  _region_type: 'region',
  _region_id: 'regionId',
};

// The extras' metric_ranges are keyed by the glb attribute name (upper case).
export const rangeKeyOf = (attribute) => attribute.toUpperCase();

function interpolate(stops, t, out, o) {
  if (!(t > 0)) t = 0; // NaN too
  if (t > 1) t = 1;
  let i = 1;
  while (i < stops.length - 1 && stops[i][0] < t) ++i;
  const [t0, c0] = stops[i - 1];
  const [t1, c1] = stops[i];
  const s = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
  for (let c = 0; c < 3; ++c) out[o + c] = c0[c] + s * (c1[c] - c0[c]);
}

// Writes the colour of `value` (RGB in 0..1) at out[o..o+2].
export function colorOf(map, value, [min, max], out, o = 0) {
  const kind = kColorMaps[map].kind;
  if (kind === 'gyri') {
    gyrusColor(Math.round(value), out, o);
    return;
  }
  if (kind === 'categorical') {
    const c = kRegionTypes[value | 0]?.color ?? [1, 0, 1];
    out[o] = c[0];
    out[o + 1] = c[1];
    out[o + 2] = c[2];
    return;
  }
  if (!Number.isFinite(value)) {
    out[o] = out[o + 1] = out[o + 2] = 0.3;
    return;
  }
  if (kind === 'shape') return interpolate(kShapeIndexStops, (value - min) / (max - min || 1), out, o);
  if (kind === 'sequential') return interpolate(kSequentialStops, (value - min) / (max - min || 1), out, o);
  // Diverging: neutral at 0 if the range straddles it, else at the range's end nearest 0.
  const zero = Math.min(Math.max(0, min), max);
  let far;
  let t;
  if (value >= zero) [far, t] = [kPositive, max > zero ? (value - zero) / (max - zero) : 0];
  else [far, t] = [kNegative, zero > min ? (zero - value) / (zero - min) : 0];
  t = Math.min(1, Math.max(0, t));
  for (let c = 0; c < 3; ++c) out[o + c] = kNeutral[c] + t * (far[c] - kNeutral[c]);
}

// [min, max] of finite values.
export function rangeOf(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < values.length; ++i) {
    const x = values[i];
    if (x < lo) lo = x;
    if (x > hi) hi = x;
  }
  return lo <= hi ? [lo, hi] : [0, 0];
}

// CSS colour of an RGB triple in 0..1.
export const css = (rgb) => `rgb(${rgb.map((x) => Math.round(255 * x)).join(', ')})`;

// CSS linear-gradient of a continuous map over its range, left = min.
export function gradientCss(map, range, steps = 16) {
  const rgb = [0, 0, 0];
  const stops = [];
  for (let i = 0; i <= steps; ++i) {
    colorOf(map, range[0] + ((range[1] - range[0]) * i) / steps, range, rgb);
    stops.push(`${css(rgb)} ${((100 * i) / steps).toFixed(1)}%`);
  }
  return `linear-gradient(to right, ${stops.join(', ')})`;
}
