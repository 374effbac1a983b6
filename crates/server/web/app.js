// The morphspace explorer: pick a point of a space and see its object, drop
// an object to analyse it and watch the job, play curves through keyframes.
// Everything goes through the public REST API.

import { draw, thumb } from '/ui/viewer.js';

const $ = (id) => document.getElementById(id);
const SVG = 'http://www.w3.org/2000/svg';

const state = {
  key: localStorage.getItem('morphspace.key') || '',
  spaces: [],
  space: null,
  weights: null,
  found: null,
  keyframes: [],
  inflight: false,
  queued: false,
  playing: false,
  trace: [],
};

// ---- the API ----------------------------------------------------------------

function headers(json) {
  const h = {};
  if (state.key) h.Authorization = `Bearer ${state.key}`;
  if (json) h['Content-Type'] = 'application/json';
  return h;
}

async function api(method, path, body) {
  const r = await fetch(path, { method, headers: headers(body !== undefined), body: body === undefined ? undefined : JSON.stringify(body) });
  if (!r.ok) {
    let p = {};
    try { p = await r.json(); } catch { p = { detail: r.statusText }; }
    throw new Error(`${r.status} ${p.code || ''}: ${p.detail || ''}${p.field ? ` (${p.field})` : ''}`);
  }
  return r.status === 204 ? null : r.json();
}

function showError(e) {
  const f = $('error');
  f.textContent = String(e.message || e);
  f.classList.add('shown');
  setTimeout(() => f.classList.remove('shown'), 6000);
}

/** Server-sent events through fetch, so that the API key header goes along. */
async function events(path, onEvent) {
  const r = await fetch(path, { headers: headers(false) });
  if (!r.ok) throw new Error(`${r.status} on ${path}`);
  const reader = r.body.pipeThrough(new TextDecoderStream()).getReader();
  let buf = '';
  for (;;) {
    const { value, done } = await reader.read();
    if (done) return;
    buf += value;
    let cut;
    while ((cut = buf.indexOf('\n\n')) >= 0) {
      const block = buf.slice(0, cut);
      buf = buf.slice(cut + 2);
      let name = 'message';
      let data = '';
      for (const line of block.split('\n')) {
        if (line.startsWith('event:')) name = line.slice(6).trim();
        else if (line.startsWith('data:')) data += line.slice(5).trim();
      }
      if (data) onEvent(name, JSON.parse(data));
    }
  }
}

// ---- lists ------------------------------------------------------------------

async function loadSpaces() {
  const page = await api('GET', '/v1/spaces?limit=1000');
  state.spaces = page.results;
  const ul = $('spaces');
  ul.replaceChildren(...state.spaces.map((s) => {
    const li = document.createElement('li');
    li.dataset.id = s.id;
    li.innerHTML = `<span class="name"></span><span class="sub"></span>`;
    li.querySelector('.name').textContent = s.name || s.id.slice(0, 8);
    li.querySelector('.sub').textContent = `${s.kind} · ${s.morph} · n = ${s.base_count} · quality ${s.quality.condition_ratio.toFixed(3)}`;
    li.onclick = () => selectSpace(s.id).catch(showError);
    if (state.space && state.space.id === s.id) li.classList.add('selected');
    return li;
  }));
  // The first look: the space the URL names, else the first, open at once;
  // the "no spaces" text only when there are none.
  $('empty').hidden = state.spaces.length > 0;
  if (!state.space && state.spaces.length) {
    const h = readHash();
    const pick = state.spaces.find((x) => x.id === h.id) || state.spaces[0];
    await selectSpace(pick.id, pick.id === h.id ? h.weights : null);
  }
}

// ---- the URL: #space=<id>&w=<w0>,<w1>,... --------------------------------------

function readHash() {
  const h = new URLSearchParams(location.hash.slice(1));
  const w = h.get('w');
  return { id: h.get('space'), weights: w ? w.split(',').map(Number) : null };
}

function writeHash() {
  if (!state.space || !state.weights) return;
  const w = state.weights.map((x) => +x.toFixed(5)).join(',');
  history.replaceState(null, '', `#space=${state.space.id}&w=${w}`);
}

async function loadJobs() {
  const page = await api('GET', '/v1/jobs?limit=10');
  if (page.results.length === 0) {
    // An empty heading says nothing: say where jobs come from.
    const hint = document.createElement('li');
    hint.className = 'hint';
    hint.textContent = 'No jobs yet. Drop an object on "Analyse an object" to start one; jobs from other clients show here too.';
    $('jobs').replaceChildren(hint);
    return;
  }
  $('jobs').replaceChildren(...page.results.reverse().map((j) => {
    const li = document.createElement('li');
    li.dataset.id = j.id;
    li.tabIndex = 0;
    li.onkeydown = (e) => { if (e.key === 'Enter') li.onclick(); };
    li.innerHTML = `<span class="status-${j.status}"></span><span class="sub"></span>`;
    li.firstChild.textContent = `${j.method}: ${j.status}`;
    li.lastChild.textContent = `${j.id.slice(0, 8)} · ${j.result ? `distance ${j.result.distance.toExponential(2)}` : ''}`;
    // A running job of the open space is followed live; an ended one shows
    // its found point.
    li.onclick = async () => {
      const now = await api('GET', `/v1/jobs/${j.id}`).catch(() => j);
      if (['enqueued', 'processing'].includes(now.status) && state.space && now.space_id === state.space.id) {
        delete $('job').dataset.weights;
        follow(now).catch(showError);
      } else if (now.result) showFound(now.result.weights);
    };
    return li;
  }));
}

// ---- a space ----------------------------------------------------------------

async function selectSpace(id, weights) {
  const s = await api('GET', `/v1/spaces/${id}`);
  state.space = s;
  state.found = null;
  state.keyframes = [];
  $('empty').hidden = true;
  $('space').hidden = false;
  $('space-name').textContent = s.name || s.id;
  $('space-meta').textContent = `${s.kind} · morph ${s.morph} · distance ${s.distance} · n = ${s.base_count} · ${s.object_size} values`;
  const q = s.quality;
  $('quality').textContent = `basis quality (smallest / largest singular value of M): ${q.condition_ratio.toFixed(4)} · rank ${q.rank} of ${s.dimension}${q.independent ? '' : ' · the bases are dependent'}`;
  document.querySelectorAll('#spaces li').forEach((li) => li.classList.toggle('selected', li.dataset.id === id));
  $('compare').hidden = true;
  $('job').textContent = '';
  delete $('job').dataset.weights;
  delete $('job').dataset.status;
  $('downloads').replaceChildren();
  buildPicker(s.base_count);
  drawKeys();
  drawSpectrum(s);
  $('convergence').setAttribute('hidden', '');
  let w = Array(s.base_count).fill(0);
  if (s.base_count >= 3) w.fill(1 / 3, 0, 3); else w.fill(1 / s.base_count);
  if (weights && weights.length === s.base_count && weights.every(Number.isFinite)) w = weights;
  setWeights(w);
  loadBases(s).catch(showError);
  drawMosaic(s).catch(showError);
}

/** Weights that are base i's alone. */
function unit(n, i) {
  const w = Array(n).fill(0);
  w[i] = 1;
  return w;
}

// ---- the bases, the mosaic, the spectrum ---------------------------------------

/** A thumbnail of every base (at most 32); clicking one jumps to its weights. */
async function loadBases(s) {
  const box = $('bases');
  box.replaceChildren();
  for (let i = 0; i < Math.min(s.base_count, 32); i++) {
    const b = await api('GET', `/v1/spaces/${s.id}/bases/${i}`);
    if (state.space !== s) return;
    const button = document.createElement('button');
    button.className = 'tile';
    button.dataset.base = String(i);
    button.setAttribute('aria-label', `base B${i}: jump to its weights`);
    const v = document.createElement('span');
    v.className = 'thumb';
    const label = document.createElement('span');
    label.className = 'small';
    label.textContent = `B${i}`;
    button.append(v, label);
    thumb(v, s.kind, b.object || b);
    button.onclick = () => setWeights(unit(s.base_count, i));
    box.append(button);
  }
}

/** The points of the mosaic: a triangular grid over B0..B2 (the seed's
 * Figure 5.1), or over a larger triangle reaching weights -0.5..1.5 when
 * extrapolating; a row of points for two bases. Other weights are 0. */
function mosaicPoints(n, extrapolate) {
  const rows = extrapolate ? 5 : 4;
  const [lo, hi] = extrapolate ? [-0.5, 1.5] : [0, 1];
  const pts = [];
  if (n === 2) {
    for (let c = 0; c <= rows; c++) {
      const t = lo + (hi - lo) * c / rows;
      pts.push({ row: 0, col: c, weights: [1 - t, t] });
    }
    return pts;
  }
  // Corners of the (larger) triangle in weights: (hi, lo', lo') with lo' so
  // that each corner's weights sum to 1.
  const off = (1 - hi) / 2;
  const corner = [[hi, off, off], [off, hi, off], [off, off, hi]];
  for (let r = 0; r <= rows; r++) {
    for (let c = 0; c <= r; c++) {
      const g = [1 - r / rows, (r - c) / rows, c / rows];
      const w = Array(n).fill(0);
      for (let k = 0; k < 3; k++) w[k] = g[0] * corner[0][k] + g[1] * corner[1][k] + g[2] * corner[2][k];
      pts.push({ row: r, col: c, weights: w });
    }
  }
  return pts;
}

/** The mosaic, made by one batch synthesis. */
async function drawMosaic(s) {
  const box = $('mosaic');
  box.replaceChildren();
  const pts = mosaicPoints(s.base_count, $('extrapolate').checked);
  const r = await api('POST', `/v1/spaces/${s.id}/synthesize`, { points: pts.map((p) => ({ weights: p.weights })) });
  if (state.space !== s) return;
  const rows = Math.max(...pts.map((p) => p.row)) + 1;
  const caption = document.createElement('div');
  caption.className = 'mono small';
  caption.id = 'mosaic-weights';
  caption.textContent = 'hover a tile for its weights; click it to pick it';
  const grid = document.createElement('div');
  grid.className = 'mosaic-grid';
  for (let row = 0; row < rows; row++) {
    const line = document.createElement('div');
    line.className = 'mosaic-row';
    pts.forEach((p, i) => {
      if (p.row !== row) return;
      const text = `weights [${p.weights.map((x) => x.toFixed(2)).join(', ')}]`;
      const button = document.createElement('button');
      button.className = 'tile';
      button.title = text;
      button.setAttribute('aria-label', `pick ${text}`);
      button.dataset.weights = JSON.stringify(p.weights);
      const v = document.createElement('span');
      v.className = 'thumb';
      button.append(v);
      thumb(v, s.kind, r.objects[i].object);
      const show = () => { caption.textContent = text; };
      button.onmouseenter = show;
      button.onfocus = show;
      button.onclick = () => setWeights(p.weights.slice());
      line.append(button);
    });
    grid.append(line);
  }
  box.append(grid, caption);
}

/** The singular values of M as bars on a log scale, with the ratio. */
function drawSpectrum(s) {
  const svg = $('spectrum');
  svg.replaceChildren();
  const sv = s.quality.singular_values;
  const note = $('spectrum-note');
  if (!sv.length) { note.textContent = ''; return; }
  const top = Math.max(...sv);
  const floor = Math.min(top * 1e-6, ...sv.filter((x) => x > 0)) / 2;
  const lg = (x) => Math.log10(Math.max(x, floor));
  const [x0, y0, w, h] = [44, 10, 266, 130];
  const y = (v) => y0 + h * (lg(top) - lg(v)) / (lg(top) - lg(floor) || 1);
  svg.append(el('line', { class: 'axis', x1: x0, y1: y0, x2: x0, y2: y0 + h }));
  svg.append(el('line', { class: 'axis', x1: x0, y1: y0 + h, x2: x0 + w, y2: y0 + h }));
  for (let e = Math.ceil(lg(floor)); e <= Math.floor(lg(top)); e++) {
    const t = el('text', { class: 'tick', x: x0 - 4, y: y(10 ** e) + 4, 'text-anchor': 'end' });
    t.textContent = `1e${e}`;
    svg.append(t);
  }
  const bw = w / sv.length;
  sv.forEach((v, i) => {
    const bar = el('rect', { class: 'bar', x: x0 + i * bw + bw * 0.15, y: y(v), width: bw * 0.7, height: Math.max(0.5, y0 + h - y(v)) });
    const title = el('title', {});
    title.textContent = `sigma_${i + 1} = ${v.toExponential(3)}`;
    bar.append(title);
    svg.append(bar);
  });
  const label = el('text', { class: 'tick', x: x0 + w / 2, y: y0 + h + 22, 'text-anchor': 'middle' });
  label.textContent = `${sv.length} singular values of M; ratio ${s.quality.condition_ratio.toExponential(2)}`;
  svg.append(label);
  note.textContent = s.quality.condition_ratio < 1e-3
    ? 'A small ratio: some bases are nearly combinations of others, so analysis cannot tell some weights apart and a small change of an object moves its coordinates far (seed 5.32).'
    : 'The ratio of the smallest to the largest singular value; near 1 the bases are well spread and analysis is well conditioned, near 0 some weights cannot be told apart (seed 5.32).';
}

// The triangle's corners B0, B1, B2 in picker coordinates.
const CORNERS = [[150, 10], [10, 270], [290, 270]];

function barycentric([x, y]) {
  const [[ax, ay], [bx, by], [cx, cy]] = CORNERS;
  const det = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy);
  const l0 = ((by - cy) * (x - cx) + (cx - bx) * (y - cy)) / det;
  const l1 = ((cy - ay) * (x - cx) + (ax - cx) * (y - cy)) / det;
  return [l0, l1, 1 - l0 - l1];
}

function pointOf(l) {
  return [0, 1].map((k) => l[0] * CORNERS[0][k] + l[1] * CORNERS[1][k] + l[2] * CORNERS[2][k]);
}

function el(name, attrs) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
}

function buildPicker(n) {
  const svg = $('picker');
  svg.replaceChildren();
  const sliders = $('sliders');
  sliders.replaceChildren();
  const extra = n >= 3 ? n - 3 : n - 1;
  if (n >= 3) {
    svg.removeAttribute('hidden');
    svg.append(el('polygon', { class: 'tri', points: CORNERS.map((p) => p.join(',')).join(' ') }));
    const offs = [[-8, -8], [-40, 22], [10, 22]];
    CORNERS.forEach((p, i) => {
      const t = el('text', { class: 'label', x: p[0] + offs[i][0], y: p[1] + offs[i][1] });
      t.textContent = `B${i}`;
      svg.append(t);
    });
    svg.append(el('path', { class: 'curve', id: 'curve' }));
    svg.append(el('path', { class: 'path', id: 'path' }));
    svg.append(el('g', { id: 'keymarks' }));
    svg.append(el('circle', { class: 'found', id: 'found', r: 9, cx: -999, cy: -999 }));
    svg.append(el('circle', { class: 'dot', id: 'dot', r: 7, 'data-testid': 'dot' }));
    let dragging = false;
    const move = (e) => {
      const m = svg.getScreenCTM().inverse();
      const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(m);
      const l = barycentric([p.x, p.y]);
      const rest = 1 - sliderWeights().reduce((a, b) => a + b, 0);
      setWeights([...l.map((x) => x * rest), ...sliderWeights()]);
    };
    svg.onpointerdown = (e) => { dragging = true; svg.setPointerCapture(e.pointerId); move(e); };
    svg.onpointermove = (e) => { if (dragging) move(e); };
    svg.onpointerup = () => { dragging = false; };
    // The arrow keys move the point, 8 picker units a press (2 with shift).
    svg.onkeydown = (e) => {
      const d = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] }[e.key];
      if (!d) return;
      e.preventDefault();
      const step = e.shiftKey ? 2 : 8;
      const [x, y] = pointOf(normalisedCorner(state.weights));
      const l = barycentric([x + d[0] * step, y + d[1] * step]);
      const rest = 1 - sliderWeights().reduce((a, b) => a + b, 0);
      setWeights([...l.map((v) => v * rest), ...sliderWeights()]);
    };
  } else {
    svg.setAttribute('hidden', '');
  }
  for (let k = 0; k < extra; k++) {
    const i = n >= 3 ? k + 3 : k + 1;
    const row = document.createElement('label');
    row.className = 'slider';
    row.innerHTML = `B${i} <input type="range" min="-0.5" max="1.5" step="0.01" value="0" data-base="${i}"> <span class="mono"></span>`;
    row.querySelector('input').oninput = () => {
      const w = state.weights.slice();
      if (n >= 3) {
        const l = barycentric(pointOf(normalisedCorner(w)));
        const rest = 1 - sliderWeights().reduce((a, b) => a + b, 0);
        setWeights([...l.map((x) => x * rest), ...sliderWeights()]);
      } else {
        const t = sliderWeights()[0];
        setWeights([1 - t, t]);
      }
    };
    sliders.append(row);
  }
}

function sliderWeights() {
  return [...document.querySelectorAll('#sliders input')].map((i) => parseFloat(i.value));
}

/** The triangle part of weights, scaled to sum to 1 (for the dot). */
function normalisedCorner(w) {
  const s = w[0] + w[1] + w[2];
  return Math.abs(s) < 1e-9 ? [1 / 3, 1 / 3, 1 / 3] : [w[0] / s, w[1] / s, w[2] / s];
}

function placeDot(id, w) {
  const d = $(id);
  if (!d) return;
  const [x, y] = pointOf(normalisedCorner(w));
  d.setAttribute('cx', x);
  d.setAttribute('cy', y);
}

function setWeights(w) {
  state.weights = w;
  const n = w.length;
  if (n >= 3) placeDot('dot', w);
  document.querySelectorAll('#sliders input').forEach((input) => {
    const i = +input.dataset.base;
    input.value = w[i];
    input.nextElementSibling.textContent = w[i].toFixed(2);
  });
  $('weights').textContent = `weights [${w.map((x) => x.toFixed(3)).join(', ')}]`;
  $('picker').setAttribute('aria-valuetext', $('weights').textContent);
  writeHash();
  requestSynthesis();
}

/** At most one synthesis in flight; the latest point wins. */
function requestSynthesis() {
  if (state.inflight) { state.queued = true; return; }
  state.inflight = true;
  const s = state.space;
  const w = state.weights;
  const t0 = performance.now();
  api('POST', `/v1/spaces/${s.id}/synthesize`, { weights: w })
    .then((r) => {
      if (state.space !== s || state.playing) return;
      draw($('view'), s.kind, r.object);
      $('view').dataset.weights = JSON.stringify(w);
      $('synth-status').textContent = `${r.morph_calls} morphs · ${(performance.now() - t0).toFixed(0)} ms`;
    })
    .catch(showError)
    .finally(() => {
      state.inflight = false;
      if (state.queued) { state.queued = false; requestSynthesis(); }
    });
}

// ---- analysis ---------------------------------------------------------------

function base64(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

async function objectFromFile(file) {
  const name = file.name.toLowerCase();
  if (name.endsWith('.png') || file.type === 'image/png') return { png: base64(new Uint8Array(await file.arrayBuffer())) };
  if (name.endsWith('.obj')) return { obj: await file.text() };
  if (name.endsWith('.ply')) return { ply: base64(new Uint8Array(await file.arrayBuffer())) };
  const v = JSON.parse(await file.text());
  return v.object || v;
}

async function analyse(file) {
  const s = state.space;
  if (!s) throw new Error('choose a space first');
  const object = await objectFromFile(file);
  delete $('job').dataset.weights;
  $('compare').hidden = true;
  const job = await api('POST', `/v1/spaces/${s.id}/analyses`, { object, method: $('method').value });
  const last = await follow(job);
  if (last.status !== 'succeeded') return;
  const r = last.result;
  // The original beside the approximation.
  $('compare').hidden = false;
  const original = await api('POST', '/v1/morph', { kind: s.kind, a: object, b: object, t: 0 });
  draw($('original'), s.kind, original.object);
  const approx = await api('POST', `/v1/spaces/${s.id}/synthesize`, { weights: r.weights });
  draw($('approx'), s.kind, approx.object);
}

/** Follows a job's events to its end: its state in the analysis pane and
 * its convergence chart; returns the job as it ended. */
async function follow(job) {
  const bar = $('job-progress');
  bar.hidden = false;
  bar.removeAttribute('value');
  $('job').textContent = `job ${job.id.slice(0, 8)}: ${job.status}`;
  $('job').dataset.status = job.status;
  let last = job;
  state.trace = [];
  await events(`/v1/jobs/${job.id}/events`, (name, j) => {
    last = j;
    const p = j.progress;
    if (p && p.best_distance != null && p.evaluations) {
      state.trace.push({ x: p.evaluations.morph, y: p.best_distance, phase: p.phase || j.method, w: p.best_weights });
      drawConvergence();
    }
    // The end: the result is the curve's last point.
    if (j.result && j.result.evaluations) {
      const phase = state.trace.length ? state.trace.at(-1).phase : j.result.method;
      state.trace.push({ x: j.result.evaluations.morph, y: j.result.distance, phase, w: j.result.weights });
      drawConvergence();
    }
    const extra = p && p.best_distance != null ? ` · ${p.phase || ''} best ${p.best_distance.toExponential(3)} after ${p.evaluations.morph} morphs` : '';
    $('job').textContent = `job ${j.id.slice(0, 8)}: ${j.status}${extra}`;
    $('job').dataset.status = j.status;
    if (p && p.best_weights) showFound(p.best_weights);
  });
  bar.hidden = true;
  loadJobs().catch(showError);
  if (last.status !== 'succeeded') {
    $('job').textContent = `job ${last.id.slice(0, 8)}: ${last.status}${last.error ? ` · ${last.error.detail}` : ''}`;
    return last;
  }
  const r = last.result;
  $('job').textContent = `job ${last.id.slice(0, 8)}: succeeded · ${r.method} · distance ${r.distance.toExponential(3)} · ${r.evaluations.morph} morphs`;
  $('job').dataset.weights = JSON.stringify(r.weights);
  showFound(r.weights);
  return last;
}

const PHASE_COLOURS = ['#08519c', '#a13d00', '#1b6e2f', '#6a3d9a', '#7a5200'];

/** The best distance against morph evaluations, log scale, one colour per
 * phase; and the path of the best weights in the picker. */
function drawConvergence() {
  const svg = $('convergence');
  svg.removeAttribute('hidden');
  svg.replaceChildren();
  const pts = state.trace.filter((p) => p.y > 0 && Number.isFinite(p.y));
  if (!pts.length) return;
  const [x0, y0, w, h] = [44, 10, 266, 120];
  const xmax = Math.max(1, ...pts.map((p) => p.x));
  const lo = Math.log10(Math.min(...pts.map((p) => p.y)));
  const hi = Math.log10(Math.max(...pts.map((p) => p.y)));
  const span = hi - lo || 1;
  const px = (p) => [x0 + w * p.x / xmax, y0 + h * (hi - Math.log10(p.y)) / span];
  svg.append(el('line', { class: 'axis', x1: x0, y1: y0, x2: x0, y2: y0 + h }));
  svg.append(el('line', { class: 'axis', x1: x0, y1: y0 + h, x2: x0 + w, y2: y0 + h }));
  for (const [v, yy] of [[hi, y0 + 4], [lo, y0 + h]]) {
    const t = el('text', { class: 'tick', x: x0 - 4, y: yy, 'text-anchor': 'end' });
    t.textContent = (10 ** v).toExponential(0);
    svg.append(t);
  }
  const xl = el('text', { class: 'tick', x: x0 + w / 2, y: y0 + h + 18, 'text-anchor': 'middle' });
  xl.textContent = `morph evaluations (to ${xmax}); best distance, log scale`;
  svg.append(xl);
  const phases = [...new Set(pts.map((p) => p.phase))];
  phases.forEach((ph, k) => {
    const mine = pts.filter((p) => p.phase === ph);
    const colour = PHASE_COLOURS[k % PHASE_COLOURS.length];
    svg.append(el('polyline', { class: 'trace', stroke: colour, points: mine.map((p) => px(p).join(',')).join(' ') }));
    mine.forEach((p) => { const [cx, cy] = px(p); svg.append(el('circle', { class: 'point', cx, cy, r: 2.2, fill: colour })); });
    const t = el('text', { class: 'tick', x: x0 + w, y: y0 + 10 + 12 * k, 'text-anchor': 'end', fill: colour });
    t.textContent = ph;
    svg.append(t);
  });
  const path = $('path');
  if (path) {
    const ws = state.trace.filter((p) => p.w && p.w.length >= 3).map((p) => pointOf(normalisedCorner(p.w)));
    path.setAttribute('d', ws.length ? `M${ws.map((p) => p.join(',')).join('L')}` : '');
  }
}

function showFound(w) {
  state.found = w;
  if (w.length >= 3) placeDot('found', w);
}

// ---- animation ----------------------------------------------------------------

function drawKeys() {
  const g = $('keymarks');
  $('keys').textContent = `${state.keyframes.length} keyframes`;
  if (!g) return;
  g.replaceChildren(...state.keyframes.map((w) => {
    const [x, y] = pointOf(normalisedCorner(w));
    return el('circle', { class: 'key', r: 4, cx: x, cy: y });
  }));
}

async function play() {
  const s = state.space;
  if (state.keyframes.length < 2) throw new Error('add at least two keyframes');
  const body = {
    keyframes: state.keyframes.map((w, i) => ({ time: i, weights: w })),
    fps: 12,
    interpolation: 'catmull_rom',
  };
  const anim = await api('POST', `/v1/spaces/${s.id}/animate`, body);
  const curve = anim.frames.map((f) => pointOf(normalisedCorner(f.weights)));
  if (s.base_count >= 3) $('curve').setAttribute('d', `M${curve.map((p) => p.join(',')).join('L')}`);
  state.playing = true;
  for (const f of anim.frames) {
    draw($('view'), s.kind, f.object);
    if (s.base_count >= 3) placeDot('dot', f.weights);
    await new Promise((r) => setTimeout(r, 1000 / 12));
  }
  state.playing = false;
  downloads(body);
}

/** Links to the animation in the space kind's file format. */
async function downloads(body) {
  const s = state.space;
  const format = { image: 'png', polygon: 'svg', mesh: 'glb' }[s.kind];
  const box = $('downloads');
  box.replaceChildren();
  if (format) {
    const r = await fetch(`/v1/spaces/${s.id}/animate?format=${format}`, { method: 'POST', headers: headers(true), body: JSON.stringify(body) });
    if (r.ok) {
      const a = document.createElement('a');
      a.href = URL.createObjectURL(await r.blob());
      a.download = `animation.${format}`;
      a.textContent = `download animation.${format}`;
      box.append(a);
    }
  }
  if (s.kind === 'mesh' && s.linear) {
    const a = document.createElement('a');
    a.textContent = ' · space as glTF morph targets';
    a.onclick = async () => {
      const r = await fetch(`/v1/spaces/${s.id}/gltf`, { headers: headers(false) });
      const link = document.createElement('a');
      link.href = URL.createObjectURL(await r.blob());
      link.download = 'space.glb';
      link.click();
    };
    a.href = '#';
    box.append(a);
  }
}

// ---- wiring -----------------------------------------------------------------

function wire() {
  const key = $('api-key');
  key.value = state.key;
  key.onchange = () => {
    state.key = key.value.trim();
    localStorage.setItem('morphspace.key', state.key);
    refresh();
  };
  const drop = $('drop');
  drop.ondragover = (e) => { e.preventDefault(); drop.classList.add('over'); };
  drop.ondragleave = () => drop.classList.remove('over');
  drop.ondrop = (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const f = e.dataTransfer.files[0];
    if (f) analyse(f).catch(showError);
  };
  $('file').onchange = (e) => {
    const f = e.target.files[0];
    if (f) analyse(f).catch(showError);
    e.target.value = '';
  };
  $('add-key').onclick = () => { state.keyframes.push(state.weights.slice()); drawKeys(); };
  $('clear-keys').onclick = () => { state.keyframes = []; drawKeys(); if ($('curve')) $('curve').setAttribute('d', ''); };
  $('play').onclick = () => play().catch((e) => { state.playing = false; showError(e); });
  $('extrapolate').onchange = () => { if (state.space) drawMosaic(state.space).catch(showError); };
  window.onhashchange = () => {
    const h = readHash();
    if (h.id && (!state.space || h.id !== state.space.id)) selectSpace(h.id, h.weights).catch(showError);
  };
}

function refresh() {
  state.space = null;
  loadSpaces().catch(showError);
  loadJobs().catch(showError);
}

wire();
refresh();
// Jobs submitted elsewhere (other clients, queue consumers) appear too.
setInterval(() => { if (!document.hidden) loadJobs().catch(() => {}); }, 2000);
document.body.dataset.ready = 'true';
