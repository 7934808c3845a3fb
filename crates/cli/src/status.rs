//! `fbpack status` (jobs by state, running jobs) and `fbpack retry` (requeue failed jobs).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use fbpack_scheduler::Store;

/// Flags of `fbpack status`.
#[derive(Args, Debug)]
pub struct StatusArgs {
    /// Database file.
    #[arg(long, default_value = "fbpack.sqlite")]
    pub db: PathBuf,
    /// Also list every failed job with its message (default: the first 10).
    #[arg(long)]
    pub all_failures: bool,
}

/// Flags of `fbpack retry`.
#[derive(Args, Debug)]
pub struct RetryArgs {
    /// Database file.
    #[arg(long, default_value = "fbpack.sqlite")]
    pub db: PathBuf,
    /// Only the failed jobs of this study (default: of every study).
    #[arg(long)]
    pub study: Option<String>,
    /// Only the failed jobs whose id starts with one of these (default: every failed job).
    pub ids: Vec<String>,
}

/// Runs `fbpack status`.
pub fn run(a: StatusArgs) -> Result<ExitCode> {
    let store = Store::open_existing(&a.db)?;
    let studies = store.status()?;
    if studies.is_empty() {
        println!("no studies in {}", a.db.display());
        return Ok(ExitCode::SUCCESS);
    }
    let w = studies
        .iter()
        .map(|s| s.name.len())
        .max()
        .unwrap_or(5)
        .max(5);
    println!(
        "{:<w$}  {:>8}  {:>8}  {:>8}  {:>8}  {:>8}  {:>12}",
        "study", "total", "pending", "running", "done", "failed", "CPU s (done)"
    );
    for s in &studies {
        println!(
            "{:<w$}  {:>8}  {:>8}  {:>8}  {:>8}  {:>8}  {:>12.0}",
            s.name,
            s.total(),
            s.pending,
            s.running,
            s.done,
            s.failed,
            s.cpu_seconds_done
        );
    }
    let running = store.running_jobs()?;
    if !running.is_empty() {
        println!("\nrunning jobs:");
        println!(
            "  {:<12}  {:<w$}  {:>10}  {:>8}  {:>8}  {:>7}  runner / parameters",
            "job", "study", "iteration", "eta_act", "updated", "attempt"
        );
        for r in &running {
            let it = r.iteration.map_or("-".into(), |i| i.to_string());
            let eta = r.eta_act.map_or("-".into(), |e| format!("{e:.5}"));
            let age = r
                .age_seconds
                .map_or("-".into(), |s| format!("{s:.0} s ago"));
            let p = &r.params;
            let mut params = format!("n={} gamma1={}", p.n, p.gamma1);
            if let Some(g2) = p.gamma2 {
                params.push_str(&format!(" gamma2={g2}"));
            }
            params.push_str(&format!(" seed={}", p.seed));
            println!(
                "  {:<12}  {:<w$}  {:>10}  {:>8}  {:>8}  {:>7}  {} / {}",
                &r.id[..12],
                r.study,
                it,
                eta,
                age,
                r.attempts,
                r.runner,
                params
            );
        }
    }
    let failed = store.failed_jobs(None)?;
    if !failed.is_empty() {
        let shown = if a.all_failures {
            failed.len()
        } else {
            failed.len().min(10)
        };
        println!(
            "\nfailed jobs ({} of {}; `fbpack retry` requeues them):",
            shown,
            failed.len()
        );
        for f in &failed[..shown] {
            println!(
                "  {}  n={} gamma1={} seed={}: {}",
                &f.id[..12],
                f.params.n,
                f.params.gamma1,
                f.params.seed,
                f.error
            );
        }
    }
    crate::submit::print_slurm(&a.db);
    Ok(ExitCode::SUCCESS)
}

/// Runs `fbpack retry`.
pub fn retry(a: RetryArgs) -> Result<ExitCode> {
    let mut store = Store::open_existing(&a.db)?;
    let n = store.retry(a.study.as_deref(), &a.ids)?;
    println!("requeued {n} failed jobs; `fbpack run <sweep file>` runs them");
    Ok(ExitCode::SUCCESS)
}
