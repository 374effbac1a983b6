-- Big targets live apart from their job rows. SQLite rewrites a row's
-- whole record, overflow pages included, when any column changes, so a
-- job row holding an 8 MB target paid 110-135 ms at its claim, at every
-- heartbeat and progress write, and at its end (bench/sqlite_blob_rows.py);
-- a row without it pays 0.4 ms. Targets of more than 4096 values are kept
-- here, the job row's `target` left empty; small ones stay inline, where
-- they cost nothing and the claim reads them in the same statement. A
-- target goes with the update that ends its job.
CREATE TABLE job_targets (
    job_id TEXT PRIMARY KEY REFERENCES jobs(id) ON DELETE CASCADE,
    data   BLOB NOT NULL
);
CREATE TRIGGER jobs_drop_target AFTER UPDATE OF status ON jobs
WHEN NEW.status IN ('succeeded', 'failed', 'canceled') AND OLD.status IN ('enqueued', 'processing')
BEGIN
    DELETE FROM job_targets WHERE job_id = NEW.id;
END;
