// Drawing objects of each kind: images on a canvas, polygons as SVG, meshes
// in WebGL (flat-shaded, drag to turn), with a Canvas 2D painter's fallback
// where WebGL is unavailable. No libraries: nothing is fetched at run time.

const SVG = 'http://www.w3.org/2000/svg';

/** Draws `object` (the API's JSON form of `kind`) into `el`, reusing what is there. */
export function draw(el, kind, object) {
  if (kind === 'image') return drawImage(el, object);
  if (kind === 'polygon') return drawPolygon(el, object.points);
  if (kind === 'mesh') return drawMesh(el, object);
  el.textContent = JSON.stringify(object.values.map((v) => +v.toFixed(4)));
}

/** A small picture of `object` for tiles and thumbnails: images and polygons
 * as in `draw`, meshes as an SVG silhouette (a WebGL context per tile would
 * run out of contexts), vectors as a sparkline. */
export function thumb(el, kind, object) {
  if (kind === 'image') return drawImage(el, object);
  if (kind === 'polygon') return drawPolygon(el, object.points);
  if (kind === 'mesh') return drawSilhouette(el, object);
  return drawSparkline(el, object.values);
}

function drawSilhouette(el, { vertices, faces }) {
  // 3-D meshes seen along z (x right, y up); 2-D ones as they are.
  const pts = vertices.map((v) => [v[0], v[1]]);
  const [x, y, w, h] = bounds(pts);
  const svg = document.createElementNS(SVG, 'svg');
  svg.setAttribute('class', 'silhouette');
  svg.setAttribute('viewBox', `${x} ${-(y + h)} ${w} ${h}`);
  const path = faces.map((f) => `M${f.map((i) => `${pts[i][0]},${-pts[i][1]}`).join('L')}Z`).join('');
  const shape = document.createElementNS(SVG, 'path');
  shape.setAttribute('d', path);
  svg.append(shape);
  el.replaceChildren(svg);
}

function drawSparkline(el, values) {
  const pts = values.slice(0, 256).map((v, i) => [i, v]);
  const [x, y, w, h] = bounds(pts);
  const svg = document.createElementNS(SVG, 'svg');
  svg.setAttribute('class', 'sparkline');
  svg.setAttribute('viewBox', `${x} ${-(y + h)} ${w} ${h}`);
  svg.setAttribute('preserveAspectRatio', 'none');
  const line = document.createElementNS(SVG, 'polyline');
  line.setAttribute('points', pts.map(([i, v]) => `${i},${-v}`).join(' '));
  line.setAttribute('vector-effect', 'non-scaling-stroke');
  svg.append(line);
  el.replaceChildren(svg);
}

function drawImage(el, { width, height, channels, pixels, landmarks }) {
  let c = el.querySelector('canvas.pixels');
  if (!c) {
    el.replaceChildren();
    const box = document.createElement('div');
    box.className = 'image-box';
    c = document.createElement('canvas');
    c.className = 'pixels';
    box.append(c);
    el.append(box);
  }
  drawLandmarks(c.parentElement, width, height, landmarks || []);
  c.width = width;
  c.height = height;
  const ctx = c.getContext('2d');
  const img = ctx.createImageData(width, height);
  const d = img.data;
  for (let i = 0; i < width * height; i++) {
    const p = pixels.slice(i * channels, (i + 1) * channels).map((x) => Math.round(255 * Math.min(1, Math.max(0, x))));
    const [r, g, b] = channels >= 3 ? p : [p[0], p[0], p[0]];
    d.set([r, g, b, channels === 4 ? p[3] : 255], 4 * i);
  }
  ctx.putImageData(img, 0, 0);
}

// Landmarks (the `warp` morphs' points) as dots over the image, in the
// image's pixel units; an extrapolated landmark may lie outside it.
function drawLandmarks(box, width, height, landmarks) {
  let svg = box.querySelector('svg.landmarks');
  if (!landmarks.length) {
    if (svg) svg.remove();
    return;
  }
  if (!svg) {
    svg = document.createElementNS(SVG, 'svg');
    svg.setAttribute('class', 'landmarks');
    svg.setAttribute('role', 'img');
    box.append(svg);
  }
  svg.setAttribute('aria-label', `${landmarks.length} landmarks`);
  svg.setAttribute('viewBox', `0 0 ${width} ${height}`);
  const r = String(Math.max(width, height) / 90);
  svg.replaceChildren(...landmarks.map(([x, y]) => {
    const dot = document.createElementNS(SVG, 'circle');
    dot.setAttribute('cx', String(x));
    dot.setAttribute('cy', String(y));
    dot.setAttribute('r', r);
    return dot;
  }));
}

function bounds(points) {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of points) {
    x0 = Math.min(x0, x); x1 = Math.max(x1, x);
    y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  const size = Math.max(x1 - x0, y1 - y0, 1e-9);
  const pad = 0.08 * size;
  return [x0 - pad, y0 - pad, x1 - x0 + 2 * pad, y1 - y0 + 2 * pad, size];
}

function drawPolygon(el, points) {
  let svg = el.querySelector('svg.polygon');
  if (!svg) {
    el.replaceChildren();
    svg = document.createElementNS(SVG, 'svg');
    svg.setAttribute('class', 'polygon');
    svg.setAttribute('width', '300');
    svg.setAttribute('height', '300');
    const g = document.createElementNS(SVG, 'g');
    const poly = document.createElementNS(SVG, 'polygon');
    poly.setAttribute('fill', '#9ecae1');
    poly.setAttribute('stroke', '#08519c');
    g.append(poly);
    svg.append(g);
    el.append(svg);
  }
  const [x, y, w, h, size] = bounds(points);
  svg.setAttribute('viewBox', `${x} ${y} ${w} ${h}`);
  svg.firstChild.setAttribute('transform', `translate(0 ${2 * y + h}) scale(1 -1)`);
  const poly = svg.querySelector('polygon');
  poly.setAttribute('stroke-width', String(size * 0.012));
  poly.setAttribute('points', points.map((p) => p.join(',')).join(' '));
}

// ---- meshes ---------------------------------------------------------------

function meshView(el) {
  let c = el.querySelector('canvas.mesh');
  if (c && c._view) return c._view;
  el.replaceChildren();
  c = document.createElement('canvas');
  c.className = 'mesh';
  c.width = 300;
  c.height = 300;
  el.append(c);
  const view = { canvas: c, yaw: 0, pitch: 0, object: null, gl: null, posed: false };
  view.gl = c.getContext('webgl', { antialias: true, preserveDrawingBuffer: true });
  if (view.gl) setupGl(view);
  let drag = null;
  c.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; c.setPointerCapture(e.pointerId); });
  c.addEventListener('pointerup', () => { drag = null; });
  c.addEventListener('pointermove', (e) => {
    if (!drag) return;
    view.yaw += (e.clientX - drag[0]) * 0.01;
    view.pitch = Math.max(-1.5, Math.min(1.5, view.pitch + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    render(view);
  });
  c._view = view;
  return view;
}

function drawMesh(el, object) {
  const view = meshView(el);
  // 2-D meshes face the viewer; 3-D ones are seen from a little above.
  if (!view.posed) {
    const solid = object.vertices[0].length > 2;
    [view.yaw, view.pitch] = solid ? [0.6, 0.5] : [0, 0];
    view.posed = true;
  }
  view.object = object;
  render(view);
}

/** Vertices centred and scaled to the unit ball, as xyz. */
function normalised(vertices) {
  const v = vertices.map((p) => [p[0], p[1], p.length > 2 ? p[2] : 0]);
  const c = [0, 1, 2].map((k) => v.reduce((s, p) => s + p[k], 0) / v.length);
  const r = Math.max(1e-12, ...v.map((p) => Math.hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2])));
  return v.map((p) => p.map((x, k) => (x - c[k]) / r));
}

/** Y up, as in glTF and OBJ: yaw about y, then pitch about x (positive
 * pitch looks from above). View space: x right, y up, z towards the viewer. */
function turn(view, [x, y, z]) {
  const [cy, sy, cp, sp] = [Math.cos(view.yaw), Math.sin(view.yaw), Math.cos(view.pitch), Math.sin(view.pitch)];
  const x1 = cy * x + sy * z;
  const z1 = -sy * x + cy * z;
  return [x1, cp * y - sp * z1, sp * y + cp * z1];
}

/** Flat-shaded triangles in view space: positions and a shade per vertex. */
function triangles(view) {
  const v = normalised(view.object.vertices).map((p) => turn(view, p));
  const pos = [];
  const shade = [];
  for (const [a, b, c] of view.object.faces) {
    const [p, q, r] = [v[a], v[b], v[c]];
    const u = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
    const w = [r[0] - p[0], r[1] - p[1], r[2] - p[2]];
    const n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
    const len = Math.hypot(...n) || 1;
    // Two-sided: light towards the viewer (+z) whichever way the face points.
    const s = 0.25 + 0.75 * Math.abs(n[2] / len);
    pos.push(...p, ...q, ...r);
    shade.push(s, s, s);
  }
  return { pos, shade };
}

function setupGl(view) {
  const gl = view.gl;
  const compile = (type, src) => {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    return s;
  };
  const prog = gl.createProgram();
  gl.attachShader(prog, compile(gl.VERTEX_SHADER, `
    attribute vec3 pos; attribute float shade; varying float v;
    void main() { v = shade; gl_Position = vec4(0.85 * pos.x, 0.85 * pos.y, -0.5 * pos.z, 1.0); }`));
  gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, `
    precision mediump float; varying float v;
    void main() { gl_FragColor = vec4(v * vec3(0.36, 0.62, 0.84), 1.0); }`));
  gl.linkProgram(prog);
  view.prog = prog;
  view.buffers = [gl.createBuffer(), gl.createBuffer()];
}

function render(view) {
  if (!view.object) return;
  const { pos, shade } = triangles(view);
  if (view.gl) {
    const gl = view.gl;
    gl.viewport(0, 0, view.canvas.width, view.canvas.height);
    gl.clearColor(0.93, 0.95, 0.97, 1);
    gl.enable(gl.DEPTH_TEST);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.useProgram(view.prog);
    [[pos, 'pos', 3], [shade, 'shade', 1]].forEach(([data, name, size], i) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, view.buffers[i]);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(data), gl.DYNAMIC_DRAW);
      const loc = gl.getAttribLocation(view.prog, name);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
    });
    gl.drawArrays(gl.TRIANGLES, 0, pos.length / 3);
    return;
  }
  // Painter's algorithm: far triangles first.
  const ctx = view.canvas.getContext('2d');
  const W = view.canvas.width;
  ctx.fillStyle = '#eef3f8';
  ctx.fillRect(0, 0, W, W);
  const tris = [];
  for (let i = 0; i < pos.length; i += 9) tris.push([i, (pos[i + 2] + pos[i + 5] + pos[i + 8]) / 3]);
  tris.sort((a, b) => a[1] - b[1]);
  const px = (x) => (0.5 + 0.425 * x) * W;
  const py = (y) => (0.5 - 0.425 * y) * W;
  for (const [i] of tris) {
    const s = shade[i / 3];
    ctx.fillStyle = `rgb(${92 * s}, ${158 * s}, ${214 * s})`;
    ctx.beginPath();
    ctx.moveTo(px(pos[i]), py(pos[i + 1]));
    ctx.lineTo(px(pos[i + 3]), py(pos[i + 4]));
    ctx.lineTo(px(pos[i + 6]), py(pos[i + 7]));
    ctx.closePath();
    ctx.fill();
  }
}
