//! What a study's jobs are expected to cost, before they run: `fbpack run --dry-run`'s
//! plan, and the weights of `fbpack run`'s progress bar.
//!
//! A job's estimate is the mean CPU seconds of the finished replicas of its setting where
//! the database has any; else `N · n_tau · (1 + γ)` ([`JobParams::cost`]) at the
//! database's calibration (the finished jobs' CPU seconds per cost unit), or at the
//! built-in [`COST_SECONDS_PER_UNIT`] for a database without finished jobs.

use std::collections::HashMap;

use crate::storage::store::{JobStatus, Store, StoreError};
use crate::study::job::{setting_key, JobParams, JobSpec, COST_SECONDS_PER_UNIT};

/// Estimates the CPU seconds of jobs.
#[derive(Clone, Debug)]
pub struct Estimator {
    per_unit: f64,
    calibrated: bool,
    by_setting: HashMap<String, (f64, u64)>,
}

impl Estimator {
    /// The estimator of a database (`None`: no database, the built-in calibration).
    pub fn load(store: Option<&Store>) -> Result<Estimator, StoreError> {
        let calibrated = match store {
            Some(s) => s.seconds_per_cost()?,
            None => None,
        };
        Ok(Estimator {
            per_unit: calibrated.unwrap_or(COST_SECONDS_PER_UNIT),
            calibrated: calibrated.is_some(),
            by_setting: match store {
                Some(s) => s.cpu_by_setting()?,
                None => HashMap::new(),
            },
        })
    }

    /// The estimate in CPU seconds, and whether it comes from finished replicas.
    pub fn of(&self, p: &JobParams) -> (f64, bool) {
        match self.by_setting.get(&setting_key(p)) {
            Some(&(mean, _)) => (mean, true),
            None => (p.cost() * self.per_unit, false),
        }
    }

    /// Whether the cost model is calibrated on the database's finished jobs.
    pub fn calibrated(&self) -> bool {
        self.calibrated
    }
}

/// One job of a [`Plan`].
#[derive(Clone, Debug)]
pub struct PlannedJob<'a> {
    /// The job.
    pub job: &'a JobSpec,
    /// Its state in the database (`None`: new).
    pub state: Option<JobStatus>,
    /// Estimated CPU seconds.
    pub cpu_seconds: f64,
    /// Whether the estimate comes from finished replicas.
    pub from_replicas: bool,
}

impl PlannedJob<'_> {
    /// Whether running the study would run it (new, pending, or running elsewhere).
    pub fn to_run(&self) -> bool {
        matches!(
            self.state,
            None | Some(JobStatus::Pending | JobStatus::Running)
        )
    }
}

/// The jobs of a study with their states and estimates, costliest first (the order the
/// pool claims them in), and the totals.
#[derive(Clone, Debug)]
pub struct Plan<'a> {
    /// Every job, costliest first (then by id).
    pub jobs: Vec<PlannedJob<'a>>,
    /// Jobs new, pending, running, done, failed.
    pub counts: [usize; 5],
    /// Estimated CPU seconds of the jobs to run.
    pub cpu_seconds_to_run: f64,
    /// Jobs to run estimated from finished replicas.
    pub from_replicas: usize,
    /// Jobs to run estimated from the cost model.
    pub from_model: usize,
    /// Whether the cost model is calibrated on the database.
    pub calibrated: bool,
}

/// The plan of `jobs` against a database (`None`: none yet).
pub fn plan<'a>(store: Option<&Store>, jobs: &'a [JobSpec]) -> Result<Plan<'a>, StoreError> {
    let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
    let states = match store {
        Some(s) => s.job_states(&ids)?,
        None => HashMap::new(),
    };
    let estimator = Estimator::load(store)?;
    let mut sorted: Vec<&JobSpec> = jobs.iter().collect();
    sorted.sort_by(|x, y| {
        y.params
            .cost()
            .total_cmp(&x.params.cost())
            .then_with(|| x.id.cmp(&y.id))
    });
    let mut plan = Plan {
        jobs: Vec::with_capacity(jobs.len()),
        counts: [0; 5],
        cpu_seconds_to_run: 0.0,
        from_replicas: 0,
        from_model: 0,
        calibrated: estimator.calibrated(),
    };
    for j in sorted {
        let state = states.get(&j.id).copied();
        let (cpu_seconds, from_replicas) = estimator.of(&j.params);
        plan.counts[match state {
            None => 0,
            Some(JobStatus::Pending) => 1,
            Some(JobStatus::Running) => 2,
            Some(JobStatus::Done) => 3,
            Some(JobStatus::Failed) => 4,
        }] += 1;
        let p = PlannedJob {
            job: j,
            state,
            cpu_seconds,
            from_replicas,
        };
        if p.to_run() {
            plan.cpu_seconds_to_run += cpu_seconds;
            if from_replicas {
                plan.from_replicas += 1;
            } else {
                plan.from_model += 1;
            }
        }
        plan.jobs.push(p);
    }
    Ok(plan)
}
