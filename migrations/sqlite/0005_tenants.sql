-- Tenants (issue 6): with API keys configured, each key is a tenant that
-- sees only its own spaces and jobs. '' is the tenant of an open service.
ALTER TABLE spaces ADD COLUMN tenant TEXT NOT NULL DEFAULT '';
ALTER TABLE jobs ADD COLUMN tenant TEXT NOT NULL DEFAULT '';
CREATE INDEX spaces_tenant ON spaces (tenant, seq);
CREATE INDEX jobs_tenant ON jobs (tenant, seq);
