// Sets of polylines in flat typed arrays: the form in which the file worker (file_worker.js) hands
// the line overlays of anatomy.json and macro_elements.json to the page (issue 19).  A Colin27
// file has hundreds of thousands of [x, y, z] points; as nested JS arrays they would be
// structured-cloned point by point, as two typed arrays their buffers are transferred at no cost.
// No three.js and no DOM: the worker, the views and the Node tests all use it.
//
// A set is {points: Float64Array (x, y, z per point, the file's numbers as read), starts:
// Uint32Array (polylines + 1 point offsets: polyline i is points starts[i] .. starts[i + 1] - 1)}.

// The set of `list`, arrays of [x, y, z]; anything else (a missing polyline) is an empty one.
export function packPolylines(list) {
  const lines = list.map((p) => (Array.isArray(p) ? p : []));
  let n = 0;
  for (const p of lines) n += p.length;
  const points = new Float64Array(3 * n);
  const starts = new Uint32Array(lines.length + 1);
  let k = 0;
  lines.forEach((p, i) => {
    starts[i] = k / 3;
    for (const q of p) {
      points[k++] = q[0];
      points[k++] = q[1];
      points[k++] = q[2];
    }
  });
  starts[lines.length] = n;
  return { points, starts };
}

export const polylineCount = (set) => set.starts.length - 1;

// Points of polyline i.
export const pointsOf = (set, i) => set.starts[i + 1] - set.starts[i];

// Polyline i as [[x, y, z], ...] (tests and small lists; the views read the flat arrays).
export function polylineAt(set, i) {
  const out = [];
  for (let v = set.starts[i]; v < set.starts[i + 1]; ++v)
    out.push([set.points[3 * v], set.points[3 * v + 1], set.points[3 * v + 2]]);
  return out;
}
