-- The PostgreSQL schema: the same tables as the SQLite migrations leave
-- (migrations/sqlite/0001 to 0007), in one step. Floats are blobs (bytea)
-- of little-endian f64 so that they round-trip bit for bit; times of leases
-- and keys are seconds since the Unix epoch.
CREATE TABLE spaces (
    seq          BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
    id           TEXT NOT NULL UNIQUE,
    name         TEXT,
    kind         TEXT NOT NULL,
    morph        TEXT NOT NULL,
    distance     TEXT NOT NULL,
    base_count   BIGINT NOT NULL,
    object_size  BIGINT NOT NULL,
    shape        TEXT NOT NULL,
    quality      TEXT NOT NULL,
    gram         BYTEA,
    projection   BYTEA,
    projection_evaluations BIGINT,
    align        TEXT NOT NULL DEFAULT 'none',
    alignment    TEXT,
    tenant       TEXT NOT NULL DEFAULT '',
    created_at   TEXT NOT NULL
);
CREATE INDEX spaces_tenant ON spaces (tenant, seq);

CREATE TABLE bases (
    space_id TEXT NOT NULL REFERENCES spaces(id) ON DELETE CASCADE,
    idx      BIGINT NOT NULL,
    data     BYTEA NOT NULL,
    PRIMARY KEY (space_id, idx)
);

CREATE TABLE jobs (
    seq           BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
    id            TEXT NOT NULL UNIQUE,
    space_id      TEXT NOT NULL,
    status        TEXT NOT NULL CHECK (status IN ('enqueued', 'processing', 'succeeded', 'failed', 'canceled')),
    method        TEXT NOT NULL,
    options       TEXT NOT NULL,
    target        BYTEA NOT NULL,
    progress      TEXT,
    result        TEXT,
    error         TEXT,
    attempts      BIGINT NOT NULL DEFAULT 0,
    enqueued_at   TEXT NOT NULL,
    started_at    TEXT,
    finished_at   TEXT,
    lease_owner   TEXT,
    lease_expires DOUBLE PRECISION,
    not_before    DOUBLE PRECISION,
    tenant        TEXT NOT NULL DEFAULT ''
);
CREATE INDEX jobs_status ON jobs (status, seq);
CREATE INDEX jobs_space ON jobs (space_id, seq);
CREATE INDEX jobs_lease ON jobs (status, lease_expires);
CREATE INDEX jobs_tenant ON jobs (tenant, seq);

CREATE TABLE idempotency (
    key          TEXT PRIMARY KEY,
    fingerprint  TEXT NOT NULL,
    state        TEXT NOT NULL CHECK (state IN ('in_progress', 'done')),
    status       BIGINT,
    location     TEXT,
    content_type TEXT,
    body         BYTEA,
    created_at   TEXT NOT NULL,
    created_unix DOUBLE PRECISION NOT NULL DEFAULT 0
);
CREATE INDEX idempotency_created ON idempotency (created_unix);

CREATE TABLE settings (
    name  TEXT PRIMARY KEY,
    value BYTEA NOT NULL
);
-- 32 bytes from two version-4 UUIDs (gen_random_uuid draws from the
-- server's strong random source; 244 random bits).
INSERT INTO settings (name, value) VALUES ('cursor_key',
    decode(replace(gen_random_uuid()::text, '-', '') || replace(gen_random_uuid()::text, '-', ''), 'hex'));
