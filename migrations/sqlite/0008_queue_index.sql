-- Unfinished jobs by tenant (see migrations/postgres/0003): an insert
-- counts its tenant's unfinished jobs for the queue limit from this index
-- alone, not from every job the tenant ever ran.
CREATE INDEX jobs_unfinished ON jobs (tenant, seq) WHERE status IN ('enqueued', 'processing');
