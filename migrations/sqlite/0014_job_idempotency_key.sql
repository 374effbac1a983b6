-- A job carries the Idempotency-Key it was submitted with (scoped by
-- tenant), written in the job's own insert: the key and the job commit
-- together, so a retry after an unknown outcome finds the job, and no key
-- can make a second one.
ALTER TABLE jobs ADD COLUMN idempotency_key TEXT;
CREATE UNIQUE INDEX jobs_idempotency_key ON jobs (idempotency_key) WHERE idempotency_key IS NOT NULL;
