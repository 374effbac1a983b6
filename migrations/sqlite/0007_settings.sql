-- Per-database secrets (issue 11). `cursor_key` keys the permutation that
-- turns a row's global sequence number into an opaque list cursor, so that
-- cursors neither reveal how many rows other tenants wrote nor change when
-- the service restarts.
CREATE TABLE settings (
    name  TEXT PRIMARY KEY,
    value BLOB NOT NULL
);
INSERT INTO settings (name, value) VALUES ('cursor_key', randomblob(32));
