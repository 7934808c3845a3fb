//! `fbpack compare`: fbpack's values beside every number a paper states, with standard
//! errors, differences and verdicts. The claims are data (`crates/paper/data/*.toml`),
//! measured by `fbpack_paper::claims`; this module parses flags, opens the database
//! read-only and prints ([`render`]). Its help lists the claims from the same file.

mod print;

use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use fbpack_paper::claims;
use fbpack_scheduler::storage::store::Store;

use crate::store_args::DbArg;

pub use print::{render, Style};

/// Output formats of `fbpack compare`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Aligned columns for a terminal.
    Table,
    /// A GitHub table, to paste into docs/REPRODUCTION.md.
    Markdown,
}

/// The paper `fbpack compare` reads by default.
pub const DEFAULT_PAPER: &str = "bargiel2008";

/// Printed under `fbpack compare --help`: every built-in paper's claims and where each
/// one's jobs come from, made from the paper files.
fn after_help() -> String {
    match fbpack_paper::papers() {
        Ok(papers) => papers
            .iter()
            .map(|p| p.sources_help())
            .collect::<Vec<_>>()
            .join("\n"),
        Err(e) => format!("(the built-in paper files do not parse: {e})"),
    }
}

/// Flags of `fbpack compare`.
#[derive(Args, Debug)]
#[command(after_help = after_help())]
#[command(mut_arg("db", |a| a.help("Database file (opened read-only)")))]
pub struct CompareArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// Output format: `table` (aligned columns) or `markdown` (a GitHub table).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// The paper whose claims are compared (one of the built-in paper files, listed
    /// below).
    #[arg(long, default_value = DEFAULT_PAPER)]
    pub paper: String,
}

/// Runs `fbpack compare`.
pub fn run(a: CompareArgs) -> Result<ExitCode> {
    let paper = fbpack_paper::paper(&a.paper)?;
    let path = a.db.path.display().to_string();
    if !a.db.path.exists() {
        bail!("{path}: no such database (`fbpack run SWEEP.toml` creates it)");
    }
    let Some(store) = Store::open_read_only(&a.db.path)? else {
        bail!("{path}: not an fbpack database (empty, or made by another version of fbpack)");
    };
    // the errors name the file already
    let report = claims::compare(&store, &paper)?;
    let style = match a.format {
        Format::Table => Style::Table,
        Format::Markdown => Style::Markdown,
    };
    print!("{}", render(&report, style));
    Ok(ExitCode::SUCCESS)
}
