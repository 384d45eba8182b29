// The viewer's check of macro_elements.json (web/js/macro_elements_file.js, run by the file worker;
// docs/formats.md "Macro elements"), under plain Node: the cube-sphere layout of
// tests/support/macro_element_fixtures.mjs passes, what the worker sends the page has the file's
// numbers and no patch (the sides as flat polyline sets equal to the file's), its summary
// (web/js/macro_elements.js) likewise, the side segments are counted, and each corruption is
// refused with a message naming the key.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import { sideSegments, summarizeMacroElements } from '../../web/js/macro_elements.js';
import { checkMacroElements, packMacroElements } from '../../web/js/macro_elements_file.js';
import { polylineAt, polylineCount } from '../../web/js/polylines.js';
import { cubeSphereLayout, sideSegmentCount } from '../support/macro_element_fixtures.mjs';

const layout = cubeSphereLayout();
const fresh = () => JSON.parse(JSON.stringify(layout.json));

describe('macro_elements.json checker', () => {
  test('the fixture passes; summary and segments follow the file', () => {
    const m = checkMacroElements(fresh(), 'me.json');
    assert.equal(m.macro_elements.length, 20);
    assert.equal(m.layout.sides.length, 44); // 5 faces x 4 inner sides + 16 half edges + 8 on the border
    const packed = packMacroElements(m);
    assert.equal(packed.sides.count, 44);
    for (const s of ['pial', 'white']) {
      assert.ok(packed.sides[s].points instanceof Float64Array, s);
      assert.equal(polylineCount(packed.sides[s]), 44, s);
      m.layout.sides.forEach((side, i) =>
        assert.deepEqual(polylineAt(packed.sides[s], i), side[s], `${s} ${i}`),
      );
    }
    assert.deepEqual(
      Array.from(packed.sides.macroElements),
      m.layout.sides.flatMap((side) => [side.macro_elements[0], side.macro_elements[1] ?? 0]),
    );
    assert.ok(
      packed.macro_elements.every((e) => e.patch === undefined),
      'no patch coefficients for the page',
    );
    assert.deepEqual(summarizeMacroElements(packed), summarizeMacroElements(m));
    const segments = sideSegments(packed);
    assert.deepEqual(segments, { pial: sideSegmentCount(layout), white: sideSegmentCount(layout) });
    assert.equal(segments.white, 44 * 8);
    const names = { gyrus: (id) => `G${id}`, lobe: (id) => `L${id}` };
    const list = summarizeMacroElements(m, names);
    assert.equal(list.length, 20);
    for (const [i, e] of list.entries()) {
      const want = layout.macroElements[i];
      assert.equal(e.id, want.id);
      assert.equal(e.name, want.name);
      assert.equal(e.gyrusName, `G${want.gyrus}`);
      assert.equal(e.lobeName, `L${want.lobe}`);
      assert.deepEqual(e.neighbours, want.neighbours);
      assert.deepEqual(e.fit, want.fit);
      assert.deepEqual(e.alignment_deg, want.alignment_deg);
      assert.deepEqual(e.corners, want.corners);
      assert.equal(e.patch, undefined);
    }
  });

  const refused = [
    ['not an object', (m) => 42, /^me\.json: not a JSON object$/],
    [
      'format',
      (m) => ({ ...m, format: 'brainforest-anatomy' }),
      /^me\.json: format: expected "brainforest-macro-elements"/,
    ],
    ['version', (m) => ({ ...m, version: 2 }), /^me\.json: version: 2 is not supported/],
    ['hemisphere', (m) => ({ ...m, hemisphere: 'up' }), /^me\.json: hemisphere: expected "left" or "right"/],
    ['no list', (m) => ({ ...m, macro_elements: undefined }), /^me\.json: missing array "macro_elements"$/],
    ['no layout', (m) => ({ ...m, layout: [] }), /^me\.json: missing object "layout"$/],
    [
      'ids out of order',
      (m) => ((m.macro_elements[3].id = 7), m),
      /^me\.json: macro_elements\[3\]\.id: expected 4 \(ids 1\.\.M in order\), got 7$/,
    ],
    [
      'gyrus',
      (m) => ((m.macro_elements[1].gyrus = 1.5), m),
      /^me\.json: macro_elements\[1\]\.gyrus: expected an integer >= 1, got 1\.5$/,
    ],
    [
      'name',
      (m) => (delete m.macro_elements[0].name, m),
      /^me\.json: macro_elements\[0\]\.name: expected a string$/,
    ],
    [
      'three corners',
      (m) => (m.macro_elements[2].corners.white.pop(), m),
      /^me\.json: macro_elements\[2\]\.corners\.white: expected 4 points \[x, y, z\], got 3$/,
    ],
    [
      'a bad corner',
      (m) => ((m.macro_elements[2].corners.pial[1] = [1, 2]), m),
      /^me\.json: macro_elements\[2\]\.corners\.pial\[1\]: expected \[x, y, z\] of finite numbers, got an array of 2$/,
    ],
    [
      'three neighbours',
      (m) => (m.macro_elements[2].neighbours.pop(), m),
      /^me\.json: macro_elements\[2\]\.neighbours: expected 4 entries \(an id or null\), got an array of 3$/,
    ],
    [
      'a missing neighbour',
      (m) => ((m.macro_elements[5].neighbours[0] = 99), m),
      /^me\.json: macro_elements\[5\]\.neighbours\[0\]: macro element 99 does not exist \(ids 1\.\.20\)$/,
    ],
    [
      'a one-way neighbour',
      (m) => ((m.macro_elements[0].neighbours[0] = 20), m),
      /^me\.json: macro_elements\[0\]\.neighbours\[0\]: macro element 20 lists 1 across 0 sides, not exactly one$/,
    ],
    [
      'fit',
      (m) => ((m.macro_elements[4].fit.white.p95_mm = 'x'), m),
      /^me\.json: macro_elements\[4\]\.fit\.white\.p95_mm: expected a number, got "x"$/,
    ],
    [
      'fit vertices',
      (m) => ((m.macro_elements[4].fit.pial.vertices = -1), m),
      /^me\.json: macro_elements\[4\]\.fit\.pial\.vertices: expected an integer >= 0/,
    ],
    [
      'alignment',
      (m) => (delete m.macro_elements[6].alignment_deg.after, m),
      /^me\.json: macro_elements\[6\]\.alignment_deg\.after: expected a number/,
    ],
    ['no sides', (m) => (delete m.layout.sides, m), /^me\.json: layout: missing array "sides"$/],
    [
      'a side of no ME',
      (m) => ((m.layout.sides[3].macro_elements = [0, 2]), m),
      /^me\.json: layout\.sides\[3\]\.macro_elements\[0\]: macro element 0 does not exist$/,
    ],
    [
      'a side of one point',
      (m) => (m.layout.sides[7].pial.splice(1), m),
      /^me\.json: layout\.sides\[7\]\.pial: a side needs at least 2 points, got 1$/,
    ],
    [
      'a side point not finite',
      (m) => ((m.layout.sides[7].white[2] = [0, null, 0]), m),
      /^me\.json: layout\.sides\[7\]\.white\[2\]: expected \[x, y, z\] of finite numbers/,
    ],
  ];
  for (const [what, corrupt, message] of refused)
    test(`refused: ${what}`, () => {
      assert.throws(
        () => checkMacroElements(corrupt(fresh()), 'me.json'),
        (e) => (assert.match(e.message, message), true),
      );
    });
});
