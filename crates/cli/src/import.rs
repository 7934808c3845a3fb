//! `fbpack import`: rebuild a database from a shipped results dataset (`results/`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use fbpack_scheduler::storage::dataset;
use fbpack_scheduler::storage::store::Store;

use crate::store_args::DbArg;

/// Flags of `fbpack import`.
#[derive(Args, Debug)]
#[command(mut_arg("db", |a| a.help(
    "Database file to import into (created if missing; an existing one keeps what it \
     holds, and a job it holds with a different result refuses the import)"
)))]
pub struct ImportArgs {
    /// The dataset: a directory holding jobs.jsonl and studies.jsonl (such as the
    /// repository's results/), or a jobs.jsonl file.
    #[arg(value_name = "DATASET")]
    pub dataset: PathBuf,
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
}

/// Runs `fbpack import`.
pub fn run(a: ImportArgs) -> Result<ExitCode> {
    let fresh = !a.db.path.exists();
    let mut store = Store::open(&a.db.path)?;
    let r = match dataset::import(&mut store, &a.dataset) {
        Ok(r) => r,
        Err(e) => {
            // a refused import into a new path leaves no empty database behind
            drop(store);
            if fresh {
                for suffix in ["", "-wal", "-shm"] {
                    let mut p = a.db.path.clone().into_os_string();
                    p.push(suffix);
                    let _ = std::fs::remove_file(p);
                }
            }
            return Err(e.into());
        }
    };
    println!(
        "{}: imported {} rows from {}: {} results new, {} already stored; {} analyses new; \
         {} shipped packings new; studies: {} new, {} already stored; {} jobs of the studies \
         have no result yet (pending)",
        a.db.path.display(),
        r.rows,
        a.dataset.display(),
        r.results_new,
        r.results_same,
        r.analyses_new,
        r.packings_new,
        r.studies_new,
        r.studies_same,
        r.pending
    );
    Ok(ExitCode::SUCCESS)
}
