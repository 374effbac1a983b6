-- Floats are stored out of line and uncompressed. PostgreSQL compresses a
-- large bytea (pglz) by default, and decompressing it on every read cost
-- more than the read itself: the first load of a 48 MB image space took
-- 0.9-1.2 s against SQLite's 0.6 s (integration `cutoff`). Float data
-- seldom compresses much, and bases are written once and read once per
-- replica, so disk is the cheaper price.
ALTER TABLE bases ALTER COLUMN data SET STORAGE EXTERNAL;
ALTER TABLE jobs ALTER COLUMN target SET STORAGE EXTERNAL;
ALTER TABLE spaces ALTER COLUMN gram SET STORAGE EXTERNAL;
ALTER TABLE spaces ALTER COLUMN projection SET STORAGE EXTERNAL;
