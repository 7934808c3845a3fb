//! Status reports: job counts per study, the running and the failed jobs, and finding a
//! job by an id prefix.

use super::connection::{decode_params, Store, JOB_COLUMNS};
use super::error::{Ctx, StoreError};
use super::host::now;
use super::lifecycle::JobStatus;
use crate::study::job::JobParams;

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

impl Store {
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
                Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?))
            })
            .ctx(&self.path, doing)?;
        let mut out: Vec<StudyStatus> = Vec::new();
        for row in rows {
            let (name, description, status, count, cpu): (String, String, String, i64, f64) =
                row.ctx(&self.path, doing)?;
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
                let job: (String, String, u32) = (r.get(0)?, r.get(1)?, r.get(2)?);
                let progress: (Option<i64>, Option<f64>, Option<f64>) =
                    (r.get(3)?, r.get(4)?, r.get(5)?);
                let study_and_runner: (Option<String>, String) = (r.get(6)?, r.get(7)?);
                Ok((job, progress, study_and_runner))
            })
            .ctx(&self.path, doing)?;
        let mut out = Vec::new();
        for row in rows {
            let ((id, canonical, attempts), (it, eta, at), (study, runner)) =
                row.ctx(&self.path, doing)?;
            let params = decode_params(&self.path, &id, &canonical)?;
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
            let params = decode_params(&self.path, &id, &canonical)?;
            out.push(FailedJob { id, params, error });
        }
        Ok(out)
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
}
