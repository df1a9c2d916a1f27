// Loads the painterly page in headless Chromium with WebGPU on SwiftShader and records what it
// drew, for tests/browser.rs:
//   node web/test/browser.mjs URL OUT_DIR [SECONDS]
// OUT_DIR/page.png: the canvas (overlay hidden) after the page reported 20 frames, and
// page-full.png the whole page then;
// OUT_DIR/report.json: the page's report then, and again after SECONDS (default 5) more, for
// the frame rate; OUT_DIR/bad.json: the page after a broken OBJ was picked (the error it shows,
// and its frames before and after, to show it kept painting) with bad.png the page then;
// OUT_DIR/controls.json: the reports after the density slider moved to cell 8 and after a
// drag across the canvas, and whether the drag changed the picture.
import { chromium } from 'playwright-core';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

const [url, out, seconds = '5'] = process.argv.slice(2);
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
// SwiftShader's Vulkan for WebGPU, and for the compositor (ANGLE on Vulkan): with ANGLE on its
// GL path the canvas's shared images cannot be made and the device is lost at the first frame.
const args = [
  '--no-sandbox', '--enable-unsafe-webgpu', '--enable-unsafe-swiftshader',
  '--enable-features=Vulkan', '--use-angle=vulkan', '--use-vulkan=swiftshader',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--no-first-run',
];
const browser = await chromium.launch({ executablePath: chromiumPath, args });
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const log = [];
  page.on('console', (m) => log.push(`${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => log.push(`pageerror: ${e.message}`));
  await page.goto(url);
  const report = async () => JSON.parse((await page.textContent('#report')) || '{}');
  const framesAtLeast = (n) =>
    page.waitForFunction((n) => {
      const text = document.getElementById('report').textContent;
      if (!text) return false;
      const r = JSON.parse(text);
      return r.ready === false || (r.frames >= n && r.strokes !== null);
    }, n, { timeout: 120000 });
  await framesAtLeast(20);
  const first = await report();
  if (first.ready === false) throw new Error(`the page did not start: ${first.error}`);
  await page.screenshot({ path: join(out, 'page-full.png') });
  await page.addStyleTag({ content: '#overlay { display: none; }' });
  await page.waitForTimeout(500);
  await page.locator('#view').screenshot({ path: join(out, 'page.png') });
  const start = await report();
  await page.waitForTimeout(Number(seconds) * 1000);
  const end = await report();
  // What the browser says its adapter is (wgpu's WebGPU backend leaves the name empty).
  const adapter = await page.evaluate(async () => {
    const a = await navigator.gpu.requestAdapter();
    return a ? `${a.info.vendor} ${a.info.architecture} ${a.info.description}`.trim() : null;
  });
  const browserVersion = browser.version();
  writeFileSync(
    join(out, 'report.json'),
    JSON.stringify({ browser: browserVersion, adapter, first, start, end, seconds: Number(seconds), log }, null, 2),
  );
  // The controls: a coarser density through its slider, then a drag that orbits the camera.
  const settled = async (check) => {
    await page.waitForFunction(check, null, { timeout: 60000 });
    const r = await report();
    await page.waitForFunction((f) => JSON.parse(document.getElementById('report').textContent).frames >= f + 20, r.frames, { timeout: 60000 });
    return report();
  };
  await page.$eval('#cell', (e) => { e.value = '8'; e.dispatchEvent(new Event('input')); });
  const coarse = await settled(() => JSON.parse(document.getElementById('report').textContent).cell === 8);
  const still = await page.locator('#view').screenshot();
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2, { steps: 6 });
  await page.mouse.up();
  const turned = await settled(() => true);
  const orbited = await page.locator('#view').screenshot();
  writeFileSync(join(out, 'controls.json'), JSON.stringify({ coarse, turned, orbit_changed_picture: !still.equals(orbited) }, null, 2));
  // A broken OBJ through the file picker: the page says why and keeps painting the knot.
  await page.setInputFiles('#file', {
    name: 'broken.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0 0\nv 1 0 0\nf 1 2 9\n'),
  });
  await page.waitForFunction(() => document.getElementById('error').textContent.length > 0, null, { timeout: 30000 });
  const before = await report();
  await page.waitForTimeout(2000);
  const after = await report();
  const error = await page.textContent('#error');
  await page.screenshot({ path: join(out, 'bad.png') });
  writeFileSync(join(out, 'bad.json'), JSON.stringify({ error, before, after }, null, 2));
} finally {
  await browser.close();
}
