-- The outbox trigger runs at every job's end. Most ends have nowhere to
-- go (no endpoint for the tenant, no one-off webhook), and for those it
-- still built the payload and planned and ran an INSERT ... SELECT that
-- found nothing: about 5% of PostgreSQL's CPU in the queue benchmark's
-- burst. It now looks first, with one probe of the webhooks' tenant
-- index, and builds the event only when an endpoint or a one-off hook
-- may take it. What it writes is unchanged.
CREATE OR REPLACE FUNCTION jobs_outbox() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE
    event   TEXT;
    payload TEXT;
    t       DOUBLE PRECISION;
BEGIN
    IF NEW.webhook IS NULL AND NOT EXISTS (
        SELECT 1 FROM webhooks w WHERE w.tenant = NEW.tenant AND w.disabled_at IS NULL
    ) THEN
        RETURN NULL;
    END IF;
    event := 'job.' || NEW.status;
    payload := json_build_object('type', 'job.' || NEW.status, 'timestamp', NEW.finished_at,
        'data', json_build_object('id', NEW.id, 'space_id', NEW.space_id, 'status', NEW.status,
                                  'method', NEW.method, 'finished_at', NEW.finished_at))::text;
    t := extract(epoch FROM clock_timestamp());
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
