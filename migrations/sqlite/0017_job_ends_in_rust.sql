-- A job's end, and each insert, write the tenant's count of unfinished
-- jobs and the webhook outbox themselves, in the command that ends or
-- inserts the job (crates/server/src/store/sql/ended.rs): no trigger
-- writes an event or a counter.
DROP TRIGGER jobs_outbox;
DROP TRIGGER jobs_queue_insert;
DROP TRIGGER jobs_queue_update;
DROP TRIGGER jobs_queue_delete;
