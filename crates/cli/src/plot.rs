//! `fbpack plot fig2|fig3|fig4|fig5|cost`: one of the paper's figures from aggregated
//! rows, or what accuracy costs in time (`cost`, from the study's rows in a database).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use fbpack_scheduler::compare::most_seeds_per_point;
use fbpack_scheduler::query::{query, GroupRow, QueryTable, Selection};
use fbpack_scheduler::{Param, Store};

use crate::figure::{self, PaperFigure, Row};

/// What `fbpack plot` draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlotWhat {
    /// φ against γ for several (ε, ε_r) (Fig. 2 of the paper).
    Fig2,
    /// φ against γ up to γ = 80, with φ = 4.5/γ (Fig. 3).
    Fig3,
    /// S against γ (Fig. 4).
    Fig4,
    /// Bidisperse mixtures (Fig. 5).
    Fig5,
    /// Error of one packing's φ against its CPU seconds, the front marked (see `fbpack
    /// cost`); needs --db.
    Cost,
    /// Mean contact number <z> against γ (stored analyses, one series per --gap), and,
    /// where the study has rods with γ >= 5, φ·γ against <c>/2 beside the random contact
    /// equation into OUT-rce.EXT; needs --db.
    Contacts,
}

impl PlotWhat {
    fn paper(self) -> Option<PaperFigure> {
        match self {
            PlotWhat::Fig2 => Some(PaperFigure::Fig2),
            PlotWhat::Fig3 => Some(PaperFigure::Fig3),
            PlotWhat::Fig4 => Some(PaperFigure::Fig4),
            PlotWhat::Fig5 => Some(PaperFigure::Fig5),
            PlotWhat::Cost | PlotWhat::Contacts => None,
        }
    }
}

/// Flags of `fbpack plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// Which figure: one of the paper's, or `cost`.
    #[arg(value_enum)]
    pub figure: PlotWhat,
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
    /// Study (sweep name) in the database; default: the figure's own (fig2 … fig5,
    /// accuracy for cost), or the database's only study when it has just one. A point
    /// the study holds at several n_tau or eta0 is drawn at the one with the most seeds.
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
    /// plot contacts: the stored gap tolerances delta to draw <z> at (1e-4, 1e-3, 1e-2,
    /// 3e-2, 1e-1); repeat for several [default: 1e-3, 1e-2, 3e-2, 1e-1].
    #[arg(long = "gap", value_name = "DELTA", allow_hyphen_values = true)]
    pub gaps: Vec<f64>,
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

/// The study to read: `asked` if given (it must exist), else `default` if the database
/// has it, else the database's only study (said on standard error); otherwise an error
/// that lists the studies there are.
pub fn resolve_study(store: &Store, asked: Option<&str>, default: &str) -> Result<String> {
    if let Some(name) = asked {
        store.study_id(name)?;
        return Ok(name.to_string());
    }
    let names = store.study_names()?;
    if names.iter().any(|n| n == default) {
        return Ok(default.to_string());
    }
    match names.as_slice() {
        [only] => {
            eprintln!(
                "{} has no study `{default}`: using its only study, `{only}`",
                store.path()
            );
            Ok(only.clone())
        }
        [] => bail!(
            "{} holds no study yet (fbpack run SWEEP.toml)",
            store.path()
        ),
        _ => bail!(
            "{} has no study `{default}`; pick one with --study: {}",
            store.path(),
            names.join(", ")
        ),
    }
}

/// The grouping of the rows a paper figure is drawn from: its point, then the schedule
/// and start, of which one per point is drawn ([`one_schedule_per_point`]).
const FIGURE_BY: [Param; 8] = [
    Param::Gamma1,
    Param::Gamma2,
    Param::X1,
    Param::Eps,
    Param::EpsR,
    Param::N,
    Param::NTau,
    Param::Eta0,
];

/// The point part of [`FIGURE_BY`]: (γ1, γ2, x1, ε, ε_r, N).
const POINT_KEYS: usize = 6;

/// Per point, the one (n_tau, η_0) with the most finished jobs (on a tie the slower
/// n_tau; scheduler `compare::most_seeds_per_point`): a mean over several schedules is no
/// point of the figure. Returns the rows kept and the number of jobs left out.
fn one_schedule_per_point(table: &QueryTable) -> (Vec<&GroupRow>, u64) {
    let kept = most_seeds_per_point(table, &FIGURE_BY[..POINT_KEYS]);
    let left = kept.iter().map(|(_, l)| l).sum();
    (kept.into_iter().map(|(r, _)| r).collect(), left)
}

/// The rows of study `study`, read from the results database: mean and standard error
/// of φ and S per (γ1, γ2, x1, ε, ε_r, N), seeds folded; where the study holds several
/// n_tau or η_0 for a point, the one with the most seeds (said on stderr).
pub fn rows_from_store(store: &Store, study: &str) -> Result<Vec<Row>> {
    let sel = Selection {
        study: Some(study.into()),
        filters: vec![],
    };
    let table = query(store, &sel, Some(&FIGURE_BY))?;
    let (kept, left) = one_schedule_per_point(&table);
    if left > 0 {
        eprintln!(
            "study `{study}` holds several n_tau or eta0 for some points: drawing the one \
             with the most seeds per point, {left} jobs left out (fbpack query --study \
             {study} --by gamma1,n_tau,eta0 lists them all)"
        );
    }
    let rows: Vec<Row> = kept
        .into_iter()
        .map(|r| {
            let k = |i: usize| r.key[i];
            Row {
                gamma1: k(0).unwrap_or(0.0),
                gamma2: k(1),
                x1: k(2),
                eps: k(3).unwrap_or(0.0),
                eps_r: k(4).unwrap_or(0.0),
                n: k(5).unwrap_or(0.0) as u64,
                phi_mean: r.phi.mean,
                phi_stderr: r.phi.sem.unwrap_or(0.0),
                s_mean: r.nematic_s.map(|s| s.mean),
                s_stderr: r.nematic_s.map(|s| s.sem.unwrap_or(0.0)),
                count: r.count,
            }
        })
        .collect();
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
        return crate::contacts::plot(&a);
    }
    let mut fig = match (a.figure.paper(), &a.rows, &a.db) {
        (Some(paper), Some(path), _) => paper.build(&figure::read_rows(path)?)?,
        (Some(paper), None, Some(db)) => {
            let store = open(db)?;
            let study = resolve_study(&store, a.study.as_deref(), paper.study())?;
            paper.build(&rows_from_store(&store, &study)?)?
        }
        (None, None, Some(db)) => {
            let store = open(db)?;
            let study = resolve_study(&store, a.study.as_deref(), crate::cost::DEFAULT_STUDY)?;
            let report = crate::cost::report(&store, &study, &[])?;
            let mut fig = figure::cost_figure(&report)?;
            fig.log_x = true;
            fig
        }
        (None, Some(_), _) => bail!("plot cost reads a database: --db FILE"),
        (_, None, None) => bail!("give the rows to plot: --rows FILE.json|FILE.csv (or --db)"),
    };
    fig.log_x |= a.log_x;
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

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_scheduler::query::Stats;

    fn row(gamma1: f64, n_tau: f64, count: u64, phi: f64) -> GroupRow {
        let st = Stats {
            count,
            mean: phi,
            std: None,
            sem: None,
        };
        GroupRow {
            key: vec![
                Some(gamma1),
                None,
                None,
                Some(0.1),
                Some(0.02),
                Some(2000.0),
                Some(n_tau),
                Some(0.7),
            ],
            count,
            phi: st,
            nematic_s: None,
            iterations_mean: 1.0,
            cpu_seconds_mean: 1.0,
        }
    }

    #[test]
    fn a_point_is_drawn_at_one_schedule_the_one_with_most_seeds() {
        let rows = [
            row(0.4, 1e5, 10, 0.694),
            row(0.4, 1e6, 5, 0.705),
            // a tie: the slower schedule
            row(1.0, 1e5, 5, 0.66),
            row(1.0, 1e6, 5, 0.67),
            row(2.0, 1e4, 3, 0.60),
        ];
        let table = QueryTable {
            by: FIGURE_BY.to_vec(),
            rows: rows.to_vec(),
        };
        let (kept, left) = one_schedule_per_point(&table);
        let got: Vec<(f64, f64)> = kept
            .iter()
            .map(|r| (r.key[0].unwrap(), r.phi.mean))
            .collect();
        assert_eq!(got, vec![(0.4, 0.694), (1.0, 0.67), (2.0, 0.60)]);
        assert_eq!(left, 10);
    }
}
