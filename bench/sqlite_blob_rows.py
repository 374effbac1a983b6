"""Why a job over a big target is slow on SQLite (issue 14, part 1).

SQLite rewrites a row's whole record, overflow pages included, when any of
its columns changes. A job row that holds an 8 MB target is updated by the
claim, heartbeats, progress and the end: each such update copies the 8 MB.
This measures it beside the same updates with the blob in a table of its
own, in WAL mode with synchronous = FULL as the service runs.

    python3 bench/sqlite_blob_rows.py
"""

import os
import sqlite3
import tempfile
import time


def main():
    path = os.path.join(tempfile.mkdtemp(), "blob.db")
    db = sqlite3.connect(path, isolation_level=None)
    db.execute("PRAGMA journal_mode=WAL")
    db.execute("PRAGMA synchronous=FULL")
    db.execute("CREATE TABLE inline (id INTEGER PRIMARY KEY, status TEXT, b BLOB)")
    db.execute("CREATE TABLE jobs (id INTEGER PRIMARY KEY, status TEXT)")
    db.execute("CREATE TABLE targets (id INTEGER PRIMARY KEY, b BLOB)")
    blob = os.urandom(8 << 20)
    ms = lambda t: (time.perf_counter() - t) * 1e3
    print("8 MB target; ms per statement")
    print(f"{'':10} {'insert':>8} {'update status':>14} {'read':>8} {'drop target':>12}")
    for trial in range(3):
        t = time.perf_counter(); db.execute("INSERT INTO inline VALUES (?, 'enqueued', ?)", (trial, blob)); ins = ms(t)
        t = time.perf_counter(); db.execute("UPDATE inline SET status = 'processing' WHERE id = ?", (trial,)); upd = ms(t)
        t = time.perf_counter(); db.execute("SELECT b FROM inline WHERE id = ?", (trial,)).fetchone(); rd = ms(t)
        t = time.perf_counter(); db.execute("UPDATE inline SET b = x'' WHERE id = ?", (trial,)); drop = ms(t)
        print(f"{'same row':10} {ins:8.1f} {upd:14.1f} {rd:8.1f} {drop:12.1f}")
        t = time.perf_counter()
        db.execute("BEGIN")
        db.execute("INSERT INTO jobs VALUES (?, 'enqueued')", (trial,))
        db.execute("INSERT INTO targets VALUES (?, ?)", (trial, blob))
        db.execute("COMMIT")
        ins = ms(t)
        t = time.perf_counter(); db.execute("UPDATE jobs SET status = 'processing' WHERE id = ?", (trial,)); upd = ms(t)
        t = time.perf_counter(); db.execute("SELECT b FROM targets WHERE id = ?", (trial,)).fetchone(); rd = ms(t)
        t = time.perf_counter(); db.execute("DELETE FROM targets WHERE id = ?", (trial,)); drop = ms(t)
        print(f"{'apart':10} {ins:8.1f} {upd:14.1f} {rd:8.1f} {drop:12.1f}")
    print("sqlite", sqlite3.sqlite_version)


if __name__ == "__main__":
    main()
