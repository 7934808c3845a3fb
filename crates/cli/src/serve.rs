//! `fbpack serve`: a live local web page of a results database (crate `fbpack-serve`),
//! with the study figures drawn by the code of `fbpack plot`.

use std::net::IpAddr;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{bail, Result};
use clap::Args;
use fbpack_kernel::HistoryPoint;
use fbpack_scheduler::query::{query, Selection};
use fbpack_scheduler::{Param, Store};
use fbpack_serve::{Figures, Options};

use fbpack_paper::figures::{Figure, PaperFigure, Point, Series};

use crate::plot::{cost::cost_figure, draw::svg};
use crate::store_args::DbArg;

/// Flags of `fbpack serve`.
#[derive(Args, Debug)]
#[command(mut_arg("db", |a| a.help(
    "Database file. It is opened read-only and may be written by `fbpack run` workers \
     meanwhile; a missing file, a file that is not an fbpack database and a newer schema \
     are refused at start"
)))]
pub struct ServeArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// Port to listen on; 0 takes any free port (the address is printed on start).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Address to listen on. The default serves this machine only. Any other address
    /// (e.g. 0.0.0.0 for every interface) makes every study and packing of the database
    /// readable from the network, without a password; serve says so on start.
    #[arg(long, default_value = "127.0.0.1", value_name = "IP")]
    pub bind: IpAddr,
}

/// The figures of `fbpack plot`, drawn as SVG text.
struct PlotFigures;

const KINDS: [(&str, &str); 5] = [
    ("fig2", "φ against γ, one curve per (ε, ε_r)"),
    ("fig3", "φ against γ over the whole range, with φ = 4.5/γ"),
    ("fig4", "the nematic order S against γ"),
    (
        "fig5",
        "bidisperse mixtures: φ against γ1, one curve per γ2",
    ),
    ("cost", "error of one packing against its CPU seconds"),
];

fn paper(kind: &str) -> Option<PaperFigure> {
    match kind {
        "fig2" => Some(PaperFigure::Fig2),
        "fig3" => Some(PaperFigure::Fig3),
        "fig4" => Some(PaperFigure::Fig4),
        "fig5" => Some(PaperFigure::Fig5),
        _ => None,
    }
}

/// The most points of a history drawn (evenly thinned beyond, the last one always kept).
const HISTORY_POINTS: usize = 400;

impl Figures for PlotFigures {
    fn kinds(&self) -> Vec<(String, String)> {
        KINDS
            .iter()
            .map(|(n, d)| (n.to_string(), d.to_string()))
            .collect()
    }

    /// The figure named by the study's name (`fig3-quick` → fig3, `accuracy…` → cost), else
    /// fig5 for a study of mixtures, else fig3.
    fn default_kind(&self, store: &Store, study: &str) -> Result<String> {
        for (kind, _) in KINDS {
            let own = if kind == "cost" {
                crate::cost::DEFAULT_STUDY
            } else {
                kind
            };
            if study.starts_with(own) {
                return Ok(kind.to_string());
            }
        }
        let sel = Selection {
            study: Some(study.into()),
            filters: vec!["gamma2!=null".parse()?],
        };
        let mixtures = query(store, &sel, Some(&[Param::Gamma2]))?;
        Ok(if mixtures.rows.is_empty() {
            "fig3"
        } else {
            "fig5"
        }
        .to_string())
    }

    /// What `fbpack plot KIND --db DB --study STUDY --out F.svg` writes to F.svg.
    fn study_svg(&self, store: &Store, study: &str, kind: &str) -> Result<String> {
        let fig = match paper(kind) {
            Some(p) => p.build(&crate::plot::rows_from_store(store, study)?)?,
            None if kind == "cost" => {
                let report = crate::cost::report(store, study, &[])?;
                let mut fig = cost_figure(&report)?;
                fig.log_x = true;
                fig
            }
            None => bail!("no figure `{kind}`"),
        };
        svg(&fig)
    }

    fn history_svg(&self, job: &str, history: &[HistoryPoint]) -> Result<String> {
        let step = history.len().div_ceil(HISTORY_POINTS).max(1);
        let mut kept: Vec<&HistoryPoint> = history.iter().step_by(step).collect();
        if let Some(last) = history.last() {
            if !std::ptr::eq(*kept.last().expect("a history has points"), last) {
                kept.push(last);
            }
        }
        let note = if step > 1 {
            format!(", every {step}th of {} points", history.len())
        } else {
            String::new()
        };
        let mut fig = Figure::new(
            &format!("Convergence of job {}{note}", &job[..job.len().min(12)]),
            "iteration",
            "density η",
        );
        let series = |label: &str, f: fn(&HistoryPoint) -> f64| Series {
            label: label.into(),
            points: kept
                .iter()
                .map(|h| Point {
                    x: h.iteration as f64,
                    y: f(h),
                    y_err: 0.0,
                })
                .collect(),
        };
        fig.series = vec![
            series("η_nom (outer diameters)", |h| h.eta_nom),
            series("η_act (inner diameters, overlap-free)", |h| h.eta_act),
        ];
        fig.size = (760, 420);
        svg(&fig)
    }
}

/// Runs `fbpack serve`.
pub fn run(a: ServeArgs) -> Result<ExitCode> {
    let opts = Options {
        db: a.db.path.clone(),
        bind: a.bind,
        port: a.port,
    };
    let server = fbpack_serve::bind(&opts, Arc::new(PlotFigures))?;
    let addr = server.local_addr();
    let open = if addr.ip().is_unspecified() {
        format!("http://127.0.0.1:{}/", addr.port())
    } else {
        format!("http://{addr}/")
    };
    println!(
        "fbpack serve: {open} (database {}, read-only; Ctrl-C stops)",
        a.db.path.display()
    );
    if !addr.ip().is_loopback() {
        eprintln!(
            "warning: listening on {addr} (--bind {}): the pages, with every study and packing \
             of {}, are reachable from other machines, without a password; the default \
             --bind 127.0.0.1 serves this machine only",
            a.bind,
            a.db.path.display()
        );
    }
    server.run()?;
    Ok(ExitCode::SUCCESS)
}
