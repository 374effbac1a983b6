-- Each tenant's unfinished jobs (enqueued or processing), kept by triggers
-- on every change of a job's status or tenant, so that a submission reads
-- its tenant's count instead of counting it. Counting grew with the
-- backlog: 1.5 ms a submission at 20000 jobs waiting, and a group of 16
-- counted 16 times, with the one writer's lock held, so that a long burst
-- fell behind (queue benchmark). `shard` is always 0 here (one writer);
-- it keeps the table the same as PostgreSQL's.
CREATE TABLE tenant_queue (
    tenant     TEXT NOT NULL,
    shard      INTEGER NOT NULL,
    unfinished INTEGER NOT NULL,
    PRIMARY KEY (tenant, shard)
) WITHOUT ROWID;
INSERT INTO tenant_queue (tenant, shard, unfinished)
    SELECT tenant, 0, COUNT(*) FROM jobs WHERE status IN ('enqueued', 'processing') GROUP BY tenant;
CREATE TRIGGER jobs_queue_insert AFTER INSERT ON jobs
WHEN NEW.status IN ('enqueued', 'processing')
BEGIN
    INSERT INTO tenant_queue (tenant, shard, unfinished) VALUES (NEW.tenant, 0, 1)
    ON CONFLICT (tenant, shard) DO UPDATE SET unfinished = unfinished + 1;
END;
CREATE TRIGGER jobs_queue_update AFTER UPDATE OF status, tenant ON jobs
WHEN (OLD.status IN ('enqueued', 'processing')) <> (NEW.status IN ('enqueued', 'processing'))
  OR OLD.tenant <> NEW.tenant
BEGIN
    UPDATE tenant_queue SET unfinished = unfinished - 1
    WHERE tenant = OLD.tenant AND shard = 0 AND OLD.status IN ('enqueued', 'processing');
    INSERT INTO tenant_queue (tenant, shard, unfinished)
    SELECT NEW.tenant, 0, 1 WHERE NEW.status IN ('enqueued', 'processing')
    ON CONFLICT (tenant, shard) DO UPDATE SET unfinished = unfinished + 1;
END;
CREATE TRIGGER jobs_queue_delete AFTER DELETE ON jobs
WHEN OLD.status IN ('enqueued', 'processing')
BEGIN
    UPDATE tenant_queue SET unfinished = unfinished - 1 WHERE tenant = OLD.tenant AND shard = 0;
END;
