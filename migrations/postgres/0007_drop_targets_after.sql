-- As migrations/sqlite/0012: a big target is dropped by the worker after
-- its job's end is committed, not by that update; a job canceled before it
-- ran still drops its target here.
DROP TRIGGER jobs_drop_target ON jobs;
CREATE TRIGGER jobs_drop_target AFTER UPDATE OF status ON jobs FOR EACH ROW
WHEN (NEW.status = 'canceled' AND OLD.status = 'enqueued')
EXECUTE FUNCTION jobs_drop_target();
-- How `data` holds the values: 'f64' (8 bytes each) or 'u16/65535' (the
-- 16-bit levels k of values k / 65535, what every PNG decodes to: a
-- quarter of the bytes to write and flush at the submission's commit).
ALTER TABLE job_targets ADD COLUMN encoding TEXT NOT NULL DEFAULT 'f64';
