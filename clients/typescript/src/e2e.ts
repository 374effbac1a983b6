// The generated TypeScript types with openapi-fetch against a running
// morphspace, end to end:
//
//     npx tsc && node dist/e2e.js http://127.0.0.1:8080
//
// Run by crates/server/tests/integration/clients.rs. The compiler checks
// every request and response against src/schema.d.ts (generated from
// openapi.yaml); at run time each rendition is read by an independent
// decoder (pngjs, three's OBJLoader, the SVG's points) and compared with the
// JSON synthesis of the same point.
import createClient from "openapi-fetch";
import { PNG } from "pngjs";
import { OBJLoader } from "three/examples/jsm/loaders/OBJLoader.js";
import type { Mesh } from "three";
import type { components, paths } from "./schema.js";

type Schemas = components["schemas"];
type Job = Schemas["Job"];
type Analysis = Schemas["AnalysisRequest"];

function check(cond: unknown, what: string): asserts cond {
  if (!cond) throw new Error(what);
}

function close(a: number[], b: number[], tol = 1e-9): boolean {
  return a.length === b.length && a.every((x, i) => Math.abs(x - b[i]!) <= tol * (1 + Math.abs(b[i]!)));
}

const url = process.argv[2];
check(url, "usage: node dist/e2e.js URL");
const client = createClient<paths>({ baseUrl: url });

async function register(body: Schemas["CreateSpace"]): Promise<Schemas["Space"]> {
  const { data, error, response } = await client.POST("/v1/spaces", { body });
  check(data && response.status === 201, `createSpace: ${response.status} ${JSON.stringify(error)}`);
  check(response.headers.get("location") === `/v1/spaces/${data.id}`, "Location names the space");
  return data;
}

async function synthJson(id: string, weights: number[]): Promise<Schemas["Object"]> {
  const { data, error } = await client.POST("/v1/spaces/{id}/synthesize", {
    params: { path: { id } },
    body: { weights },
  });
  check(typeof data === "object" && "object" in data, `synthesize: ${JSON.stringify(error)}`);
  return data.object;
}

async function wait(id: string): Promise<Job> {
  const end = Date.now() + 60_000;
  for (;;) {
    const { data, error } = await client.GET("/v1/jobs/{id}", { params: { path: { id } } });
    check(data, `getJob: ${JSON.stringify(error)}`);
    if (["succeeded", "failed", "canceled"].includes(data.status)) return data;
    check(Date.now() < end, `job ${id} still ${data.status}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

async function submit(space: string, body: Analysis): Promise<Job> {
  const { data, error, response } = await client.POST("/v1/spaces/{id}/analyses", {
    params: { path: { id: space } },
    body,
  });
  check(data && response.status === 202, `submitAnalysis: ${response.status} ${JSON.stringify(error)}`);
  check(response.headers.get("location") === `/v1/jobs/${data.id}`, "Location names the job");
  return data;
}

// A space of each kind.
const vector = await register({
  kind: "vector",
  bases: [{ values: [1, 0, 0] }, { values: [0, 1, 0] }, { values: [0, 0, 1] }],
});
const image = await register({
  kind: "image",
  bases: [
    { width: 3, height: 2, channels: 1, pixels: [0, 0.2, 0.4, 0.6, 0.8, 1] },
    { width: 3, height: 2, channels: 1, pixels: [1, 1, 0, 0, 0.5, 0.25] },
  ],
});
const polygon = await register({
  kind: "polygon",
  morph: "arap",
  bases: [
    { points: [[0, 0], [1, 0], [1, 1], [0, 1]] },
    { points: [[0, 0], [2, 0], [1.5, 1.5], [0, 0.5]] },
    { points: [[0, 0], [1, 0.5], [0.5, 1.5], [-0.5, 1]] },
  ],
});
const obj = (z: number) => `v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 ${z}\nf 1 2 3\nf 2 4 3\n`;
const mesh = await register({ kind: "mesh", bases: [{ obj: obj(0) }, { obj: obj(2) }] });

// The renditions, each against the JSON of the same point.
const w = [0.25, 0.75];
const pixels = await synthJson(image.id, w);
check("pixels" in pixels, "an image object");
{
  const { data, response } = await client.POST("/v1/spaces/{id}/synthesize/png", {
    params: { path: { id: image.id } },
    body: { weights: w },
    parseAs: "arrayBuffer",
  });
  check(data && response.headers.get("content-type") === "image/png", "a PNG");
  const png = PNG.sync.read(Buffer.from(data));
  check(png.width === 3 && png.height === 2, `PNG ${png.width}x${png.height}`);
  // pngjs expands grey to RGBA; numpy's and our rounding is half to even.
  const even = (x: number) => {
    const f = Math.floor(x);
    return x - f === 0.5 ? (f % 2 === 0 ? f : f + 1) : Math.round(x);
  };
  const want = pixels.pixels.map((p) => even(Math.min(Math.max(p, 0), 1) * 255));
  const got = Array.from({ length: 6 }, (_, i) => png.data[4 * i]!);
  check(got.join() === want.join(), `PNG samples ${got} vs ${want}`);
}
{
  const vertices = await synthJson(mesh.id, w);
  check("vertices" in vertices, "a mesh object");
  const { data } = await client.POST("/v1/spaces/{id}/synthesize/obj", {
    params: { path: { id: mesh.id } },
    body: { weights: w },
    parseAs: "text",
  });
  check(typeof data === "string", "OBJ text");
  const loaded = new OBJLoader().parse(data);
  const child = loaded.children[0] as Mesh;
  const position = Array.from(child.geometry.getAttribute("position").array as Float32Array);
  // OBJLoader unrolls faces: triangle (1 2 3) then (2 4 3).
  const v = vertices.vertices;
  const unrolled = [0, 1, 2, 1, 3, 2].flatMap((i) => v[i]!);
  check(close(position, unrolled, 1e-6), `OBJ positions ${position} vs ${unrolled}`);
}
{
  const w3 = [0.2, 0.5, 0.3];
  const points = await synthJson(polygon.id, w3);
  check("points" in points, "a polygon object");
  const { data } = await client.POST("/v1/spaces/{id}/synthesize/svg", {
    params: { path: { id: polygon.id } },
    body: { weights: w3 },
    parseAs: "text",
  });
  check(typeof data === "string", "SVG text");
  const attr = /<polygon[^>]*\spoints="([^"]*)"/.exec(data);
  check(attr, "one polygon in the SVG");
  const xy = attr[1]!.trim().split(/[\s,]+/).map(Number);
  check(close(xy, points.points.flat(), 1e-6), `SVG points ${xy} vs ${points.points}`);
}

// Each method, with its defaults and with explicit options.
const target = { values: [0.2, 0.3, 0.5] };
const w3 = [0.2, 0.5, 0.3];
const onPolygon = await synthJson(polygon.id, w3);
const runs: [string, Analysis, string][] = [
  [vector.id, { object: target }, "least_squares"], // no method: auto
  [vector.id, { method: "least_squares", object: target }, "least_squares"],
  [vector.id, { method: "projection", object: target, options: {} }, "projection"],
  [polygon.id, { method: "auto", object: onPolygon, options: { restarts: 1 } }, "gauss_newton"],
  [polygon.id, { method: "cyclic", object: onPolygon }, "cyclic"],
  [polygon.id, { method: "cyclic", object: onPolygon, options: { max_cycles: 3, tolerance: 1e-12 } }, "cyclic"],
  [polygon.id, { method: "annealing", object: onPolygon, options: { max_evaluations: 4000 } }, "annealing"],
  [polygon.id, { method: "annealing", object: onPolygon, options: { seed: 7, cooling: 0.9, range: [-0.5, 1.5] } }, "annealing"],
  [polygon.id, { method: "gauss_newton", object: onPolygon }, "gauss_newton"],
  [polygon.id, { method: "gauss_newton", object: onPolygon, options: { restarts: 0, max_evaluations: 500 } }, "gauss_newton"],
];
let last: Job | undefined;
for (const [space, body, method] of runs) {
  const job = await wait((await submit(space, body)).id);
  check(job.status === "succeeded", `${JSON.stringify(body)}: ${job.status} ${JSON.stringify(job.error)}`);
  check(job.method === method, `${JSON.stringify(body)}: ran ${job.method}`);
  const want = space === vector.id ? [0.2, 0.3, 0.5] : w3;
  // Annealing within a small budget is near, the others at the point.
  const tol = method === "annealing" ? 1e-2 : 1e-6;
  check(job.result && close(job.result.weights, want, tol), `${JSON.stringify(body)}: ${job.result?.weights}`);
  last = job;
}
check(last, "a job ran");

// The event stream, read as it comes, to its end event.
{
  const { data, response } = await client.GET("/v1/jobs/{id}/events", {
    params: { path: { id: last.id } },
    parseAs: "stream",
  });
  check(data && response.headers.get("content-type")?.startsWith("text/event-stream"), "an event stream");
  const reader = data.pipeThrough(new TextDecoderStream()).getReader();
  let text = "";
  let end: Job | undefined;
  while (!end) {
    const { value, done } = await reader.read();
    if (done) break;
    text += value;
    for (const block of text.split("\n\n").slice(0, -1)) {
      const lines = block.split("\n");
      if (lines.includes("event: end")) {
        const line = lines.find((l) => l.startsWith("data:"));
        check(line, "end carries data");
        end = JSON.parse(line.slice(5)) as Job;
      }
    }
  }
  check(end && end.id === last.id && end.status === "succeeded", "end carries the finished job");
}

// A cancel of a running job.
const long = await submit(polygon.id, {
  method: "annealing",
  object: onPolygon,
  options: { max_evaluations: 50_000_000, tolerance: 0, cooling: 0.999999 },
});
{
  const { data, response } = await client.POST("/v1/jobs/{id}/cancel", { params: { path: { id: long.id } } });
  check(response.status === 202 && data?.status === "canceled", `cancel: ${response.status}`);
  check((await wait(long.id)).status === "canceled", "stays canceled");
}

// Paging through the jobs, two at a time.
{
  const seen: string[] = [];
  let from: string | undefined;
  let total = -1;
  for (;;) {
    const { data } = await client.GET("/v1/jobs", { params: { query: { limit: 2, from } } });
    check(data, "listJobs");
    total = data.total;
    seen.push(...data.results.map((j) => j.id));
    if (data.next === null) break;
    from = data.next;
  }
  check(seen.length === total && total === runs.length + 1 && new Set(seen).size === total, `paged ${seen.length} of ${total}`);
  const { data } = await client.GET("/v1/jobs", { params: { query: { status: "canceled" } } });
  check(data && data.results.map((j) => j.id).join() === long.id, "filtered by status");
}

// Problems as typed errors.
{
  const { error, response } = await client.GET("/v1/spaces/{id}", {
    params: { path: { id: "00000000-0000-0000-0000-000000000000" } },
  });
  const code: Schemas["Problem"]["code"] | undefined = error?.code;
  check(response.status === 404 && code === "not_found", `getSpace of none: ${JSON.stringify(error)}`);
  const refused = await client.POST("/v1/spaces/{id}/analyses", {
    params: { path: { id: vector.id } },
    body: { method: "auto", object: target, options: { tolerance: 1e-9 } },
  });
  check(
    refused.response.status === 422 && refused.error?.code === "invalid_field" && refused.error.field === "options.tolerance",
    `an option least_squares lacks: ${JSON.stringify(refused.error)}`,
  );
}
console.log(`typescript client e2e: ok (${runs.length + 1} jobs)`);
