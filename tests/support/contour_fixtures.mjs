// Analytic contour-stack fixtures for the JS test layers, generated on the fly (nothing is
// committed), and the writer of contour stack format v1 (shared/contours/contour_stack_io.h).
//
// Every fixture carries its analytic truth: section and contour counts, point counts, and the
// world bounding box, so that tests check against geometry rather than against earlier output.

// Serialize a stack {name, frame: {origin, u, v, normal}, sections: [{offset, contours: [[[u, v]...]]}],
// links} as format v1.
export function writeContourStack(stack) {
  return JSON.stringify(
    {
      format: 'brainforest-contours',
      version: 1,
      units: 'mm',
      name: stack.name,
      frame: stack.frame,
      sections: stack.sections,
      links: stack.links ?? [],
    },
    null,
    1,
  );
}

export const kStandardFrame = { origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0], normal: [0, 0, 1] };

// Counter-clockwise circle of n points (n a multiple of 4, so the extremes are exact points).
export function circle(cu, cv, radius, n, clockwise = false) {
  const pts = [];
  for (let i = 0; i < n; ++i) {
    const t = ((clockwise ? -1 : 1) * 2 * Math.PI * i) / n;
    // Exact values at the quarter turns keep the bbox exact.
    const q = i % (n / 4) === 0 ? (i / (n / 4)) % 4 : -1;
    const c = q >= 0 ? [1, 0, -1, 0][q] : Math.cos(t);
    const s = q >= 0 ? [0, 1, 0, -1][q] * (clockwise ? -1 : 1) : Math.sin(t);
    pts.push([cu + radius * c, cv + radius * s]);
  }
  return pts;
}

// Sphere of `radius` about the frame's origin (u = v = 0, offset 0), cut every `spacing` mm:
// sections at k * spacing for |k * spacing| < radius, one circle each.
export function sphereFixture({
  radius = 20,
  spacing = 0.7,
  pointsPerContour = 64,
  frame = kStandardFrame,
  name = 'sphere',
} = {}) {
  const kmax = Math.floor(radius / spacing - 1e-9);
  const sections = [];
  for (let k = -kmax; k <= kmax; ++k) {
    const offset = Math.round(k * spacing * 1e9) / 1e9;
    const r = Math.sqrt(radius * radius - offset * offset);
    sections.push({ offset, contours: [circle(0, 0, r, pointsPerContour)] });
  }
  const stack = { name, frame, sections };
  // World bbox: the equator's extremes along u and v, the end sections along the normal.
  const endOffset = kmax * spacing;
  const bbox = [0, 1, 2].map((a) => {
    // For axis-aligned frames only (the fixtures' frames are permutations of the unit axes).
    const du = radius * Math.abs(frame.u[a]);
    const dv = radius * Math.abs(frame.v[a]);
    const dn = endOffset * Math.abs(frame.normal[a]);
    const d = Math.max(du, dv, dn);
    return [frame.origin[a] - d, frame.origin[a] + d];
  });
  return {
    stack,
    text: writeContourStack(stack),
    expected: {
      name,
      sections: sections.length,
      contours: sections.length,
      points: sections.length * pointsPerContour,
      bbox: [bbox.map((b) => b[0]), bbox.map((b) => b[1])],
      maxNestingDepth: 0,
    },
  };
}

// A thick-walled tube along the normal: per section an outer circle R and a hole r (written
// clockwise-first on purpose: the reader must normalize orientation), plus a separate island.
export function tubeFixture({
  outer = 10,
  inner = 6,
  sections = 5,
  spacing = 1,
  n = 32,
  name = 'tube',
} = {}) {
  const list = [];
  for (let k = 0; k < sections; ++k) {
    list.push({
      offset: k * spacing,
      contours: [circle(0, 0, inner, n, false), circle(0, 0, outer, n, true), circle(25, 0, 3, n)],
    });
  }
  const stack = { name, frame: kStandardFrame, sections: list };
  return {
    stack,
    text: writeContourStack(stack),
    expected: {
      name,
      sections,
      contours: 3 * sections,
      points: 3 * sections * n,
      bbox: [
        [-outer, -outer, 0],
        [28, outer, (sections - 1) * spacing],
      ],
      maxNestingDepth: 1,
      // Per section, in file order: hole (depth 1), outer (0), island (0).
      depths: [1, 0, 0],
    },
  };
}

// Inputs the reader must reject, each with the words its message must contain (lower case).
export function badFixtures() {
  const good = sphereFixture({ radius: 5, spacing: 1, pointsPerContour: 8 }).stack;
  const clone = () => JSON.parse(JSON.stringify(good));
  const cases = [];
  const add = (name, text, words) => cases.push({ name, text, words });
  add('not JSON', 'this is not json {', []);
  add('truncated JSON', writeContourStack(good).slice(0, 100), []);
  add('wrong format', JSON.stringify({ ...JSON.parse(writeContourStack(good)), format: 'something-else' }), [
    'format',
  ]);
  add('wrong version', JSON.stringify({ ...JSON.parse(writeContourStack(good)), version: 99 }), ['version']);
  {
    const o = JSON.parse(writeContourStack(good));
    delete o.sections;
    add('missing sections', JSON.stringify(o), ['sections']);
  }
  {
    const s = clone();
    [s.sections[1].offset, s.sections[2].offset] = [s.sections[2].offset, s.sections[1].offset];
    add('offsets not increasing', writeContourStack(s), ['offset']);
  }
  {
    const s = clone();
    s.sections[2].contours[0] = s.sections[2].contours[0].slice(0, 2);
    add('contour of two points', writeContourStack(s), ['section 2', 'fewer than 3']);
  }
  {
    const s = clone();
    s.sections[1].contours[0] = [
      [0, 0],
      [2, 2],
      [2, 0],
      [0, 2],
    ];
    add('self-intersecting contour (bow tie)', writeContourStack(s), ['self-intersecting']);
  }
  {
    const s = clone();
    s.sections[1].contours.push(circle(3, 0, 2, 8));
    add('two contours of one section cross', writeContourStack(s), ['contour 1', 'cross']);
  }
  {
    const s = clone();
    s.frame = { ...s.frame, u: [1, 0.5, 0] };
    add('frame not orthonormal', writeContourStack(s), ['frame']);
  }
  {
    const s = clone();
    s.frame = { ...s.frame, normal: [0, 0, -1] };
    add('frame left-handed', writeContourStack(s), ['frame']);
  }
  add(
    'not finite (1e999)',
    writeContourStack(clone()).replace(/"offset": *-?[0-9.]+/, '"offset": 1e999'),
    [],
  );
  return cases;
}
