// Browser test of the explorer in Debian's Chromium, driven by playwright-core:
// open the page, pick the demo image space, drag the picker and see the
// picture change, submit an analysis by file and see it succeed at the
// weights the file was made with; check the polygon and mesh viewers draw;
// and the API reference at /docs renders every operation.
//
// usage: node explorer.mjs <base-url> <screenshot-dir>
import { chromium } from 'playwright-core';
import { readFileSync, writeFileSync } from 'node:fs';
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
// Batch syntheses (the mosaic's), by space.
const batches = [];
page.on('request', (r) => {
  if (r.method() === 'POST' && /\/synthesize$/.test(r.url()) && (r.postData() || '').includes('"points"')) batches.push(r.url());
});
const consoleErrors = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(String(e)));

try {
  await page.goto(base + '/');
  await page.waitForSelector('#spaces li');
  const names = await page.locator('#spaces li .name').allTextContents();
  check(names.some((n) => n.startsWith('demo: images')), `the demo spaces are listed: ${names.join(' | ')}`);
  // The first look: a space is open at once, and "no spaces" is not shown.
  await page.waitForFunction(() => document.querySelector('#view').dataset.weights);
  check(await page.locator('#empty').isHidden() && await page.locator('#space').isVisible(), 'the first space opens by itself');
  // No job yet: the Jobs heading says where jobs come from.
  await page.waitForSelector('#jobs li');
  const hint = await page.locator('#jobs li.hint').textContent().catch(() => '');
  check(/No jobs yet/.test(hint), `the empty Jobs list explains itself: ${hint}`);

  // The image space: drag the picker, compare screenshots of the view.
  await page.locator('#spaces li', { hasText: 'demo: images' }).click();
  await page.waitForSelector('#view canvas.pixels');
  await page.waitForFunction(() => document.querySelector('#view').dataset.weights);
  const quality = await page.locator('#quality').textContent();
  check(/basis quality/.test(quality), `basis quality shown: ${quality}`);
  const listed = (await (await page.request.get(base + '/v1/spaces')).json()).results;
  const imageSpace = listed.find((s) => s.name.startsWith('demo: images'));
  // The bases, the mosaic (one batch request) and the spectrum.
  await page.waitForFunction(() => document.querySelectorAll('#mosaic .tile').length > 0);
  await page.waitForFunction(() => document.querySelectorAll('#bases .tile').length === 3);
  const tiles = page.locator('#mosaic .tile');
  const mine = batches.filter((u) => u.includes(imageSpace.id));
  check(await tiles.count() === 15 && mine.length === 1, `the mosaic has 15 tiles from one batch request (${await tiles.count()}, ${mine.length})`);
  await tiles.nth(7).hover();
  const title = await tiles.nth(7).getAttribute('title');
  check(await page.locator('#mosaic-weights').textContent() === title, `hovering a tile shows its weights: ${title}`);
  const tileWeights = JSON.parse(await tiles.nth(7).getAttribute('data-weights'));
  await tiles.nth(7).click();
  await page.waitForFunction((w) => {
    const v = document.querySelector('#view').dataset.weights;
    return v && JSON.parse(v).every((x, i) => Math.abs(x - w[i]) < 1e-9);
  }, tileWeights);
  check(true, `clicking a tile picks its weights ${tileWeights.map((x) => x.toFixed(2))}`);
  const bars = await page.locator('#spectrum rect.bar').count();
  check(bars === imageSpace.dimension, `the spectrum has n - 1 = ${imageSpace.dimension} bars (${bars})`);
  await page.locator('#extrapolate').check();
  await page.waitForFunction(() => document.querySelectorAll('#mosaic .tile').length === 21);
  check(batches.filter((u) => u.includes(imageSpace.id)).length === 2, 'extrapolation redraws the mosaic with 21 tiles, by one more batch');
  await page.locator('#mosaic').screenshot({ path: join(outDir, 'mosaic.png') });
  // The picker moves with the arrow keys.
  const wKey = await page.locator('#view').getAttribute('data-weights');
  await page.locator('#picker').focus();
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction((w) => document.querySelector('#view').dataset.weights !== w, wKey);
  check(true, 'the arrow keys move the picker');
  // The URL carries the space and the weights, and survives a reload.
  await page.waitForTimeout(300);
  const hash = await page.evaluate(() => location.hash);
  const hashWeights = new URLSearchParams(hash.slice(1)).get('w').split(',').map(Number);
  await page.reload();
  await page.waitForFunction(() => document.querySelector('#view').dataset.weights);
  const reloaded = JSON.parse(await page.locator('#view').getAttribute('data-weights'));
  check(hash.includes(`space=${imageSpace.id}`) && (await page.locator('#space-name').textContent()).startsWith('demo: images')
    && reloaded.every((x, i) => Math.abs(x - hashWeights[i]) < 1e-9), `the URL state survives a reload: ${hash}`);
  await page.waitForSelector('#view canvas.pixels');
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
    window.points = [];
    new MutationObserver(() => window.points.push(document.querySelectorAll('#convergence circle.point').length))
      .observe(document.querySelector('#convergence'), { childList: true });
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
  const points = await page.evaluate(() => window.points);
  // This job ends within one SSE read (21 morphs), so its progress and its
  // end may be drawn at once: the chart holds both.
  check(points.length >= 1 && points.at(-1) >= 2, `the convergence chart drew the job's progress and its end: ${points.join(',')}`);
  await page.screenshot({ path: join(outDir, 'polygon-analysis.png') });
  // A longer job, submitted by another client (annealing for 4 s, cooling slowly, progress
  // every 0.5 s), followed from the job list: its chart gains points while
  // it runs. The evaluations are not what stops it: the default 200000
  // morphs took 1.2 s of a release build, less than the list's 2 s refresh
  // and the click, so the job had often ended before it could be followed.
  const slow = await (await page.request.post(`${base}/v1/spaces/${poly.id}/analyses`, {
    data: { object: made.object, method: 'annealing', options: { max_seconds: 4, max_evaluations: 1e8, cooling: 0.99999, tolerance: 1e-300, refine: false } },
  })).json();
  await page.waitForSelector(`#jobs li[data-id="${slow.id}"]`, { timeout: 10000 });
  await page.evaluate(() => { window.points = []; delete document.querySelector('#job').dataset.weights; });
  await page.locator(`#jobs li[data-id="${slow.id}"]`).click();
  await page.waitForFunction(() => document.querySelector('#job').dataset.weights, null, { timeout: 60000 });
  const grown = await page.evaluate(() => window.points);
  const slowEnd = await (await page.request.get(`${base}/v1/jobs/${slow.id}`)).json();
  check(new Set(grown).size >= 3 && grown.at(-1) > grown[0],
    `the convergence chart gained points while annealing ran: ${grown.join(',')} (${slowEnd.status}, ${slowEnd.result && slowEnd.result.evaluations.morph} morphs)`);
  await page.locator('#convergence').screenshot({ path: join(outDir, 'convergence.png') });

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

  // The warp faces: landmarks drawn over the image.
  await page.locator('#spaces li', { hasText: 'demo: faces' }).click();
  await page.waitForSelector('#view svg.landmarks circle');
  check(await page.locator('#view svg.landmarks circle').count() === 14, 'the 14 landmarks are drawn over the face');

  // Accessible: axe-core (evaluated in the page, not a script tag, which
  // the CSP refuses) reports no serious or critical violation, and the
  // layout works at 1280x800 and at a phone's 390 px.
  await page.evaluate(readFileSync(new URL('./node_modules/axe-core/axe.min.js', import.meta.url), 'utf8'));
  const axe = await page.evaluate(async () => {
    const r = await window.axe.run(document, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21aa'] } });
    return r.violations.filter((v) => ['serious', 'critical'].includes(v.impact))
      .map((v) => `${v.id}: ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
  });
  check(axe.length === 0, `axe-core: no serious or critical violation (${axe.join(' | ')})`);
  for (const [w, h] of [[1280, 900], [390, 844]]) {
    await page.setViewportSize({ width: w, height: h });
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.waitForTimeout(300);
    const wide = await page.evaluate(() => document.documentElement.scrollWidth);
    await page.screenshot({ path: join(outDir, `explorer-${w}.png`), fullPage: true });
    check(wide <= w + 1, `at ${w} px nothing overflows sideways (${wide} px wide); screenshot explorer-${w}.png`);
    const box = (s) => page.evaluate((s) => {
      const r = document.querySelector(s).getBoundingClientRect();
      return { top: r.top, bottom: r.bottom, height: r.height, right: r.right };
    }, s);
    if (w === 1280) {
      // The first view holds the picker, the synthesis and the whole space at a glance.
      const mosaic = await box('#mosaic');
      check(mosaic.bottom <= h, `at ${w}x${h} the space at a glance is above the fold (${mosaic.top}-${mosaic.bottom} px)`);
    } else {
      // A phone: the title on one line, the key field on the title's row.
      const [h1, key, name] = [await box('header h1'), await box('header .key'), await box('#space-name')];
      const line = await page.evaluate(() => parseFloat(getComputedStyle(document.querySelector('header h1')).lineHeight) || 25);
      check(h1.height < 1.5 * line && key.top < h1.bottom && key.right <= w,
        `at ${w} px the header is one row (title ${h1.height} px high, key field at ${key.top}-${key.right} px)`);
      const nameLine = await page.evaluate(() => parseFloat(getComputedStyle(document.querySelector('#space-name')).lineHeight) || 25);
      check(name.height < 2.5 * nameLine, `at ${w} px the space's name takes at most two lines (${name.height} px)`);
    }
  }
  await page.setViewportSize({ width: 1300, height: 1000 });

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
