-- Spaces, their bases and the analysis jobs. Floats are stored as blobs of
-- little-endian f64 so that they round-trip bit for bit.
CREATE TABLE spaces (
    seq          INTEGER PRIMARY KEY AUTOINCREMENT,
    id           TEXT NOT NULL UNIQUE,
    name         TEXT,
    kind         TEXT NOT NULL,
    morph        TEXT NOT NULL,
    distance     TEXT NOT NULL,
    base_count   INTEGER NOT NULL,
    object_size  INTEGER NOT NULL,
    -- JSON: {"width","height","channels"} / {"dim","faces"} / {} by kind
    shape        TEXT NOT NULL,
    -- JSON: the Quality object served with the space
    quality      TEXT NOT NULL,
    -- Per-space precomputation, kept so that a restart does not redo it
    gram         BLOB,
    projection   BLOB,
    projection_evaluations INTEGER,
    created_at   TEXT NOT NULL
);

CREATE TABLE bases (
    space_id TEXT NOT NULL REFERENCES spaces(id) ON DELETE CASCADE,
    idx      INTEGER NOT NULL,
    data     BLOB NOT NULL,
    PRIMARY KEY (space_id, idx)
);

CREATE TABLE jobs (
    seq          INTEGER PRIMARY KEY AUTOINCREMENT,
    id           TEXT NOT NULL UNIQUE,
    space_id     TEXT NOT NULL,
    status       TEXT NOT NULL CHECK (status IN ('enqueued', 'processing', 'succeeded', 'failed', 'canceled')),
    method       TEXT NOT NULL,
    options      TEXT NOT NULL,
    target       BLOB NOT NULL,
    progress     TEXT,
    result       TEXT,
    error        TEXT,
    attempts     INTEGER NOT NULL DEFAULT 0,
    enqueued_at  TEXT NOT NULL,
    started_at   TEXT,
    finished_at  TEXT
);

CREATE INDEX jobs_status ON jobs (status, seq);
CREATE INDEX jobs_space ON jobs (space_id, seq);
