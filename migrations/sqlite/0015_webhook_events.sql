-- An event is stored once, however many endpoints it goes to: a job's end
-- wrote its payload, and the endpoint's URL and secret, into every
-- delivery row (100 endpoints with 2 KB URLs made 787 KB a job). Now
-- `webhook_events` holds the payload once (and a one-off endpoint's URL
-- and secret, which live nowhere else once the job is gone); a delivery
-- row names its event and its endpoint, whose URL and secret are read at
-- delivery. The event's id is the job's, as a job ends once.
CREATE TABLE webhook_events (
    id           TEXT PRIMARY KEY,
    tenant       TEXT NOT NULL,
    job_id       TEXT NOT NULL,
    event        TEXT NOT NULL,
    payload      TEXT NOT NULL,
    url          TEXT,
    secret       TEXT,
    created_unix REAL NOT NULL
);
CREATE INDEX webhook_events_created ON webhook_events (created_unix);

-- The rows written before: an event each, as each held its own copy.
INSERT INTO webhook_events (id, tenant, job_id, event, payload, url, secret, created_unix)
SELECT 'evt_' || id, tenant, job_id, event, payload, url, secret, created_unix FROM deliveries;

DROP TRIGGER jobs_outbox;
CREATE TABLE deliveries_new (
    seq           INTEGER PRIMARY KEY AUTOINCREMENT,
    id            TEXT NOT NULL UNIQUE,
    webhook_id    TEXT REFERENCES webhooks(id) ON DELETE CASCADE,
    tenant        TEXT NOT NULL,
    event_id      TEXT NOT NULL,
    event         TEXT NOT NULL,
    job_id        TEXT NOT NULL,
    status        TEXT NOT NULL CHECK (status IN ('pending', 'delivered', 'failed')),
    attempts      INTEGER NOT NULL DEFAULT 0,
    next_at       REAL NOT NULL,
    lease_expires REAL,
    last_code     INTEGER,
    last_error    TEXT,
    created_unix  REAL NOT NULL,
    created_at    TEXT NOT NULL,
    delivered_at  TEXT
);
INSERT INTO deliveries_new (seq, id, webhook_id, tenant, event_id, event, job_id, status, attempts, next_at,
                            lease_expires, last_code, last_error, created_unix, created_at, delivered_at)
SELECT seq, id, webhook_id, tenant, 'evt_' || id, event, job_id, status, attempts, next_at,
       lease_expires, last_code, last_error, created_unix, created_at, delivered_at FROM deliveries;
DROP TABLE deliveries;
ALTER TABLE deliveries_new RENAME TO deliveries;
CREATE INDEX deliveries_due ON deliveries (next_at) WHERE status = 'pending';
CREATE INDEX deliveries_webhook ON deliveries (webhook_id, seq);
CREATE INDEX deliveries_event ON deliveries (event_id);
CREATE INDEX deliveries_settled ON deliveries (created_unix) WHERE status <> 'pending';

CREATE TRIGGER jobs_outbox AFTER UPDATE OF status ON jobs
WHEN NEW.status IN ('succeeded', 'failed', 'canceled') AND OLD.status IN ('enqueued', 'processing')
  AND (NEW.webhook IS NOT NULL OR EXISTS (
      SELECT 1 FROM webhooks w WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL
        AND EXISTS (SELECT 1 FROM json_each(w.events) e WHERE e.value = 'job.' || NEW.status)))
BEGIN
    INSERT INTO webhook_events (id, tenant, job_id, event, payload, url, secret, created_unix)
    VALUES ('evt_' || NEW.id, NEW.tenant, NEW.id, 'job.' || NEW.status,
            json_object('type', 'job.' || NEW.status, 'timestamp', NEW.finished_at,
                'data', json_object('id', NEW.id, 'space_id', NEW.space_id, 'status', NEW.status,
                                    'method', NEW.method, 'finished_at', NEW.finished_at)),
            json_extract(NEW.webhook, '$.url'), json_extract(NEW.webhook, '$.secret'),
            (julianday('now') - 2440587.5) * 86400.0);
    INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at)
    SELECT 'msg_' || lower(hex(randomblob(16))), w.id, NEW.tenant, 'evt_' || NEW.id, 'job.' || NEW.status, NEW.id,
           'pending', (julianday('now') - 2440587.5) * 86400.0, (julianday('now') - 2440587.5) * 86400.0,
           NEW.finished_at
    FROM webhooks w
    WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL
      AND EXISTS (SELECT 1 FROM json_each(w.events) e WHERE e.value = 'job.' || NEW.status);
    INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at)
    SELECT 'msg_' || lower(hex(randomblob(16))), NULL, NEW.tenant, 'evt_' || NEW.id, 'job.' || NEW.status, NEW.id,
           'pending', (julianday('now') - 2440587.5) * 86400.0, (julianday('now') - 2440587.5) * 86400.0,
           NEW.finished_at
    WHERE NEW.webhook IS NOT NULL;
END;
