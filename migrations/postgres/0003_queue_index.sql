-- The queue's index: unfinished jobs by tenant, in queue order. Only
-- enqueued and processing rows are in it, so it stays as small as the
-- queue however many finished jobs the table keeps. The claim finds the
-- tenants with waiting jobs by a skip scan of it and each tenant's next
-- jobs in order; an insert counts its tenant's unfinished jobs (the queue
-- limit) from it alone.
CREATE INDEX jobs_unfinished ON jobs (tenant, seq) WHERE status IN ('enqueued', 'processing');
