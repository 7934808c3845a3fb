//! What accuracy costs, as a figure: the error of one packing's φ against its CPU
//! seconds, from the rows of `fbpack cost` ([`CostReport`]).

use std::collections::BTreeMap;

use fbpack_kernel::param::Param;
use fbpack_stats::accuracy::CostReport;

use super::model::{Figure, FigureError, Point, Reference, Series};

/// The study the cost figure (and `fbpack cost`) reads by default.
pub const COST_STUDY: &str = "accuracy";

/// The grouping of the cost rows: every physics parameter, with `n` and `n_tau`; the
/// families are the distinct values of all but `n` and `n_tau`.
pub const COST_BY: [Param; 7] = [
    Param::Gamma1,
    Param::Gamma2,
    Param::X1,
    Param::Eps,
    Param::EpsR,
    Param::N,
    Param::NTau,
];

/// Shortest decimal text of a parameter value.
fn num(v: f64) -> String {
    format!("{v}")
}

/// What accuracy costs: the error of one packing's φ (√(bias² + sd²), see
/// `fbpack_stats::accuracy`) on a log₁₀ ordinate against its CPU seconds on a
/// logarithmic abscissa, one series per family and N (its points are the N_τ values),
/// and per family a black line through the front. Families are labelled by the
/// parameters that tell them apart. The error bars carry the bias's standard error into
/// the error (|bias| · se(bias) / error, then to log₁₀); the uncertainty of sd itself is
/// left out. Settings with one packing (no sd) are left out.
pub fn cost_figure(rep: &CostReport) -> Result<Figure, FigureError> {
    let mut fig = Figure::new(
        "What accuracy costs: error of one packing against its CPU time",
        "CPU seconds per packing",
        "log₁₀ of the error of one packing's φ, √(bias² + sd²)",
    );
    fig.log_x = true;
    // label families by the key values that differ between them
    let differs = |i: usize| {
        rep.families
            .iter()
            .any(|f| f.key[i].1.map(f64::to_bits) != rep.families[0].key[i].1.map(f64::to_bits))
    };
    let varying: Vec<usize> = match rep.families.first() {
        Some(f) => (0..f.key.len()).filter(|&i| differs(i)).collect(),
        None => Vec::new(),
    };
    for f in &rep.families {
        let fam: Vec<String> = varying
            .iter()
            .map(|&i| {
                let (p, v) = f.key[i];
                let name = match p.name() {
                    "gamma1" => "γ",
                    other => other,
                };
                v.map_or(format!("{name} = -"), |x| format!("{name} = {}", num(x)))
            })
            .collect();
        let fam = fam.join(", ");
        let mut by_n: BTreeMap<u64, Vec<Point>> = BTreeMap::new();
        let mut front: Vec<(f64, f64)> = Vec::new();
        for s in &f.settings {
            let Some(err) = s.error.filter(|e| *e > 0.0) else {
                continue;
            };
            let y_err = match s.bias_se {
                Some(se) => s.bias.abs() * se / err / err / std::f64::consts::LN_10,
                None => 0.0,
            };
            by_n.entry(s.n).or_default().push(Point {
                x: s.cpu_seconds,
                y: err.log10(),
                y_err,
            });
            if s.on_front {
                front.push((s.cpu_seconds, err.log10()));
            }
        }
        let sep = if fam.is_empty() { "" } else { ", " };
        for (n, mut points) in by_n {
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            fig.series.push(Series {
                label: format!("{fam}{sep}N = {n}"),
                points,
            });
        }
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        if front.len() >= 2 {
            fig.references.push(Reference {
                label: if fam.is_empty() {
                    "front".into()
                } else {
                    format!("front ({fam})")
                },
                points: front,
            });
        }
    }
    if fig.series.is_empty() {
        return Err(FigureError::Empty(
            "no setting has two or more packings: nothing to draw".into(),
        ));
    }
    Ok(fig)
}
