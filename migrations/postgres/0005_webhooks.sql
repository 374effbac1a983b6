-- Signed webhooks through a transactional outbox: the same tables and
-- trigger as migrations/sqlite/0010 (see there).
CREATE TABLE webhooks (
    seq          BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
    id           TEXT NOT NULL UNIQUE,
    tenant       TEXT NOT NULL,
    url          TEXT NOT NULL,
    events       TEXT NOT NULL,
    secret       TEXT NOT NULL,
    failures     BIGINT NOT NULL DEFAULT 0,
    disabled_at  TEXT,
    disabled_reason TEXT,
    created_at   TEXT NOT NULL
);
CREATE INDEX webhooks_tenant ON webhooks (tenant, seq);

CREATE TABLE deliveries (
    seq           BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
    id            TEXT NOT NULL UNIQUE,
    webhook_id    TEXT REFERENCES webhooks(id) ON DELETE CASCADE,
    tenant        TEXT NOT NULL,
    url           TEXT NOT NULL,
    secret        TEXT NOT NULL,
    event         TEXT NOT NULL,
    job_id        TEXT NOT NULL,
    payload       TEXT NOT NULL,
    status        TEXT NOT NULL CHECK (status IN ('pending', 'delivered', 'failed')),
    attempts      BIGINT NOT NULL DEFAULT 0,
    next_at       DOUBLE PRECISION NOT NULL,
    lease_expires DOUBLE PRECISION,
    last_code     BIGINT,
    last_error    TEXT,
    created_unix  DOUBLE PRECISION NOT NULL,
    created_at    TEXT NOT NULL,
    delivered_at  TEXT
);
CREATE INDEX deliveries_due ON deliveries (next_at) WHERE status = 'pending';
CREATE INDEX deliveries_webhook ON deliveries (webhook_id, seq);

ALTER TABLE jobs ADD COLUMN webhook TEXT;

CREATE FUNCTION jobs_outbox() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE
    event   TEXT := 'job.' || NEW.status;
    payload TEXT := json_build_object('type', 'job.' || NEW.status, 'timestamp', NEW.finished_at,
        'data', json_build_object('id', NEW.id, 'space_id', NEW.space_id, 'status', NEW.status,
                                  'method', NEW.method, 'finished_at', NEW.finished_at))::text;
    t       DOUBLE PRECISION := extract(epoch FROM clock_timestamp());
BEGIN
    INSERT INTO deliveries (id, webhook_id, tenant, url, secret, event, job_id, payload, status, next_at, created_unix, created_at)
    SELECT 'msg_' || replace(gen_random_uuid()::text, '-', ''), w.id, NEW.tenant, w.url, w.secret, event, NEW.id,
           payload, 'pending', t, t, NEW.finished_at
    FROM webhooks w
    WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL AND w.events::jsonb ? event;
    IF NEW.webhook IS NOT NULL THEN
        INSERT INTO deliveries (id, webhook_id, tenant, url, secret, event, job_id, payload, status, next_at, created_unix, created_at)
        VALUES ('msg_' || replace(gen_random_uuid()::text, '-', ''), NULL, NEW.tenant, NEW.webhook::jsonb ->> 'url',
                NEW.webhook::jsonb ->> 'secret', event, NEW.id, payload, 'pending', t, t, NEW.finished_at);
    END IF;
    RETURN NULL;
END $$;

CREATE TRIGGER jobs_outbox AFTER UPDATE OF status ON jobs FOR EACH ROW
WHEN (NEW.status IN ('succeeded', 'failed', 'canceled') AND OLD.status IN ('enqueued', 'processing'))
EXECUTE FUNCTION jobs_outbox();
