//! `fbpack compare`: fbpack's values beside every number the paper states (Bargiel, ICCS
//! 2008, Sec. 3), with standard errors, differences and verdicts. The claims and their
//! arithmetic live in `fbpack_scheduler::compare`; this file parses flags, opens the
//! database read-only and prints.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use fbpack_scheduler::compare::{self, Style};
use fbpack_scheduler::Store;

/// Output formats of `fbpack compare`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Aligned columns for a terminal.
    Table,
    /// A GitHub table, to paste into docs/REPRODUCTION.md.
    Markdown,
}

/// Where the claims' jobs come from (printed under `fbpack compare --help`).
const AFTER_HELP: &str = "Where each claim's jobs come from: claims 1, 2 and 5 (one \
    species, eps = 0.1, eps_r = 0.02) from study fig3, fig2 or fig4, whichever holds the \
    most such jobs; claim 4 (gamma > 10) from fig3; claims 3 and 5-8 (the three \
    eps/eps_r curves of Figs. 2 and 4) from fig2 or fig4; claims 9 and 10 (two species) \
    from fig5. Where the database has none of a claim's studies, every finished job with \
    those parameters is used. The data column names the source, N, n_tau and seeds per \
    point; a claim without data prints `no data` and the study (sweeps/NAME.toml) that \
    provides it. The database is only read, so a running study may be compared.";

/// Flags of `fbpack compare`.
#[derive(Args, Debug)]
#[command(after_help = AFTER_HELP)]
pub struct CompareArgs {
    /// Database file (opened read-only).
    #[arg(long, default_value = "fbpack.sqlite")]
    pub db: PathBuf,
    /// Output format: `table` (aligned columns) or `markdown` (a GitHub table).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Runs `fbpack compare`.
pub fn run(a: CompareArgs) -> Result<ExitCode> {
    let path = a.db.display().to_string();
    if !a.db.exists() {
        bail!("{path}: no such database (`fbpack run SWEEP.toml` creates it)");
    }
    let Some(store) = Store::open_read_only(&a.db)? else {
        bail!("{path}: not an fbpack database (empty, or made by another version of fbpack)");
    };
    // the errors name the file already
    let report = compare::compare(&store)?;
    let style = match a.format {
        Format::Table => Style::Table,
        Format::Markdown => Style::Markdown,
    };
    print!("{}", compare::render(&report, style));
    Ok(ExitCode::SUCCESS)
}
