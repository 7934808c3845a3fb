//! The SQLite store: studies, jobs, runners, checkpoints, results and histories.
//!
//! One [`Store`] is one connection. The database runs in WAL mode with a busy timeout,
//! and every write is one short transaction, so `status` and `query` read while a study
//! runs. The schema is the append-only list [`MIGRATIONS`] (files `migrations/NNNN_*.sql`),
//! tracked by `PRAGMA user_version` and applied in one exclusive transaction.
//!
//! Claiming: [`Store::claim`] picks the costliest pending job of a study and marks it
//! running under the caller's runner id in one `BEGIN IMMEDIATE` transaction, so two
//! processes never get the same job. A runner whose process is gone (dead pid on this
//! host, or a heartbeat older than the stale limit) has its jobs requeued by
//! [`Store::reclaim_stale`]; they resume from their latest checkpoint.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use fbpack_kernel::{HistoryPoint, Packing};
use rusqlite::{params, Connection, OpenFlags, OptionalExtension, TransactionBehavior};
use thiserror::Error;

use crate::job::{setting_key, JobParams, JobSpec};
use crate::sweep::{Param, Study};

/// The schema migrations, in order. Never remove or edit an entry: append.
///
/// They are applied by [`Store::migrate`], not by the `rusqlite_migration` crate: several
/// runners open one database at once, so the migration takes SQLite's exclusive lock
/// *before* it reads `user_version`, and applies every missing step inside that one
/// transaction. The crate opens its own transaction inside `to_latest`, which cannot be
/// nested in ours, so two runners starting together could both read the old version.
/// The hand-rolled loop is 40 lines and keeps the crate's `user_version` convention.
pub const MIGRATIONS: &[(&str, &str)] = &[
    (
        "0001_init",
        include_str!("../../../migrations/0001_init.sql"),
    ),
    (
        "0002_analysis",
        include_str!("../../../migrations/0002_analysis.sql"),
    ),
    (
        "0003_provenance",
        include_str!("../../../migrations/0003_provenance.sql"),
    ),
];

/// The git commit (short hash) of this build, written beside every result it computes
/// (`unknown` for a build outside a git checkout).
pub const FBPACK_COMMIT: &str = env!("FBPACK_COMMIT");

/// The schema version this build writes (`PRAGMA user_version`).
pub const SCHEMA_VERSION: u32 = MIGRATIONS.len() as u32;

/// How long a connection waits for another writer before giving up.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(60);

/// A job claimed more often than this (its process died every time) is failed.
pub const MAX_ATTEMPTS: u32 = 25;

/// Why a store operation failed. Each variant names the database, and the job or study
/// where there is one.
#[derive(Debug, Error)]
pub enum StoreError {
    /// An SQLite error, with what was being done.
    #[error("{path}: {doing}: {source}")]
    Sqlite {
        /// The database.
        path: String,
        /// What was being done.
        doing: String,
        /// The cause.
        source: rusqlite::Error,
    },
    /// The database was written by a newer fbpack.
    #[error(
        "{path}: the database has schema version {found}, newer than this fbpack knows \
         ({supported}): use a newer fbpack, or another --db"
    )]
    TooNew {
        /// The database.
        path: String,
        /// Its schema version.
        found: u32,
        /// [`SCHEMA_VERSION`].
        supported: u32,
    },
    /// No database file at the path.
    #[error("{path}: no such database (`fbpack run` creates it)")]
    Missing {
        /// The path.
        path: String,
    },
    /// The file is not an fbpack database (not SQLite, or without fbpack's tables).
    #[error("{path}: not an fbpack database: {why}")]
    NotFbpack {
        /// The path.
        path: String,
        /// What it is instead.
        why: String,
    },
    /// No study of that name.
    #[error("{path}: no study named `{name}` (studies: {known})")]
    NoStudy {
        /// The database.
        path: String,
        /// The name asked for.
        name: String,
        /// The names there are.
        known: String,
    },
    /// No job, or more than one, matches an id prefix.
    #[error("{path}: {what} job id `{prefix}`")]
    JobId {
        /// The database.
        path: String,
        /// The prefix asked for.
        prefix: String,
        /// "no" or "more than one".
        what: &'static str,
    },
    /// A stored value could not be decoded.
    #[error("{path}: job {job}: {what}")]
    Corrupt {
        /// The database.
        path: String,
        /// The job.
        job: String,
        /// What is wrong.
        what: String,
    },
}

/// The state of a job.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JobStatus {
    /// Waiting to be claimed.
    Pending,
    /// Claimed by a runner.
    Running,
    /// Finished, with a result.
    Done,
    /// Failed, with a message; `fbpack retry` requeues it.
    Failed,
}

impl JobStatus {
    /// The text stored in `jobs.status`.
    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Pending => "pending",
            JobStatus::Running => "running",
            JobStatus::Done => "done",
            JobStatus::Failed => "failed",
        }
    }
    pub(crate) fn parse(s: &str) -> JobStatus {
        match s {
            "running" => JobStatus::Running,
            "done" => JobStatus::Done,
            "failed" => JobStatus::Failed,
            _ => JobStatus::Pending,
        }
    }
}

/// The latest snapshot of an unfinished job.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// Iteration of the snapshot.
    pub iteration: u64,
    /// postcard of the kernel's `Snapshot`.
    pub snapshot: Vec<u8>,
    /// CPU seconds spent up to the snapshot, over all attempts.
    pub cpu_seconds: f64,
    /// Wall seconds spent up to the snapshot, over all attempts.
    pub wall_seconds: f64,
}

/// A job claimed by a runner.
#[derive(Clone, Debug)]
pub struct Claim {
    /// The job.
    pub job: JobSpec,
    /// This claim's number (1 for the first).
    pub attempt: u32,
    /// When the first attempt started (unix seconds).
    pub started_at: f64,
    /// Where to resume, if an earlier attempt checkpointed.
    pub checkpoint: Option<Checkpoint>,
}

/// What a finished job stores beside its packing.
#[derive(Clone, Debug)]
pub struct Finished<'a> {
    /// The final packing (checked: finite, no overlap).
    pub packing: &'a Packing,
    /// CPU seconds over all attempts.
    pub cpu_seconds: f64,
    /// Wall seconds over all attempts.
    pub wall_seconds: f64,
    /// Claims it took.
    pub attempts: u32,
    /// Host that finished it.
    pub host: &'a str,
    /// When the first attempt started (unix seconds).
    pub started_at: f64,
}

/// Job counts of one study.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StudyStatus {
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Jobs by state.
    pub pending: u64,
    /// Running.
    pub running: u64,
    /// Done.
    pub done: u64,
    /// Failed.
    pub failed: u64,
    /// CPU seconds of the finished jobs (each over all its attempts).
    pub cpu_seconds_done: f64,
}

impl StudyStatus {
    /// All jobs.
    pub fn total(&self) -> u64 {
        self.pending + self.running + self.done + self.failed
    }
}

/// A job now running (as last reported).
#[derive(Clone, Debug, PartialEq)]
pub struct RunningJob {
    /// Job id.
    pub id: String,
    /// A study it belongs to.
    pub study: String,
    /// Its parameters.
    pub params: JobParams,
    /// Claims so far.
    pub attempts: u32,
    /// Last reported iteration.
    pub iteration: Option<u64>,
    /// Last reported actual density.
    pub eta_act: Option<f64>,
    /// Seconds since the last report.
    pub age_seconds: Option<f64>,
    /// The runner's host and pid.
    pub runner: String,
}

/// A failed job.
#[derive(Clone, Debug, PartialEq)]
pub struct FailedJob {
    /// Job id.
    pub id: String,
    /// Its parameters.
    pub params: JobParams,
    /// The message.
    pub error: String,
}

/// One finished job, for export.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultRow {
    /// Job id.
    pub id: String,
    /// Its parameters.
    pub params: JobParams,
    /// Packing fraction φ.
    pub phi: f64,
    /// Nematic order S (rods only).
    pub nematic_s: Option<f64>,
    /// Iterations.
    pub iterations: u64,
    /// Iterations of the contraction.
    pub contraction_iterations: u64,
    /// φ at the end of the contraction.
    pub phi_contraction: f64,
    /// Whether it converged.
    pub converged: bool,
    /// CPU seconds over all attempts.
    pub cpu_seconds: f64,
    /// Wall seconds over all attempts.
    pub wall_seconds: f64,
    /// Claims it took.
    pub attempts: u32,
    /// fbpack version that finished it.
    pub fbpack_version: String,
    /// Git commit of the binary that computed it (None: stored before the schema kept it).
    pub fbpack_commit: Option<String>,
    /// Host that finished it.
    pub host: String,
    /// Start of the first attempt (unix seconds).
    pub started_at: f64,
    /// End (unix seconds).
    pub finished_at: f64,
}

/// Inserts a job as pending unless the database knows it (a known job keeps its state
/// and results).
pub(crate) fn insert_job(tx: &Connection, j: &JobSpec) -> rusqlite::Result<()> {
    let q = &j.params;
    tx.prepare_cached(
        "INSERT OR IGNORE INTO jobs (id, canonical, n, gamma1, gamma2, x1, eps, eps_r, n_tau, eta0, seed,
         max_iter, growth_g0, growth_iter, growth_tol, cost)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
    )?
    .execute(params![
        j.id,
        j.canonical,
        q.n as i64,
        q.gamma1,
        q.gamma2,
        q.x1,
        q.eps,
        q.eps_r,
        q.n_tau,
        q.eta0,
        q.seed as i64,
        q.max_iter as i64,
        q.growth_g0,
        q.growth_iter as i64,
        q.growth_tol,
        q.cost()
    ])?;
    Ok(())
}

/// Replaces the stored convergence history of job `job` (by full id).
pub(crate) fn write_history(
    tx: &Connection,
    job: &str,
    history: &[HistoryPoint],
) -> rusqlite::Result<()> {
    tx.execute(
        "DELETE FROM histories WHERE job_key = (SELECT key FROM jobs WHERE id = ?1)",
        [job],
    )?;
    let mut stmt = tx.prepare_cached(
        "INSERT INTO histories (job_key, idx, iteration, eta_nom, eta_act)
         VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2, ?3, ?4, ?5)",
    )?;
    for (k, h) in history.iter().enumerate() {
        stmt.execute(params![
            job,
            k as i64,
            h.iteration as i64,
            h.eta_nom,
            h.eta_act
        ])?;
    }
    Ok(())
}

/// Unix time in seconds.
pub fn now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// This machine's host name (`unknown` when it cannot be read).
pub fn host_name() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| {
            std::fs::read_to_string(p)
                .ok()
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
        })
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// Whether a process of this host is alive: `None` where that cannot be told (no /proc).
fn pid_alive(pid: u32) -> Option<bool> {
    if !Path::new("/proc/self/stat").exists() {
        return None;
    }
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => Some(false),
        Ok(stat) => {
            // the state follows the last ')' (the command name may hold any character)
            let state = stat
                .rsplit(')')
                .next()
                .and_then(|rest| rest.trim_start().chars().next());
            Some(!matches!(state, Some('Z' | 'X')))
        }
    }
}

/// One connection to an fbpack database.
pub struct Store {
    conn: Connection,
    path: String,
}

impl std::fmt::Debug for Store {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Store").field("path", &self.path).finish()
    }
}

trait Ctx<T> {
    fn ctx(self, path: &str, doing: &str) -> Result<T, StoreError>;
}

impl<T> Ctx<T> for rusqlite::Result<T> {
    fn ctx(self, path: &str, doing: &str) -> Result<T, StoreError> {
        self.map_err(|source| StoreError::Sqlite {
            path: path.to_string(),
            doing: doing.to_string(),
            source,
        })
    }
}

const JOB_COLUMNS: &str = "j.id, j.canonical";

impl Store {
    /// Opens (creating it if needed) and migrates a database.
    pub fn open(path: &Path) -> Result<Store, StoreError> {
        let p = path.display().to_string();
        let conn = Connection::open(path).ctx(&p, "opening the database")?;
        let mut store = Store { conn, path: p };
        store.configure()?;
        store.migrate()?;
        Ok(store)
    }

    /// Opens an existing database (refusing a missing file) and migrates it.
    pub fn open_existing(path: &Path) -> Result<Store, StoreError> {
        if !path.exists() {
            return Err(StoreError::Missing {
                path: path.display().to_string(),
            });
        }
        Store::open(path)
    }

    /// Opens an existing database read-only, without migrating (`None` if the file does
    /// not exist or has another schema version).
    pub fn open_read_only(path: &Path) -> Result<Option<Store>, StoreError> {
        if !path.exists() {
            return Ok(None);
        }
        let p = path.display().to_string();
        let conn = Connection::open_with_flags(
            path,
            OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )
        .ctx(&p, "opening the database")?;
        conn.busy_timeout(BUSY_TIMEOUT)
            .ctx(&p, "setting the busy timeout")?;
        let store = Store { conn, path: p };
        if store.schema_version()? != SCHEMA_VERSION {
            return Ok(None);
        }
        Ok(Some(store))
    }

    /// Opens an existing database read-only for a reader beside running writers (`fbpack
    /// serve`), never migrating or writing it (`query_only`). Refuses, each with its own
    /// error, a missing file, a file that is not an fbpack database, and a schema version
    /// other than [`SCHEMA_VERSION`].
    pub fn open_reader(path: &Path) -> Result<Store, StoreError> {
        let p = path.display().to_string();
        if !path.exists() {
            return Err(StoreError::Missing { path: p });
        }
        let not_fbpack = |why: String| StoreError::NotFbpack {
            path: p.clone(),
            why,
        };
        if !path.is_file() {
            return Err(not_fbpack("it is not a file".into()));
        }
        let conn = Connection::open_with_flags(
            path,
            OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )
        .ctx(&p, "opening the database")?;
        conn.busy_timeout(BUSY_TIMEOUT)
            .ctx(&p, "setting the busy timeout")?;
        conn.pragma_update(None, "query_only", true)
            .ctx(&p, "making the connection read-only")?;
        let found: u32 = match conn.query_row("PRAGMA user_version", [], |r| r.get(0)) {
            Ok(v) => v,
            Err(rusqlite::Error::SqliteFailure(e, _))
                if e.code == rusqlite::ErrorCode::NotADatabase =>
            {
                return Err(not_fbpack("the file is not an SQLite database".into()));
            }
            Err(e) => return Err(e).ctx(&p, "reading the schema version"),
        };
        if found > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: p,
                found,
                supported: SCHEMA_VERSION,
            });
        }
        let tables: i64 = conn
            .query_row(
                "SELECT count(*) FROM sqlite_master WHERE type = 'table'
                 AND name IN ('studies', 'jobs', 'study_jobs', 'results', 'packings', 'histories')",
                [],
                |r| r.get(0),
            )
            .ctx(&p, "reading the tables")?;
        if found == 0 || tables < 6 {
            return Err(not_fbpack(format!(
                "an SQLite database without fbpack's tables (schema version {found}, {tables} \
                 of fbpack's 6 tables)"
            )));
        }
        if found < SCHEMA_VERSION {
            return Err(not_fbpack(format!(
                "schema version {found}, older than this fbpack's {SCHEMA_VERSION}: \
                 `fbpack status --db {p}` migrates it"
            )));
        }
        Ok(Store { conn, path: p })
    }

    /// The path it was opened with.
    pub fn path(&self) -> &str {
        &self.path
    }

    pub(crate) fn conn(&self) -> &Connection {
        &self.conn
    }

    fn configure(&self) -> Result<(), StoreError> {
        let p = &self.path;
        self.conn
            .busy_timeout(BUSY_TIMEOUT)
            .ctx(p, "setting the busy timeout")?;
        // Switching a new database to WAL needs an exclusive lock. When two processes
        // open the same new file at once, SQLite can answer SQLITE_BUSY at once, without
        // waiting in the busy handler (it would deadlock otherwise), so retry here, with
        // the same overall patience as the busy timeout.
        let start = std::time::Instant::now();
        let mut pause = Duration::from_millis(5);
        let mode: String = loop {
            match self
                .conn
                .query_row("PRAGMA journal_mode = WAL", [], |r| r.get(0))
            {
                Ok(m) => break m,
                Err(rusqlite::Error::SqliteFailure(e, _))
                    if e.code == rusqlite::ErrorCode::DatabaseBusy
                        && start.elapsed() < BUSY_TIMEOUT =>
                {
                    std::thread::sleep(pause);
                    pause = (pause * 2).min(Duration::from_millis(200));
                }
                Err(e) => return Err(e).ctx(p, "enabling WAL mode"),
            }
        };
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(StoreError::Corrupt {
                path: p.clone(),
                job: "-".into(),
                what: format!("cannot enable WAL mode (journal_mode is {mode})"),
            });
        }
        // NORMAL in WAL mode: a crash of the process loses nothing committed; a power
        // loss may lose the last commits but never corrupts the database.
        self.conn
            .execute_batch("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;")
            .ctx(p, "setting pragmas")?;
        Ok(())
    }

    /// The database's schema version (`PRAGMA user_version`).
    pub fn schema_version(&self) -> Result<u32, StoreError> {
        self.conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .ctx(&self.path, "reading the schema version")
    }

    /// Applies the migrations the database lacks, in one exclusive transaction; returns
    /// how many it applied. Refuses a database newer than [`SCHEMA_VERSION`].
    pub fn migrate(&mut self) -> Result<usize, StoreError> {
        let p = self.path.clone();
        let found = self.schema_version()?;
        if found > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: p,
                found,
                supported: SCHEMA_VERSION,
            });
        }
        if found == SCHEMA_VERSION {
            return Ok(0);
        }
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Exclusive)
            .ctx(&p, "starting the migration")?;
        // another process may have migrated while we waited for the lock
        let found: u32 = tx
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .ctx(&p, "reading the schema version")?;
        if found > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: p,
                found,
                supported: SCHEMA_VERSION,
            });
        }
        let mut applied = 0;
        for (name, sql) in &MIGRATIONS[found as usize..] {
            tx.execute_batch(sql)
                .ctx(&p, &format!("applying migration {name}"))?;
            applied += 1;
        }
        tx.pragma_update(None, "user_version", SCHEMA_VERSION)
            .ctx(&p, "setting the schema version")?;
        tx.commit().ctx(&p, "committing the migration")?;
        Ok(applied)
    }

    /// `PRAGMA integrity_check`: `"ok"` for a sound database.
    pub fn integrity_check(&self) -> Result<String, StoreError> {
        let mut stmt = self
            .conn
            .prepare("PRAGMA integrity_check")
            .ctx(&self.path, "checking integrity")?;
        let rows: Vec<String> = stmt
            .query_map([], |r| r.get(0))
            .ctx(&self.path, "checking integrity")?
            .collect::<Result<_, _>>()
            .ctx(&self.path, "checking integrity")?;
        Ok(rows.join("\n"))
    }

    /// Stores a study and its jobs: the study row is created or updated (by name), jobs
    /// not yet known are inserted as pending (known ones keep their state and results),
    /// and the study's job list becomes exactly `jobs`. Returns the study's id.
    pub fn sync_study(&mut self, study: &Study, jobs: &[JobSpec]) -> Result<i64, StoreError> {
        let p = self.path.clone();
        let doing = format!("storing study `{}`", study.name);
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, &doing)?;
        let t = now();
        let keys: Vec<&str> = study.grid_keys().iter().map(|k| k.name()).collect();
        tx.execute(
            "INSERT INTO studies (name, description, origin, source, grid_keys, created_at, updated_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?6)
             ON CONFLICT (name) DO UPDATE SET description = ?2, origin = ?3, source = ?4, grid_keys = ?5, updated_at = ?6",
            params![study.name, study.description, study.origin, study.source, keys.join(","), t],
        )
        .ctx(&p, &doing)?;
        let id: i64 = tx
            .query_row(
                "SELECT id FROM studies WHERE name = ?1",
                [&study.name],
                |r| r.get(0),
            )
            .ctx(&p, &doing)?;
        tx.execute("DELETE FROM study_jobs WHERE study_id = ?1", [id])
            .ctx(&p, &doing)?;
        {
            let mut link = tx.prepare("INSERT OR IGNORE INTO study_jobs (study_id, job_key) SELECT ?1, key FROM jobs WHERE id = ?2").ctx(&p, &doing)?;
            for j in jobs {
                insert_job(&tx, j).ctx(&p, &doing)?;
                link.execute(params![id, j.id]).ctx(&p, &doing)?;
            }
        }
        tx.commit().ctx(&p, &doing)?;
        Ok(id)
    }

    /// The id of a study by name.
    pub fn study_id(&self, name: &str) -> Result<i64, StoreError> {
        let id = self
            .conn
            .query_row("SELECT id FROM studies WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .ctx(&self.path, "looking up a study")?;
        match id {
            Some(id) => Ok(id),
            None => {
                let known = self.study_names()?.join(", ");
                Err(StoreError::NoStudy {
                    path: self.path.clone(),
                    name: name.into(),
                    known: if known.is_empty() {
                        "none".into()
                    } else {
                        known
                    },
                })
            }
        }
    }

    /// The names of all studies.
    pub fn study_names(&self) -> Result<Vec<String>, StoreError> {
        let mut stmt = self
            .conn
            .prepare("SELECT name FROM studies ORDER BY name")
            .ctx(&self.path, "listing studies")?;
        let names = stmt
            .query_map([], |r| r.get(0))
            .ctx(&self.path, "listing studies")?
            .collect::<Result<_, _>>()
            .ctx(&self.path, "listing studies")?;
        Ok(names)
    }

    /// The parameters a study's grid varies, as stored.
    pub fn grid_keys(&self, study: &str) -> Result<Vec<Param>, StoreError> {
        self.study_id(study)?;
        let keys: String = self
            .conn
            .query_row(
                "SELECT grid_keys FROM studies WHERE name = ?1",
                [study],
                |r| r.get(0),
            )
            .ctx(&self.path, "reading a study")?;
        Ok(keys.split(',').filter_map(Param::from_name).collect())
    }

    /// The state of each of these jobs that the database knows.
    pub fn job_states(&self, ids: &[&str]) -> Result<HashMap<String, JobStatus>, StoreError> {
        let mut stmt = self
            .conn
            .prepare_cached("SELECT status FROM jobs WHERE id = ?1")
            .ctx(&self.path, "reading job states")?;
        let mut out = HashMap::new();
        for id in ids {
            if let Some(s) = stmt
                .query_row([id], |r| r.get::<_, String>(0))
                .optional()
                .ctx(&self.path, "reading job states")?
            {
                out.insert(id.to_string(), JobStatus::parse(&s));
            }
        }
        Ok(out)
    }

    /// CPU seconds per unit of [`JobParams::cost`] over the finished jobs, if any.
    pub fn seconds_per_cost(&self) -> Result<Option<f64>, StoreError> {
        let (cpu, cost): (Option<f64>, Option<f64>) = self
            .conn
            .query_row("SELECT sum(r.cpu_seconds), sum(j.cost) FROM results r JOIN jobs j ON j.key = r.job_key", [], |r| Ok((r.get(0)?, r.get(1)?)))
            .ctx(&self.path, "calibrating the cost estimate")?;
        Ok(match (cpu, cost) {
            (Some(c), Some(k)) if k > 0.0 && c > 0.0 => Some(c / k),
            _ => None,
        })
    }

    /// Mean CPU seconds of the finished jobs per setting: keyed by the canonical text of
    /// their parameters with the seed set to 0 ([`setting_key`]), with the number of jobs.
    /// Replicas of one setting cost about the same, so this predicts a pending seed better
    /// than [`Store::seconds_per_cost`] does.
    pub fn cpu_by_setting(&self) -> Result<HashMap<String, (f64, u64)>, StoreError> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT j.canonical, r.cpu_seconds FROM results r JOIN jobs j ON j.key = r.job_key",
            )
            .ctx(&self.path, "reading CPU seconds")?;
        let rows = stmt
            .query_map([], |r| Ok((r.get::<_, String>(0)?, r.get::<_, f64>(1)?)))
            .ctx(&self.path, "reading CPU seconds")?;
        let mut sums: HashMap<String, (f64, u64)> = HashMap::new();
        for row in rows {
            let (canonical, cpu) = row.ctx(&self.path, "reading CPU seconds")?;
            // a job of an older canonical format has no setting to match: skip it
            let Ok(p) = JobParams::from_canonical(&canonical) else {
                continue;
            };
            let e = sums.entry(setting_key(&p)).or_insert((0.0, 0));
            e.0 += cpu;
            e.1 += 1;
        }
        Ok(sums
            .into_iter()
            .map(|(k, (sum, n))| (k, (sum / n as f64, n)))
            .collect())
    }

    /// Registers a runner (one `fbpack run` process) and returns its id.
    pub fn register_runner(&mut self, host: &str, pid: u32) -> Result<i64, StoreError> {
        let t = now();
        self.conn
            .execute(
                "INSERT INTO runners (host, pid, started_at, heartbeat_at) VALUES (?1, ?2, ?3, ?3)",
                params![host, pid, t],
            )
            .ctx(&self.path, "registering the runner")?;
        Ok(self.conn.last_insert_rowid())
    }

    /// Removes a runner, requeueing any job it still holds.
    pub fn remove_runner(&mut self, runner: i64) -> Result<(), StoreError> {
        let p = self.path.clone();
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, "removing the runner")?;
        tx.execute("UPDATE jobs SET status = 'pending', runner_id = NULL WHERE runner_id = ?1 AND status = 'running'", [runner])
            .ctx(&p, "removing the runner")?;
        tx.execute("DELETE FROM runners WHERE id = ?1", [runner])
            .ctx(&p, "removing the runner")?;
        tx.commit().ctx(&p, "removing the runner")
    }

    /// Refreshes a runner's heartbeat and records the progress of its running jobs
    /// (`(job id, iteration, η_act)`), in one transaction.
    pub fn heartbeat(
        &mut self,
        runner: i64,
        progress: &[(String, u64, f64)],
    ) -> Result<(), StoreError> {
        let p = self.path.clone();
        let t = now();
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, "recording progress")?;
        tx.execute(
            "UPDATE runners SET heartbeat_at = ?2 WHERE id = ?1",
            params![runner, t],
        )
        .ctx(&p, "recording progress")?;
        {
            let mut stmt = tx
                .prepare_cached(
                    "UPDATE jobs SET progress_iteration = ?3, progress_eta_act = ?4, progress_at = ?5
                     WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                )
                .ctx(&p, "recording progress")?;
            for (job, it, eta) in progress {
                stmt.execute(params![job, runner, *it as i64, eta, t])
                    .ctx(&p, "recording progress")?;
            }
        }
        tx.commit().ctx(&p, "recording progress")
    }

    /// Requeues the jobs of runners that are gone: their process is dead (same host), or
    /// their heartbeat is older than `stale_after` seconds; and running jobs of no runner.
    /// Never touches `me`. Returns how many jobs it requeued.
    pub fn reclaim_stale(
        &mut self,
        me: Option<i64>,
        stale_after: f64,
    ) -> Result<usize, StoreError> {
        let p = self.path.clone();
        let doing = "requeueing the jobs of dead runners";
        let host = host_name();
        let t = now();
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, doing)?;
        let runners: Vec<(i64, String, u32, f64)> = {
            let mut stmt = tx
                .prepare("SELECT id, host, pid, heartbeat_at FROM runners")
                .ctx(&p, doing)?;
            let rows = stmt
                .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))
                .ctx(&p, doing)?;
            rows.collect::<Result<_, _>>().ctx(&p, doing)?
        };
        let mut requeued = 0;
        for (id, h, pid, beat) in runners {
            if Some(id) == me {
                continue;
            }
            let dead = (h == host && pid_alive(pid) == Some(false)) || t - beat > stale_after;
            if dead {
                requeued += tx
                    .execute("UPDATE jobs SET status = 'pending', runner_id = NULL WHERE runner_id = ?1 AND status = 'running'", [id])
                    .ctx(&p, doing)?;
                tx.execute("DELETE FROM runners WHERE id = ?1", [id])
                    .ctx(&p, doing)?;
            }
        }
        requeued += tx
            .execute(
                "UPDATE jobs SET status = 'pending', runner_id = NULL
                 WHERE status = 'running' AND (runner_id IS NULL OR runner_id NOT IN (SELECT id FROM runners))",
                [],
            )
            .ctx(&p, doing)?;
        tx.commit().ctx(&p, doing)?;
        Ok(requeued)
    }

    /// Claims the costliest pending job of a study for `runner`, in one transaction.
    /// `None` when no job is pending. A job already claimed [`MAX_ATTEMPTS`] times is
    /// failed instead (its process died every time).
    pub fn claim(&mut self, study: i64, runner: i64) -> Result<Option<Claim>, StoreError> {
        let p = self.path.clone();
        let doing = "claiming a job";
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, doing)?;
        let claim = loop {
            let row: Option<(String, String, u32, Option<f64>)> = tx
                .prepare_cached(&format!(
                    "SELECT {JOB_COLUMNS}, j.attempts, j.first_started_at FROM jobs j
                     WHERE j.status = 'pending'
                       AND EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ?1 AND s.job_key = j.key)
                     ORDER BY j.cost DESC, j.id LIMIT 1"
                ))
                .ctx(&p, doing)?
                .query_row([study], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))
                .optional()
                .ctx(&p, doing)?;
            let Some((id, canonical, attempts, first)) = row else {
                break None;
            };
            if attempts >= MAX_ATTEMPTS {
                tx.execute(
                    "UPDATE jobs SET status = 'failed', last_error = ?2 WHERE id = ?1",
                    params![id, format!("gave up after {attempts} attempts: the process running it died every time")],
                )
                .ctx(&p, doing)?;
                continue;
            }
            let params =
                JobParams::from_canonical(&canonical).map_err(|e| StoreError::Corrupt {
                    path: p.clone(),
                    job: id.clone(),
                    what: format!("unreadable canonical parameters: {e}"),
                })?;
            let started_at = first.unwrap_or_else(now);
            tx.prepare_cached(
                "UPDATE jobs SET status = 'running', runner_id = ?2, attempts = attempts + 1, first_started_at = ?3,
                 progress_iteration = NULL, progress_eta_act = NULL, progress_at = NULL WHERE id = ?1",
            )
            .ctx(&p, doing)?
            .execute(params![id, runner, started_at])
            .ctx(&p, doing)?;
            let checkpoint = tx
                .prepare_cached("SELECT iteration, snapshot, cpu_seconds, wall_seconds FROM checkpoints WHERE job_key = (SELECT key FROM jobs WHERE id = ?1)")
                .ctx(&p, doing)?
                .query_row([&id], |r| {
                    Ok(Checkpoint { iteration: r.get::<_, i64>(0)? as u64, snapshot: r.get(1)?, cpu_seconds: r.get(2)?, wall_seconds: r.get(3)? })
                })
                .optional()
                .ctx(&p, doing)?;
            let job = JobSpec {
                id,
                canonical,
                params,
            };
            break Some(Claim {
                job,
                attempt: attempts + 1,
                started_at,
                checkpoint,
            });
        };
        tx.commit().ctx(&p, doing)?;
        Ok(claim)
    }

    /// Saves a job's latest snapshot, if `runner` still holds it (returns whether it did).
    pub fn save_checkpoint(
        &mut self,
        job: &str,
        runner: i64,
        cp: &Checkpoint,
    ) -> Result<bool, StoreError> {
        let p = self.path.clone();
        let doing = format!("saving a checkpoint of job {job}");
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, &doing)?;
        let held = tx
            .execute("UPDATE jobs SET progress_iteration = ?3, progress_at = ?4 WHERE id = ?1 AND runner_id = ?2 AND status = 'running'", params![
                job,
                runner,
                cp.iteration as i64,
                now()
            ])
            .ctx(&p, &doing)?
            == 1;
        if held {
            tx.execute(
                "INSERT OR REPLACE INTO checkpoints (job_key, iteration, snapshot, cpu_seconds, wall_seconds, saved_at)
                 VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2, ?3, ?4, ?5, ?6)",
                params![job, cp.iteration as i64, cp.snapshot, cp.cpu_seconds, cp.wall_seconds, now()],
            )
            .ctx(&p, &doing)?;
        }
        tx.commit().ctx(&p, &doing)?;
        Ok(held)
    }

    /// Gives a job back to the queue (after a stop), saving its snapshot first if given.
    pub fn release(
        &mut self,
        job: &str,
        runner: i64,
        cp: Option<&Checkpoint>,
    ) -> Result<(), StoreError> {
        if let Some(cp) = cp {
            self.save_checkpoint(job, runner, cp)?;
        }
        self.conn
            .execute("UPDATE jobs SET status = 'pending', runner_id = NULL WHERE id = ?1 AND runner_id = ?2 AND status = 'running'", params![job, runner])
            .ctx(&self.path, &format!("releasing job {job}"))?;
        Ok(())
    }

    /// Stores a finished job's result, packing and history, and marks it done, in one
    /// transaction, if `runner` still holds it (returns whether it did).
    pub fn finish(&mut self, job: &str, runner: i64, f: &Finished<'_>) -> Result<bool, StoreError> {
        let p = self.path.clone();
        let doing = format!("storing the result of job {job}");
        let mut packing = f.packing.clone();
        let history = std::mem::take(&mut packing.history);
        let blob = postcard::to_stdvec(&packing).map_err(|e| StoreError::Corrupt {
            path: p.clone(),
            job: job.into(),
            what: format!("cannot encode the packing: {e}"),
        })?;
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, &doing)?;
        let held = tx
            .execute(
                "UPDATE jobs SET status = 'done', runner_id = NULL, last_error = NULL, progress_iteration = ?3, progress_at = ?4
                 WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                params![job, runner, packing.iterations as i64, now()],
            )
            .ctx(&p, &doing)?
            == 1;
        if held {
            tx.execute(
                "INSERT INTO results (job_key, phi, nematic_s, iterations, contraction_iterations, phi_contraction, converged,
                 cpu_seconds, wall_seconds, attempts, fbpack_version, host, started_at, finished_at, fbpack_commit)
                 VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2, ?3, ?4, ?5, ?6, 1, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)",
                params![
                    job,
                    packing.phi,
                    packing.nematic_s,
                    packing.iterations as i64,
                    packing.contraction_iterations as i64,
                    packing.phi_contraction,
                    f.cpu_seconds,
                    f.wall_seconds,
                    f.attempts,
                    env!("CARGO_PKG_VERSION"),
                    f.host,
                    f.started_at,
                    now(),
                    FBPACK_COMMIT
                ],
            )
            .ctx(&p, &doing)?;
            tx.execute("INSERT OR REPLACE INTO packings (job_key, packing) VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2)", params![job, blob]).ctx(&p, &doing)?;
            write_history(&tx, job, &history).ctx(&p, &doing)?;
            tx.execute(
                "DELETE FROM checkpoints WHERE job_key = (SELECT key FROM jobs WHERE id = ?1)",
                [job],
            )
            .ctx(&p, &doing)?;
        }
        tx.commit().ctx(&p, &doing)?;
        Ok(held)
    }

    /// Records a job as failed with its message (its checkpoint is dropped: a retry
    /// starts afresh), if `runner` still holds it.
    pub fn fail(&mut self, job: &str, runner: i64, message: &str) -> Result<bool, StoreError> {
        let p = self.path.clone();
        let doing = format!("recording the failure of job {job}");
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, &doing)?;
        let held = tx
            .execute(
                "UPDATE jobs SET status = 'failed', runner_id = NULL, last_error = ?3 WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                params![job, runner, message],
            )
            .ctx(&p, &doing)?
            == 1;
        if held {
            tx.execute(
                "DELETE FROM checkpoints WHERE job_key = (SELECT key FROM jobs WHERE id = ?1)",
                [job],
            )
            .ctx(&p, &doing)?;
        }
        tx.commit().ctx(&p, &doing)?;
        Ok(held)
    }

    /// Requeues failed jobs: of one study (or all), and only those whose id starts with
    /// one of `ids` (or all). Returns how many.
    pub fn retry(&mut self, study: Option<&str>, ids: &[String]) -> Result<usize, StoreError> {
        let study_id = study.map(|s| self.study_id(s)).transpose()?;
        let p = self.path.clone();
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&p, "requeueing failed jobs")?;
        let failed: Vec<String> = {
            let mut stmt = tx
                .prepare(
                    "SELECT j.id FROM jobs j WHERE j.status = 'failed'
                     AND (?1 IS NULL OR EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ?1 AND s.job_key = j.key))",
                )
                .ctx(&p, "requeueing failed jobs")?;
            let rows = stmt
                .query_map([study_id], |r| r.get(0))
                .ctx(&p, "requeueing failed jobs")?;
            rows.collect::<Result<_, _>>()
                .ctx(&p, "requeueing failed jobs")?
        };
        let mut n = 0;
        for id in failed
            .iter()
            .filter(|id| ids.is_empty() || ids.iter().any(|x| id.starts_with(x.as_str())))
        {
            n += tx
                .execute(
                    "UPDATE jobs SET status = 'pending', attempts = 0 WHERE id = ?1",
                    [id],
                )
                .ctx(&p, "requeueing failed jobs")?;
        }
        tx.commit().ctx(&p, "requeueing failed jobs")?;
        tracing::info!(requeued = n, study = ?study, "failed jobs requeued");
        Ok(n)
    }

    /// Job counts of every study.
    pub fn status(&self) -> Result<Vec<StudyStatus>, StoreError> {
        let doing = "reading the status";
        let mut stmt = self
            .conn
            .prepare(
                "SELECT s.name, s.description, j.status, count(*), total(r.cpu_seconds) FROM studies s
                 JOIN study_jobs sj ON sj.study_id = s.id JOIN jobs j INDEXED BY jobs_key_status ON j.key = sj.job_key
                 LEFT JOIN results r ON r.job_key = j.key
                 GROUP BY s.id, j.status ORDER BY s.name",
            )
            .ctx(&self.path, doing)?;
        let rows = stmt
            .query_map([], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, i64>(3)?,
                    r.get::<_, f64>(4)?,
                ))
            })
            .ctx(&self.path, doing)?;
        let mut out: Vec<StudyStatus> = Vec::new();
        for row in rows {
            let (name, description, status, count, cpu) = row.ctx(&self.path, doing)?;
            if out.last().is_none_or(|s| s.name != name) {
                out.push(StudyStatus {
                    name,
                    description,
                    ..Default::default()
                });
            }
            let s = out.last_mut().expect("pushed");
            let c = count as u64;
            match JobStatus::parse(&status) {
                JobStatus::Pending => s.pending += c,
                JobStatus::Running => s.running += c,
                JobStatus::Done => {
                    s.done += c;
                    s.cpu_seconds_done += cpu;
                }
                JobStatus::Failed => s.failed += c,
            }
        }
        // studies without jobs
        for name in self.study_names()? {
            if !out.iter().any(|s| s.name == name) {
                out.push(StudyStatus {
                    name,
                    ..Default::default()
                });
            }
        }
        Ok(out)
    }

    /// The running jobs, as last reported.
    pub fn running_jobs(&self) -> Result<Vec<RunningJob>, StoreError> {
        let doing = "reading the running jobs";
        let t = now();
        let mut stmt = self
            .conn
            .prepare(&format!(
                "SELECT {JOB_COLUMNS}, j.attempts, j.progress_iteration, j.progress_eta_act, j.progress_at,
                        (SELECT s.name FROM study_jobs sj JOIN studies s ON s.id = sj.study_id WHERE sj.job_key = j.key ORDER BY s.name LIMIT 1),
                        coalesce(r.host || ':' || r.pid, '?')
                 FROM jobs j LEFT JOIN runners r ON r.id = j.runner_id
                 WHERE j.status = 'running' ORDER BY j.cost DESC, j.id"
            ))
            .ctx(&self.path, doing)?;
        let rows = stmt
            .query_map([], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, u32>(2)?,
                    r.get::<_, Option<i64>>(3)?,
                    r.get::<_, Option<f64>>(4)?,
                    r.get::<_, Option<f64>>(5)?,
                    r.get::<_, Option<String>>(6)?,
                    r.get::<_, String>(7)?,
                ))
            })
            .ctx(&self.path, doing)?;
        let mut out = Vec::new();
        for row in rows {
            let (id, canonical, attempts, it, eta, at, study, runner) =
                row.ctx(&self.path, doing)?;
            let params = self.decode_params(&id, &canonical)?;
            out.push(RunningJob {
                id,
                study: study.unwrap_or_default(),
                params,
                attempts,
                iteration: it.map(|i| i as u64),
                eta_act: eta,
                age_seconds: at.map(|a| t - a),
                runner,
            });
        }
        Ok(out)
    }

    /// The failed jobs of a study (or of all).
    pub fn failed_jobs(&self, study: Option<&str>) -> Result<Vec<FailedJob>, StoreError> {
        let study_id = study.map(|s| self.study_id(s)).transpose()?;
        let doing = "reading the failed jobs";
        let mut stmt = self
            .conn
            .prepare(&format!(
                "SELECT {JOB_COLUMNS}, coalesce(j.last_error, '') FROM jobs j WHERE j.status = 'failed'
                 AND (?1 IS NULL OR EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ?1 AND s.job_key = j.key))
                 ORDER BY j.id"
            ))
            .ctx(&self.path, doing)?;
        let rows = stmt
            .query_map([study_id], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                ))
            })
            .ctx(&self.path, doing)?;
        let mut out = Vec::new();
        for row in rows {
            let (id, canonical, error) = row.ctx(&self.path, doing)?;
            let params = self.decode_params(&id, &canonical)?;
            out.push(FailedJob { id, params, error });
        }
        Ok(out)
    }

    fn decode_params(&self, id: &str, canonical: &str) -> Result<JobParams, StoreError> {
        JobParams::from_canonical(canonical).map_err(|e| StoreError::Corrupt {
            path: self.path.clone(),
            job: id.into(),
            what: format!("unreadable canonical parameters: {e}"),
        })
    }

    /// The full id of the one job whose id starts with `prefix`.
    pub fn find_job(&self, prefix: &str) -> Result<String, StoreError> {
        let doing = "looking up a job";
        let clean: String = prefix
            .chars()
            .filter(char::is_ascii_hexdigit)
            .collect::<String>()
            .to_ascii_lowercase();
        let err = |what| StoreError::JobId {
            path: self.path.clone(),
            prefix: prefix.into(),
            what,
        };
        if clean.is_empty() || clean.len() != prefix.len() {
            return Err(err("no"));
        }
        let hi = format!("{clean}g");
        let mut stmt = self
            .conn
            .prepare("SELECT id FROM jobs WHERE id >= ?1 AND id < ?2 LIMIT 2")
            .ctx(&self.path, doing)?;
        let ids: Vec<String> = stmt
            .query_map([&clean, &hi], |r| r.get(0))
            .ctx(&self.path, doing)?
            .collect::<Result<_, _>>()
            .ctx(&self.path, doing)?;
        match ids.len() {
            0 => Err(err("no")),
            1 => Ok(ids.into_iter().next().expect("one")),
            _ => Err(err("more than one")),
        }
    }

    /// A finished job's packing (with its history), by full id.
    pub fn packing(&self, job: &str) -> Result<Packing, StoreError> {
        let doing = format!("reading the packing of job {job}");
        let blob: Option<Vec<u8>> = self
            .conn
            .query_row(
                "SELECT packing FROM packings WHERE job_key = (SELECT key FROM jobs WHERE id = ?1)",
                [job],
                |r| r.get(0),
            )
            .optional()
            .ctx(&self.path, &doing)?;
        let blob = blob.ok_or_else(|| StoreError::Corrupt {
            path: self.path.clone(),
            job: job.into(),
            what: "has no result (not finished)".into(),
        })?;
        let mut packing: Packing =
            postcard::from_bytes(&blob).map_err(|e| StoreError::Corrupt {
                path: self.path.clone(),
                job: job.into(),
                what: format!("unreadable packing: {e}"),
            })?;
        packing.history = self.history(job)?;
        Ok(packing)
    }

    /// A finished job's convergence history.
    pub fn history(&self, job: &str) -> Result<Vec<HistoryPoint>, StoreError> {
        let doing = format!("reading the history of job {job}");
        let mut stmt = self.conn.prepare("SELECT iteration, eta_nom, eta_act FROM histories WHERE job_key = (SELECT key FROM jobs WHERE id = ?1) ORDER BY idx").ctx(&self.path, &doing)?;
        let rows = stmt
            .query_map([job], |r| {
                Ok(HistoryPoint {
                    iteration: r.get::<_, i64>(0)? as u64,
                    eta_nom: r.get(1)?,
                    eta_act: r.get(2)?,
                })
            })
            .ctx(&self.path, &doing)?;
        rows.collect::<Result<_, _>>().ctx(&self.path, &doing)
    }

    /// Finished jobs, filtered like [`crate::query::query`] (study and conditions), in id order.
    pub fn results(&self, sel: &crate::query::Selection) -> Result<Vec<ResultRow>, StoreError> {
        let doing = "reading results";
        let (clause, args) = sel.sql(self)?;
        let sql = format!(
            "SELECT {JOB_COLUMNS}, r.phi, r.nematic_s, r.iterations, r.contraction_iterations, r.phi_contraction, r.converged,
                    r.cpu_seconds, r.wall_seconds, r.attempts, r.fbpack_version, r.host, r.started_at, r.finished_at, r.fbpack_commit
             FROM results r JOIN jobs j ON j.key = r.job_key WHERE {clause} ORDER BY j.id"
        );
        let mut stmt = self.conn.prepare(&sql).ctx(&self.path, doing)?;
        let rows = stmt
            .query_map(rusqlite::params_from_iter(args.iter()), |r| {
                let id: String = r.get(0)?;
                let canonical: String = r.get(1)?;
                let params = JobParams::from_canonical(&canonical).map_err(|e| {
                    rusqlite::Error::FromSqlConversionFailure(
                        1,
                        rusqlite::types::Type::Text,
                        Box::new(e),
                    )
                })?;
                Ok(ResultRow {
                    id,
                    params,
                    phi: r.get(2)?,
                    nematic_s: r.get(3)?,
                    iterations: r.get::<_, i64>(4)? as u64,
                    contraction_iterations: r.get::<_, i64>(5)? as u64,
                    phi_contraction: r.get(6)?,
                    converged: r.get(7)?,
                    cpu_seconds: r.get(8)?,
                    wall_seconds: r.get(9)?,
                    attempts: r.get(10)?,
                    fbpack_version: r.get(11)?,
                    host: r.get(12)?,
                    started_at: r.get(13)?,
                    finished_at: r.get(14)?,
                    fbpack_commit: r.get(15)?,
                })
            })
            .ctx(&self.path, doing)?;
        let out = rows.collect::<Result<Vec<_>, _>>().ctx(&self.path, doing)?;
        Ok(out)
    }
}

/// The database file and its WAL companions.
pub fn database_files(path: &Path) -> Vec<PathBuf> {
    let s = path.as_os_str().to_owned();
    let mut wal = s.clone();
    wal.push("-wal");
    let mut shm = s;
    shm.push("-shm");
    vec![path.to_path_buf(), PathBuf::from(wal), PathBuf::from(shm)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp() -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.sqlite");
        (dir, p)
    }

    #[test]
    fn migrating_twice_is_a_no_op() {
        let (_d, path) = tmp();
        let mut s = Store::open(&path).unwrap();
        assert_eq!(s.schema_version().unwrap(), SCHEMA_VERSION);
        assert_eq!(s.migrate().unwrap(), 0);
        let schema = |s: &Store| -> Vec<String> {
            let mut st = s
                .conn
                .prepare("SELECT sql FROM sqlite_master WHERE sql IS NOT NULL ORDER BY name")
                .unwrap();
            st.query_map([], |r| r.get(0))
                .unwrap()
                .collect::<Result<_, _>>()
                .unwrap()
        };
        let before = schema(&s);
        drop(s);
        let mut s = Store::open(&path).unwrap();
        assert_eq!(s.migrate().unwrap(), 0);
        assert_eq!(schema(&s), before);
        assert!(before.iter().any(|t| t.contains("CREATE TABLE results")));
    }

    #[test]
    fn a_fresh_database_applies_every_migration() {
        let (_d, path) = tmp();
        let conn = Connection::open(&path).unwrap();
        drop(conn);
        let s = Store::open(&path).unwrap();
        assert_eq!(s.schema_version().unwrap() as usize, MIGRATIONS.len());
    }

    #[test]
    fn a_newer_schema_is_refused() {
        let (_d, path) = tmp();
        drop(Store::open(&path).unwrap());
        let conn = Connection::open(&path).unwrap();
        conn.pragma_update(None, "user_version", SCHEMA_VERSION + 1)
            .unwrap();
        drop(conn);
        let e = Store::open(&path).unwrap_err();
        assert!(
            matches!(e, StoreError::TooNew { found, .. } if found == SCHEMA_VERSION + 1),
            "{e}"
        );
        assert!(e.to_string().contains("newer than this fbpack"), "{e}");
    }

    #[test]
    fn wal_mode_is_on() {
        let (_d, path) = tmp();
        let s = Store::open(&path).unwrap();
        let mode: String = s
            .conn
            .query_row("PRAGMA journal_mode", [], |r| r.get(0))
            .unwrap();
        assert_eq!(mode, "wal");
    }

    fn study(text: &str) -> (Study, Vec<JobSpec>) {
        let s = Study::parse(text, "t.toml").unwrap();
        let jobs = s.expand().unwrap();
        (s, jobs)
    }

    #[test]
    fn syncing_again_never_duplicates_and_widening_keeps_states() {
        let (_d, path) = tmp();
        let mut s = Store::open(&path).unwrap();
        let (st, jobs) = study("name = \"a\"\nn = 100\n[grid]\ngamma1 = [0.0, 1.0]\n");
        let id = s.sync_study(&st, &jobs).unwrap();
        assert_eq!(s.sync_study(&st, &jobs).unwrap(), id);
        let r = s.register_runner("h", std::process::id()).unwrap();
        let c = s.claim(id, r).unwrap().unwrap();
        assert_eq!(c.job.params.gamma1, 1.0, "costliest first");
        assert!(s.fail(&c.job.id, r, "boom").unwrap());
        let (wide, wjobs) = study("name = \"a\"\nn = 100\n[grid]\ngamma1 = [0.0, 1.0, 2.0]\n");
        assert_eq!(s.sync_study(&wide, &wjobs).unwrap(), id);
        let st = &s.status().unwrap()[0];
        assert_eq!((st.pending, st.failed, st.total()), (2, 1, 3));
        let count: i64 = s
            .conn
            .query_row("SELECT count(*) FROM jobs", [], |r| r.get(0))
            .unwrap();
        assert_eq!(count, 3);
        assert_eq!(s.retry(Some("a"), &[]).unwrap(), 1);
        assert_eq!(s.status().unwrap()[0].pending, 3);
    }

    #[test]
    fn a_claimed_job_is_not_claimed_again_and_dead_runners_are_reclaimed() {
        let (_d, path) = tmp();
        let mut a = Store::open(&path).unwrap();
        let mut b = Store::open(&path).unwrap();
        let (st, jobs) = study("name = \"a\"\nn = 100\nreplicas = 3\n");
        let id = a.sync_study(&st, &jobs).unwrap();
        let ra = a.register_runner(&host_name(), std::process::id()).unwrap();
        let rb = b.register_runner(&host_name(), std::process::id()).unwrap();
        let mut got = vec![];
        while let Some(c) = if got.len() % 2 == 0 {
            a.claim(id, ra).unwrap()
        } else {
            b.claim(id, rb).unwrap()
        } {
            got.push(c.job.id);
        }
        got.sort();
        got.dedup();
        assert_eq!(got.len(), 3);
        // live runners are left alone
        assert_eq!(a.reclaim_stale(Some(ra), 60.0).unwrap(), 0);
        // a runner whose heartbeat is old is gone
        b.conn
            .execute("UPDATE runners SET heartbeat_at = 0 WHERE id = ?1", [rb])
            .unwrap();
        assert_eq!(a.reclaim_stale(Some(ra), 60.0).unwrap(), 1);
        // a runner whose pid is dead is gone at once
        a.conn
            .execute("UPDATE runners SET pid = 999999999 WHERE id = ?1", [ra])
            .unwrap();
        assert_eq!(b.reclaim_stale(None, 60.0).unwrap(), 2);
        assert_eq!(a.claim(id, ra).unwrap().unwrap().attempt, 2);
    }

    #[test]
    fn cpu_by_setting_averages_the_replicas_of_each_setting() {
        let (_d, path) = tmp();
        let mut s = Store::open(&path).unwrap();
        let (st, jobs) =
            study("name = \"a\"\nn = 100\nreplicas = 3\n[grid]\ngamma1 = [0.0, 1.0]\n");
        s.sync_study(&st, &jobs).unwrap();
        // seeds 0 and 1 of γ = 0 took 2 s and 4 s, seed 0 of γ = 1 took 10 s
        let done = [(0.0, 0, 2.0), (0.0, 1, 4.0), (1.0, 0, 10.0)];
        for (g, seed, cpu) in done {
            let j = jobs
                .iter()
                .find(|j| j.params.gamma1 == g && j.params.seed == seed)
                .unwrap();
            s.conn
                .execute(
                    "INSERT INTO results (job_key, phi, iterations, contraction_iterations, \
                     phi_contraction, converged, cpu_seconds, wall_seconds, attempts, \
                     fbpack_version, host, started_at, finished_at) \
                     SELECT key, 0.6, 1, 1, 0.6, 1, ?2, 1, 1, 'v', 'h', 0, 0 FROM jobs WHERE id = ?1",
                    params![j.id, cpu],
                )
                .unwrap();
        }
        let by = s.cpu_by_setting().unwrap();
        assert_eq!(by.len(), 2);
        let key = |g: f64, seed: u64| {
            let j = jobs
                .iter()
                .find(|j| j.params.gamma1 == g && j.params.seed == seed)
                .unwrap();
            setting_key(&j.params)
        };
        // the pending seed 2 finds its replicas' mean
        assert_eq!(by[&key(0.0, 2)], (3.0, 2));
        assert_eq!(by[&key(1.0, 2)], (10.0, 1));
        assert_ne!(key(0.0, 2), key(1.0, 2));
    }

    #[test]
    fn pid_liveness() {
        if Path::new("/proc/self/stat").exists() {
            assert_eq!(pid_alive(std::process::id()), Some(true));
            assert_eq!(pid_alive(999_999_999), Some(false));
        }
    }
}
