//! The job lifecycle: a pending job is claimed by a runner, checkpointed while it runs,
//! and then finished, failed or released; failed jobs are retried.

use fbpack_kernel::Packing;
use rusqlite::{params, Connection, OptionalExtension, Transaction};

use super::connection::{decode_params, Store, JOB_COLUMNS};
use super::error::{Ctx, StoreError};
use super::host::now;
use super::results::write_history;
use crate::study::job::JobSpec;

/// The git commit (short hash) of this build, written beside every result it computes
/// (`unknown` for a build outside a git checkout).
pub const FBPACK_COMMIT: &str = env!("FBPACK_COMMIT");

/// A job claimed more often than this (its process died every time) is failed.
pub const MAX_ATTEMPTS: u32 = 25;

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

    /// The state stored as `s` in `jobs.status` (an unknown text reads as pending).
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

impl Store {
    /// Claims the costliest pending job of a study for `runner`, in one transaction.
    /// `None` when no job is pending. A job already claimed [`MAX_ATTEMPTS`] times is
    /// failed instead (its process died every time).
    pub fn claim(&mut self, study: i64, runner: i64) -> Result<Option<Claim>, StoreError> {
        let p = self.path.clone();
        let doing = "claiming a job";
        let tx = self.begin(doing)?;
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
            let params = decode_params(&p, &id, &canonical)?;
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
        self.if_held(
            &format!("saving a checkpoint of job {job}"),
            |tx| tx.execute(
                "UPDATE jobs SET progress_iteration = ?3, progress_at = ?4 WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                params![job, runner, cp.iteration as i64, now()],
            ),
            |tx| write_checkpoint(tx, job, cp, now()),
        )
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
        let blob =
            crate::storage::blob::encode_packing(&packing).map_err(|e| StoreError::Corrupt {
                path: p.clone(),
                job: job.into(),
                what: format!("cannot encode the packing: {e}"),
            })?;
        self.if_held(
            &doing,
            |tx| tx.execute(
                "UPDATE jobs SET status = 'done', runner_id = NULL, last_error = NULL, progress_iteration = ?3, progress_at = ?4
             WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                params![job, runner, packing.iterations as i64, now()],
            ),
            |tx| {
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
                )?;
                tx.execute(
                    "INSERT OR REPLACE INTO packings (job_key, packing) VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2)",
                    params![job, blob],
                )?;
                write_history(tx, job, &history)?;
                drop_checkpoint(tx, job)
            },
        )
    }

    /// Records a job as failed with its message (its checkpoint is dropped: a retry
    /// starts afresh), if `runner` still holds it.
    pub fn fail(&mut self, job: &str, runner: i64, message: &str) -> Result<bool, StoreError> {
        self.if_held(
            &format!("recording the failure of job {job}"),
            |tx| tx.execute(
                "UPDATE jobs SET status = 'failed', runner_id = NULL, last_error = ?3 WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                params![job, runner, message],
            ),
            |tx| drop_checkpoint(tx, job),
        )
    }

    /// Runs `update`, a statement on one job that changes it only while its runner holds
    /// it, in one transaction, and then `then` in the same transaction if it changed it;
    /// returns whether it did.
    fn if_held(
        &mut self,
        doing: &str,
        update: impl FnOnce(&Transaction<'_>) -> rusqlite::Result<usize>,
        then: impl FnOnce(&Transaction<'_>) -> rusqlite::Result<()>,
    ) -> Result<bool, StoreError> {
        let p = self.path.clone();
        let tx = self.begin(doing)?;
        let held = update(&tx).ctx(&p, doing)? == 1;
        if held {
            then(&tx).ctx(&p, doing)?;
        }
        tx.commit().ctx(&p, doing)?;
        Ok(held)
    }

    /// Requeues failed jobs: of one study (or all), and only those whose id starts with
    /// one of `ids` (or all). Returns how many.
    pub fn retry(&mut self, study: Option<&str>, ids: &[String]) -> Result<usize, StoreError> {
        let study_id = study.map(|s| self.study_id(s)).transpose()?;
        let p = self.path.clone();
        let tx = self.begin("requeueing failed jobs")?;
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
}

/// Drops the checkpoint of job `job` (by full id).
fn drop_checkpoint(tx: &Connection, job: &str) -> rusqlite::Result<()> {
    tx.execute(
        "DELETE FROM checkpoints WHERE job_key = (SELECT key FROM jobs WHERE id = ?1)",
        [job],
    )?;
    Ok(())
}

/// Writes (or replaces) the checkpoint of job `job` (by full id), saved at `saved_at`.
pub(crate) fn write_checkpoint(
    tx: &Connection,
    job: &str,
    cp: &Checkpoint,
    saved_at: f64,
) -> rusqlite::Result<()> {
    tx.execute(
        "INSERT OR REPLACE INTO checkpoints (job_key, iteration, snapshot, cpu_seconds, wall_seconds, saved_at)
         VALUES ((SELECT key FROM jobs WHERE id = ?1), ?2, ?3, ?4, ?5, ?6)",
        params![job, cp.iteration as i64, cp.snapshot, cp.cpu_seconds, cp.wall_seconds, saved_at],
    )?;
    Ok(())
}
