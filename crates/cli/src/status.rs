//! `fbpack status` (jobs by state, running jobs) and `fbpack retry` (requeue failed jobs).

use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use fbpack_scheduler::storage::store::Store;

use crate::store_args::{DbArg, StudyArg};
use crate::text_table::Columns;

/// Flags of `fbpack status`.
#[derive(Args, Debug)]
pub struct StatusArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// Also list every failed job with its message (default: the first 10).
    #[arg(long)]
    pub all_failures: bool,
}

/// Flags of `fbpack retry`.
#[derive(Args, Debug)]
#[command(mut_arg("study", |a| a.help(
    "Only the failed jobs of this study (default: of every study)"
)))]
pub struct RetryArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// The study (`--study`).
    #[command(flatten)]
    pub study: StudyArg,
    /// Only the failed jobs whose id starts with one of these (default: every failed job).
    pub ids: Vec<String>,
}

/// Runs `fbpack status`.
pub fn run(a: StatusArgs) -> Result<ExitCode> {
    let store = Store::open_existing(&a.db.path)?;
    let studies = store.status()?;
    if studies.is_empty() {
        println!("no studies in {}", a.db.path.display());
        return Ok(ExitCode::SUCCESS);
    }
    let mut t = Columns::new([
        "study",
        "total",
        "pending",
        "running",
        "done",
        "failed",
        "CPU s (done)",
    ]);
    for s in &studies {
        t.rows.push(vec![
            s.name.clone(),
            s.total().to_string(),
            s.pending.to_string(),
            s.running.to_string(),
            s.done.to_string(),
            s.failed.to_string(),
            format!("{:.0}", s.cpu_seconds_done),
        ]);
    }
    print!("{}", t.table(&[1, 2, 3, 4, 5, 6]));
    let running = store.running_jobs()?;
    if !running.is_empty() {
        println!("\nrunning jobs:");
        let mut t = Columns::new([
            "job",
            "study",
            "iteration",
            "eta_act",
            "updated",
            "attempt",
            "runner / parameters",
        ]);
        for r in &running {
            let p = &r.params;
            let mut params = match p.alpha {
                Some(a) => format!("n={} alpha={a} beta={}", p.n, p.beta.unwrap_or(0.0)),
                None => format!("n={} gamma1={}", p.n, p.gamma1),
            };
            if let Some(g2) = p.gamma2 {
                params.push_str(&format!(" gamma2={g2}"));
            }
            params.push_str(&format!(" seed={}", p.seed));
            t.rows.push(vec![
                r.id[..12].to_string(),
                r.study.clone(),
                r.iteration.map_or("-".into(), |i| i.to_string()),
                r.eta_act.map_or("-".into(), |e| format!("{e:.5}")),
                r.age_seconds
                    .map_or("-".into(), |s| format!("{s:.0} s ago")),
                r.attempts.to_string(),
                format!("{} / {}", r.runner, params),
            ]);
        }
        for line in t.table(&[2, 3, 4, 5]).lines() {
            println!("  {line}");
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
    crate::submit::print_slurm(&a.db.path);
    Ok(ExitCode::SUCCESS)
}

/// Runs `fbpack retry`.
pub fn retry(a: RetryArgs) -> Result<ExitCode> {
    let mut store = Store::open_existing(&a.db.path)?;
    let n = store.retry(a.study.name(), &a.ids)?;
    println!("requeued {n} failed jobs; `fbpack run <sweep file>` runs them");
    Ok(ExitCode::SUCCESS)
}
