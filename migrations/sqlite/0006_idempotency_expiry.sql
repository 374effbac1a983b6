-- Idempotency keys expire (issue 11): a key `in_progress` longer than a
-- request can run belongs to a request that was cut off and is taken over;
-- every key is forgotten after the retention period. Seconds since the Unix
-- epoch, so that both are one comparison.
ALTER TABLE idempotency ADD COLUMN created_unix REAL NOT NULL DEFAULT 0;
CREATE INDEX idempotency_created ON idempotency (created_unix);
