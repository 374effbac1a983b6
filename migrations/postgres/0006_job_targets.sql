-- Big targets apart from their job rows, as migrations/sqlite/0011 (see
-- there). PostgreSQL keeps big values in TOAST, which an update of other
-- columns does not copy, so this matters less here; the tables stay the
-- same on both backends.
CREATE TABLE job_targets (
    job_id TEXT PRIMARY KEY REFERENCES jobs(id) ON DELETE CASCADE,
    data   BYTEA NOT NULL
);
CREATE FUNCTION jobs_drop_target() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    DELETE FROM job_targets WHERE job_id = NEW.id;
    RETURN NULL;
END $$;
CREATE TRIGGER jobs_drop_target AFTER UPDATE OF status ON jobs FOR EACH ROW
WHEN (NEW.status IN ('succeeded', 'failed', 'canceled') AND OLD.status IN ('enqueued', 'processing'))
EXECUTE FUNCTION jobs_drop_target();
