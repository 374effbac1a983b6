// openapi-generator's typescript-fetch client (generated into src/gen by
// clients/regenerate.sh, not committed) against a running morphspace:
//   node clients/typescript/og/dist/e2e.js URL
// A space of each kind with a rendition, JSON and each rendition (PNG read
// by pngjs), a job to its end, the jobs paged, a 404 read as a problem.
import { PNG } from "pngjs";
import * as og from "./gen/index";

function check(cond: unknown, what: string): asserts cond {
  if (!cond) throw new Error(what);
}

async function main(url: string) {
  const config = new og.Configuration({ basePath: url });
  const spaces = new og.SpacesApi(config);
  const synthesis = new og.SynthesisApi(config);
  const analysis = new og.AnalysisApi(config);
  const jobs = new og.JobsApi(config);

  const register = async (body: unknown) => {
    const r = await spaces.createSpaceRaw({ createSpace: og.CreateSpaceFromJSON(body) });
    const space = await r.value();
    check(r.raw.status === 201, `createSpace: ${r.raw.status}`);
    check(r.raw.headers.get("location") === `/v1/spaces/${space.id}`, "Location names the space");
    return space.id;
  };
  const vector = await register({ kind: "vector", bases: [[1, 0, 0], [0, 1, 0], [0, 0, 1]].map((values) => ({ values })) });
  const image = await register({ kind: "image", bases: [
    { width: 3, height: 2, channels: 1, pixels: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0] },
    { width: 3, height: 2, channels: 1, pixels: [1.0, 1.0, 0.0, 0.0, 0.5, 0.25] }] });
  const obj = (z: number) => `v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 ${z}\nf 1 2 3\nf 2 4 3\n`;
  const mesh = await register({ kind: "mesh", morph: "linear", bases: [{ obj: obj(0) }, { obj: obj(2) }] });
  const polygon = await register({ kind: "polygon", bases: [
    { points: [[0, 0], [1, 0], [1, 1], [0, 1]] }, { points: [[0, 0], [2, 0], [1.5, 1.5], [0, 0.5]] }] });

  const point = og.SynthesizeRequestFromJSON({ weights: [0.25, 0.75] });
  // The object's members differ by kind: read as JSON.
  const object = async (id: string): Promise<any> => og.SynthesisToJSON(await synthesis.synthesize({ id, synthesizeRequest: point })).object;

  const pixels: number[] = (await object(image)).pixels;
  const blob = await synthesis.synthesizePng({ id: image, synthesizeRequest: point });
  const png = PNG.sync.read(Buffer.from(await blob.arrayBuffer()));
  const want = pixels.map((p) => Math.round(Math.min(Math.max(p, 0), 1) * 255));
  const got = Array.from({ length: 6 }, (_, k) => png.data[4 * k]);
  check(JSON.stringify(got) === JSON.stringify(want), `PNG samples ${got} vs ${want}`);

  const vertices: number[][] = (await object(mesh)).vertices;
  const text = await synthesis.synthesizeObj({ id: mesh, synthesizeRequest: point });
  const read = text.split("\n").filter((l) => l.startsWith("v ")).map((l) => l.slice(2).split(" ").map(Number));
  check(read.length === 4 && read.every((v, i) => v.every((x, k) => Math.abs(x - vertices[i]![k]!) < 1e-9)), "OBJ vertices are the JSON's");
  const svg = await synthesis.synthesizeSvg({ id: polygon, synthesizeRequest: point });
  check(svg.includes("<polygon"), "an SVG polygon");

  const target = { values: [0.2, 0.3, 0.5] };
  const submitted = await analysis.submitAnalysisRaw({ id: vector, analysisRequest: og.AnalysisRequestFromJSON({ object: target }) });
  const job0 = await submitted.value();
  check(submitted.raw.status === 202 && submitted.raw.headers.get("location") === `/v1/jobs/${job0.id}`, "202 with Location");
  const end = Date.now() + 60_000;
  let job = await jobs.getJob({ id: job0.id });
  while (!["succeeded", "failed", "canceled"].includes(job.status)) {
    check(Date.now() < end, `job still ${job.status}`);
    await new Promise((r) => setTimeout(r, 50));
    job = await jobs.getJob({ id: job0.id });
  }
  const weights: number[] = job.result?.weights ?? [];
  check(job.status === "succeeded" && weights.every((w, i) => Math.abs(w - target.values[i]!) < 1e-9), `job ${job.status} ${weights}`);
  for (let k = 0; k < 2; k++) await analysis.submitAnalysis({ id: vector, analysisRequest: og.AnalysisRequestFromJSON({ object: target }) });
  const seen: string[] = [];
  let cursor: string | undefined;
  do {
    const page = await jobs.listJobs({ spaceId: vector, limit: 2, from: cursor });
    seen.push(...page.results.map((j) => j.id));
    cursor = page.next ?? undefined;
  } while (cursor);
  check(seen.length === 3 && new Set(seen).size === 3, `three jobs over the pages: ${seen}`);

  try {
    await spaces.getSpace({ id: "no-such-space" });
    check(false, "getSpace of a missing space raised nothing");
  } catch (e) {
    check(e instanceof og.ResponseError, `not a ResponseError: ${e}`);
    const problem = await e.response.json();
    check(e.response.status === 404 && problem.code === "not_found", `problem ${JSON.stringify(problem)}`);
  }
  console.log("openapi-generator typescript-fetch client e2e: ok");
}

main(process.argv[2]!).catch((e) => {
  console.error(e);
  process.exit(1);
});
