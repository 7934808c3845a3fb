//! `fbpack export`: results as CSV or JSON, and final packings in the `fbpack pack --out`
//! JSON format.

use std::fmt::Display;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Args;
use fbpack_format::{write_atomic, PackingDoc};
use fbpack_scheduler::store::ResultRow;
use fbpack_scheduler::Store;

use crate::query::Format;
use crate::store_args::{DbArg, StudyArg, WhereArg};
use crate::table::Columns;

/// Flags of `fbpack export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// The study (`--study`).
    #[command(flatten)]
    pub study: StudyArg,
    /// Conditions on parameters (`--where`).
    #[command(flatten)]
    pub filter: WhereArg,
    /// Format of the results (csv or json; one row per finished job).
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Write to this file instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Export the final packing of this one job instead (a unique prefix of its id), in
    /// the `fbpack pack --out` JSON format.
    #[arg(long, value_name = "ID")]
    pub job: Option<String>,
    /// Also write the final packing of every selected job to DIR/<job id>.json.
    #[arg(long, value_name = "DIR")]
    pub packings: Option<PathBuf>,
}

/// Runs `fbpack export`.
pub fn run(a: ExportArgs) -> Result<ExitCode> {
    let sel = crate::query::selection(&a.study.name, &a.filter.conditions)?;
    let store = Store::open_existing(&a.db.path)?;
    if let Some(prefix) = &a.job {
        let id = store.find_job(prefix)?;
        let packing = store.packing(&id)?;
        emit(&a.out, &PackingDoc::from_packing(&packing).to_json())?;
        return Ok(ExitCode::SUCCESS);
    }
    let rows = store.results(&sel)?;
    let an = store.analyses(&sel)?;
    let bytes = match a.format {
        Format::Csv => {
            let mut cols = columns(&rows);
            crate::contacts::export_columns(&mut cols, &rows, &an);
            cols.csv().into_bytes()
        }
        Format::Json => {
            let with = |r: &ResultRow| {
                crate::contacts::export_json(fbpack_scheduler::json::result(r), an.get(&r.id))
            };
            let mut v = serde_json::to_vec_pretty(&rows.iter().map(with).collect::<Vec<_>>())?;
            v.push(b'\n');
            v
        }
        Format::Table => bail!("--format table is not an export format: use csv or json"),
    };
    emit(&a.out, &bytes)?;
    if let Some(dir) = &a.packings {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for r in &rows {
            let path = dir.join(format!("{}.json", r.id));
            let packing = store.packing(&r.id)?;
            write_atomic(&path, &PackingDoc::from_packing(&packing).to_json())
                .with_context(|| format!("writing {}", path.display()))?;
        }
        eprintln!("wrote {} packings to {}", rows.len(), dir.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn emit(out: &Option<PathBuf>, bytes: &[u8]) -> Result<()> {
    match out {
        Some(path) => {
            write_atomic(path, bytes).with_context(|| format!("writing {}", path.display()))
        }
        None => {
            let mut o = std::io::stdout().lock();
            o.write_all(bytes).context("writing to standard output")?;
            o.flush().context("writing to standard output")
        }
    }
}

/// The columns of a finished job in `fbpack export`'s CSV.
const COLUMNS: [&str; 27] = [
    "job",
    "n",
    "gamma1",
    "gamma2",
    "x1",
    "eps",
    "eps_r",
    "n_tau",
    "eta0",
    "seed",
    "max_iter",
    "growth_g0",
    "growth_iter",
    "growth_tol",
    "phi",
    "nematic_s",
    "iterations",
    "contraction_iterations",
    "phi_contraction",
    "converged",
    "cpu_seconds",
    "wall_seconds",
    "attempts",
    "fbpack_version",
    "host",
    "started_at",
    "finished_at",
];

/// One row per finished job (written as CSV by the `csv` crate, which quotes a host
/// name with a comma): the job, its parameters, its result, where and when it ran.
fn columns(rows: &[ResultRow]) -> Columns {
    let mut c = Columns::new(COLUMNS);
    for r in rows {
        let p = &r.params;
        let (gamma2, x1, s) = (Blank(p.gamma2), Blank(p.x1), Blank(r.nematic_s));
        // one cell per name of COLUMNS, in its order
        #[rustfmt::skip]
        let cells: [&dyn Display; COLUMNS.len()] = [
            &r.id,
            &p.n, &p.gamma1, &gamma2, &x1, &p.eps, &p.eps_r, &p.n_tau, &p.eta0, &p.seed,
            &p.max_iter, &p.growth_g0, &p.growth_iter, &p.growth_tol,
            &r.phi, &s, &r.iterations, &r.contraction_iterations, &r.phi_contraction,
            &r.converged, &r.cpu_seconds, &r.wall_seconds, &r.attempts,
            &r.fbpack_version, &r.host, &r.started_at, &r.finished_at,
        ];
        c.rows.push(cells.iter().map(|v| v.to_string()).collect());
    }
    c
}

/// A number, or nothing (an empty cell) where there is none.
struct Blank(Option<f64>);

impl Display for Blank {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(v) => write!(f, "{v}"),
            None => Ok(()),
        }
    }
}
