//! `fbpack`: the command-line tool. Glue only: parse flags, call the kernel and the
//! scheduler, print.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod analyze;
mod compare;
mod contacts;
mod cost;
mod export;
mod import;
mod log;
mod pack;
mod param_flags;
mod params;
mod plot;
mod query;
mod render;
mod run;
mod serve;
mod status;
mod store_args;
mod study;
mod submit;
mod text_table;

/// Dense random packings of spheres, spherocylinders and ellipsoids (force-biased algorithm),
/// and whole parameter studies of them.
#[derive(Parser)]
#[command(name = "fbpack", version)]
#[command(after_help = "Environment: RUST_LOG sets the log filter (for example \
    RUST_LOG=info to log each job's start and end, RUST_LOG=fbpack_scheduler=debug for \
    checkpoints too); -v and -vv are RUST_LOG=info and debug. Logs go to stderr, above \
    the progress bar. POVRAY names the povray binary for `fbpack render` (default: \
    povray on the PATH).")]
struct Cli {
    /// Log the library's events on stderr: -v info (each job's start and end, retries,
    /// merges), -vv debug (checkpoints too). RUST_LOG, if set, chooses instead.
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Make one packing from flags and print phi, S, iterations and CPU time.
    Pack(pack::PackArgs),
    /// Every parameter of a packing: its sweep key (and database and export column), its
    /// `pack` flag, its default and its domain, from the one table the code checks against.
    Params(params::ParamsArgs),
    /// Run a study: expand its sweep file into jobs, store them, run those not done yet
    /// (running it again resumes), then print phi and S per grid point.
    Run(run::RunArgs),
    /// Per study, jobs by state and the CPU seconds of the finished ones; the running jobs
    /// with their iteration and eta_act.
    Status(status::StatusArgs),
    /// Per grid point (seeds folded): count, mean, std and standard error of phi and S.
    Query(query::QueryArgs),
    /// Results as CSV or JSON, and final packings in the `pack --out` format.
    Export(export::ExportArgs),
    /// Rebuild a database from a shipped results dataset (the repository's results/):
    /// checked row by row, keyed by job id, all or nothing; importing twice changes
    /// nothing. Then query, compare, plot, cost and export answer from it.
    Import(import::ImportArgs),
    /// Requeue failed jobs (then `fbpack run` the sweep file again).
    Retry(status::RetryArgs),
    /// Draw one of the paper's figures (fig2 … fig5), `cost` (error against CPU time) or
    /// `cgw15` (CGW'15 Fig. 1b of ellipsoids), as SVG or PNG from aggregated rows.
    Plot(plot::PlotArgs),
    /// What accuracy costs in time: phi ± se, bias against the slowest setting, CPU
    /// seconds per packing and the front, per (N, n_tau); with --target-se and
    /// --target-bias, the cheapest (N, n_tau, replicas) that meets them.
    Cost(cost::CostArgs),
    /// A paper's numbers beside fbpack's: per claim of the paper's data file (for
    /// Bargiel 2008: gamma_m, phi_max, phi*gamma, S, the mixtures' peak) the value with its
    /// standard error, the difference and whether it lies within the error bars; as a
    /// table or a GitHub (markdown) table.
    Compare(compare::CompareArgs),
    /// The geometry of a final packing (file or stored job): contacts at a gap tolerance
    /// and P(z), rattlers, contact types, the random contact equation, g(r), g2(r), local
    /// nematic order, q6 crystallinity; without a target, store the analysis of the
    /// finished jobs in --db that lack one.
    Analyze(analyze::AnalyzeArgs),
    /// Write a packing as a POV-Ray scene, and render it to PNG where povray is installed
    /// (on the PATH, or the binary the POVRAY environment variable names).
    Render(render::RenderArgs),
    /// Run a study on a Slurm cluster: the jobs not done become a job array, one SQLite
    /// shard per task, merged into the database by a dependent job (or `fbpack merge`).
    Submit(submit::SubmitArgs),
    /// Run one array task of a submission on its own shard (what `fbpack submit` runs).
    Worker(submit::WorkerArgs),
    /// Fold the shards of cluster submissions into the database (merging twice changes
    /// nothing).
    Merge(submit::MergeArgs),
    /// Watch the database in a browser: a local page with every study's progress, its
    /// query table and figure, running jobs live, and any job's packing in 3D
    /// (read-only; works while `fbpack run` writes).
    Serve(serve::ServeArgs),
}

fn main() -> ExitCode {
    quiet_on_closed_pipe();
    let cli = Cli::parse();
    log::init(cli.verbose);
    let result = match cli.command {
        Command::Pack(args) => pack::run(args),
        Command::Params(args) => params::run(args),
        Command::Run(args) => run::run(args),
        Command::Status(args) => status::run(args),
        Command::Query(args) => query::run(args),
        Command::Export(args) => export::run(args),
        Command::Import(args) => import::run(args),
        Command::Retry(args) => status::retry(args),
        Command::Plot(args) => plot::run(args),
        Command::Render(args) => render::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Submit(args) => submit::submit(args),
        Command::Worker(args) => submit::worker(args),
        Command::Merge(args) => submit::merge(args),
        Command::Cost(args) => cost::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Serve(args) => serve::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Like other command-line tools, end quietly when the reader of our output goes away
/// (`fbpack status | head`) instead of printing a panic: `print!` panics with "failed
/// printing to stdout" on a closed pipe, and this hook turns exactly that panic into exit
/// status 141 (128 + SIGPIPE, what a shell reports for a tool killed by the signal).
fn quiet_on_closed_pipe() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let p = info.payload();
        let msg = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to std") && msg.contains("Broken pipe") {
            std::process::exit(141);
        }
        default_hook(info);
    }));
}
