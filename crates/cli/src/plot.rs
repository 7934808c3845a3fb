//! `fbpack plot fig2|fig3|fig4|fig5`: one of the paper's figures from aggregated rows.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::Args;

use crate::figure::{self, PaperFigure, Row};

/// Flags of `fbpack plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// Which figure of the paper.
    #[arg(value_enum)]
    pub figure: PaperFigure,
    /// Output file: .svg or .png.
    #[arg(long)]
    pub out: PathBuf,
    /// Aggregated rows (one per grid point) as a JSON array or a CSV file with a header:
    /// gamma1, gamma2, x1, eps, eps_r, n, phi_mean, phi_stderr, s_mean, s_stderr, count. The
    /// output of `fbpack query --by gamma1,gamma2,x1,eps,eps_r,n --format json|csv` works.
    #[arg(long)]
    pub rows: Option<PathBuf>,
    /// Results database to read the rows from (instead of --rows).
    #[arg(long, conflicts_with = "rows")]
    pub db: Option<PathBuf>,
    /// Study (sweep name) in the database; default: the figure's own (fig2 … fig5).
    #[arg(long)]
    pub study: Option<String>,
    /// Logarithmic gamma axis (points at gamma = 0 are then left out).
    #[arg(long)]
    pub log_x: bool,
    /// Replace the figure's caption.
    #[arg(long)]
    pub title: Option<String>,
    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "900x650", value_parser = parse_size)]
    pub size: (u32, u32),
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{s:?} is not WIDTHxHEIGHT"))?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("width {w:?} is not a whole number"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("height {h:?} is not a whole number"))?;
    if !(100..=10_000).contains(&w) || !(100..=10_000).contains(&h) {
        return Err(format!("{w}x{h}: each side must be 100 to 10000 pixels"));
    }
    Ok((w, h))
}

/// The rows of one study, read from the results database.
///
/// Not connected yet: this is where the scheduler's query API (mean and standard error
/// of φ and S per grid point of study `study`) is to be called and mapped onto [`Row`].
fn rows_from_db(db: &std::path::Path, study: &str) -> Result<Vec<Row>> {
    bail!(
        "reading rows from a database ({}, study {study}) is not connected yet; \
         pass the aggregated rows with --rows FILE.json|FILE.csv",
        db.display()
    )
}

/// Runs `fbpack plot`.
pub fn run(a: PlotArgs) -> Result<ExitCode> {
    let rows = match (&a.rows, &a.db) {
        (Some(path), _) => figure::read_rows(path)?,
        (None, Some(db)) => rows_from_db(db, a.study.as_deref().unwrap_or(a.figure.study()))?,
        (None, None) => bail!("give the rows to plot: --rows FILE.json|FILE.csv (or --db)"),
    };
    let mut fig = a.figure.build(&rows)?;
    fig.log_x = a.log_x;
    fig.size = a.size;
    if let Some(t) = a.title {
        fig.title = t;
    }
    figure::draw(&fig, &a.out)?;
    let points: usize = fig.series.iter().map(|s| s.points.len()).sum();
    println!(
        "wrote {} ({} series, {points} points)",
        a.out.display(),
        fig.series.len()
    );
    Ok(ExitCode::SUCCESS)
}
