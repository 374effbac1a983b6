"""The generated Python client against a running morphspace, end to end.

    python3 clients/python/e2e.py http://127.0.0.1:8080

Run by crates/server/tests/integration/clients.rs against the real binary's
router on a temporary database; it imports the committed package in
clients/python/morphspace-client. Every step checks what it got against an
independent reading: the PNG is decoded by Pillow, the OBJ loaded by
trimesh, the SVG parsed as XML, and each is compared with the JSON synthesis
of the same point.
"""

import io
import json
import os
import sys
import time
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "morphspace-client"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import trimesh  # noqa: E402
from PIL import Image  # noqa: E402

from morphspace_client import Client  # noqa: E402
from morphspace_events import job_events as job_events_live  # noqa: E402
from morphspace_client.api.analysis import submit_analysis  # noqa: E402
from morphspace_client.api.jobs import cancel_job, get_job, job_events, list_jobs  # noqa: E402
from morphspace_client.api.spaces import create_space, get_space  # noqa: E402
from morphspace_client.api.synthesis import (  # noqa: E402
    synthesize,
    synthesize_obj,
    synthesize_png,
    synthesize_svg,
)
from morphspace_client.models import (  # noqa: E402
    AnnealingAnalysis,
    AnnealingOptions,
    AutoAnalysis,
    AutoOptions,
    CreateImageSpace,
    CreateMeshSpace,
    CreatePolygonSpace,
    CreateVectorSpace,
    CyclicAnalysis,
    CyclicOptions,
    GaussNewtonAnalysis,
    GaussNewtonOptions,
    ImageObject,
    Job,
    LeastSquaresAnalysis,
    ObjMesh,
    PolygonObject,
    Problem,
    ProjectionAnalysis,
    Space,
    Synthesis,
    SynthesizeRequest,
    VectorObject,
)


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def close(a, b, tol=1e-9):
    return len(a) == len(b) and all(abs(x - y) <= tol * (1 + abs(y)) for x, y in zip(a, b))


def register(client, body):
    r = create_space.sync_detailed(client=client, body=body)
    check(r.status_code == 201 and isinstance(r.parsed, Space), f"createSpace: {r.status_code} {r.content!r}")
    check(r.headers["location"] == f"/v1/spaces/{r.parsed.id}", "Location names the space")
    return r.parsed


def synth_json(client, space, weights):
    got = synthesize.sync(space.id, client=client, body=SynthesizeRequest(weights=weights))
    check(isinstance(got, Synthesis), f"synthesize: {got}")
    check(close(got.weights, weights, 0), "weights echoed")
    return got.object_


def wait(client, job_id, timeout=60.0):
    end = time.monotonic() + timeout
    while True:
        job = get_job.sync(job_id, client=client)
        check(isinstance(job, Job), f"getJob: {job}")
        if job.status in ("succeeded", "failed", "canceled"):
            return job
        check(time.monotonic() < end, f"job {job_id} still {job.status}")
        time.sleep(0.05)


def submit(client, space, body):
    r = submit_analysis.sync_detailed(space.id, client=client, body=body)
    check(r.status_code == 202 and isinstance(r.parsed, Job), f"submitAnalysis: {r.status_code} {r.content!r}")
    check(r.headers["location"] == f"/v1/jobs/{r.parsed.id}", "Location names the job")
    return r.parsed


def main(url):
    client = Client(base_url=url, raise_on_unexpected_status=True, timeout=60.0)

    # A space of each kind.
    vector = register(client, CreateVectorSpace(kind="vector", bases=[
        VectorObject(values=[1.0, 0.0, 0.0]), VectorObject(values=[0.0, 1.0, 0.0]),
        VectorObject(values=[0.0, 0.0, 1.0])]))
    image = register(client, CreateImageSpace(kind="image", bases=[
        ImageObject(width=3, height=2, channels=1, pixels=[0.0, 0.2, 0.4, 0.6, 0.8, 1.0]),
        ImageObject(width=3, height=2, channels=1, pixels=[1.0, 1.0, 0.0, 0.0, 0.5, 0.25])]))
    square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    kite = [[0.0, 0.0], [2.0, 0.0], [1.5, 1.5], [0.0, 0.5]]
    bent = [[0.0, 0.0], [1.0, 0.5], [0.5, 1.5], [-0.5, 1.0]]
    polygon = register(client, CreatePolygonSpace(kind="polygon", morph="arap", bases=[
        PolygonObject(points=p) for p in (square, kite, bent)]))
    obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 {z}\nf 1 2 3\nf 2 4 3\n"
    mesh = register(client, CreateMeshSpace(kind="mesh", morph="linear", bases=[
        ObjMesh(obj=obj.format(z=0)), ObjMesh(obj=obj.format(z=2))]))
    check(space_of(client, vector.id).kind == "vector", "getSpace reads the space back")

    # JSON and the renditions, each against the JSON of the same point.
    w = [0.25, 0.75]
    pixels = synth_json(client, image, w).pixels
    png = synthesize_png.sync(image.id, client=client, body=SynthesizeRequest(weights=w))
    decoded = Image.open(io.BytesIO(png.payload.read()))
    check(decoded.size == (3, 2) and decoded.mode == "L", f"PNG {decoded.size} {decoded.mode}")
    want = [round(min(max(p, 0.0), 1.0) * 255) for p in pixels]  # Python rounds half to even too
    check(list(decoded.getdata()) == want, f"PNG samples {list(decoded.getdata())} vs {want}")

    vertices = synth_json(client, mesh, w).vertices
    text = synthesize_obj.sync(mesh.id, client=client, body=SynthesizeRequest(weights=w))
    loaded = trimesh.load(io.StringIO(text), file_type="obj", process=False)
    check(close([x for v in loaded.vertices.tolist() for x in v], [x for v in vertices for x in v]),
          "OBJ vertices are the JSON's")
    check(loaded.faces.tolist() == [[0, 1, 2], [1, 3, 2]], f"OBJ faces {loaded.faces.tolist()}")

    w3 = [0.2, 0.5, 0.3]
    points = synth_json(client, polygon, w3).points
    svg = ET.fromstring(synthesize_svg.sync(polygon.id, client=client, body=SynthesizeRequest(weights=w3)))
    drawn = [el for el in svg.iter() if el.tag.endswith("polygon")]
    check(len(drawn) == 1, "one polygon in the SVG")
    xy = [float(t) for pair in drawn[0].get("points").split() for t in pair.split(",")]
    check(close(xy, [x for p in points for x in p], 1e-6), f"SVG points {xy} vs {points}")

    # Each method, with its defaults and with explicit options.
    target = VectorObject(values=[0.2, 0.3, 0.5])
    on_polygon = synth_json(client, polygon, w3)
    runs = [
        (vector, AutoAnalysis(object_=target), "least_squares"),
        (vector, LeastSquaresAnalysis(method="least_squares", object_=target), "least_squares"),
        (vector, ProjectionAnalysis(method="projection", object_=target), "projection"),
        (polygon, AutoAnalysis(object_=on_polygon, options=AutoOptions(restarts=1)), "gauss_newton"),
        (polygon, CyclicAnalysis(method="cyclic", object_=on_polygon, options=CyclicOptions()), "cyclic"),
        (polygon, CyclicAnalysis(method="cyclic", object_=on_polygon,
                                 options=CyclicOptions(max_cycles=3, refine=True, tolerance=1e-12)), "cyclic"),
        (polygon, AnnealingAnalysis(method="annealing", object_=on_polygon,
                                    options=AnnealingOptions(max_evaluations=4000)), "annealing"),
        (polygon, AnnealingAnalysis(method="annealing", object_=on_polygon,
                                    options=AnnealingOptions(seed=7, cooling=0.9, range_=[-0.5, 1.5])), "annealing"),
        (polygon, GaussNewtonAnalysis(method="gauss_newton", object_=on_polygon, options=GaussNewtonOptions()),
         "gauss_newton"),
        (polygon, GaussNewtonAnalysis(method="gauss_newton", object_=on_polygon,
                                      options=GaussNewtonOptions(restarts=0, max_evaluations=500)), "gauss_newton"),
    ]
    for space, body, method in runs:
        sent = body.to_dict()
        job = wait(client, submit(client, space, body).id)
        check(job.status == "succeeded", f"{sent}: {job.status} {job.error}")
        check(job.method == method, f"{sent}: ran {job.method}")
        weights = job.result.weights
        want = [0.2, 0.3, 0.5] if space is vector else w3
        # Annealing within a small budget is near, the others at the point.
        check(close(weights, want, 1e-2 if method == "annealing" else 1e-6), f"{sent}: weights {weights}")

    # The event stream to its end, for a finished job and its last state.
    events = job_events.sync(job.id, client=client)
    parsed = [block for block in events.split("\n\n") if block.strip()]
    kinds = [line.split(":", 1)[1].strip() for block in parsed for line in block.splitlines()
             if line.startswith("event:")]
    check(kinds and kinds[-1] == "end", f"events {kinds}")
    last = next(line for line in parsed[-1].splitlines() if line.startswith("data:"))
    check(Job.from_dict(json.loads(last[5:])).status == "succeeded", "end carries the finished job")

    # The events of a running job as they come (clients/python/morphspace_events.py):
    # progress while it runs, each before the end, then the end with its result.
    running = submit(client, polygon, AnnealingAnalysis(method="annealing", object_=on_polygon, options=AnnealingOptions(
        max_evaluations=60_000, tolerance=0.0)))
    seen_events = []
    for event in job_events_live(client, running.id):
        seen_events.append((event.event, event.job.status, time.monotonic()))
    names = [e[0] for e in seen_events]
    check(names[-1] == "end" and names.count("end") == 1, f"live events {names}")
    check("progress" in names, f"no progress before the end: {names}")
    check(seen_events[-1][1] == "succeeded", f"end says {seen_events[-1][1]}")
    check(get_job.sync(running.id, client=client).status == "succeeded", "the job agrees")

    # A cancel of a running job.
    long = submit(client, polygon, AnnealingAnalysis(method="annealing", object_=on_polygon, options=AnnealingOptions(
        max_evaluations=50_000_000, tolerance=0.0, cooling=0.999999)))
    r = cancel_job.sync_detailed(long.id, client=client)
    check(r.status_code == 202 and r.parsed.status == "canceled", f"cancel: {r.status_code}")
    check(wait(client, long.id).status == "canceled", "stays canceled")

    # Paging through the jobs, two at a time.
    seen, cursor, total = [], None, None
    while True:
        page = list_jobs.sync(client=client, limit=2, **({"from_": cursor} if cursor else {}))
        total = page.total
        seen += [j.id for j in page.results]
        cursor = page.next_
        if cursor is None:
            break
    check(len(seen) == total == len(runs) + 2 and len(set(seen)) == total, f"paged {len(seen)} of {total}")
    only = list_jobs.sync(client=client, status="canceled")
    check([j.id for j in only.results] == [long.id], "filtered by status")

    # Problems as typed errors.
    missing = get_space.sync("00000000-0000-0000-0000-000000000000", client=client)
    check(isinstance(missing, Problem) and missing.code == "not_found" and missing.status == 404,
          f"getSpace of none: {missing}")
    refused = submit_analysis.sync_detailed(vector.id, client=client, body=AutoAnalysis(
        object_=target, options=AutoOptions(tolerance=1e-9)))
    p = refused.parsed
    check(refused.status_code == 422 and isinstance(p, Problem) and p.code == "invalid_field"
          and p.field == "options.tolerance", f"an option least_squares lacks: {refused.status_code} {p}")
    print(f"python client e2e: ok ({len(runs) + 1} jobs)")


def space_of(client, space_id):
    s = get_space.sync(space_id, client=client)
    check(isinstance(s, Space), f"getSpace: {s}")
    return s


if __name__ == "__main__":
    main(sys.argv[1])
