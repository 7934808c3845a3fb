//! `fbpack plot fig2|fig3|fig4|fig5|cost|cgw15|contacts`: one of the paper's figures
//! from aggregated rows, what accuracy costs in time, CGW'15's Fig. 1b of ellipsoids, or
//! the stored contacts. The figures'
//! data come from `fbpack_paper::figures`, a study's figure from the database and the
//! drawing from `fbpack_plot`; [`input`] reads `--rows` files, [`contacts`] writes the
//! contact figures.

mod args;
pub mod contacts;
pub mod input;

pub use args::{PlotArgs, PlotWhat};

use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use fbpack_plot::study::{default_study, study_figure};
use fbpack_scheduler::storage::store::Store;

use crate::study::resolve_study;

fn open(db: &Path) -> Result<Store> {
    Store::open_existing(db).with_context(|| format!("opening {}", db.display()))
}

/// Runs `fbpack plot`.
pub fn run(a: PlotArgs) -> Result<ExitCode> {
    if a.figure == PlotWhat::Contacts {
        return contacts::plot(&a);
    }
    let mut fig = match (a.figure.paper(), &a.rows, &a.db) {
        (Some(paper), Some(path), _) => paper.build(&input::read_rows(path)?)?,
        (_, None, Some(db)) => {
            let store = open(db)?;
            let kind = a.figure.kind();
            let study = resolve_study(&store, a.study.name(), default_study(kind))?;
            study_figure(&store, &study, kind)?
        }
        (None, Some(_), _) => bail!("plot {} reads a database: --db FILE", a.figure.kind()),
        (_, None, None) => bail!("give the rows to plot: --rows FILE.json|FILE.csv (or --db)"),
    };
    a.style(&mut fig, true);
    fbpack_plot::draw(&fig, &a.out)?;
    let points: usize = fig.series.iter().map(|s| s.points.len()).sum();
    println!(
        "wrote {} ({} series, {points} points)",
        a.out.display(),
        fig.series.len()
    );
    Ok(ExitCode::SUCCESS)
}
