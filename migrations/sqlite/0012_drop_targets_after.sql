-- A big target is no longer dropped by the update that ends its job:
-- freeing 8 MB of overflow pages held that commit, and so the job's end as
-- its client sees it, for tens of milliseconds. The worker drops it right
-- after the end is committed, and every start sweeps what a crash left
-- (`drop_targets`). A job canceled before it ran has no worker, so its
-- cancel still drops the target here.
DROP TRIGGER jobs_drop_target;
CREATE TRIGGER jobs_drop_target AFTER UPDATE OF status ON jobs
WHEN NEW.status = 'canceled' AND OLD.status = 'enqueued'
BEGIN
    DELETE FROM job_targets WHERE job_id = NEW.id;
END;
-- How `data` holds the values: 'f64' (8 bytes each) or 'u16/65535' (the
-- 16-bit levels k of values k / 65535, what every PNG decodes to: a
-- quarter of the bytes to write and flush at the submission's commit).
ALTER TABLE job_targets ADD COLUMN encoding TEXT NOT NULL DEFAULT 'f64';
