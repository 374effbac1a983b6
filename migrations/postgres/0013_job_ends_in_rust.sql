-- As migrations/sqlite/0017: a job's end, and each insert, write the
-- tenant's count of unfinished jobs and the webhook outbox themselves
-- (crates/server/src/store/sql/ended.rs): no trigger writes an event or a
-- counter.
DROP TRIGGER jobs_outbox ON jobs;
DROP TRIGGER jobs_queue_insert ON jobs;
DROP TRIGGER jobs_queue_update ON jobs;
DROP TRIGGER jobs_queue_delete ON jobs;
DROP FUNCTION jobs_outbox();
DROP FUNCTION jobs_queue_added();
DROP FUNCTION jobs_queue_changed();
DROP FUNCTION jobs_queue_removed();
DROP FUNCTION jobs_queue_add(TEXT[], BIGINT[]);
