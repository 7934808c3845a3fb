//! Submitting a study to Slurm, as a plan: which jobs go (not finished, not held by a
//! submission still in the queue), how they split into array tasks, the submission's
//! directory and scripts; then writing it, handing it to `sbatch`, and merging finished
//! submissions back. `fbpack submit`, `merge`, `worker` and `status` parse flags, call
//! these and print.
//!
//! A submission directory (under the shard root, `DB.shards` by default) holds
//! `submission.json` ([`Submission`]), one shard database per task, the two batch scripts
//! and the task logs.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::exec::slurm::{self, QueuedTask, SbatchOptions, SlurmError};
use crate::storage::shard::{self, MergeReport, ShardError, Submission};
use crate::storage::store::{now, JobStatus, Store, StoreError};
use crate::study::job::JobSpec;
use crate::study::sweep::Study;

/// Why a submission could not be planned, written, submitted or merged.
#[derive(Debug, Error)]
pub enum SubmitError {
    /// The shards or the submission file.
    #[error(transparent)]
    Shard(Box<ShardError>),
    /// The main database.
    #[error(transparent)]
    Store(Box<StoreError>),
    /// A Slurm command.
    #[error("{doing}: {cause}")]
    Slurm {
        /// What was being done.
        doing: &'static str,
        /// The failure.
        cause: SlurmError,
    },
    /// A file or directory of the submission.
    #[error("{doing} {}: {cause}", path.display())]
    Io {
        /// What was being done.
        doing: &'static str,
        /// The path.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// A `--shard I/M` that is not one.
    #[error("--shard {text}: {why}")]
    BadShard {
        /// The text given.
        text: String,
        /// What is wrong with it.
        why: String,
    },
    /// A submission merged with `--submission DIR` failed.
    #[error("merging submission {}: {cause}", dir.display())]
    Merge {
        /// The submission directory.
        dir: PathBuf,
        /// The cause.
        cause: Box<ShardError>,
    },
}

impl From<ShardError> for SubmitError {
    fn from(e: ShardError) -> Self {
        SubmitError::Shard(Box::new(e))
    }
}

impl From<StoreError> for SubmitError {
    fn from(e: StoreError) -> Self {
        SubmitError::Store(Box::new(e))
    }
}

/// The shard root of a database: `shards` if given, else `DB.shards` beside it.
pub fn shard_root(db: &Path, shards: Option<&Path>) -> PathBuf {
    shards.map_or_else(|| slurm::default_shard_root(db), Path::to_path_buf)
}

/// A submission whose array or merge job is still in Slurm's queue.
#[derive(Clone, Debug)]
pub struct Live {
    /// Its directory.
    pub dir: PathBuf,
    /// Its `submission.json`.
    pub submission: Submission,
    /// Its tasks in the queue, as `squeue` reports them.
    pub queued: Vec<QueuedTask>,
}

/// The submissions under `root` that are still in Slurm's queue (none without asking
/// Slurm when no submission names a Slurm job).
pub fn live_submissions(root: &Path) -> Result<Vec<Live>, SubmitError> {
    let subs: Vec<(PathBuf, Submission)> = shard::submissions(root)?
        .into_iter()
        .map(|d| Submission::load(&d).map(|s| (d, s)))
        .collect::<Result<_, _>>()?;
    let ids: Vec<String> = subs
        .iter()
        .flat_map(|(_, s)| s.array_job.iter().chain(s.merge_job.iter()).cloned())
        .collect();
    if ids.is_empty() {
        return Ok(Vec::new());
    }
    let queue = slurm::squeue(&ids).map_err(|cause| SubmitError::Slurm {
        doing: "asking Slurm which submissions are still queued",
        cause,
    })?;
    Ok(subs
        .into_iter()
        .filter_map(|(dir, submission)| {
            let mine = |t: &&QueuedTask| {
                Some(&t.job) == submission.array_job.as_ref()
                    || Some(&t.job) == submission.merge_job.as_ref()
            };
            let queued: Vec<QueuedTask> = queue.iter().filter(mine).cloned().collect();
            (!queued.is_empty()).then_some(Live {
                dir,
                submission,
                queued,
            })
        })
        .collect())
}

/// The job ids held by submissions still in the queue: they are not submitted again.
pub fn held_jobs(live: &[Live]) -> HashSet<String> {
    live.iter()
        .flat_map(|l| l.submission.jobs.iter().flatten().cloned())
        .collect()
}

/// Readies the main database for a submission: the study and its jobs are stored,
/// claims of runners silent for [`crate::exec::pool::STALE_AFTER`] are released, and the
/// finished work of earlier submissions under `root` is merged first (idempotent).
/// Returns how many submission directories were merged.
pub fn prepare(
    store: &mut Store,
    study: &Study,
    jobs: &[JobSpec],
    root: &Path,
) -> Result<usize, SubmitError> {
    store.sync_study(study, jobs)?;
    store.reclaim_stale(None, crate::exec::pool::STALE_AFTER.as_secs_f64())?;
    Ok(merge_all(store, root, &[])?.1.len())
}

/// What a submission needs besides the study's jobs.
#[derive(Clone, Debug)]
pub struct Request {
    /// Array tasks wanted (default: one per job, at most 100).
    pub tasks: Option<usize>,
    /// The shard root (absolute: the tasks run elsewhere).
    pub root: PathBuf,
    /// The main database (absolute).
    pub db: PathBuf,
    /// The fbpack binary the tasks run.
    pub fbpack: PathBuf,
    /// The `#SBATCH` options.
    pub opts: SbatchOptions,
}

/// A submission, planned: nothing written yet.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The study's name.
    pub study: String,
    /// The study's jobs in all.
    pub total: usize,
    /// The jobs to run, split into array tasks (empty: nothing to submit).
    pub groups: Vec<Vec<JobSpec>>,
    /// The submission's directory.
    pub dir: PathBuf,
    /// The array job's script.
    pub array_script: String,
    /// The merge job's script.
    pub merge_script: String,
    /// When it was planned (seconds since the epoch).
    pub created_at: f64,
}

/// Plans the submission of `jobs`: those without a state in `states` or pending, and
/// not in `held`, split into tasks of about equal cost.
pub fn plan(
    study: &Study,
    jobs: &[JobSpec],
    states: &HashMap<String, JobStatus>,
    held: &HashSet<String>,
    req: &Request,
) -> Plan {
    let todo: Vec<JobSpec> = jobs
        .iter()
        .filter(|j| {
            matches!(states.get(&j.id), None | Some(JobStatus::Pending)) && !held.contains(&j.id)
        })
        .cloned()
        .collect();
    let groups = if todo.is_empty() {
        Vec::new()
    } else {
        shard::split(&todo, req.tasks.unwrap_or(todo.len().min(100)))
    };
    let created_at = now();
    let dir = req.root.join(format!(
        "{}-{}-{}",
        created_at as u64,
        std::process::id(),
        safe_name(&study.name)
    ));
    let array_script = slurm::array_script(&study.name, &req.fbpack, &dir, groups.len(), &req.opts);
    let merge_script = slurm::merge_script(&study.name, &req.fbpack, &req.db, &dir, &req.opts);
    Plan {
        study: study.name.clone(),
        total: jobs.len(),
        groups,
        dir,
        array_script,
        merge_script,
        created_at,
    }
}

impl Plan {
    /// The number of jobs to run.
    pub fn jobs(&self) -> usize {
        self.groups.iter().map(Vec::len).sum()
    }

    /// The array script's path.
    pub fn array_path(&self) -> PathBuf {
        self.dir.join("fbpack.sbatch")
    }

    /// The merge script's path.
    pub fn merge_path(&self) -> PathBuf {
        self.dir.join("merge.sbatch")
    }

    /// Writes the submission: its directory, one shard per task (with the progress the
    /// main database holds), `submission.json` and the two scripts.
    pub fn write(
        &self,
        store: &Store,
        study: &Study,
        db: &Path,
    ) -> Result<Submission, SubmitError> {
        let logs = self.dir.join("logs");
        std::fs::create_dir_all(&logs).map_err(|cause| SubmitError::Io {
            doing: "creating",
            path: logs,
            cause,
        })?;
        shard::create_shards(store, study, &self.groups, &self.dir)?;
        let sub = Submission {
            study: self.study.clone(),
            db: db.to_path_buf(),
            tasks: self.groups.len(),
            jobs: self
                .groups
                .iter()
                .map(|g| g.iter().map(|j| j.id.clone()).collect())
                .collect(),
            created_at: self.created_at,
            array_job: None,
            merge_job: None,
        };
        sub.save(&self.dir)?;
        for (path, text) in [
            (self.array_path(), &self.array_script),
            (self.merge_path(), &self.merge_script),
        ] {
            std::fs::write(&path, text).map_err(|cause| SubmitError::Io {
                doing: "writing",
                path,
                cause,
            })?;
        }
        Ok(sub)
    }

    /// Hands the written submission to `sbatch`: the array, then (with `merge_job`) the
    /// merge job after every task of it. Each job id is saved into `submission.json` as
    /// soon as Slurm gives it. Returns the array's and the merge's job ids.
    pub fn submit(
        &self,
        sub: &mut Submission,
        merge_job: bool,
    ) -> Result<(String, Option<String>), SubmitError> {
        let id = slurm::sbatch(&self.array_path(), &[]).map_err(|cause| SubmitError::Slurm {
            doing: "submitting the job array",
            cause,
        })?;
        sub.array_job = Some(id.clone());
        sub.save(&self.dir)?;
        if !merge_job {
            return Ok((id, None));
        }
        let m = slurm::sbatch(&self.merge_path(), &[format!("--dependency=afterany:{id}")])
            .map_err(|cause| SubmitError::Slurm {
                doing: "submitting the merge job",
                cause,
            })?;
        sub.merge_job = Some(m.clone());
        sub.save(&self.dir)?;
        Ok((id, Some(m)))
    }
}

/// A study name as a directory name: ASCII letters, digits, `-` and `_`, the rest `_`.
fn safe_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One merged submission: its directory, its summed report, and each shard's.
pub type Merged = (PathBuf, MergeReport, Vec<(PathBuf, MergeReport)>);

/// Merges the given submission directories (or every one under `root`) into the main
/// database. Idempotent: a result already merged counts as such.
pub fn merge_all(
    store: &mut Store,
    root: &Path,
    only: &[PathBuf],
) -> Result<(MergeReport, Vec<Merged>), SubmitError> {
    let dirs = if only.is_empty() {
        shard::submissions(root)?
    } else {
        only.to_vec()
    };
    let mut total = MergeReport::default();
    let mut each = Vec::with_capacity(dirs.len());
    for dir in dirs {
        let (r, shards) =
            shard::merge_submission(store, &dir).map_err(|cause| SubmitError::Merge {
                dir: dir.clone(),
                cause: Box::new(cause),
            })?;
        total.add(&r);
        each.push((dir, r, shards));
    }
    Ok((total, each))
}

/// Parses `--shard I/M`: task `I` of `M`, with `I < M`.
pub fn parse_shard(text: &str) -> Result<(usize, usize), SubmitError> {
    let bad = |why: &str| SubmitError::BadShard {
        text: text.into(),
        why: why.into(),
    };
    let (i, m) = text
        .split_once('/')
        .and_then(|(i, m)| {
            Some((
                i.trim().parse::<usize>().ok()?,
                m.trim().parse::<usize>().ok()?,
            ))
        })
        .ok_or_else(|| bad("expected I/M, e.g. 3/16"))?;
    if i >= m {
        return Err(bad("the task index must be below the task count"));
    }
    Ok((i, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs_parse_or_say_why_not() {
        assert_eq!(parse_shard("3/16").unwrap(), (3, 16));
        assert_eq!(parse_shard(" 0 / 1 ").unwrap(), (0, 1));
        for (text, why) in [
            ("3", "expected I/M"),
            ("a/2", "expected I/M"),
            ("2/2", "below the task count"),
        ] {
            let e = parse_shard(text).unwrap_err().to_string();
            assert!(e.contains(text) && e.contains(why), "{text}: {e}");
        }
    }

    #[test]
    fn directory_names_keep_only_safe_characters() {
        assert_eq!(safe_name("fig3-quick_2"), "fig3-quick_2");
        assert_eq!(safe_name("a b/../c"), "a_b____c");
    }

    #[test]
    fn the_shard_root_defaults_beside_the_database() {
        assert_eq!(
            shard_root(Path::new("/d/x.sqlite"), None),
            PathBuf::from("/d/x.sqlite.shards")
        );
        assert_eq!(
            shard_root(Path::new("/d/x.sqlite"), Some(Path::new("/s"))),
            PathBuf::from("/s")
        );
    }
}
