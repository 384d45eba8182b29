// The viewer in headless Chromium: loading through the WASM core, numbers on screen and in
// stats(), the section slider, errors shown in the page, and a canvas that is not blank.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { launchBrowser, openViewer, repo, startServer } from '../support/browser.mjs';
import { badFixtures, sphereFixture, tubeFixture } from '../support/contour_fixtures.mjs';
import { countNonBackground, decodePng } from '../support/png.mjs';

const sphere = sphereFixture({ radius: 20, spacing: 0.7 });
const tube = tubeFixture();

describe('viewer', () => {
  let server;
  let browser;
  let emptyOut;
  before(async () => {
    emptyOut = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-out-empty-'));
    [server, browser] = await Promise.all([startServer({ outDir: emptyOut }), launchBrowser()]);
  });
  after(async () => {
    await Promise.all([server?.close(), browser?.close()]);
    fs.rmSync(emptyOut, { recursive: true, force: true });
  });

  test('WebGL2 runs on SwiftShader', async () => {
    const page = await browser.context.newPage();
    await page.goto(server.url + 'index.html');
    const renderer = await page.evaluate(() => {
      const gl = document.createElement('canvas').getContext('webgl2');
      if (!gl) return null;
      const ext = gl.getExtension('WEBGL_debug_renderer_info');
      return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
    });
    await page.close();
    assert.ok(renderer, 'no WebGL2 context');
    assert.match(renderer, /SwiftShader/i);
  });

  test('loads a sphere stack: counts, section, on-screen numbers', async (t) => {
    const { page, problems, loadMs } = await openViewer(browser.context, server.url);
    const ready = await page.evaluate(() => window.brainforest.stats());
    t.diagnostic(
      `viewer ready in ${loadMs} ms (page), core ${ready.timings.coreMs.toFixed(0)} ms, ready ${ready.timings.readyMs.toFixed(0)} ms`,
    );
    assert.deepEqual(ready.stacks, [], 'no default stacks in an empty out/');
    assert.equal(ready.error, null);

    const stats = await page.evaluate((text) => window.brainforest.loadContours(text), sphere.text);
    assert.deepEqual(stats.stacks, [
      {
        name: 'sphere',
        sections: sphere.expected.sections,
        contours: sphere.expected.contours,
        points: sphere.expected.points,
      },
    ]);
    // The viewer opens on the middle section: k = 28 of 57, the equator (offset 0).
    assert.equal(stats.section.count, 57);
    assert.equal(stats.section.index, 28);
    assert.ok(Math.abs(stats.section.offset - 0) < 1e-9);
    assert.equal(stats.section.contours, 1);
    assert.equal(await page.textContent('#section-offset'), '0.00');
    assert.equal(await page.textContent('#section-contours'), '1');
    assert.equal(await page.textContent('#section-index'), '29 / 57');
    assert.match(await page.textContent('#stats-body'), /sphere\s*57\s*57\s*3,648/);
    assert.equal(await page.isVisible('#error'), false);
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('the section slider moves the section and the readout', async () => {
    const { page } = await openViewer(browser.context, server.url);
    await page.evaluate((text) => window.brainforest.loadContours(text), tube.text);
    // Tube: 5 sections at 0, 1, 2, 3, 4 mm, 3 contours each.
    await page.fill('#section-slider', '4');
    let s = await page.evaluate(() => window.brainforest.stats().section);
    assert.equal(s.index, 4);
    assert.equal(s.offset, 4);
    assert.equal(s.contours, 3);
    assert.equal(await page.textContent('#section-offset'), '4.00');
    assert.equal(await page.textContent('#section-contours'), '3');
    await page.fill('#section-slider', '0');
    assert.equal(await page.textContent('#section-offset'), '0.00');
    // setSection clamps to the stack.
    s = await page.evaluate(() => window.brainforest.setSection(99));
    assert.equal(s.index, 4);
    assert.equal(await page.inputValue('#section-slider'), '4');
    await page.close();
  });

  test('sphere: slider to section k shows offset (k - 28) * 0.7 and one contour', async () => {
    const { page } = await openViewer(browser.context, server.url);
    await page.evaluate((text) => window.brainforest.loadContours(text), sphere.text);
    for (const k of [0, 10, 56]) {
      await page.fill('#section-slider', String(k));
      const s = await page.evaluate(() => window.brainforest.stats().section);
      assert.equal(s.index, k);
      assert.ok(Math.abs(s.offset - (k - 28) * 0.7) < 1e-9, `offset ${s.offset}`);
      assert.equal(await page.textContent('#section-offset'), ((k - 28) * 0.7).toFixed(2));
      assert.equal(s.contours, 1);
    }
    await page.close();
  });

  test('a bad file shows a readable error and keeps what was shown', async () => {
    const { page } = await openViewer(browser.context, server.url);
    await page.evaluate((text) => window.brainforest.loadContours(text), tube.text);
    for (const bad of badFixtures().slice(0, 6)) {
      const message = await page.evaluate(
        (text) =>
          window.brainforest.loadContours(text).then(
            () => null,
            (e) => `${e.name}: ${e.message}`,
          ),
        bad.text,
      );
      assert.match(message, /^BrainForestError: /, bad.name);
      assert.equal(await page.isVisible('#error'), true, bad.name);
      const shown = await page.textContent('#error');
      assert.ok(
        shown.length > 10 && message.endsWith(shown.replace(/^.*?: /, '')),
        `${bad.name}: '${shown}' vs '${message}'`,
      );
      for (const word of bad.words)
        assert.ok(shown.toLowerCase().includes(word), `${bad.name}: '${shown}' lacks '${word}'`);
      const s = await page.evaluate(() => window.brainforest.stats());
      assert.equal(s.stacks.length, 1, 'the previous stack stays');
      assert.equal(s.stacks[0].name, 'tube');
    }
    // Not a blank page: the header, the table and the 2D view are still there.
    const text = await page.textContent('body');
    assert.match(text, /BrainForest/);
    assert.match(await page.textContent('#stats-body'), /tube/);
    assert.equal(await page.textContent('#status'), '1 stack(s), 15 contours');
    // A later good load clears the error.
    await page.evaluate((text) => window.brainforest.loadContours(text), sphere.text);
    assert.equal(await page.isVisible('#error'), false);
    await page.close();
  });

  test('a missing URL shows the HTTP error', async () => {
    const { page } = await openViewer(browser.context, server.url);
    const message = await page.evaluate(() =>
      window.brainforest.loadContours('/out/contours/nothing.json').then(
        () => null,
        (e) => e.message,
      ),
    );
    assert.match(message, /nothing\.json: HTTP 404/);
    assert.match(await page.textContent('#error'), /HTTP 404/);
    await page.close();
  });

  test('a chosen file is parsed by the core', async () => {
    const { page } = await openViewer(browser.context, server.url);
    await page.setInputFiles('#file-input', {
      name: 'tube.json',
      mimeType: 'application/json',
      buffer: Buffer.from(tube.text),
    });
    await page.waitForFunction(() => window.brainforest.stats().stacks.length === 1);
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(s.stacks[0], { name: 'tube', sections: 5, contours: 15, points: 480 });
    await page.close();
  });

  test('a dropped file is parsed by the core, a dropped bad file shows its error', async () => {
    const { page } = await openViewer(browser.context, server.url);
    const drop = (name, text) =>
      page.evaluate(
        ([name, text]) => {
          const data = new DataTransfer();
          data.items.add(new File([text], name, { type: 'application/json' }));
          document.body.dispatchEvent(
            new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }),
          );
        },
        [name, text],
      );
    await drop('sphere.json', sphere.text);
    await page.waitForFunction(() => window.brainforest.stats().stacks.length === 1);
    assert.equal((await page.evaluate(() => window.brainforest.stats())).stacks[0].contours, 57);
    await drop('broken.json', badFixtures().find((b) => b.name === 'offsets not increasing').text);
    await page.waitForSelector('#error:not([hidden])');
    assert.match(await page.textContent('#error'), /^broken: section 2: offset -3 does not increase/);
    await page.close();
  });

  test('the 3D canvas is not blank (screenshot, decoded in Node)', async (t) => {
    const { page } = await openViewer(browser.context, server.url);
    const empty = countNonBackground(decodePng(await page.locator('#canvas3d').screenshot()));
    await page.evaluate((text) => window.brainforest.loadContours(text), sphere.text);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const image = decodePng(await page.locator('#canvas3d').screenshot());
    const area = image.width * image.height;
    const lit = countNonBackground(image);
    // Before loading only the hint text over the canvas differs from the black background.
    assert.ok(empty / area < 0.01, `empty canvas: ${empty} of ${area} pixels not background`);
    // 57 circles and the section plane seen obliquely cover a good part of the view, not all of it.
    const fraction = (lit - empty) / area;
    assert.ok(fraction > 0.02 && fraction < 0.8, `non-background fraction ${fraction.toFixed(4)}`);
    t.diagnostic(`3D canvas ${image.width}x${image.height}: ${(100 * fraction).toFixed(1)} % drawn`);
    await page.close();
  });
});

describe('viewer with out/contours from `brainforest build`', () => {
  let server;
  let browser;
  let out;
  before(async () => {
    out = fs.mkdtempSync(path.join(os.tmpdir(), 'bf-out-'));
    fs.mkdirSync(path.join(out, 'contours'));
    fs.writeFileSync(path.join(out, 'contours/pial.json'), sphereFixture({ radius: 20, name: 'pial' }).text);
    fs.writeFileSync(
      path.join(out, 'contours/white.json'),
      sphereFixture({ radius: 15, name: 'white' }).text,
    );
    fs.writeFileSync(path.join(out, 'contours/tube.json'), tube.text);
    [server, browser] = await Promise.all([startServer({ outDir: out }), launchBrowser()]);
  });
  after(async () => {
    await Promise.all([server?.close(), browser?.close()]);
    fs.rmSync(out, { recursive: true, force: true });
  });

  test('loads pial.json and white.json by default and matches their sections', async (t) => {
    const { page, loadMs } = await openViewer(browser.context, server.url);
    t.diagnostic(`viewer with two default stacks ready in ${loadMs} ms`);
    const s = await page.evaluate(() => window.brainforest.stats());
    // r = 20 -> 57 sections; r = 15 at 0.7 mm -> |k| <= 21 -> 43 sections, on the same offsets.
    assert.deepEqual(
      s.stacks.map((x) => [x.name, x.sections, x.contours]),
      [
        ['pial', 57, 57],
        ['white', 43, 43],
      ],
    );
    assert.equal(s.section.contours, 2);
    assert.deepEqual(
      s.section.perStack.map((p) => p.index),
      [28, 21],
    );
    // Near the pole only the outer sphere is cut.
    const pole = await page.evaluate(() => window.brainforest.setSection(1));
    assert.equal(pole.contours, 1);
    assert.equal(await page.textContent('#section-contours'), '1');
    assert.equal(await page.textContent('#section-breakdown'), '(pial 1, white –)');
    await page.close();
  });

  test('?contours=URL overrides the defaults', async () => {
    const { page } = await openViewer(browser.context, server.url + '?contours=/out/contours/tube.json');
    const s = await page.evaluate(() => window.brainforest.stats());
    assert.deepEqual(
      s.stacks.map((x) => x.name),
      ['tube'],
    );
    await page.close();
  });
});

// The real thing: the right hemisphere of Colin27 as `brainforest build` cut it (tools/test.sh
// runs the pipeline into $BF_BUILD_OUT).  Counts must equal the native CLI's `inspect`.
const buildOut = process.env.BF_BUILD_OUT;
describe(
  'viewer on the output of `brainforest build`',
  { skip: !buildOut && 'BF_BUILD_OUT is not set' },
  () => {
    let server;
    let browser;
    before(async () => {
      [server, browser] = await Promise.all([startServer({ outDir: buildOut }), launchBrowser()]);
    });
    after(async () => {
      await Promise.all([server?.close(), browser?.close()]);
    });

    test('pial and white of Colin27 load, with the native counts, and draw', async (t) => {
      const cli = process.env.BF_CLI ?? path.join(repo, 'build/native/native/brainforest');
      const expected = ['pial', 'white'].map((name) => {
        const file = path.join(buildOut, 'contours', `${name}.json`);
        assert.ok(fs.existsSync(file), `${file} is missing: did brainforest build run?`);
        const r = spawnSync(cli, ['inspect', file], { encoding: 'utf8', timeout: 120000 });
        assert.equal(r.status, 0, r.stderr);
        const s = JSON.parse(r.stdout);
        return { name, sections: s.sections, contours: s.contours, points: s.points };
      });
      const { page, problems, loadMs } = await openViewer(browser.context, server.url);
      const s = await page.evaluate(() => window.brainforest.stats());
      t.diagnostic(
        `Colin27 pial + white (${expected.map((e) => e.points).reduce((a, b) => a + b)} points) ` +
          `ready in ${loadMs} ms (page); core ${s.timings.coreMs.toFixed(0)} ms, parse + draw ${s.timings.lastLoadMs.toFixed(0)} ms`,
      );
      assert.deepEqual(s.stacks, expected);
      assert.equal(s.error, null);
      assert.deepEqual(problems, []);
      // ~256 coronal sections at 0.7 mm over the right hemisphere (data.md), several contours on the
      // middle one for both surfaces.
      assert.ok(s.section.count > 200 && s.section.count < 320, `${s.section.count} sections`);
      assert.ok(
        s.section.perStack.every((p) => p.index >= 0 && p.contours >= 1),
        JSON.stringify(s.section.perStack),
      );
      assert.equal(await page.textContent('#section-contours'), String(s.section.contours));
      const image = decodePng(await page.locator('#canvas3d').screenshot());
      const fraction = countNonBackground(image) / (image.width * image.height);
      assert.ok(fraction > 0.05, `3D canvas drawn: ${fraction.toFixed(3)}`);
      await page.close();
    });
  },
);
