-- fbpack database: the geometry of finished packings (fbpack analyze, docs/ANALYSIS.md).
-- Written when a job finishes (the worker analyses its packing) and by
-- `fbpack analyze --db` for jobs that finished before; read by query and export.
-- Never edit a migration once committed: add the next one.

-- The scalar analysis of a finished job.
CREATE TABLE analyses (
    job_key          INTEGER PRIMARY KEY REFERENCES jobs (key),
    analysis_version INTEGER NOT NULL,   -- fbpack_analysis::ANALYSIS_VERSION
    crystal_share    REAL,               -- q6 / ten Wolde crystal-like share; NULL for gamma > 2
    q6_mean          REAL,               -- mean q6 of the centres; NULL for gamma > 2
    cpu_seconds      REAL NOT NULL,      -- thread CPU time of the analysis
    analysed_at      REAL NOT NULL       -- unix seconds
);

-- Contacts of a finished job at each stored gap tolerance delta
-- (a pair is in contact when dist/sigma <= 1 + delta).
CREATE TABLE contacts (
    job_key    INTEGER NOT NULL REFERENCES jobs (key),
    gap        REAL NOT NULL,            -- delta
    z_mean     REAL NOT NULL,            -- mean contact number <z>
    z_backbone REAL,                     -- <z> of the non-rattlers among themselves; NULL if all rattle
    rattlers   REAL NOT NULL,            -- share of particles that rattle
    cap_cap    REAL,                     -- shares of the contacts; NULL for spheres or no contacts
    cap_side   REAL,
    side_side  REAL,
    PRIMARY KEY (job_key, gap)
) WITHOUT ROWID;
