-- A space's bases are written in parts of a few MiB, each in a short
-- transaction of its own, before the small one that inserts the space's
-- row: one transaction writing 537 MB of bases held the one write lock for
-- seconds, and every other tenant's writes waited behind it. A part has no
-- foreign key (its space's row comes last); parts whose space never came
-- (a registration cut off or refused) are swept after an hour.
CREATE TABLE base_parts (
    space_id     TEXT NOT NULL,
    idx          BIGINT NOT NULL,
    part         BIGINT NOT NULL,
    data         BYTEA NOT NULL,
    created_unix DOUBLE PRECISION NOT NULL,
    PRIMARY KEY (space_id, idx, part)
);
INSERT INTO base_parts (space_id, idx, part, data, created_unix)
SELECT space_id, idx, 0, data, 0 FROM bases;
DROP TABLE bases;
