//! `fbpack run`: expand a sweep file, store its jobs, run what is not done yet.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use clap::Args;
use fbpack_scheduler::exec::forecast;
use fbpack_scheduler::exec::pool::{self, Event, PoolOptions};
use fbpack_scheduler::storage::query as q;
use fbpack_scheduler::storage::store::JobStatus;
use fbpack_scheduler::storage::store::Store;
use fbpack_scheduler::study::job::JobSpec;
use fbpack_scheduler::study::sweep::Study;
use fbpack_stats::select::Selection;
use indicatif::{ProgressBar, ProgressStyle};

use crate::store_args::DbArg;

/// Flags of `fbpack run`.
#[derive(Args, Debug)]
#[command(mut_arg("db", |a| a.help(
    "Database file; created if missing. Running a study again resumes it: finished jobs \
     are kept, interrupted ones resume from their last checkpoint"
)))]
pub struct RunArgs {
    /// The study's sweep file (TOML; see sweeps/quick.toml).
    pub sweep: PathBuf,
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// Number of worker threads (default: the available cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Seconds between checkpoints of each running job (fractions allowed). A kill -9
    /// loses at most this much work per running job.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
    pub checkpoint_every: f64,
    /// List the jobs, their state in the database and an estimate of their CPU time (the
    /// mean of the finished replicas of the same setting where there are any, else
    /// N · n_tau · (1 + γ) calibrated on the finished jobs); run nothing and write nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// No progress bar and no final table (errors and failures are still printed). The
    /// bar fills by the estimated CPU time of the finished jobs (as in --dry-run), so its
    /// ETA counts the long jobs, which run first, by their length.
    #[arg(long, short)]
    pub quiet: bool,
    /// On the tail of a study (fewer jobs running than workers), let a job use the idle
    /// workers' threads inside its iterations. Results are bit-identical either way, but
    /// CPU seconds then count the job's main thread only. Worth it for long rods (2
    /// threads: 1.4-1.5x at gamma = 80, N = 15000; no gain for short rods and spheres;
    /// docs/PERFORMANCE.md); off by default so that CPU times stay comparable.
    #[arg(long)]
    pub tail_threads: bool,
    /// Threads inside each job (default 1). Results are bit-identical for any number,
    /// and a job's CPU seconds sum all its threads. Pays only for large scenes (N of
    /// 10^5 and more; docs/PERFORMANCE.md); at the paper's sizes --jobs spreads cores
    /// over jobs better. --jobs J with --threads-per-job T uses J*T threads.
    #[arg(long, value_name = "T", default_value_t = 1)]
    pub threads_per_job: usize,
    /// Check every finished packing over all N(N-1)/2 pairs as well (O(N^2): slow for
    /// large N), besides the neighbour-list check every packing gets before it is stored.
    #[arg(long)]
    pub check_all_pairs: bool,
}

static STOP: AtomicBool = AtomicBool::new(false);
static SIGNALS: AtomicUsize = AtomicUsize::new(0);

/// Exit code after a stop on Ctrl-C / SIGTERM (as shells report SIGINT).
const EXIT_STOPPED: u8 = 130;

/// `--checkpoint-every` must be a positive, finite number of seconds (run and worker).
pub fn check_checkpoint_every(seconds: f64) -> Result<()> {
    if !(seconds.is_finite() && seconds > 0.0) {
        bail!("--checkpoint-every must be a positive number of seconds, not {seconds}");
    }
    Ok(())
}

/// Runs `fbpack run`.
pub fn run(a: RunArgs) -> Result<ExitCode> {
    if a.jobs == Some(0) {
        bail!("--jobs must be at least 1");
    }
    if a.threads_per_job == 0 {
        bail!("--threads-per-job must be at least 1");
    }
    check_checkpoint_every(a.checkpoint_every)?;
    // everything about the file is checked before the database is touched
    let study = Study::load(&a.sweep)?;
    let jobs = study.expand()?;
    // every job must fit this machine before anything is stored
    fbpack_scheduler::exec::memory::check_jobs(&jobs)
        .with_context(|| a.sweep.display().to_string())?;
    let fast: Vec<&JobSpec> = jobs
        .iter()
        .filter(|j| j.params.eps > fbpack_kernel::param::EPS_STEADY_MAX)
        .collect();
    if let Some(w) = fast
        .iter()
        .map(|j| j.params.eps)
        .reduce(f64::max)
        .and_then(fbpack_kernel::param::eps_warning)
    {
        eprintln!(
            "warning: {}: {} of {} jobs: {w}",
            a.sweep.display(),
            fast.len(),
            jobs.len()
        );
    }
    let workers = a.jobs.unwrap_or_else(pool::default_workers);
    if a.dry_run {
        return dry_run(&a, &study, &jobs, workers);
    }
    let mut store = Store::open(&a.db.path)?;
    let study_id = store.sync_study(&study, &jobs)?;
    ctrlc::set_handler(|| {
        if SIGNALS.fetch_add(1, Ordering::SeqCst) > 0 {
            eprintln!(
                "\nsecond interrupt: exiting now (running jobs resume from their last checkpoint)"
            );
            std::process::exit(i32::from(EXIT_STOPPED));
        }
        STOP.store(true, Ordering::SeqCst);
    })
    .context("installing the Ctrl-C / SIGTERM handler")?;

    let before = study_status(&store, &study.name)?;
    let total = before.total();
    // the bar advances by each finished job's estimated CPU time (in ms), so that its ETA
    // weighs the long jobs, which run first, by their length and not as one job each
    let estimator = forecast::Estimator::load(Some(&store))?;
    let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
    let states = store.job_states(&ids)?;
    let ms = |j: &JobSpec| (estimator.of(&j.params).0 * 1000.0).round() as u64;
    let todo: u64 = jobs
        .iter()
        .filter(|j| {
            matches!(
                states.get(&j.id),
                Some(JobStatus::Pending | JobStatus::Running)
            )
        })
        .map(ms)
        .sum();
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(todo)
    };
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:24}] {msg}, {elapsed} elapsed, ETA {eta}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix(study.name.clone());
    bar.enable_steady_tick(Duration::from_millis(250));
    crate::log::set_bar(Some(&bar));
    let mut done = before.done;
    let mut failed = before.failed;
    let mut running = 0usize;
    let message = |done: u64, failed: u64, running: usize| {
        format!("{done}/{total} done, {running} running, {failed} failed")
    };
    bar.set_message(message(done, failed, running));
    let say = |bar: &ProgressBar, line: String| {
        if bar.is_hidden() {
            eprintln!("{line}");
        } else {
            bar.println(line);
        }
    };
    if before.pending + before.running == 0 {
        say(
            &bar,
            format!(
                "{}: all {} jobs are finished or failed; nothing to run",
                study.name, total
            ),
        );
    }
    let opts = PoolOptions {
        workers,
        checkpoint_every: Duration::from_secs_f64(a.checkpoint_every),
        tail_threads: a.tail_threads,
        threads_per_job: a.threads_per_job,
        all_pairs_check: a.check_all_pairs,
        ..PoolOptions::default()
    };
    let t0 = Instant::now();
    let summary = pool::run(&mut store, study_id, &opts, &STOP, &mut |e| match e {
        Event::Started { .. } => {
            running += 1;
            bar.set_message(message(done, failed, running));
        }
        Event::Finished { job, .. } => {
            running -= 1;
            done += 1;
            bar.inc(ms(&job));
            bar.set_message(message(done, failed, running));
        }
        Event::Failed { job, error } => {
            running -= 1;
            failed += 1;
            bar.inc(ms(&job));
            bar.set_message(message(done, failed, running));
            say(
                &bar,
                format!(
                    "job {} failed ({}): {error}",
                    job.short_id(),
                    job.describe()
                ),
            );
        }
        Event::Released { .. } | Event::Lost { .. } => {
            running -= 1;
            bar.set_message(message(done, failed, running));
        }
    });
    crate::log::set_bar(None);
    let summary = summary?;
    bar.finish_and_clear();
    let after = study_status(&store, &study.name)?;
    let secs = t0.elapsed().as_secs_f64();
    eprintln!(
        "{}: {}/{} done, {} failed, {} pending, {} running elsewhere (this run: {} finished, {} failed, {workers} workers, {secs:.1} s)",
        study.name, after.done, after.total(), after.failed, after.pending, after.running, summary.finished, summary.failed
    );
    if summary.stopped {
        eprintln!(
            "stopped: {} running jobs were checkpointed; run the same command again to resume",
            summary.released
        );
        return Ok(ExitCode::from(EXIT_STOPPED));
    }
    if !a.quiet {
        let sel = Selection {
            study: Some(study.name.clone()),
            filters: vec![],
        };
        let table = q::query(&store, &sel, None)?;
        print!(
            "{}",
            crate::query::render(&table, crate::query::Format::Table, false)
        );
    }
    if after.failed > 0 {
        eprintln!(
            "{} jobs failed: `fbpack status` shows why, `fbpack retry --study {}` requeues them",
            after.failed, study.name
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

fn study_status(
    store: &Store,
    name: &str,
) -> Result<fbpack_scheduler::storage::store::StudyStatus> {
    store
        .status()?
        .into_iter()
        .find(|s| s.name == name)
        .with_context(|| format!("study `{name}` vanished from the database"))
}

fn dry_run(a: &RunArgs, study: &Study, jobs: &[JobSpec], workers: usize) -> Result<ExitCode> {
    let store = Store::open_read_only(&a.db.path)?;
    let plan = forecast::plan(store.as_ref(), jobs)?;
    println!(
        "{:<12}  {:<8}  {:>10}  parameters",
        "job", "state", "est. cpu s"
    );
    for p in &plan.jobs {
        println!(
            "{:<12}  {:<8}  {:>10.1}  {}",
            p.job.short_id(),
            p.state.map_or("new", JobStatus::as_str),
            p.cpu_seconds,
            p.job.describe()
        );
    }
    let c = plan.counts;
    println!(
        "{}: {} jobs ({} new, {} pending, {} running, {} done, {} failed)",
        study.name,
        jobs.len(),
        c[0],
        c[1],
        c[2],
        c[3],
        c[4]
    );
    let model = if plan.calibrated {
        "N · n_tau · (1 + γ) calibrated on the finished jobs in the database"
    } else {
        "the built-in N · n_tau · (1 + γ) estimate"
    };
    let source = match (plan.from_replicas, plan.from_model) {
        (0, _) => model.to_string(),
        (r, 0) => format!("the mean CPU seconds of finished replicas, for all {r} jobs to run"),
        (r, m) => format!(
            "the mean CPU seconds of finished replicas for {r} jobs to run, {model} for the other {m}"
        ),
    };
    println!(
        "estimated CPU time to run: {:.0} s, about {:.0} s of wall time on {workers} workers ({source}); nothing was run or written",
        plan.cpu_seconds_to_run,
        plan.cpu_seconds_to_run / workers as f64
    );
    Ok(ExitCode::SUCCESS)
}
