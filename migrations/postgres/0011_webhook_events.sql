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
    created_unix DOUBLE PRECISION NOT NULL
);
CREATE INDEX webhook_events_created ON webhook_events (created_unix);

-- The rows written before: an event each, as each held its own copy.
INSERT INTO webhook_events (id, tenant, job_id, event, payload, url, secret, created_unix)
SELECT 'evt_' || id, tenant, job_id, event, payload, url, secret, created_unix FROM deliveries;
ALTER TABLE deliveries ADD COLUMN event_id TEXT;
UPDATE deliveries SET event_id = 'evt_' || id;
ALTER TABLE deliveries ALTER COLUMN event_id SET NOT NULL;
ALTER TABLE deliveries DROP COLUMN url, DROP COLUMN secret, DROP COLUMN payload;
CREATE INDEX deliveries_event ON deliveries (event_id);
CREATE INDEX deliveries_settled ON deliveries (created_unix) WHERE status <> 'pending';

CREATE OR REPLACE FUNCTION jobs_outbox() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE
    event TEXT;
    t     DOUBLE PRECISION;
BEGIN
    event := 'job.' || NEW.status;
    IF NEW.webhook IS NULL AND NOT EXISTS (
        SELECT 1 FROM webhooks w
        WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL AND w.events::jsonb ? event
    ) THEN
        RETURN NULL;
    END IF;
    t := extract(epoch FROM clock_timestamp());
    INSERT INTO webhook_events (id, tenant, job_id, event, payload, url, secret, created_unix)
    VALUES ('evt_' || NEW.id, NEW.tenant, NEW.id, event,
            json_build_object('type', event, 'timestamp', NEW.finished_at,
                'data', json_build_object('id', NEW.id, 'space_id', NEW.space_id, 'status', NEW.status,
                                          'method', NEW.method, 'finished_at', NEW.finished_at))::text,
            NEW.webhook::jsonb ->> 'url', NEW.webhook::jsonb ->> 'secret', t);
    INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at)
    SELECT 'msg_' || replace(gen_random_uuid()::text, '-', ''), w.id, NEW.tenant, 'evt_' || NEW.id, event, NEW.id,
           'pending', t, t, NEW.finished_at
    FROM webhooks w
    WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL AND w.events::jsonb ? event;
    IF NEW.webhook IS NOT NULL THEN
        INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at)
        VALUES ('msg_' || replace(gen_random_uuid()::text, '-', ''), NULL, NEW.tenant, 'evt_' || NEW.id, event, NEW.id,
                'pending', t, t, NEW.finished_at);
    END IF;
    RETURN NULL;
END $$;
