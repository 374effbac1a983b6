-- Signed webhooks (Standard Webhooks) through a transactional outbox.
-- `webhooks` are a tenant's endpoints. `deliveries` is the outbox: a
-- trigger writes one row per subscribed endpoint (and one for a job's
-- one-off `webhook`) in the same transaction as the update that ends the
-- job, whichever statement that is (a result, a failure, a cancel, a
-- deleted space), so an event is never lost between a job's end and its
-- delivery, and survives restarts. The row's id is the `webhook-id`,
-- the same for every attempt; its payload is fixed when it is written.
CREATE TABLE webhooks (
    seq          INTEGER PRIMARY KEY AUTOINCREMENT,
    id           TEXT NOT NULL UNIQUE,
    tenant       TEXT NOT NULL,
    url          TEXT NOT NULL,
    events       TEXT NOT NULL,
    secret       TEXT NOT NULL,
    failures     INTEGER NOT NULL DEFAULT 0,
    disabled_at  TEXT,
    disabled_reason TEXT,
    created_at   TEXT NOT NULL
);
CREATE INDEX webhooks_tenant ON webhooks (tenant, seq);

CREATE TABLE deliveries (
    seq           INTEGER PRIMARY KEY AUTOINCREMENT,
    id            TEXT NOT NULL UNIQUE,
    webhook_id    TEXT REFERENCES webhooks(id) ON DELETE CASCADE,
    tenant        TEXT NOT NULL,
    url           TEXT NOT NULL,
    secret        TEXT NOT NULL,
    event         TEXT NOT NULL,
    job_id        TEXT NOT NULL,
    payload       TEXT NOT NULL,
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
CREATE INDEX deliveries_due ON deliveries (next_at) WHERE status = 'pending';
CREATE INDEX deliveries_webhook ON deliveries (webhook_id, seq);

-- A job's one-off endpoint: {"url": ..., "secret": ...}.
ALTER TABLE jobs ADD COLUMN webhook TEXT;

CREATE TRIGGER jobs_outbox AFTER UPDATE OF status ON jobs
WHEN NEW.status IN ('succeeded', 'failed', 'canceled') AND OLD.status IN ('enqueued', 'processing')
BEGIN
    INSERT INTO deliveries (id, webhook_id, tenant, url, secret, event, job_id, payload, status, next_at, created_unix, created_at)
    SELECT 'msg_' || lower(hex(randomblob(16))), w.id, NEW.tenant, w.url, w.secret, 'job.' || NEW.status, NEW.id,
           json_object('type', 'job.' || NEW.status, 'timestamp', NEW.finished_at,
               'data', json_object('id', NEW.id, 'space_id', NEW.space_id, 'status', NEW.status,
                                   'method', NEW.method, 'finished_at', NEW.finished_at)),
           'pending', (julianday('now') - 2440587.5) * 86400.0, (julianday('now') - 2440587.5) * 86400.0,
           NEW.finished_at
    FROM webhooks w
    WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL
      AND EXISTS (SELECT 1 FROM json_each(w.events) e WHERE e.value = 'job.' || NEW.status);
    INSERT INTO deliveries (id, webhook_id, tenant, url, secret, event, job_id, payload, status, next_at, created_unix, created_at)
    SELECT 'msg_' || lower(hex(randomblob(16))), NULL, NEW.tenant, json_extract(NEW.webhook, '$.url'),
           json_extract(NEW.webhook, '$.secret'), 'job.' || NEW.status, NEW.id,
           json_object('type', 'job.' || NEW.status, 'timestamp', NEW.finished_at,
               'data', json_object('id', NEW.id, 'space_id', NEW.space_id, 'status', NEW.status,
                                   'method', NEW.method, 'finished_at', NEW.finished_at)),
           'pending', (julianday('now') - 2440587.5) * 86400.0, (julianday('now') - 2440587.5) * 86400.0,
           NEW.finished_at
    WHERE NEW.webhook IS NOT NULL;
END;
