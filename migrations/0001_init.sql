-- fbpack database, schema version 1.
-- Applied by crates/scheduler/src/store.rs in one exclusive transaction; tracked by
-- PRAGMA user_version. Never edit a migration once committed: add the next one.

-- A study: one sweep file, by name.
CREATE TABLE studies (
    id          INTEGER PRIMARY KEY,
    name        TEXT NOT NULL UNIQUE,
    description TEXT NOT NULL,
    origin      TEXT NOT NULL,          -- the path the sweep file was read from
    source      TEXT NOT NULL,          -- the sweep file's text
    grid_keys   TEXT NOT NULL,          -- comma-separated parameters the grid varies
    created_at  REAL NOT NULL,          -- unix seconds
    updated_at  REAL NOT NULL
);

-- A job: one full parameter set plus seed. Shared by every study that expands to it.
CREATE TABLE jobs (
    key                INTEGER PRIMARY KEY,  -- internal: what the other tables reference
    id                 TEXT NOT NULL UNIQUE, -- SHA-256 (hex) of canonical
    canonical          TEXT NOT NULL,      -- canonical JSON of every parameter
    n                  INTEGER NOT NULL,
    gamma1             REAL NOT NULL,
    gamma2             REAL,               -- NULL: one species
    x1                 REAL,               -- NULL: one species
    eps                REAL NOT NULL,
    eps_r              REAL NOT NULL,
    n_tau              REAL NOT NULL,
    eta0               REAL NOT NULL,
    seed               INTEGER NOT NULL,
    max_iter           INTEGER NOT NULL,
    growth_g0          REAL NOT NULL,
    growth_iter        INTEGER NOT NULL,
    growth_tol         REAL NOT NULL,
    cost               REAL NOT NULL,      -- relative cost estimate: longest first
    status             TEXT NOT NULL DEFAULT 'pending'
                       CHECK (status IN ('pending', 'running', 'done', 'failed')),
    attempts           INTEGER NOT NULL DEFAULT 0,   -- claims so far
    last_error         TEXT,
    runner_id          INTEGER,            -- runners.id while running
    first_started_at   REAL,
    progress_iteration INTEGER,            -- last reported while running
    progress_eta_act   REAL,
    progress_at        REAL
);
-- claim: the costliest pending job first (ties by id), without a sort
CREATE INDEX jobs_by_status_cost ON jobs (status, cost DESC, id);
-- status: a job's state without reading its (wide) row
CREATE INDEX jobs_key_status ON jobs (key, status);
CREATE INDEX jobs_by_runner ON jobs (runner_id) WHERE runner_id IS NOT NULL;

CREATE TABLE study_jobs (
    study_id INTEGER NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
    job_key  INTEGER NOT NULL REFERENCES jobs (key),
    PRIMARY KEY (study_id, job_key)
) WITHOUT ROWID;
CREATE INDEX study_jobs_by_job ON study_jobs (job_key);

-- A `fbpack run` process. Its jobs are requeued when it is gone (its pid is dead on
-- this host, or its heartbeat is older than the stale limit).
CREATE TABLE runners (
    id           INTEGER PRIMARY KEY,
    host         TEXT NOT NULL,
    pid          INTEGER NOT NULL,
    started_at   REAL NOT NULL,
    heartbeat_at REAL NOT NULL
);

-- The result of a finished job (exactly one per done job).
CREATE TABLE results (
    job_key                INTEGER PRIMARY KEY REFERENCES jobs (key),
    phi                    REAL NOT NULL,
    nematic_s              REAL,            -- NULL for spheres
    iterations             INTEGER NOT NULL,
    contraction_iterations INTEGER NOT NULL,
    phi_contraction        REAL NOT NULL,
    converged              INTEGER NOT NULL,
    cpu_seconds            REAL NOT NULL,   -- thread CPU time over all attempts
    wall_seconds           REAL NOT NULL,
    attempts               INTEGER NOT NULL,
    fbpack_version         TEXT NOT NULL,
    host                   TEXT NOT NULL,
    started_at             REAL NOT NULL,   -- unix seconds, first attempt
    finished_at            REAL NOT NULL
);

-- The final packing of a finished job (kept apart so that scans of results stay small).
CREATE TABLE packings (
    job_key INTEGER PRIMARY KEY REFERENCES jobs (key),
    packing BLOB NOT NULL                   -- postcard of fbpack_kernel::Packing, history left out
);

-- The latest snapshot of a job that has not finished.
CREATE TABLE checkpoints (
    job_key      INTEGER PRIMARY KEY REFERENCES jobs (key),
    iteration    INTEGER NOT NULL,
    snapshot     BLOB NOT NULL,             -- postcard of fbpack_kernel::Snapshot
    cpu_seconds  REAL NOT NULL,             -- spent up to this snapshot, all attempts
    wall_seconds REAL NOT NULL,
    saved_at     REAL NOT NULL
);

-- The convergence history of a finished job.
CREATE TABLE histories (
    job_key   INTEGER NOT NULL REFERENCES jobs (key),
    idx       INTEGER NOT NULL,
    iteration INTEGER NOT NULL,
    eta_nom   REAL NOT NULL,
    eta_act   REAL NOT NULL,
    PRIMARY KEY (job_key, idx)
) WITHOUT ROWID;
