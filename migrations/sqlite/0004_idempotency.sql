-- Idempotency-Key (IETF httpapi draft): the first response to a key is kept
-- and replayed to retries; `fingerprint` (method, path and body) tells a
-- retry from a different request reusing the key.
CREATE TABLE idempotency (
    key          TEXT PRIMARY KEY,
    fingerprint  TEXT NOT NULL,
    state        TEXT NOT NULL CHECK (state IN ('in_progress', 'done')),
    status       INTEGER,
    location     TEXT,
    content_type TEXT,
    body         BLOB,
    created_at   TEXT NOT NULL
);
