-- Alignment of bases before the space is built (seed 5.6): the option and
-- the transform applied to each base (JSON array, null for `none`).
ALTER TABLE spaces ADD COLUMN align TEXT NOT NULL DEFAULT 'none';
ALTER TABLE spaces ADD COLUMN alignment TEXT;
