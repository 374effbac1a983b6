"""A least-squares job on a big image space beside numpy (issue 14, part 1).

The space: n = 16 grey 1024 x 1024 images (d = 2^20 values, 128 MB of
bases as f64), linear morph, l2. The target: a mix of the bases plus
noise. Measured in one run:

- the job's own processing time, `finished_at - started_at` (claim to
  commit), the median over --repeat jobs;
- the client's wall time from submission to seeing the job succeed, told
  by the job's event stream (`GET /v1/jobs/{id}/events`), as a careful
  client waits; `--poll` polls `GET /v1/jobs/{id}` every 2 ms instead,
  which shares the machine's two cores with the job it waits for;
- numpy: normal equations with the Gram matrix cached, one pass D^T r over
  the same data in f64 (what a careful numpy user does per target);
- the core's own least-squares call on the same data, in a process of its
  own (`crates/core/examples/lstsq_pass.rs`, built by this script), fed
  one round at a time.

Rounds alternate the four, so that all see the same machine.

The job's coordinates are checked against numpy's to 1e-9.

    python3 bench/image_lstsq.py --url http://127.0.0.1:8080
"""

import argparse
import base64
import os
import subprocess
import tempfile
import datetime
import http.client
import io
import json
import statistics
import time
import urllib.parse
import zlib
import struct

import numpy as np


def png_grey16(img):
    """A 16-bit grey PNG of `img` in [0, 1] (stdlib only)."""
    h, w = img.shape
    raw = (np.clip(img, 0, 1) * 65535).round().astype(">u2")
    rows = b"".join(b"\x00" + raw[r].tobytes() for r in range(h))
    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows, 1)) + chunk(b"IEND", b"")


def iso(s):
    return datetime.datetime.fromisoformat(s.replace("Z", "+00:00")).timestamp()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--url", required=True)
    ap.add_argument("--n", type=int, default=16)
    ap.add_argument("--side", type=int, default=1024)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--poll", action="store_true", help="poll the job every 2 ms instead of waiting on its events")
    args = ap.parse_args()
    # Built before the connection opens: a build may outlast the service's
    # idle timeout.
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "morphspace-core", "--example", "lstsq_pass"],
                   cwd=root, check=True)
    u = urllib.parse.urlparse(args.url)
    conn = http.client.HTTPConnection(u.hostname, u.port, timeout=600)

    events = http.client.HTTPConnection(u.hostname, u.port, timeout=600)

    def wait_end(job_id):
        """The job as its event stream's `end` event carries it."""
        events.request("GET", f"/v1/jobs/{job_id}/events")
        r = events.getresponse()
        assert r.status == 200, r.status
        kind, job = None, None
        for line in r:
            line = line.rstrip(b"\r\n")
            if line.startswith(b"event:"):
                kind = line[6:].strip()
            elif line.startswith(b"data:") and kind == b"end":
                job = json.loads(line[5:])
        assert job is not None, "the stream ended without an end event"
        return job

    def call(method, path, body=None):
        data = None if body is None else json.dumps(body)
        conn.request(method, path, body=data, headers={"content-type": "application/json"} if data else {})
        r = conn.getresponse()
        return r.status, json.loads(r.read() or b"null")

    rng = np.random.default_rng(7)
    side = args.side
    yy, xx = np.mgrid[0:side, 0:side] / side
    bases = []
    for k in range(args.n):
        fx, fy = 1 + k % 4, 1 + k // 4
        bases.append(0.5 + 0.4 * np.sin(2 * np.pi * (fx * xx + 0.3 * k)) * np.cos(2 * np.pi * fy * yy))
    # What the service holds: the PNG's 16-bit levels as f64.
    q = lambda img: (np.clip(img, 0, 1) * 65535).round() / 65535
    bases = [q(b) for b in bases]
    w = rng.dirichlet(np.ones(args.n))
    target = q(sum(wi * b for wi, b in zip(w, bases)) + 0.01 * rng.standard_normal((side, side)))
    png = lambda img: {"png": base64.b64encode(png_grey16(img)).decode()}
    t = time.perf_counter()
    s, space = call("POST", "/v1/spaces", {"kind": "image", "morph": "linear", "distance": "l2",
                                           "bases": [png(b) for b in bases]})
    assert s == 201, space
    print(f"registered {args.n} x {side}x{side} in {time.perf_counter() - t:.1f} s")
    sid = space["id"]

    d = np.stack([b.ravel() for b in bases])  # n x d
    a = (d[1:] - d[0]).T  # d x (n-1)
    g_inv = np.linalg.inv(a.T @ a)  # cached, as the service caches its factor
    c = target.ravel()

    def numpy_gram():
        return g_inv @ (a.T @ (c - d[0]))

    def numpy_pass():
        return d @ c  # the bare pass over the bases, D^T c

    want = numpy_gram()
    scratch = tempfile.mkdtemp()
    d.astype("<f8").tofile(os.path.join(scratch, "bases"))
    c.astype("<f8").tofile(os.path.join(scratch, "target"))
    core_proc = subprocess.Popen([os.path.join(root, "target", "release", "examples", "lstsq_pass"),
                                  os.path.join(scratch, "bases"), os.path.join(scratch, "target"), str(args.n)],
                                 stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def core_pass():
        core_proc.stdin.write("go\n")
        core_proc.stdin.flush()
        ms, x0 = core_proc.stdout.readline().split()
        assert abs(float(x0) - want[0]) < 1e-9, (x0, want[0])
        return float(ms)

    body = {"object": png(target), "method": "least_squares"}
    # Rounds alternate numpy and the service, so that both see the same
    # machine: on a shared host the memory bandwidth drifts between runs
    # (numpy's pass took 4 to 23 ms here on different runs).
    gram, bare, core, processing, wall = [], [], [], [], []
    for _ in range(args.repeat):
        for ts, f in [(gram, numpy_gram), (bare, numpy_pass)]:
            t = time.perf_counter()
            f()
            ts.append((time.perf_counter() - t) * 1e3)
        core.append(core_pass())
        t = time.perf_counter()
        s, job = call("POST", f"/v1/spaces/{sid}/analyses", body)
        assert s == 202, job
        if args.poll:
            while job["status"] in ("enqueued", "processing"):
                time.sleep(0.002)
                s, job = call("GET", f"/v1/jobs/{job['id']}")
        else:
            job = wait_end(job["id"])
        wall.append((time.perf_counter() - t) * 1e3)
        assert job["status"] == "succeeded", job
        err = float(np.abs(np.array(job["result"]["coordinates"]) - want).max())
        assert err < 1e-9, err
        processing.append((iso(job["finished_at"]) - iso(job["started_at"])) * 1e3)
    core_proc.stdin.close()
    core_proc.wait()
    for f in ("bases", "target"):
        os.remove(os.path.join(scratch, f))
    os.rmdir(scratch)
    times = {
        "numpy cached Gram (D^T r, solve)": gram,
        "numpy bare pass D c": bare,
        "core least squares (its own process)": core,
        "job processing (finished_at - started_at)": processing,
        "job, client wall (submit to succeeded)": wall,
    }
    waited = "polling every 2 ms" if args.poll else "waiting on the event stream"
    print(f"n = {args.n}, d = {side * side}; medians of {args.repeat} alternating rounds, {waited}")
    for name, ts in times.items():
        ratio = statistics.median(t / g for t, g in zip(ts, gram))
        vs_core = statistics.median(t / k for t, k in zip(ts, core))
        print(f"{name:45} {statistics.median(ts):7.1f} ms {ratio:6.2f}x numpy's cached Gram {vs_core:6.2f}x the core")
    print("(ratios: medians over rounds of each round's ratio)")


if __name__ == "__main__":
    main()
