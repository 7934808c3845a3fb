//! Read-only views of a database for a page that watches a study while it runs (`fbpack
//! serve`): a study's jobs with their state, progress and result ([`study_jobs`]), one job
//! in full ([`job_detail`]), and the CPU seconds still to run ([`Estimate`]).
//!
//! Nothing here writes; every function reads through one statement (one read transaction
//! in WAL mode), so it sees a consistent state while `fbpack run` workers write.

use rusqlite::types::Value as SqlValue;
use rusqlite::OptionalExtension;

use crate::exec::forecast::Estimator;
use crate::storage::store::{
    decode_params, now, JobStatus, ResultRow, Store, StoreError, RESULT_COLUMNS,
};
use crate::study::job::JobParams;

/// One job of a study, as the database holds it now.
#[derive(Clone, Debug, PartialEq)]
pub struct JobSummary {
    /// Job id (SHA-256 hex).
    pub id: String,
    /// Its parameters.
    pub params: JobParams,
    /// Its state.
    pub status: JobStatus,
    /// Claims so far.
    pub attempts: u32,
    /// Last reported iteration (while running; the final one once done).
    pub iteration: Option<u64>,
    /// Last reported actual density η_act (while running).
    pub eta_act: Option<f64>,
    /// Seconds since the last report.
    pub age_seconds: Option<f64>,
    /// φ of the finished packing.
    pub phi: Option<f64>,
    /// S of the finished packing (rods).
    pub nematic_s: Option<f64>,
    /// CPU seconds: of the result once done, else up to the latest checkpoint.
    pub cpu_seconds: Option<f64>,
    /// The failure message of a failed job.
    pub error: Option<String>,
    /// `host:pid` of the runner holding a running job.
    pub runner: Option<String>,
}

/// One job in full: its summary, the studies it belongs to and its result.
#[derive(Clone, Debug, PartialEq)]
pub struct JobDetail {
    /// State, progress and the main numbers.
    pub summary: JobSummary,
    /// Canonical JSON of its parameters (what its id hashes).
    pub canonical: String,
    /// The studies that hold it, by name.
    pub studies: Vec<String>,
    /// Its result, once done.
    pub result: Option<ResultRow>,
}

const SUMMARY_SELECT: &str = "SELECT j.id, j.canonical, j.status, j.attempts, j.last_error,
        j.progress_iteration, j.progress_eta_act, j.progress_at,
        r.phi, r.nematic_s, coalesce(r.cpu_seconds, c.cpu_seconds),
        CASE WHEN j.status = 'running' THEN rn.host || ':' || rn.pid END
    FROM jobs j
    LEFT JOIN results r ON r.job_key = j.key
    LEFT JOIN checkpoints c ON c.job_key = j.key
    LEFT JOIN runners rn ON rn.id = j.runner_id";

fn summaries(
    store: &Store,
    clause: &str,
    args: &[SqlValue],
    doing: &str,
) -> Result<Vec<(JobSummary, String)>, StoreError> {
    let ctx = store.sql_err(doing);
    let t = now();
    let mut stmt = store
        .conn()
        .prepare_cached(&format!("{SUMMARY_SELECT} WHERE {clause} ORDER BY j.id"))
        .map_err(&ctx)?;
    let rows = stmt
        .query_map(rusqlite::params_from_iter(args.iter()), |r| {
            Ok((
                r.get::<_, String>(0)?,
                r.get::<_, String>(1)?,
                r.get::<_, String>(2)?,
                r.get::<_, u32>(3)?,
                r.get::<_, Option<String>>(4)?,
                r.get::<_, Option<i64>>(5)?,
                r.get::<_, Option<f64>>(6)?,
                r.get::<_, Option<f64>>(7)?,
                r.get::<_, Option<f64>>(8)?,
                r.get::<_, Option<f64>>(9)?,
                r.get::<_, Option<f64>>(10)?,
                r.get::<_, Option<String>>(11)?,
            ))
        })
        .map_err(&ctx)?;
    let mut out = Vec::new();
    for row in rows {
        let (id, canonical, status, attempts, error, it, eta, at, phi, s, cpu, runner) =
            row.map_err(&ctx)?;
        let params = decode_params(store.path(), &id, &canonical)?;
        let status = JobStatus::parse(&status);
        out.push((
            JobSummary {
                id,
                params,
                status,
                attempts,
                iteration: it.map(|i| i as u64),
                eta_act: eta,
                age_seconds: at.map(|a| (t - a).max(0.0)),
                phi,
                nematic_s: s,
                cpu_seconds: cpu,
                error: error.filter(|_| status == JobStatus::Failed),
                runner,
            },
            canonical,
        ));
    }
    Ok(out)
}

/// Every job of study `study`, in id order (an unknown name is [`StoreError::NoStudy`]).
pub fn study_jobs(store: &Store, study: &str) -> Result<Vec<JobSummary>, StoreError> {
    let id = store.study_id(study)?;
    let rows = summaries(
        store,
        "EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ?1 AND s.job_key = j.key)",
        &[SqlValue::Integer(id)],
        &format!("reading the jobs of study `{study}`"),
    )?;
    Ok(rows.into_iter().map(|(s, _)| s).collect())
}

/// The pending and running jobs of study `study`, in id order: what is left to run.
pub fn unfinished_jobs(store: &Store, study: &str) -> Result<Vec<JobSummary>, StoreError> {
    let id = store.study_id(study)?;
    let rows = summaries(
        store,
        "j.status IN ('pending', 'running')
         AND EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ?1 AND s.job_key = j.key)",
        &[SqlValue::Integer(id)],
        &format!("reading the unfinished jobs of study `{study}`"),
    )?;
    Ok(rows.into_iter().map(|(s, _)| s).collect())
}

/// The job with full id `id` (find it from a prefix with [`Store::find_job`]).
pub fn job_detail(store: &Store, id: &str) -> Result<JobDetail, StoreError> {
    let doing = format!("reading job {id}");
    let ctx = store.sql_err(&doing);
    let (summary, canonical) = summaries(store, "j.id = ?1", &[SqlValue::Text(id.into())], &doing)?
        .into_iter()
        .next()
        .ok_or_else(|| StoreError::JobId {
            path: store.path().to_string(),
            prefix: id.into(),
            what: "no",
        })?;
    let studies: Vec<String> = {
        let mut stmt = store
            .conn()
            .prepare_cached(
                "SELECT s.name FROM studies s JOIN study_jobs sj ON sj.study_id = s.id
                 JOIN jobs j ON j.key = sj.job_key WHERE j.id = ?1 ORDER BY s.name",
            )
            .map_err(&ctx)?;
        let rows = stmt.query_map([id], |r| r.get(0)).map_err(&ctx)?;
        rows.collect::<Result<_, _>>().map_err(&ctx)?
    };
    let result = store
        .conn()
        .prepare_cached(&format!(
            "SELECT {RESULT_COLUMNS} FROM results r JOIN jobs j ON j.key = r.job_key WHERE j.id = ?1"
        ))
        .map_err(&ctx)?
        .query_row([id], |r| {
            ResultRow::from_row(id.to_string(), summary.params.clone(), r, 0)
        })
        .optional()
        .map_err(&ctx)?;
    Ok(JobDetail {
        summary,
        canonical,
        studies,
        result,
    })
}

/// The CPU seconds still to run, by the rule of `fbpack run --dry-run`
/// ([`crate::exec::forecast::Estimator`]).
#[derive(Clone, Debug)]
pub struct Estimate(Estimator);

impl Estimate {
    /// Calibrates on the finished jobs of the database.
    pub fn load(store: &Store) -> Result<Estimate, StoreError> {
        Estimator::load(Some(store)).map(Estimate)
    }

    /// The estimated CPU seconds of a job with these parameters.
    pub fn of(&self, p: &JobParams) -> f64 {
        self.0.of(p).0
    }

    /// The CPU seconds still to run of these jobs: the estimate of each pending job, and
    /// of each running one less what its latest checkpoint has spent (at least 0).
    pub fn remaining(&self, jobs: &[JobSummary]) -> f64 {
        jobs.iter()
            .map(|j| match j.status {
                JobStatus::Pending => self.of(&j.params),
                JobStatus::Running => (self.of(&j.params) - j.cpu_seconds.unwrap_or(0.0)).max(0.0),
                JobStatus::Done | JobStatus::Failed => 0.0,
            })
            .sum()
    }
}
