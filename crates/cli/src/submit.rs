//! `fbpack submit --slurm` (a study as a Slurm job array, one SQLite shard per task),
//! `fbpack worker` (what each array task runs) and `fbpack merge` (shards into the main
//! database, idempotently).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use clap::Args;
use fbpack_scheduler::exec::pool::{self, Event, PoolOptions};
use fbpack_scheduler::exec::slurm::{self, SbatchOptions, SIGNAL_SECONDS};
use fbpack_scheduler::exec::submit::{self as plan, Request};
use fbpack_scheduler::storage::shard::{self, Submission};
use fbpack_scheduler::storage::store::Store;
use fbpack_scheduler::study::sweep::Study;

use crate::store_args::DbArg;

/// Flags of `fbpack submit`.
#[derive(Args, Debug)]
#[command(mut_arg("db", |a| a.help(
    "Main database file; created if missing. Only this host (the one that submits and \
     merges) writes it; the tasks write their own shards"
)))]
pub struct SubmitArgs {
    /// The study's sweep file (TOML; see sweeps/quick.toml).
    pub sweep: PathBuf,
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// Run the study on Slurm as a job array (required: Slurm is the only cluster
    /// scheduler fbpack submits to).
    #[arg(long)]
    pub slurm: bool,
    /// Number of array tasks to split the jobs into (each its own SQLite shard; default:
    /// one per job, at most 100). Jobs are dealt costliest first to the least loaded task.
    #[arg(long, value_name = "M")]
    pub tasks: Option<usize>,
    /// At most K array tasks run at once (sbatch --array=0-M%K; default: no limit).
    #[arg(long, value_name = "K")]
    pub array_limit: Option<usize>,
    /// Slurm partition of the tasks and of the merge job (sbatch --partition).
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each task, in Slurm's format (sbatch --time, e.g. 30, 2:00:00,
    /// 1-12). SECONDS before it (see --signal-before), a task checkpoints and exits; the
    /// next `fbpack submit` of the same study resumes from there.
    #[arg(long, value_name = "T")]
    pub time: Option<String>,
    /// CPUs per task (sbatch --cpus-per-task); each task runs this many worker threads.
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Seconds between checkpoints of each running job in a task (fractions allowed).
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    pub checkpoint_every: f64,
    /// Seconds before the time limit at which Slurm sends SIGUSR1 and the task
    /// checkpoints (sbatch --signal=B:USR1@SECONDS).
    #[arg(long, value_name = "SECONDS", default_value_t = SIGNAL_SECONDS)]
    pub signal_before: u32,
    /// Directory of the submissions' shards, scripts and logs (default: DB.shards beside
    /// the database). Must be on a filesystem the compute nodes share.
    #[arg(long, value_name = "DIR")]
    pub shards: Option<PathBuf>,
    /// Do not submit the dependent merge job (run `fbpack merge` yourself).
    #[arg(long)]
    pub no_merge_job: bool,
    /// Show the split into tasks and the sbatch scripts; submit nothing and write nothing.
    #[arg(long)]
    pub dry_run: bool,
}

/// Flags of `fbpack worker` (run by each array task; rarely by hand).
#[derive(Args, Debug)]
pub struct WorkerArgs {
    /// Which shard: I/M runs task I (0-based) of a submission of M tasks.
    #[arg(long, value_name = "I/M")]
    pub shard: String,
    /// The submission directory (holding submission.json and task-I.sqlite).
    #[arg(long, value_name = "DIR")]
    pub shard_dir: PathBuf,
    /// Worker threads (default: $SLURM_CPUS_PER_TASK, else the available cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Seconds between checkpoints of each running job (fractions allowed).
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
    pub checkpoint_every: f64,
}

/// Flags of `fbpack merge`.
#[derive(Args, Debug)]
#[command(mut_arg("db", |a| a.help("Main database file")))]
pub struct MergeArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// Merge only this submission directory (repeatable; default: every submission under
    /// --shards).
    #[arg(long, value_name = "DIR")]
    pub submission: Vec<PathBuf>,
    /// Directory of the submissions (default: DB.shards beside the database).
    #[arg(long, value_name = "DIR")]
    pub shards: Option<PathBuf>,
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("making {} absolute", p.display()))
}

/// Runs `fbpack submit`.
pub fn submit(a: SubmitArgs) -> Result<ExitCode> {
    if !a.slurm {
        bail!("fbpack submit needs --slurm (Slurm is the cluster scheduler it submits to); `fbpack run` runs a study on this machine");
    }
    if a.tasks == Some(0) || a.array_limit == Some(0) || a.cpus_per_task == 0 {
        bail!("--tasks, --array-limit and --cpus-per-task must be at least 1");
    }
    crate::run::check_checkpoint_every(a.checkpoint_every)?;
    let study = Study::load(&a.sweep)?;
    let jobs = study.expand()?;
    let req = Request {
        tasks: a.tasks,
        root: absolute(&plan::shard_root(&a.db.path, a.shards.as_deref()))?,
        db: absolute(&a.db.path)?,
        fbpack: std::env::current_exe().context("finding the fbpack binary to run in the tasks")?,
        opts: SbatchOptions {
            partition: a.partition.clone(),
            time: a.time.clone(),
            array_limit: a.array_limit,
            cpus_per_task: a.cpus_per_task,
            checkpoint_every: a.checkpoint_every,
            signal_seconds: a.signal_before,
        },
    };

    // jobs held by a submission still in the queue are not submitted again
    let live = plan::live_submissions(&req.root)?;
    for l in &live {
        eprintln!(
            "{}: submission {} (array job {}) is still in the queue ({} tasks); its jobs are left to it",
            l.submission.study,
            l.dir.display(),
            l.submission.array_job.as_deref().unwrap_or("?"),
            l.queued.len()
        );
    }

    let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
    let store = if a.dry_run {
        Store::open_read_only(&a.db.path)?
    } else {
        let mut store = Store::open(&a.db.path)?;
        let dirs = plan::prepare(&mut store, &study, &jobs, &req.root)?;
        if dirs > 0 {
            eprintln!("merged the shards of {dirs} earlier submissions first");
        }
        Some(store)
    };
    let states = match &store {
        Some(s) => s.job_states(&ids)?,
        None => Default::default(),
    };
    let p = plan::plan(&study, &jobs, &states, &plan::held_jobs(&live), &req);
    if p.groups.is_empty() {
        println!(
            "{}: nothing to submit ({} jobs: done, failed, running here, or held by a queued submission)",
            study.name, p.total
        );
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{}: {} jobs to run in {} array tasks ({} of {} not submitted: done, failed, running here or queued)",
        study.name,
        p.jobs(),
        p.groups.len(),
        p.total - p.jobs(),
        p.total
    );
    if a.dry_run {
        for (k, g) in p.groups.iter().enumerate() {
            let cost: f64 = g.iter().map(|j| j.params.cost()).sum();
            println!("task {k}: {} jobs, cost {cost:.3e}", g.len());
            for j in g {
                println!("  {}  {}", j.short_id(), j.describe());
            }
        }
        println!("\n# {}\n{}", p.array_path().display(), p.array_script);
        if !a.no_merge_job {
            println!(
                "# {} (sbatch --dependency=afterany:<array job>)\n{}",
                p.merge_path().display(),
                p.merge_script
            );
        }
        println!("dry run: nothing was written or submitted");
        return Ok(ExitCode::SUCCESS);
    }
    let store = store.expect("opened above");
    let mut sub = p.write(&store, &study, &req.db)?;
    let (id, merge) = p.submit(&mut sub, !a.no_merge_job)?;
    println!(
        "submitted array job {id} ({} tasks): {}",
        p.groups.len(),
        p.dir.display()
    );
    match merge {
        Some(m) => println!(
            "submitted merge job {m} (after every task of {id}); `fbpack status` shows the tasks"
        ),
        None => println!(
            "when the tasks are done: fbpack merge --db {}",
            slurm::shell_quote(&a.db.path.display().to_string())
        ),
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs `fbpack merge`.
pub fn merge(a: MergeArgs) -> Result<ExitCode> {
    let root = plan::shard_root(&a.db.path, a.shards.as_deref());
    let mut store = Store::open_existing(&a.db.path)?;
    let (total, each) = plan::merge_all(&mut store, &root, &a.submission)?;
    if each.is_empty() {
        println!("no submissions under {}", root.display());
        return Ok(ExitCode::SUCCESS);
    }
    for (path, r) in each.iter().flat_map(|(_, _, shards)| shards) {
        println!(
            "{}: {} new results, {} already merged, {} checkpoints, {} failed, {} unfinished",
            path.display(),
            r.results,
            r.already_done,
            r.checkpoints,
            r.failed,
            r.unfinished
        );
    }
    println!(
        "merged {} submissions into {}: {} new results, {} already merged, {} checkpoints carried, {} failures carried, {} unfinished{}",
        each.len(),
        a.db.path.display(),
        total.results,
        total.already_done,
        total.checkpoints,
        total.failed,
        total.unfinished,
        if total.changed() { "" } else { " (nothing changed)" }
    );
    Ok(ExitCode::SUCCESS)
}

/// Runs `fbpack worker`: the pool on one shard until its jobs are done, or until SIGUSR1
/// (Slurm's warning before the time limit), SIGTERM or SIGINT — then every running job is
/// checkpointed into the shard and the worker exits 0.
pub fn worker(a: WorkerArgs) -> Result<ExitCode> {
    let (i, m) = plan::parse_shard(&a.shard)?;
    crate::run::check_checkpoint_every(a.checkpoint_every)?;
    let sub = Submission::load(&a.shard_dir)?;
    if sub.tasks != m {
        bail!(
            "--shard {}: the submission in {} has {} tasks, not {m}",
            a.shard,
            a.shard_dir.display(),
            sub.tasks
        );
    }
    let path = shard::shard_path(&a.shard_dir, i);
    let mut store = Store::open_existing(&path)?;
    let study = store.study_id(&sub.study)?;
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [
        signal_hook::consts::SIGUSR1,
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGINT,
    ] {
        signal_hook::flag::register(sig, Arc::clone(&stop))
            .with_context(|| format!("installing the handler of signal {sig}"))?;
    }
    let workers = a
        .jobs
        .or_else(|| std::env::var("SLURM_CPUS_PER_TASK").ok()?.parse().ok())
        .unwrap_or_else(pool::default_workers)
        .max(1);
    let opts = PoolOptions {
        workers,
        checkpoint_every: Duration::from_secs_f64(a.checkpoint_every),
        ..PoolOptions::default()
    };
    eprintln!(
        "fbpack worker: task {i}/{m} of study `{}`, shard {}, {workers} workers",
        sub.study,
        path.display()
    );
    let summary = pool::run(&mut store, study, &opts, &stop, &mut |e| match e {
        Event::Started {
            job,
            attempt,
            resumed_from,
        } => eprintln!(
            "started {} (attempt {attempt}{}): {}",
            job.short_id(),
            resumed_from.map_or(String::new(), |it| format!(", from iteration {it}")),
            job.describe()
        ),
        Event::Finished {
            job,
            phi,
            cpu_seconds,
            ..
        } => eprintln!(
            "finished {}: phi = {phi}, {cpu_seconds:.1} CPU s",
            job.short_id()
        ),
        Event::Failed { job, error } => eprintln!("failed {}: {error}", job.short_id()),
        Event::Released { job, iteration } => {
            eprintln!("checkpointed {} at iteration {iteration}", job.short_id())
        }
        Event::Lost { job } => eprintln!("lost {} to another runner", job.short_id()),
    })?;
    eprintln!(
        "fbpack worker: task {i}/{m}: {} finished, {} failed, {} checkpointed{}",
        summary.finished,
        summary.failed,
        summary.released,
        if summary.stopped || stop.load(Ordering::SeqCst) {
            " (stopped by a signal: submit again to resume)"
        } else {
            ""
        }
    );
    Ok(ExitCode::SUCCESS)
}

/// The Slurm part of `fbpack status`: the array tasks of the submissions still queued, as
/// squeue reports them. Prints nothing when there are no submissions; a failing squeue is
/// reported, not an error (status works without Slurm).
pub fn print_slurm(db: &Path) {
    let root = slurm::default_shard_root(db);
    let subs = match shard::submissions(&root) {
        Ok(s) if !s.is_empty() => s,
        _ => return,
    };
    println!("\nslurm submissions ({}):", root.display());
    let live = match plan::live_submissions(&root) {
        Ok(l) => l,
        Err(e) => {
            println!("  cannot ask Slurm: {e:#}");
            return;
        }
    };
    for d in &subs {
        let Ok(s) = Submission::load(d) else { continue };
        let name = d
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        let queued = live.iter().find(|l| &l.dir == d);
        println!(
            "  {name}: study {}, {} tasks, array job {}, merge job {}: {}",
            s.study,
            s.tasks,
            s.array_job.as_deref().unwrap_or("-"),
            s.merge_job.as_deref().unwrap_or("-"),
            if queued.is_some() {
                "in the queue"
            } else {
                "no longer queued (`fbpack merge` folds it in)"
            }
        );
        if let Some(l) = queued {
            println!(
                "    {:<10}  {:<6}  {:<11}  {:>10}  {:>10}  nodes / reason",
                "job", "task", "state", "time", "limit"
            );
            for t in &l.queued {
                println!(
                    "    {:<10}  {:<6}  {:<11}  {:>10}  {:>10}  {}",
                    t.job,
                    t.task.as_deref().unwrap_or("-"),
                    t.state,
                    t.time,
                    t.limit,
                    t.reason
                );
            }
        }
    }
}
