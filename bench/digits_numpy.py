"""Batch analysis through the service beside numpy, on scikit-learn's digits.

The space: one 8x8 grey digit of each class (n = 10 bases, linear morph, l2).
The targets: 1000 further digits. Every figure is client wall time in this
process, the median of --repeat runs, JSON encoding and decoding included
for the service (a client pays them): with Python's json module, and with
orjson where it is installed (pip install orjson), as a client that cares
about speed would use. Checks that the service's coordinates equal numpy's
before it prints a figure.

    python3 bench/digits_numpy.py --url http://127.0.0.1:8080
"""

import argparse
import http.client
import json
import statistics
import time
import urllib.parse

import numpy as np
from sklearn.datasets import load_digits


class Client:
    """One keep-alive HTTP/1.1 connection, as a careful client holds it,
    with a JSON codec (a module with dumps and loads)."""

    def __init__(self, url, codec=json):
        u = urllib.parse.urlparse(url)
        self.conn = http.client.HTTPConnection(u.hostname, u.port)
        self.codec = codec

    def call(self, method, path, body=None):
        data = None if body is None else self.codec.dumps(body)
        headers = {"content-type": "application/json"} if data else {}
        self.conn.request(method, path, body=data, headers=headers)
        r = self.conn.getresponse()
        text = r.read()
        return r.status, self.codec.loads(text) if text else None


def median_ms(f, repeat):
    times = []
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--url", required=True)
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    c = Client(args.url)

    digits = load_digits()
    x = digits.images.reshape(len(digits.images), 64) / 16.0
    first = [int(np.flatnonzero(digits.target == k)[0]) for k in range(10)]
    rest = [i for i in range(len(x)) if i not in first][: args.count]
    bases, targets = x[first], x[rest]
    image = lambda v: {"width": 8, "height": 8, "channels": 1, "pixels": v.tolist()}
    s, space = c.call("POST", "/v1/spaces", {
        "kind": "image", "morph": "linear", "distance": "l2",
        "bases": [image(b) for b in bases],
    })
    assert s == 201, space
    sid = space["id"]

    # numpy: A = [B1 - B0 ...], coordinates x minimise |A x - (C - B0)|.
    a = (bases[1:] - bases[0]).T
    r = (targets - bases[0]).T
    loop = lambda: np.array([np.linalg.lstsq(a, r[:, j], rcond=None)[0] for j in range(r.shape[1])])
    one = lambda: np.linalg.lstsq(a, r, rcond=None)[0].T
    g_inv = np.linalg.inv(a.T @ a)  # cached, as the service caches its factor
    gram = lambda: (g_inv @ (a.T @ r)).T
    want = one()

    objects = [image(t) for t in targets]
    codecs = [("json", json)]
    try:
        import orjson

        codecs.append(("orjson", orjson))
    except ImportError:
        pass

    def sync_batch():
        s, v = c.call("POST", f"/v1/spaces/{sid}/analyze", {"objects": objects})
        assert s == 200, v
        return np.array([e["coordinates"] for e in v["results"]])

    def job_batch():
        s, job = c.call("POST", f"/v1/spaces/{sid}/analyses", {"objects": objects})
        assert s == 202, job
        while job["status"] in ("enqueued", "processing"):
            time.sleep(0.001)
            s, job = c.call("GET", f"/v1/jobs/{job['id']}")
        assert job["status"] == "succeeded", job
        return np.array([e["coordinates"] for e in job["results"]])

    def one_by_one():
        out = []
        for o in objects:
            s, v = c.call("POST", f"/v1/spaces/{sid}/analyze", {"object": o})
            assert s == 200, v
            out.append(v["coordinates"])
        return np.array(out)

    cases = [
        ("numpy lstsq, one call per object", loop),
        ("numpy lstsq, one call, all objects", one),
        ("numpy normal equations, cached Gram", gram),
    ]
    for codec_name, codec in codecs:
        def with_codec(f, codec=codec):
            def run():
                c.codec = codec
                return f()
            return run
        cases += [
            (f"service /analyze objects (1 request), {codec_name}", with_codec(sync_batch)),
            (f"service /analyses objects (1 job, polled), {codec_name}", with_codec(job_batch)),
            (f"service /analyze, a request per object, {codec_name}", with_codec(one_by_one)),
        ]
    rows = []
    for name, f in cases:
        ms, got = median_ms(f, args.repeat)
        err = float(np.abs(got - want).max())
        assert err < 1e-9, (name, err)
        rows.append((name, ms, err))
    base = rows[0][1]
    print(f"{len(targets)} digits, n = 10 bases of 64 values; median of {args.repeat} runs")
    print(f"{'':54} {'ms':>9} {'vs numpy loop':>14} {'max |dx|':>9}")
    for name, ms, err in rows:
        print(f"{name:54} {ms:9.2f} {base / ms:13.2f}x {err:9.1e}")


if __name__ == "__main__":
    main()
