// SPDX-License-Identifier: BSD-3-Clause
// Browser test of the plan viewer (docs/viewer.md): Debian's headless chromium, driven by
// playwright-core (third_party/web), opens a page written by `dexplan view` from file://
// with every network request blocked, and checks that
//   - the page loads with no console error and no page error,
//   - the WebGL canvas is not blank (pixel variance of a screenshot of it),
//   - moving the slider changes the drawn object pose and the picture,
//   - the step list highlights the step of the current frame,
//   - the friction-cone toggle hides the cones.
// It saves screenshots into OUT_DIR. Usage:
//   node browser_test.js PLAN.html OUT_DIR [--docs-screenshot docs/images/x.png]
// Exit code 0 when every check passes; each failure is printed.
'use strict';

const assert = require('node:assert/strict');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');

const webDir = path.resolve(__dirname, '../../third_party/web/node_modules');
const { chromium } = require(path.join(webDir, 'playwright-core'));

const [htmlFile, outDir, ...rest] = process.argv.slice(2);
if (!htmlFile || !outDir) {
  console.error('usage: node browser_test.js PLAN.html OUT_DIR [--docs-screenshot FILE]');
  process.exit(2);
}
const docsIndex = rest.indexOf('--docs-screenshot');
const docsScreenshot = docsIndex >= 0 ? rest[docsIndex + 1] : null;
const chromiumPath = process.env.DEXPLAN_CHROMIUM || '/usr/bin/chromium';

// Decodes PNG screenshots with the browser itself (no image package needed): the page gets
// a helper that turns a base64 PNG into its RGBA pixels.
async function installPngDecoder(page) {
  await page.evaluate(() => {
    window.dexplanTestPixels = async (base64) => {
      const image = new Image();
      image.src = `data:image/png;base64,${base64}`;
      await image.decode();
      const c = document.createElement('canvas');
      c.width = image.width;
      c.height = image.height;
      const g = c.getContext('2d');
      g.drawImage(image, 0, 0);
      return g.getImageData(0, 0, c.width, c.height).data;
    };
  });
}

// Variance of the grey level and the number of distinct colours (counted up to 1000).
async function pixelStats(page, png) {
  return page.evaluate(async (base64) => {
    const data = await window.dexplanTestPixels(base64);
    let sum = 0, sum2 = 0;
    const distinct = new Set();
    for (let i = 0; i < data.length; i += 4) {
      const grey = (data[i] + data[i + 1] + data[i + 2]) / 3;
      sum += grey;
      sum2 += grey * grey;
      if (distinct.size < 1000) distinct.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    }
    const n = data.length / 4;
    return { variance: sum2 / n - (sum / n) ** 2, distinctColours: distinct.size };
  }, png.toString('base64'));
}

// Fraction of pixels whose colour differs by more than 30 (sum over R, G, B).
async function pixelDifference(page, pngA, pngB) {
  return page.evaluate(async ([a, b]) => {
    const da = await window.dexplanTestPixels(a), db = await window.dexplanTestPixels(b);
    if (da.length !== db.length) return 1;
    let changed = 0;
    for (let i = 0; i < da.length; i += 4) {
      if (Math.abs(da[i] - db[i]) + Math.abs(da[i + 1] - db[i + 1]) +
          Math.abs(da[i + 2] - db[i + 2]) > 30) ++changed;
    }
    return changed / (da.length / 4);
  }, [pngA.toString('base64'), pngB.toString('base64')]);
}

async function main() {
  fs.mkdirSync(outDir, { recursive: true });
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'dexplan-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1280, height: 760 },
    offline: true,
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      // WebGL without a GPU: ANGLE on SwiftShader (software); Chromium >= 137 needs the
      // second flag to allow it.
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    ],
  });
  const problems = [];
  const blocked = [];
  try {
    // Only the page itself and what it makes (blob: modules, data: images) may load.
    await context.route('**/*', (route) => {
      const url = route.request().url();
      if (url.startsWith('file:') || url.startsWith('blob:') || url.startsWith('data:')) {
        return route.continue();
      }
      blocked.push(url);
      return route.abort();
    });
    const page = context.pages()[0] || (await context.newPage());
    page.on('console', (message) => {
      if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
    });
    page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));

    const url = 'file://' + path.resolve(htmlFile);
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.dexplanViewer && window.dexplanViewer.ready, null,
                               { timeout: 60000 });
    const messageHidden = await page.$eval('#message', (e) => e.hidden);
    assert.ok(messageHidden, 'the page shows an error message: ' +
              (await page.$eval('#message', (e) => e.textContent)));

    await installPngDecoder(page);
    const viewer = await page.evaluateHandle(() => window.dexplanViewer);
    const frameCount = await viewer.evaluate((v) => v.frameCount());
    assert.ok(frameCount >= 2, `expected at least 2 frames, got ${frameCount}`);
    const stepCount = await page.$$eval('#steps li', (items) => items.length);
    assert.ok(stepCount >= 1, 'the step list is empty');

    // Frame 0: canvas not blank, step 0 highlighted.
    const canvas = page.locator('#canvas');
    await page.waitForFunction(() => window.dexplanViewer.renderedFrame() === 0, null,
                               { timeout: 30000 });
    const first = await canvas.screenshot({ path: path.join(outDir, 'viewer_frame_first.png') });
    const firstStats = await pixelStats(page, first);
    console.log(`frame 0: grey variance ${firstStats.variance.toFixed(1)}, ` +
                `${firstStats.distinctColours} distinct colours`);
    assert.ok(firstStats.variance > 50 && firstStats.distinctColours > 50,
              `the canvas looks blank (variance ${firstStats.variance}, ` +
              `${firstStats.distinctColours} colours)`);
    const poseFirst = await viewer.evaluate((v) => v.objectPose());
    assert.equal(await viewer.evaluate((v) => v.frame()), 0);
    assert.equal(await viewer.evaluate((v) => v.highlightedStep()), 0);
    assert.equal(await page.$$eval('#steps li.current', (items) => items.length), 1);

    // Move the slider like a user: focus it and press End (to the last frame).
    await page.locator('#slider').focus();
    await page.keyboard.press('End');
    await page.waitForFunction((n) => window.dexplanViewer.renderedFrame() === n - 1, frameCount,
                               { timeout: 30000 });
    const lastFrame = await viewer.evaluate((v) => v.frame());
    assert.equal(lastFrame, frameCount - 1, 'End on the slider did not go to the last frame');
    const poseLast = await viewer.evaluate((v) => v.objectPose());
    const poseChange = poseFirst.reduce((m, x, k) => Math.max(m, Math.abs(x - poseLast[k])), 0);
    console.log(`object pose frame 0 ${JSON.stringify(poseFirst)}\n` +
                `object pose frame ${lastFrame} ${JSON.stringify(poseLast)}`);
    assert.ok(poseChange > 1e-3, `moving the slider did not move the object (${poseChange})`);
    const last = await canvas.screenshot({ path: path.join(outDir, 'viewer_frame_last.png') });
    const changed = await pixelDifference(page, first, last);
    console.log(`pixels changed between the first and the last frame: ${(100 * changed).toFixed(2)} %`);
    assert.ok(changed > 0.002, `the picture did not change with the slider (${changed})`);
    const lastStep = await viewer.evaluate((v) => v.currentStep());
    assert.equal(lastStep, stepCount - 1, 'the last frame is not in the last step');
    assert.equal(await viewer.evaluate((v) => v.highlightedStep()), lastStep);

    // Middle of the plan, by the slider's value as a user's drag sets it.
    const middle = Math.floor(frameCount / 2);
    await page.$eval('#slider', (slider, value) => {
      slider.value = String(value);
      slider.dispatchEvent(new Event('input', { bubbles: true }));
    }, middle);
    await page.waitForFunction((n) => window.dexplanViewer.renderedFrame() === n, middle,
                               { timeout: 30000 });
    assert.equal(await viewer.evaluate((v) => v.frame()), middle);
    const middleStep = await viewer.evaluate((v) => v.currentStep());
    assert.equal(await viewer.evaluate((v) => v.highlightedStep()), middleStep);
    const middleText = await page.$eval('#steps li.current', (e) => e.textContent);
    console.log(`frame ${middle} is in step ${middleStep + 1}: ${middleText}`);
    await canvas.screenshot({ path: path.join(outDir, 'viewer_frame_middle.png') });

    // Clicking a step in the list jumps there.
    const target = stepCount - 1 > middleStep ? stepCount - 1 : 0;
    await page.locator('#steps li').nth(target).click();
    assert.equal(await viewer.evaluate((v) => v.highlightedStep()), target);

    // The cone toggle.
    const conesBefore = await viewer.evaluate((v) => v.visibleCones());
    assert.ok(conesBefore >= 3, `expected at least 3 friction cones, got ${conesBefore}`);
    await page.locator('#cones').uncheck();
    assert.equal(await viewer.evaluate((v) => v.visibleCones()), 0, 'the cones did not hide');
    await page.locator('#cones').check();

    // Play runs the frames forward.
    await viewer.evaluate((v) => { v.setFrame(0); v.play(); });
    assert.ok(await viewer.evaluate((v) => v.playing()), 'Play did not start playing');
    await page.waitForFunction(() => window.dexplanViewer.frame() > 0, null, { timeout: 30000 });
    await viewer.evaluate((v) => v.pause());

    await viewer.evaluate((v) => v.setFrame(Math.floor(v.frameCount() * 0.4)));
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(outDir, 'viewer_page.png') });
    if (docsScreenshot) await page.screenshot({ path: docsScreenshot });

    assert.deepEqual(blocked, [], 'the page tried to reach the network');
    assert.deepEqual(problems, [], 'the page logged errors');
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
  if (problems.length) throw new Error(problems.join('\n'));
}

main().then(() => {
  console.log('browser_test: passed');
}, (error) => {
  console.error(`browser_test: FAILED: ${error.message}`);
  process.exit(1);
});
