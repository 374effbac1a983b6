-- Each tenant's unfinished jobs (enqueued or processing), kept by triggers,
-- so that a submission reads its tenant's count instead of counting it.
-- Counting grew with the backlog: 2.3-2.6 ms at 10000 jobs waiting (an
-- index-only scan that still fetches every fresh row from the heap to see
-- it), per row of a group insert.
--
-- One row per tenant and writing backend (`shard` = `pg_backend_pid()`):
-- no two transactions in flight ever update one row, so the counter adds
-- no lock waits between replicas or connections; a tenant's count is the
-- sum of its rows, one per connection that wrote for it. `fold_counts`
-- (store/postgres) folds the rows of backends that are gone into shard 0.
CREATE TABLE tenant_queue (
    tenant     TEXT NOT NULL,
    shard      INTEGER NOT NULL,
    unfinished BIGINT NOT NULL,
    PRIMARY KEY (tenant, shard)
);

-- Statement-level triggers over the statement's rows (transition tables):
-- one upsert per tenant per statement, so a group of 256 ends writes its
-- tenant's row once, where a per-row trigger on the ends would upsert it
-- 256 times (tried first: it measured a fifth slower in one pair of queue
-- benchmark runs, within noise in the next). A statement whose rows stay unfinished
-- (a claim, a heartbeat, progress) nets zero and writes nothing.
-- PostgreSQL takes no transition tables on a trigger for several events or
-- limited to some columns, so there is one per event, each over all rows.
CREATE FUNCTION jobs_queue_add(tenants TEXT[], deltas BIGINT[]) RETURNS void LANGUAGE sql AS $$
    INSERT INTO tenant_queue (tenant, shard, unfinished)
    SELECT t, pg_backend_pid(), SUM(d) FROM unnest(tenants, deltas) AS u(t, d)
    GROUP BY t HAVING SUM(d) <> 0
    ON CONFLICT (tenant, shard) DO UPDATE SET unfinished = tenant_queue.unfinished + EXCLUDED.unfinished
$$;

CREATE FUNCTION jobs_queue_added() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    PERFORM jobs_queue_add(array_agg(tenant), array_agg(1::bigint))
    FROM added WHERE status IN ('enqueued', 'processing');
    RETURN NULL;
END $$;

CREATE FUNCTION jobs_queue_changed() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    PERFORM jobs_queue_add(array_agg(tenant), array_agg(d)) FROM (
        SELECT tenant, -1::bigint AS d FROM old_rows WHERE status IN ('enqueued', 'processing')
        UNION ALL
        SELECT tenant, 1::bigint FROM new_rows WHERE status IN ('enqueued', 'processing')) c;
    RETURN NULL;
END $$;

CREATE FUNCTION jobs_queue_removed() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
    PERFORM jobs_queue_add(array_agg(tenant), array_agg(-1::bigint))
    FROM removed WHERE status IN ('enqueued', 'processing');
    RETURN NULL;
END $$;

-- The triggers first: CREATE TRIGGER locks out every writer of jobs until
-- this migration commits, so the count below misses no job in flight.
CREATE TRIGGER jobs_queue_insert AFTER INSERT ON jobs
REFERENCING NEW TABLE AS added FOR EACH STATEMENT
EXECUTE FUNCTION jobs_queue_added();
CREATE TRIGGER jobs_queue_update AFTER UPDATE ON jobs
REFERENCING OLD TABLE AS old_rows NEW TABLE AS new_rows FOR EACH STATEMENT
EXECUTE FUNCTION jobs_queue_changed();
CREATE TRIGGER jobs_queue_delete AFTER DELETE ON jobs
REFERENCING OLD TABLE AS removed FOR EACH STATEMENT
EXECUTE FUNCTION jobs_queue_removed();

INSERT INTO tenant_queue (tenant, shard, unfinished)
SELECT tenant, 0, COUNT(*) FROM jobs WHERE status IN ('enqueued', 'processing') GROUP BY tenant;
