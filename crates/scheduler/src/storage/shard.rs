//! Shards: one SQLite file per cluster task, and their idempotent merge into the main
//! database.
//!
//! SQLite must never be written by several hosts at once (WAL mode needs shared memory,
//! which a network filesystem does not give), so a study run on a cluster is split:
//! [`create_shards`] writes, on the submitting host, one shard file per task — made with
//! the same migrations as any database ([`Store::open`]), holding the study, the task's
//! jobs (pending) and their latest checkpoints copied from the main database. Each task
//! then runs the ordinary worker pool ([`crate::exec::pool::run`]) on its own shard and never
//! opens the main database. [`merge_shard`] folds a shard back, in one transaction:
//!
//! - a finished job's result, packing and history are inserted if the main database has
//!   no result for it (so a job never gets two), its checkpoint dropped, its state `done`;
//! - an unfinished job's checkpoint replaces the main one only if it is further on, so the
//!   next submission resumes from it;
//! - a failed job is marked failed (with its message) only if it is pending in the main
//!   database and does not already carry that message, so merging again after
//!   `fbpack retry` does not undo the retry.
//!
//! Every rule compares before it writes, so merging a shard twice changes nothing.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use rusqlite::{params, OptionalExtension, Transaction, TransactionBehavior};
use serde::{Deserialize, Serialize};

use crate::storage::store::{
    read_history, sqlite_error, write_checkpoint, write_history, Checkpoint, JobStatus, Store,
    StoreError,
};
use crate::study::job::JobSpec;
use crate::study::sweep::Study;

/// The file of one submission that describes it (in its directory, beside the shards).
pub const SUBMISSION_FILE: &str = "submission.json";

/// A cluster submission: which study, how many tasks, and the Slurm job ids once known.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Submission {
    /// The study's name.
    pub study: String,
    /// The main database (as given to `fbpack submit`, made absolute).
    pub db: PathBuf,
    /// Number of array tasks (= shard files `task-0.sqlite` … `task-{tasks-1}.sqlite`).
    pub tasks: usize,
    /// Jobs per task, in task order (full ids).
    pub jobs: Vec<Vec<String>>,
    /// When the shards were written (unix seconds).
    pub created_at: f64,
    /// The Slurm job id of the array, once submitted.
    pub array_job: Option<String>,
    /// The Slurm job id of the dependent merge job, once submitted.
    pub merge_job: Option<String>,
}

impl Submission {
    /// Reads `dir/submission.json`.
    pub fn load(dir: &Path) -> Result<Submission, ShardError> {
        let path = dir.join(SUBMISSION_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| ShardError::Io {
            path: path.clone(),
            doing: "reading the submission",
            source: e,
        })?;
        serde_json::from_str(&text).map_err(|e| ShardError::Format {
            path,
            what: e.to_string(),
        })
    }

    /// Writes `dir/submission.json` (through a temporary file and a rename).
    pub fn save(&self, dir: &Path) -> Result<(), ShardError> {
        let path = dir.join(SUBMISSION_FILE);
        let tmp = dir.join(format!("{SUBMISSION_FILE}.tmp"));
        let text = serde_json::to_string_pretty(self).expect("a submission serialises");
        std::fs::write(&tmp, text + "\n")
            .and_then(|()| std::fs::rename(&tmp, &path))
            .map_err(|e| ShardError::Io {
                path,
                doing: "writing the submission",
                source: e,
            })
    }
}

/// Why creating or merging shards failed; each variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ShardError {
    /// A store operation on the main database or a shard.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A file or directory could not be read or written.
    #[error("{}: {doing}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// What was being done.
        doing: &'static str,
        /// The cause.
        source: std::io::Error,
    },
    /// A file is not what it should be.
    #[error("{}: {what}", path.display())]
    Format {
        /// The path.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
}

/// The shard file of task `index` in a submission directory.
pub fn shard_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(format!("task-{index}.sqlite"))
}

/// The submission directories under a shard root (those holding a `submission.json`),
/// oldest first (their names start with the creation time).
pub fn submissions(root: &Path) -> Result<Vec<PathBuf>, ShardError> {
    if !root.exists() {
        return Ok(Vec::new());
    }
    let io = |e| ShardError::Io {
        path: root.to_path_buf(),
        doing: "listing submissions",
        source: e,
    };
    let mut out = Vec::new();
    for entry in std::fs::read_dir(root).map_err(io)? {
        let p = entry.map_err(io)?.path();
        if p.join(SUBMISSION_FILE).is_file() {
            out.push(p);
        }
    }
    out.sort();
    Ok(out)
}

/// Splits jobs into at most `tasks` non-empty groups of about equal total cost: costliest
/// job first, each to the group with the least cost so far (ties: the lower index). The
/// result depends only on the jobs' costs and ids.
pub fn split(jobs: &[JobSpec], tasks: usize) -> Vec<Vec<JobSpec>> {
    let tasks = tasks.clamp(1, jobs.len().max(1));
    let mut sorted: Vec<&JobSpec> = jobs.iter().collect();
    sorted.sort_by(|a, b| {
        b.params
            .cost()
            .total_cmp(&a.params.cost())
            .then_with(|| a.id.cmp(&b.id))
    });
    let mut groups: Vec<(f64, Vec<JobSpec>)> = vec![(0.0, Vec::new()); tasks];
    for j in sorted {
        let k = (0..tasks)
            .min_by(|&a, &b| groups[a].0.total_cmp(&groups[b].0).then(a.cmp(&b)))
            .expect("at least one task");
        groups[k].0 += j.params.cost();
        groups[k].1.push(j.clone());
    }
    groups
        .into_iter()
        .map(|(_, g)| g)
        .filter(|g| !g.is_empty())
        .collect()
}

/// Writes one shard per group into `dir` (which must not hold shards yet): the study,
/// the group's jobs as pending, and — copied from `main` — each job's attempts, first
/// start and latest checkpoint. Returns the shard paths.
pub fn create_shards(
    main: &Store,
    study: &Study,
    groups: &[Vec<JobSpec>],
    dir: &Path,
) -> Result<Vec<PathBuf>, ShardError> {
    std::fs::create_dir_all(dir).map_err(|e| ShardError::Io {
        path: dir.to_path_buf(),
        doing: "creating the shard directory",
        source: e,
    })?;
    let mut paths = Vec::new();
    for (index, group) in groups.iter().enumerate() {
        let path = shard_path(dir, index);
        if path.exists() {
            return Err(ShardError::Format {
                path,
                what: "a shard already exists here (a submission directory is written once)".into(),
            });
        }
        let mut shard = Store::open(&path)?;
        shard.sync_study(study, group)?;
        copy_progress(main, &shard, group)?;
        paths.push(path);
    }
    Ok(paths)
}

/// Copies attempts, first start and checkpoint of `jobs` from `main` into `shard`.
fn copy_progress(main: &Store, shard: &Store, jobs: &[JobSpec]) -> Result<(), ShardError> {
    let doing = "copying checkpoints into the shard";
    let sp = shard.path().to_string();
    let mp = main.path().to_string();
    let tx = Transaction::new_unchecked(shard.conn(), TransactionBehavior::Immediate)
        .map_err(|e| sqlite(&sp, doing, e))?;
    let mut read_job = main
        .conn()
        .prepare("SELECT key, attempts, first_started_at FROM jobs WHERE id = ?1")
        .map_err(|e| sqlite(&mp, doing, e))?;
    let mut read_cp = main
        .conn()
        .prepare(&format!(
            "SELECT {CHECKPOINT_COLUMNS} FROM checkpoints WHERE job_key = ?1"
        ))
        .map_err(|e| sqlite(&mp, doing, e))?;
    for j in jobs {
        let Some((key, attempts, first)) = read_job
            .query_row([&j.id], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, i64>(1)?,
                    r.get::<_, Option<f64>>(2)?,
                ))
            })
            .optional()
            .map_err(|e| sqlite(&mp, doing, e))?
        else {
            continue;
        };
        tx.execute(
            "UPDATE jobs SET attempts = ?2, first_started_at = ?3 WHERE id = ?1",
            params![j.id, attempts, first],
        )
        .map_err(|e| sqlite(&sp, doing, e))?;
        let cp = read_cp
            .query_row([key], checkpoint_row)
            .optional()
            .map_err(|e| sqlite(&mp, doing, e))?;
        if let Some((cp, saved_at)) = cp {
            write_checkpoint(&tx, &j.id, &cp, saved_at).map_err(|e| sqlite(&sp, doing, e))?;
        }
    }
    tx.commit().map_err(|e| sqlite(&sp, doing, e))
}

/// An SQLite error of database `path` while `doing`, as a shard error.
fn sqlite(path: &str, doing: &str, source: rusqlite::Error) -> ShardError {
    ShardError::Store(sqlite_error(path, doing)(source))
}

/// The columns of `checkpoints` that [`checkpoint_row`] reads.
const CHECKPOINT_COLUMNS: &str = "iteration, snapshot, cpu_seconds, wall_seconds, saved_at";

/// A checkpoint and when it was saved, from a row of [`CHECKPOINT_COLUMNS`].
fn checkpoint_row(r: &rusqlite::Row<'_>) -> rusqlite::Result<(Checkpoint, f64)> {
    Ok((
        Checkpoint {
            iteration: r.get::<_, i64>(0)? as u64,
            snapshot: r.get(1)?,
            cpu_seconds: r.get(2)?,
            wall_seconds: r.get(3)?,
        },
        r.get(4)?,
    ))
}

/// What merging one shard changed in the main database.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MergeReport {
    /// Results inserted (jobs that became done).
    pub results: u64,
    /// Results the main database already had (left as they were).
    pub already_done: u64,
    /// Checkpoints carried over (further on than the main database's).
    pub checkpoints: u64,
    /// Failures carried over.
    pub failed: u64,
    /// Jobs of the shard still unfinished and without a newer checkpoint.
    pub unfinished: u64,
}

impl MergeReport {
    /// Adds another report's counts.
    pub fn add(&mut self, o: &MergeReport) {
        self.results += o.results;
        self.already_done += o.already_done;
        self.checkpoints += o.checkpoints;
        self.failed += o.failed;
        self.unfinished += o.unfinished;
    }

    /// Whether the merge wrote anything.
    pub fn changed(&self) -> bool {
        self.results + self.checkpoints + self.failed > 0
    }
}

struct ShardJob {
    key: i64,
    id: String,
    status: JobStatus,
    attempts: i64,
    last_error: Option<String>,
    first_started_at: Option<f64>,
}

/// Folds one shard into the main database, in one transaction (see the module doc for
/// the rules). The shard is opened read-only; a job of the shard the main database does
/// not know is an error (shards are made from the main database).
pub fn merge_shard(main: &mut Store, shard_path: &Path) -> Result<MergeReport, ShardError> {
    let shard = Store::open_read_only(shard_path)?.ok_or_else(|| ShardError::Format {
        path: shard_path.to_path_buf(),
        what: "not a shard of this fbpack's schema (missing, or another schema version)".into(),
    })?;
    let sp = shard.path().to_string();
    let mp = main.path().to_string();
    let doing = format!("merging shard {sp}");
    let jobs: Vec<ShardJob> = {
        let mut stmt = shard
            .conn()
            .prepare("SELECT key, id, status, attempts, last_error, first_started_at FROM jobs ORDER BY id")
            .map_err(|e| sqlite(&sp, &doing, e))?;
        let rows = stmt
            .query_map([], |r| {
                Ok(ShardJob {
                    key: r.get(0)?,
                    id: r.get(1)?,
                    status: JobStatus::parse(&r.get::<_, String>(2)?),
                    attempts: r.get(3)?,
                    last_error: r.get(4)?,
                    first_started_at: r.get(5)?,
                })
            })
            .map_err(|e| sqlite(&sp, &doing, e))?;
        rows.collect::<Result<_, _>>()
            .map_err(|e| sqlite(&sp, &doing, e))?
    };
    let tx = Transaction::new_unchecked(main.conn(), TransactionBehavior::Immediate)
        .map_err(|e| sqlite(&mp, &doing, e))?;
    let mut report = MergeReport::default();
    let s = shard.conn();
    for j in &jobs {
        let main_row: Option<(i64, String, Option<String>, bool)> = tx
            .query_row(
                "SELECT key, status, last_error, EXISTS (SELECT 1 FROM results r WHERE r.job_key = jobs.key) FROM jobs WHERE id = ?1",
                [&j.id],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)),
            )
            .optional()
            .map_err(|e| sqlite(&mp, &doing, e))?;
        let Some((mkey, mstatus, merror, has_result)) = main_row else {
            return Err(ShardError::Format {
                path: shard_path.to_path_buf(),
                what: format!("job {} is not in the main database {mp}", j.id),
            });
        };
        let mstatus = JobStatus::parse(&mstatus);
        let e = |err| sqlite(&mp, &doing, err);
        let es = |err| sqlite(&sp, &doing, err);
        match j.status {
            JobStatus::Done if has_result => report.already_done += 1,
            JobStatus::Done => {
                let n = insert_result(&tx, s, mkey, j.key).map_err(e)?;
                if n != 1 {
                    return Err(ShardError::Format {
                        path: shard_path.to_path_buf(),
                        what: format!("job {} is done but has no result", j.id),
                    });
                }
                let blob: Vec<u8> = s
                    .query_row(
                        "SELECT packing FROM packings WHERE job_key = ?1",
                        [j.key],
                        |r| r.get(0),
                    )
                    .map_err(es)?;
                tx.execute(
                    "INSERT OR REPLACE INTO packings (job_key, packing) VALUES (?1, ?2)",
                    params![mkey, blob],
                )
                .map_err(e)?;
                let history = read_history(s, &j.id).map_err(es)?;
                write_history(&tx, &j.id, &history).map_err(e)?;
                tx.execute("DELETE FROM checkpoints WHERE job_key = ?1", [mkey])
                    .map_err(e)?;
                tx.execute(
                    "UPDATE jobs SET status = 'done', runner_id = NULL, last_error = NULL,
                     attempts = max(attempts, ?2), first_started_at = coalesce(first_started_at, ?3)
                     WHERE key = ?1",
                    params![mkey, j.attempts, j.first_started_at],
                )
                .map_err(e)?;
                report.results += 1;
            }
            _ if mstatus == JobStatus::Done || has_result => report.already_done += 1,
            JobStatus::Failed => {
                if mstatus == JobStatus::Pending && merror != j.last_error {
                    tx.execute(
                        "UPDATE jobs SET status = 'failed', last_error = ?2, attempts = max(attempts, ?3) WHERE key = ?1",
                        params![mkey, j.last_error, j.attempts],
                    )
                    .map_err(e)?;
                    tx.execute("DELETE FROM checkpoints WHERE job_key = ?1", [mkey])
                        .map_err(e)?;
                    report.failed += 1;
                } else {
                    report.unfinished += 1;
                }
            }
            JobStatus::Pending | JobStatus::Running => {
                let cp = s
                    .query_row(
                        &format!("SELECT {CHECKPOINT_COLUMNS} FROM checkpoints WHERE job_key = ?1"),
                        [j.key],
                        checkpoint_row,
                    )
                    .optional()
                    .map_err(es)?;
                let main_it: Option<i64> = tx
                    .query_row(
                        "SELECT iteration FROM checkpoints WHERE job_key = ?1",
                        [mkey],
                        |r| r.get(0),
                    )
                    .optional()
                    .map_err(e)?;
                match cp {
                    Some((cp, saved_at))
                        if mstatus != JobStatus::Failed
                            && main_it.is_none_or(|m| m < cp.iteration as i64) =>
                    {
                        write_checkpoint(&tx, &j.id, &cp, saved_at).map_err(e)?;
                        tx.execute(
                            "UPDATE jobs SET attempts = max(attempts, ?2), first_started_at = coalesce(first_started_at, ?3) WHERE key = ?1",
                            params![mkey, j.attempts, j.first_started_at],
                        )
                        .map_err(e)?;
                        report.checkpoints += 1;
                    }
                    _ => report.unfinished += 1,
                }
            }
        }
    }
    tx.commit().map_err(|e| sqlite(&mp, &doing, e))?;
    tracing::info!(
        shard = %sp,
        results = report.results,
        already_done = report.already_done,
        checkpoints = report.checkpoints,
        failed = report.failed,
        unfinished = report.unfinished,
        "shard merged"
    );
    Ok(report)
}

/// Copies one result row from the shard into the main database under the main job key;
/// returns the rows inserted (0: the shard has no result for that job).
fn insert_result(
    tx: &Transaction<'_>,
    shard: &rusqlite::Connection,
    main_key: i64,
    shard_key: i64,
) -> rusqlite::Result<usize> {
    let row = shard
        .query_row(
            "SELECT phi, nematic_s, iterations, contraction_iterations, phi_contraction, converged,
             cpu_seconds, wall_seconds, attempts, fbpack_version, host, started_at, finished_at, fbpack_commit
             FROM results WHERE job_key = ?1",
            [shard_key],
            |r| {
                Ok((
                    r.get::<_, f64>(0)?,
                    r.get::<_, Option<f64>>(1)?,
                    r.get::<_, i64>(2)?,
                    r.get::<_, i64>(3)?,
                    r.get::<_, f64>(4)?,
                    r.get::<_, i64>(5)?,
                    r.get::<_, f64>(6)?,
                    r.get::<_, f64>(7)?,
                    r.get::<_, i64>(8)?,
                    r.get::<_, String>(9)?,
                    r.get::<_, String>(10)?,
                    r.get::<_, f64>(11)?,
                    r.get::<_, f64>(12)?,
                    r.get::<_, Option<String>>(13)?,
                ))
            },
        )
        .optional()?;
    let Some(r) = row else { return Ok(0) };
    tx.execute(
        "INSERT INTO results (job_key, phi, nematic_s, iterations, contraction_iterations, phi_contraction, converged,
         cpu_seconds, wall_seconds, attempts, fbpack_version, host, started_at, finished_at, fbpack_commit)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)",
        params![main_key, r.0, r.1, r.2, r.3, r.4, r.5, r.6, r.7, r.8, r.9, r.10, r.11, r.12, r.13],
    )
}

/// Merges every shard of a submission directory; returns the summed report and the
/// report of each shard (by path). Shards not written yet are skipped.
pub fn merge_submission(
    main: &mut Store,
    dir: &Path,
) -> Result<(MergeReport, Vec<(PathBuf, MergeReport)>), ShardError> {
    let sub = Submission::load(dir)?;
    let mut total = MergeReport::default();
    let mut each = Vec::new();
    for index in 0..sub.tasks {
        let path = shard_path(dir, index);
        if !path.exists() {
            continue;
        }
        let r = merge_shard(main, &path)?;
        total.add(&r);
        each.push((path, r));
    }
    Ok((total, each))
}

/// The job ids of a submission's shards that are not done there (for excluding jobs of a
/// submission still queued or running from a new one).
pub fn jobs_of(sub: &Submission) -> HashMap<String, usize> {
    let mut out = HashMap::new();
    for (task, ids) in sub.jobs.iter().enumerate() {
        for id in ids {
            out.insert(id.clone(), task);
        }
    }
    out
}
