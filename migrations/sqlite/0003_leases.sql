-- Leases (issue 6): a processing job belongs to one worker until its lease
-- expires; `attempts` fences every write of an attempt, so a stale worker can
-- never overwrite a newer one. `not_before` delays a retry (backoff).
ALTER TABLE jobs ADD COLUMN lease_owner TEXT;
ALTER TABLE jobs ADD COLUMN lease_expires REAL;
ALTER TABLE jobs ADD COLUMN not_before REAL;
CREATE INDEX jobs_lease ON jobs (status, lease_expires);
