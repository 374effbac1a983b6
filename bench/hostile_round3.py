#!/usr/bin/env python3
"""Issue 34's attacks, as figures: run against one `morphspace` binary and
print one line per finding, so that two builds (a parent's and this one's)
give their before and after figures from the same command.

    python3 bench/hostile_round3.py --binary target/release/morphspace [--only 1,5]

Each attack starts the binary afresh on its own SQLite file (finding 2 and
12 on a fresh PostgreSQL database at 127.0.0.1:5432, through psql), on
loopback only. Nothing here asserts: the integration tests do; this prints
what a build does under each attack.
"""

import argparse
import base64
import http.server
import json
import os
import socket
import subprocess
import tempfile
import threading
import time
import uuid

import httpx
import numpy as np


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Service:
    """The binary, serving on a free port of 127.0.0.1."""

    def __init__(self, binary, database=None, flags=()):
        self.dir = tempfile.mkdtemp(prefix="hostile3-")
        self.database = database or f"sqlite://{self.dir}/db.sqlite"
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = subprocess.Popen(
            [binary, "serve", "--bind", f"127.0.0.1:{self.port}", "--database", self.database, *flags],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 60
        while time.time() < deadline:
            try:
                if httpx.get(self.url + "/healthz", timeout=1).status_code == 200:
                    return
            except httpx.HTTPError:
                time.sleep(0.1)
        raise RuntimeError("the service did not start")

    def cpu_seconds(self):
        fields = open(f"/proc/{self.proc.pid}/stat").read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def fds(self):
        return len(os.listdir(f"/proc/{self.proc.pid}/fd"))

    def stop(self):
        self.proc.kill()
        self.proc.wait()


def psql(db, sql):
    out = subprocess.run(["psql", "-h", "127.0.0.1", "-U", "postgres", "-d", db, "-At", "-c", sql],
                         capture_output=True, text=True)
    return out.stdout.strip()


def fresh_pg():
    name = "hostile3_" + uuid.uuid4().hex[:8]
    psql("postgres", f"CREATE DATABASE {name}")
    return name, f"postgres://postgres@127.0.0.1:5432/{name}"


def vector_space(c, url, key=None, n=3, d=4, distance="l2"):
    rng = np.random.default_rng(7)
    bases = [{"values": list(rng.normal(size=d))} for _ in range(n)]
    h = {"Authorization": f"Bearer {key}"} if key else {}
    r = c.post(url + "/v1/spaces", json={"kind": "vector", "distance": distance, "bases": bases}, headers=h)
    return r.json()["id"]


class Receiver:
    """An HTTP receiver on 127.0.0.1 that answers after `delay` seconds and
    records when each request came and how many it held at once."""

    def __init__(self, delay=0.0, redirects=False):
        self.arrived, self.now, self.most = [], 0, 0
        lock = threading.Lock()
        outer = self

        class Handler(http.server.BaseHTTPRequestHandler):
            def do_POST(self):
                self.rfile.read(int(self.headers.get("content-length", 0)))
                if redirects and self.path.startswith("/r/") and self.path != "/r/0":
                    self.send_response(307)
                    self.send_header("Location", f"/r/{int(self.path[3:]) - 1}")
                    self.send_header("Content-Length", "0")
                    self.end_headers()
                    return
                with lock:
                    outer.arrived.append(time.time())
                    outer.now += 1
                    outer.most = max(outer.most, outer.now)
                time.sleep(delay)
                with lock:
                    outer.now -= 1
                self.send_response(204)
                self.end_headers()

            def log_message(self, *a):
                pass

        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()


def wait_job(c, url, jid, key=None):
    h = {"Authorization": f"Bearer {key}"} if key else {}
    while True:
        j = c.get(f"{url}/v1/jobs/{jid}", headers=h).json()
        if j["status"] in ("succeeded", "failed", "canceled"):
            return j
        time.sleep(0.01)


def finding_1(binary):
    """Two GETs of /properties on a slow warp space, cut off by the client
    after 2 s: computations started, and the CPU the service spends in the
    10 s after both clients left."""
    help_text = subprocess.run([binary, "serve", "--help"], capture_output=True, text=True).stdout
    linger = ["--derived-linger", "2"] if "--derived-linger" in help_text else []
    s = Service(binary, flags=["--demo", *linger])
    try:
        c = httpx.Client(timeout=30)
        faces = [sp for sp in c.get(s.url + "/v1/spaces").json()["results"] if sp["morph"] == "warp"][0]
        bases = []
        for i in range(faces.get("base_count", 3)):
            b = c.get(f"{s.url}/v1/spaces/{faces['id']}/bases/{i}").json()
            b = b.get("object", b)
            k = 4
            w, h, ch = b["width"], b["height"], b["channels"]
            px = np.asarray(b["pixels"], float).reshape(h, w, ch).repeat(k, 0).repeat(k, 1)
            bases.append({"width": w * k, "height": h * k, "channels": ch, "pixels": px.ravel().tolist(),
                          "landmarks": [[x * k, y * k] for x, y in b["landmarks"]]})
        sid = c.post(s.url + "/v1/spaces", json={"kind": "image", "morph": "warp", "bases": bases}).json()["id"]

        def ask():
            try:
                httpx.get(f"{s.url}/v1/spaces/{sid}/properties", timeout=2)
            except httpx.HTTPError:
                pass
        ts = [threading.Thread(target=ask) for _ in range(2)]
        [t.start() for t in ts]
        [t.join() for t in ts]
        before = s.cpu_seconds()
        t0 = time.time()
        morph = c.post(s.url + "/v1/morph", json={"kind": "vector", "a": {"values": list(range(20000))},
                                                  "b": {"values": list(range(20000))}, "t": 0.5})
        morph_ms = (time.time() - t0) * 1e3
        time.sleep(10)
        cpu = s.cpu_seconds() - before
        started = [l for l in c.get(s.url + "/metrics").text.splitlines()
                   if l.startswith('morphspace_derived_views_total{view="properties",event="started"}')]
        print(f"finding 1: after two cut-off GETs, {cpu:.1f} CPU-s in the next 10 s; "
              f"computations started: {started[0].split()[-1] if started else 'not counted'}; "
              f"a 20000-value /v1/morph meanwhile {morph.status_code} in {morph_ms:.0f} ms")
    finally:
        s.stop()


def finding_2(binary):
    """Keyed submissions while every session of the service is terminated
    in a loop: keys, jobs, and keys with more than one job."""
    name, db = fresh_pg()
    s = Service(binary, database=db, flags=["--workers", "1", "--request-timeout", "3"])
    stop, kills = threading.Event(), [0]

    def killer():
        while not stop.is_set():
            out = psql(name, f"SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = '{name}' "
                             "AND pid <> pg_backend_pid() AND backend_type = 'client backend'")
            kills[0] += len([l for l in out.splitlines() if l])
            time.sleep(0.015)
    try:
        c = httpx.Client(timeout=10)
        sid = vector_space(c, s.url)
        threading.Thread(target=killer, daemon=True).start()
        keys = [f"k{i}" for i in range(300)]

        def submit(group):
            cl = httpx.Client(timeout=10)
            for key in group:
                deadline = time.time() + 120
                while time.time() < deadline:
                    try:
                        r = cl.post(f"{s.url}/v1/spaces/{sid}/analyses", headers={"Idempotency-Key": key},
                                    json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}})
                        if r.status_code == 202:
                            break
                    except httpx.HTTPError:
                        pass
                    time.sleep(0.05)
        ts = [threading.Thread(target=submit, args=(keys[i::10],)) for i in range(10)]
        [t.start() for t in ts]
        [t.join() for t in ts]
        stop.set()
        time.sleep(1)
        jobs = int(psql(name, "SELECT COUNT(*) FROM jobs"))
        print(f"finding 2: {len(keys)} keys with {kills[0]} sessions terminated made {jobs} jobs "
              f"({jobs - len(keys)} more than keys)")
    finally:
        stop.set()
        s.stop()


def finding_3(binary):
    """Beta's event, alone and beside alpha's 20 endpoints that answer after
    3 s (3 jobs, 60 deliveries)."""
    s = Service(binary, flags=["--api-keys", "alpha,beta", "--webhook-allow-private", "--workers", "1"])
    try:
        c = httpx.Client(timeout=30)
        slow, fast = Receiver(3.0), Receiver(0.0)
        a, b = vector_space(c, s.url, "alpha"), vector_space(c, s.url, "beta")
        hook = lambda key, url: c.post(s.url + "/v1/webhooks", json={"url": url},
                                       headers={"Authorization": f"Bearer {key}"})
        hook("beta", fast.url + "/beta")

        def beta_latency(n):
            t0 = time.time()
            r = c.post(f"{s.url}/v1/spaces/{b}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}},
                       headers={"Authorization": "Bearer beta"})
            wait_job(c, s.url, r.json()["id"], "beta")
            while len(fast.arrived) < n:
                time.sleep(0.005)
            return fast.arrived[n - 1] - t0
        alone = beta_latency(1)
        for k in range(20):
            hook("alpha", f"{slow.url}/alpha/{k}")
        for _ in range(3):
            r = c.post(f"{s.url}/v1/spaces/{a}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}},
                       headers={"Authorization": "Bearer alpha"})
            wait_job(c, s.url, r.json()["id"], "alpha")
        while len(slow.arrived) < 8:
            time.sleep(0.01)
        loaded = beta_latency(2)
        print(f"finding 3: beta's event {alone * 1e3:.0f} ms alone, {loaded * 1e3:.0f} ms beside alpha's slow "
              f"receivers; alpha held {slow.most} attempts at once")
    finally:
        s.stop()


def finding_5(binary):
    """400 idle sockets under --max-connections 100: peak descriptors."""
    s = Service(binary, flags=["--max-connections", "100"])
    try:
        base = s.fds()
        socks, peak = [], 0
        for i in range(400):
            socks.append(socket.create_connection(("127.0.0.1", s.port)))
            if i % 20 == 0:
                peak = max(peak, s.fds())
        for _ in range(40):
            peak = max(peak, s.fds())
            time.sleep(0.05)
        t0 = time.time()
        code = httpx.get(s.url + "/healthz", timeout=30).status_code
        print(f"finding 5: 400 idle sockets, cap 100: peak {peak} descriptors ({base} before); "
              f"/healthz {code} in {(time.time() - t0) * 1e3:.0f} ms")
        [x.close() for x in socks]
    finally:
        s.stop()


def finding_6(binary):
    """Bytes one SSE client draws for a batch job of 3000 entries."""
    s = Service(binary, flags=["--workers", "1"])
    try:
        c = httpx.Client(timeout=60)
        sid = vector_space(c, s.url, n=3, d=4, distance="l1")
        objects = [{"values": [0.1 * (i % 7), 0.2, 0.3, 0.4]} for i in range(3000)]
        r = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json={"objects": objects, "method": "cyclic"})
        jid = r.json()["id"]
        got, events = 0, 0
        with httpx.stream("GET", f"{s.url}/v1/jobs/{jid}/events", timeout=120) as ev:
            for chunk in ev.iter_bytes():
                got += len(chunk)
                events += chunk.count(b"event: ")
        final = len(c.get(f"{s.url}/v1/jobs/{jid}").content)
        print(f"finding 6: one SSE client drew {got / 1e6:.2f} MB in {events} events for a job whose view is "
              f"{final / 1e6:.2f} MB")
    finally:
        s.stop()


def finding_7(binary):
    """Database bytes per job for 40 endpoints with 2 KB URLs, and rows left
    after delivery."""
    s = Service(binary, flags=["--webhook-allow-private", "--workers", "1"])
    try:
        c = httpx.Client(timeout=30)
        rx = Receiver(0.0)
        sid = vector_space(c, s.url)
        for k in range(40):
            c.post(s.url + "/v1/webhooks", json={"url": f"{rx.url}/{k}?{'q' * 2000}"})
        path = s.database.removeprefix("sqlite://")
        size = lambda: sum(os.path.getsize(p) for p in (path, path + "-wal") if os.path.exists(p))
        import sqlite3
        c.post(f"{s.url}/v1/spaces/{sid}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}})
        while len(rx.arrived) < 40:
            time.sleep(0.01)
        con = sqlite3.connect(path)
        con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        before = size()
        for _ in range(30):
            r = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}})
            wait_job(c, s.url, r.json()["id"])
        while len(rx.arrived) < 40 * 31:
            time.sleep(0.01)
        time.sleep(0.5)
        con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        grew = (size() - before) / 30
        rows = con.execute("SELECT COUNT(*) FROM deliveries").fetchone()[0]
        print(f"finding 7: {grew / 1e3:.0f} KB of database a job for 40 endpoints with 2 KB URLs; "
              f"{rows} delivery rows kept after delivery")
    finally:
        s.stop()


def finding_9(binary):
    """A least-squares job's wait while two 6 s annealing jobs hold both
    worker slots."""
    s = Service(binary, flags=["--workers", "2", "--api-keys", "alpha,beta"])
    try:
        c = httpx.Client(timeout=30)
        ha, hb = {"Authorization": "Bearer alpha"}, {"Authorization": "Bearer beta"}
        bases = [{"values": [0.0, 0.0, 0.0]}, {"values": [1.0, 0.0, 0.0]}, {"values": [0.0, 1.0, 0.0]}]
        a = c.post(s.url + "/v1/spaces", json={"kind": "vector", "distance": "l1", "bases": bases}, headers=ha).json()["id"]
        b = c.post(s.url + "/v1/spaces", json={"kind": "vector", "bases": bases}, headers=hb).json()["id"]
        opts = {"max_seconds": 6.0, "tolerance": 1e-300, "cooling": 0.999999, "max_evaluations": 10**9}
        for _ in range(2):
            c.post(f"{s.url}/v1/spaces/{a}/analyses", headers=ha,
                   json={"object": {"values": [0.3, 0.3, 1.0]}, "method": "annealing", "options": opts})
        time.sleep(0.5)
        t0 = time.time()
        r = c.post(f"{s.url}/v1/spaces/{b}/analyses", headers=hb,
                   json={"object": {"values": [0.3, 0.3, 1.0]}, "method": "least_squares"})
        wait_job(c, s.url, r.json()["id"], "beta")
        print(f"finding 9: a least-squares job beside two 6 s jobs on both workers ended after "
              f"{(time.time() - t0) * 1e3:.0f} ms")
    finally:
        s.stop()


def finding_10_11_13_15(binary):
    s = Service(binary, flags=["--workers", "1"])
    try:
        c = httpx.Client(timeout=30)
        forms = ["::ffff:0:127.0.0.1", "2002:7f00:1::", "64:ff9b:1::7f00:1", "2001::1", "100::1"]
        accepted = [f for f in forms if c.post(s.url + "/v1/webhooks", json={"url": f"http://[{f}]/h"}).status_code == 201]
        print(f"finding 10: {len(accepted)} of {len(forms)} IPv6 forms embedding loopback or reserved accepted: {accepted}")
        hid = c.post(s.url + "/v1/webhooks", json={"url": "http://localhost:9/h"}).json()["id"]
        for w in c.get(s.url + "/v1/webhooks").json()["results"]:
            if w["id"] != hid:
                c.delete(f"{s.url}/v1/webhooks/{w['id']}")
        sid = vector_space(c, s.url)
        r = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}})
        wait_job(c, s.url, r.json()["id"])
        time.sleep(1.5)
        d = c.get(f"{s.url}/v1/webhooks/{hid}/deliveries").json()["results"][0]
        print(f"finding 11: a delivery to a name on loopback: {d['status']}, last_error {d['last_error']!r}")
        weak = []
        for secret in ["whsec_", "whsec_AA==", "whsec_" + base64.b64encode(bytes(32)).decode()]:
            r = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]},
                       "webhook": {"url": "http://localhost:9/h", "secret": secret}})
            weak.append(r.status_code)
        body = {"object": {"values": [0.1, 0.2, 0.3, 0.4]}, "webhook": {"url": "http://localhost:9/h"}}
        first = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json=body, headers={"Idempotency-Key": "once"}).json()
        again = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json=body, headers={"Idempotency-Key": "once"}).json()
        print(f"finding 13: weak secrets answered {weak}; the replay shows the secret: "
              f"{'secret' in again.get('webhook', {})}")
    finally:
        s.stop()
    s = Service(binary, flags=["--workers", "1", "--webhook-allow-private"])
    try:
        c = httpx.Client(timeout=30)
        rx = Receiver(0.0, redirects=True)
        c.post(s.url + "/v1/webhooks", json={"url": rx.url + "/r/3"})
        sid = vector_space(c, s.url)
        r = c.post(f"{s.url}/v1/spaces/{sid}/analyses", json={"object": {"values": [0.1, 0.2, 0.3, 0.4]}})
        wait_job(c, s.url, r.json()["id"])
        time.sleep(1.5)
        print(f"finding 15: a chain of 3 redirects reached its end: {len(rx.arrived) > 0}")
    finally:
        s.stop()


def finding_12(binary):
    name, db = fresh_pg()
    s = Service(binary, database=db)
    try:
        c = httpx.Client(timeout=30)
        codes = [c.get(s.url + p).status_code for p in
                 ["/v1/spaces/%00", "/v1/jobs/%00", "/v1/webhooks/%00", "/v1/jobs?space_id=%00"]]
        r = c.post(s.url + "/v1/spaces", json={"kind": "vector", "name": "a\u0000b",
                                               "bases": [{"values": [0, 1]}, {"values": [1, 0]}]})
        print(f"finding 12 (PostgreSQL): NUL in path ids and a query answered {codes}, in a name {r.status_code}")
    finally:
        s.stop()


def finding_14(binary):
    s = Service(binary, flags=["--api-keys", "right"])
    try:
        counts = {}
        for a in range(50):
            cl = httpx.Client(transport=httpx.HTTPTransport(local_address=f"127.0.1.{a + 1}"), timeout=10)
            for k in range(20):
                code = cl.get(s.url + "/v1/spaces", headers={"Authorization": f"Bearer g{a}-{k}"}).status_code
                counts[code] = counts.get(code, 0) + 1
        print(f"finding 14: 1000 wrong keys from 50 addresses answered {counts}")
    finally:
        s.stop()


FINDINGS = {"1": finding_1, "2": finding_2, "3": finding_3, "5": finding_5, "6": finding_6, "7": finding_7,
            "9": finding_9, "10": finding_10_11_13_15, "12": finding_12, "14": finding_14}

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--only", default=",".join(FINDINGS))
    args = ap.parse_args()
    for f in args.only.split(","):
        try:
            FINDINGS[f](args.binary)
        except Exception as e:  # one attack's failure must not hide the others' figures
            print(f"finding {f}: the attack failed: {e!r}")
