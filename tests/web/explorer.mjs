// Browser test of the explorer in Debian's Chromium, driven by playwright-core:
// open the page, pick the demo image space, drag the picker and see the
// picture change, submit an analysis by file and see it succeed at the
// weights the file was made with; check the polygon and mesh viewers draw;
// and the API reference at /docs renders every operation.
//
// usage: node explorer.mjs <base-url> <screenshot-dir>
import { chromium } from 'playwright-core';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

const [base, outDir] = process.argv.slice(2);
const fail = (msg) => { console.error(`FAIL: ${msg}`); process.exit(1); };
const check = (ok, msg) => { if (!ok) fail(msg); console.log(`ok - ${msg}`); };

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const page = await browser.newPage({ viewport: { width: 1300, height: 1000 } });
const external = [];
// A blob: URL of this origin (Redoc's search worker) is made here, not fetched.
page.on('request', (r) => { if (!r.url().startsWith(base) && !r.url().startsWith(`blob:${base}/`)) external.push(r.url()); });
const consoleErrors = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(String(e)));

try {
  await page.goto(base + '/');
  await page.waitForSelector('#spaces li');
  const names = await page.locator('#spaces li .name').allTextContents();
  check(names.some((n) => n.startsWith('demo: images')), `the demo spaces are listed: ${names.join(' | ')}`);

  // The image space: drag the picker, compare screenshots of the view.
  await page.locator('#spaces li', { hasText: 'demo: images' }).click();
  await page.waitForSelector('#view canvas.pixels');
  await page.waitForFunction(() => document.querySelector('#view').dataset.weights);
  const quality = await page.locator('#quality').textContent();
  check(/basis quality/.test(quality), `basis quality shown: ${quality}`);
  const view = page.locator('#view');
  const before = await view.screenshot({ path: join(outDir, 'before.png') });
  const box = await page.locator('#picker').boundingBox();
  const w0 = await view.getAttribute('data-weights');
  // Drag the dot towards B1's corner (bottom left).
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.55);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.25, box.y + box.height * 0.75, { steps: 8 });
  await page.mouse.up();
  await page.waitForFunction((w) => document.querySelector('#view').dataset.weights !== w, w0);
  await page.waitForTimeout(300);
  const weights = JSON.parse(await view.getAttribute('data-weights'));
  check(weights[1] > weights[0] && weights[1] > weights[2], `the picked point is nearer B1: ${weights.map((w) => w.toFixed(3))}`);
  const after = await view.screenshot({ path: join(outDir, 'after.png') });
  check(!before.equals(after), 'the picture changed when the picker moved');

  // Analysis: a PNG made at known weights, chosen as a file.
  const target = [0.2, 0.5, 0.3];
  const spaces = await (await page.request.get(base + '/v1/spaces')).json();
  const image = spaces.results.find((s) => s.name.startsWith('demo: images'));
  const png = await page.request.post(`${base}/v1/spaces/${image.id}/synthesize?format=png`, { data: { weights: target } });
  const file = join(outDir, 'target.png');
  writeFileSync(file, await png.body());
  await page.setInputFiles('#file', file);
  await page.waitForFunction(() => ['succeeded', 'failed', 'canceled'].includes(document.querySelector('#job').dataset.status), null, { timeout: 60000 });
  const status = await page.locator('#job').getAttribute('data-status');
  check(status === 'succeeded', `the analysis job succeeded: ${await page.locator('#job').textContent()}`);
  await page.waitForFunction(() => document.querySelector('#job').dataset.weights);
  const found = JSON.parse(await page.locator('#job').getAttribute('data-weights'));
  check(found.every((w, i) => Math.abs(w - target[i]) < 0.01), `found weights ${found.map((w) => w.toFixed(4))} match ${target}`);
  await page.waitForSelector('#approx canvas.pixels');
  const foundDot = await page.locator('#found').getAttribute('cx');
  check(foundDot !== '-999', 'the found point is marked in the picker');
  await page.screenshot({ path: join(outDir, 'analysis.png') });

  // An animation through keyframes plays and offers the APNG.
  await page.locator('#add-key').click();
  await page.mouse.click(box.x + box.width * 0.75, box.y + box.height * 0.75);
  await page.locator('#add-key').click();
  await page.locator('#play').click();
  await page.waitForSelector('#downloads a', { timeout: 30000 });
  check((await page.locator('#downloads a').first().textContent()).includes('animation.png'), 'the animation played and its APNG is offered');

  // A non-linear space: a polygon (JSON file) made by arap at known weights
  // is found by auto (gauss_newton on a non-linear space) over SSE, which the
  // page reports as it goes.
  await page.locator('#spaces li', { hasText: 'demo: polygon' }).click();
  await page.waitForSelector('#view svg.polygon');
  const poly = spaces.results.find((s) => s.name.startsWith('demo: polygon'));
  const made = await (await page.request.post(`${base}/v1/spaces/${poly.id}/synthesize`, { data: { weights: [0.25, 0.45, 0.3] } })).json();
  const jsonFile = join(outDir, 'target.json');
  writeFileSync(jsonFile, JSON.stringify(made.object));
  await page.evaluate(() => {
    window.jobTexts = [];
    new MutationObserver(() => window.jobTexts.push(document.querySelector('#job').textContent))
      .observe(document.querySelector('#job'), { childList: true, characterData: true, subtree: true });
  });
  await page.setInputFiles('#file', jsonFile);
  await page.waitForFunction(() => document.querySelector('#job').dataset.weights, null, { timeout: 120000 });
  const texts = await page.evaluate(() => window.jobTexts);
  const polyFound = JSON.parse(await page.locator('#job').getAttribute('data-weights'));
  check(texts.some((t) => /enqueued|processing/.test(t)) && /succeeded · gauss_newton/.test(texts.at(-1)),
    `the arap analysis went through the SSE states to success: ${texts.at(-1)}`);
  check(polyFound.every((w, i) => Math.abs(w - [0.25, 0.45, 0.3][i]) < 1e-4), `arap weights found: ${polyFound.map((w) => w.toFixed(6))}`);
  await page.waitForSelector('#approx svg.polygon');
  await page.screenshot({ path: join(outDir, 'polygon-analysis.png') });

  // Polygons draw as SVG, meshes in the mesh viewer, and both react to the picker.
  for (const [name, selector] of [['demo: polygon', '#view svg.polygon'], ['demo: height', '#view canvas.mesh']]) {
    await page.locator('#spaces li', { hasText: name }).click();
    await page.waitForSelector(selector);
    await page.waitForTimeout(500);
    const a = await view.screenshot();
    await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.7);
    await page.waitForTimeout(800);
    const b = await view.screenshot({ path: join(outDir, `${name.split(' ')[1]}.png`) });
    check(!a.equals(b), `${name}: the view changed when the picker moved`);
  }
  const webgl = await page.evaluate(() => !!document.querySelector('#view canvas.mesh')._view.gl);
  console.log(`# mesh viewer: ${webgl ? 'WebGL' : 'Canvas 2D fallback'}`);

  // The API reference: Redoc renders every operation of the served spec
  // from the vendored bundle (a CSP violation would be a console error).
  const spec = await (await page.request.get(base + '/openapi.yaml')).text();
  const summaries = [...spec.matchAll(/^      summary: (.*)$/gm)].map((m) => m[1].replace(/^(['"])(.*)\1$/, '$2'));
  await page.goto(base + '/docs');
  await page.waitForFunction((n) => document.querySelectorAll('h2').length >= n, summaries.length, { timeout: 30000 });
  const rendered = (await page.locator('h2').allTextContents()).map((t) => t.trim());
  // A webhook's title ends with Redoc's "Webhook" badge.
  const missing = summaries.filter((t) => !rendered.some((r) => r === t || r.startsWith(t + ' ')));
  check(summaries.length > 30 && missing.length === 0,
    `/docs renders all ${summaries.length} operations (missing: ${missing.join(' | ')})`);
  await page.screenshot({ path: join(outDir, 'docs.png') });

  check(external.length === 0, `nothing was fetched from outside the service (${external.join(', ')})`);
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
} catch (e) {
  await page.screenshot({ path: join(outDir, 'failure.png') }).catch(() => {});
  fail(e.stack || String(e));
} finally {
  await browser.close();
}
