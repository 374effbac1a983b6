-- Batch analysis jobs: one job over many objects. `batch_total` is the
-- number of objects (NULL for a job over one object); `batch_invalid`
-- lists the objects refused at submission, each with its problem, as a
-- JSON array of [index, problem] (their values in `target` are zeros).
-- The results are written in chunks, each a run of consecutive entries
-- in input order, so a crash loses at most the chunk in flight and a
-- resumed attempt continues after the chunks written.
ALTER TABLE jobs ADD COLUMN batch_total BIGINT;
ALTER TABLE jobs ADD COLUMN batch_invalid TEXT;
CREATE TABLE job_chunks (
    job_id  TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
    start   BIGINT NOT NULL,
    count   BIGINT NOT NULL,
    entries TEXT NOT NULL,
    PRIMARY KEY (job_id, start)
);
