//! `fbpack plot fig2|fig3|fig4|fig5|cost|contacts`: one of the paper's figures from
//! aggregated rows, what accuracy costs in time, or the stored contacts. The figures'
//! data come from `fbpack_paper::figures` ([`cost`] and [`contacts`] make fbpack's own);
//! [`input`] reads `--rows` files; [`draw`] draws with plotters.

mod args;
pub mod contacts;
pub mod cost;
pub mod draw;
pub mod input;

pub use args::{PlotArgs, PlotWhat};

use std::path::Path;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use fbpack_paper::figures::{rows_of, Row, FIGURE_BY};
use fbpack_scheduler::query::{query, Selection};
use fbpack_scheduler::Store;

use crate::study::resolve_study;

/// The rows of study `study`, read from the results database: mean and standard error
/// of φ and S per (γ1, γ2, x1, ε, ε_r, N), seeds folded; where the study holds several
/// n_tau or η_0 for a point, the one with the most seeds (said on stderr).
pub fn rows_from_store(store: &Store, study: &str) -> Result<Vec<Row>> {
    let sel = Selection {
        study: Some(study.into()),
        filters: vec![],
    };
    let table = query(store, &sel, Some(&FIGURE_BY))?;
    let (rows, left) = rows_of(&table);
    if left > 0 {
        eprintln!(
            "study `{study}` holds several n_tau or eta0 for some points: drawing the one \
             with the most seeds per point, {left} jobs left out (fbpack query --study \
             {study} --by gamma1,n_tau,eta0 lists them all)"
        );
    }
    if rows.is_empty() {
        bail!(
            "study `{study}` in {} has no finished jobs yet (fbpack status)",
            store.path()
        );
    }
    Ok(rows)
}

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
        (Some(paper), None, Some(db)) => {
            let store = open(db)?;
            let study = resolve_study(&store, a.study.name(), paper.study())?;
            paper.build(&rows_from_store(&store, &study)?)?
        }
        (None, None, Some(db)) => {
            let store = open(db)?;
            let study = resolve_study(&store, a.study.name(), crate::cost::DEFAULT_STUDY)?;
            let report = crate::cost::report(&store, &study, &[])?;
            let mut fig = cost::cost_figure(&report)?;
            fig.log_x = true;
            fig
        }
        (None, Some(_), _) => bail!("plot cost reads a database: --db FILE"),
        (_, None, None) => bail!("give the rows to plot: --rows FILE.json|FILE.csv (or --db)"),
    };
    a.style(&mut fig, true);
    draw::draw(&fig, &a.out)?;
    let points: usize = fig.series.iter().map(|s| s.points.len()).sum();
    println!(
        "wrote {} ({} series, {points} points)",
        a.out.display(),
        fig.series.len()
    );
    Ok(ExitCode::SUCCESS)
}
