//! Fig. 1b of CGW'15 (Bargieł et al. 2015): φ of ellipsoids with semi-axes
//! 1 : α^β : α against α, one curve per β, from the query rows grouped by [`CGW15_BY`]
//! (one schedule per point, [`crate::setting::most_seeds_per_point`]).

use fbpack_kernel::param::Param;
use fbpack_stats::aggregate::QueryTable;

use super::model::{Figure, FigureError, Point, Series};
use crate::setting::most_seeds_per_point;

/// The study Fig. 1b is drawn from by default (`sweeps/cgw15.toml`).
pub const CGW15_STUDY: &str = "cgw15";

/// The grouping of Fig. 1b's rows: its point (the first [`CGW15_POINT_KEYS`]: α, β, ε,
/// ε_r, N), then the schedule and start, of which one per point is drawn.
pub const CGW15_BY: [Param; 7] = [
    Param::Alpha,
    Param::Beta,
    Param::Eps,
    Param::EpsR,
    Param::N,
    Param::NTau,
    Param::Eta0,
];

/// The point part of [`CGW15_BY`].
pub const CGW15_POINT_KEYS: usize = 5;

/// Shortest decimal text of a parameter value.
fn num(v: f64) -> String {
    format!("{v}")
}

/// Fig. 1b from a table grouped by [`CGW15_BY`]: φ (mean ± se over seeds) against α,
/// one curve per β (and per (ε, ε_r) where the rows hold several), the ellipsoid rows
/// only (those with α). Per point the (n_tau, η_0) with the most seeds; returns the
/// figure and the number of jobs left out.
pub fn cgw15_figure(table: &QueryTable) -> Result<(Figure, u64), FigureError> {
    let ix = |p: Param| table.by.iter().position(|b| *b == p);
    let kept = most_seeds_per_point(table, &CGW15_BY[..CGW15_POINT_KEYS]);
    let get = |key: &[Option<f64>], p: Param| ix(p).and_then(|i| key.get(i).copied().flatten());
    let rows: Vec<_> = kept
        .iter()
        .filter(|(r, _)| get(&r.key, Param::Alpha).is_some())
        .collect();
    if rows.is_empty() {
        return Err(FigureError::NoRows(
            "CGW'15 Fig. 1b (rows with alpha)".into(),
        ));
    }
    let left = rows.iter().map(|(_, l)| l).sum();
    // the curves: β, then (ε, ε_r)
    let curve = |key: &[Option<f64>]| {
        [Param::Beta, Param::Eps, Param::EpsR].map(|p| get(key, p).unwrap_or(0.0))
    };
    let mut curves: Vec<[f64; 3]> = rows.iter().map(|(r, _)| curve(&r.key)).collect();
    curves.sort_by(|a, b| a.partial_cmp(b).expect("finite parameters"));
    curves.dedup();
    let mut eps: Vec<[f64; 2]> = curves.iter().map(|c| [c[1], c[2]]).collect();
    eps.sort_by(|a, b| a.partial_cmp(b).expect("finite parameters"));
    eps.dedup();
    let mut ns: Vec<f64> = rows
        .iter()
        .filter_map(|(r, _)| get(&r.key, Param::N))
        .collect();
    ns.sort_by(f64::total_cmp);
    ns.dedup();
    let n_text: Vec<String> = ns.iter().map(|n| num(*n)).collect();
    let eps_note = match eps.as_slice() {
        [[e, er]] => format!(", ε = {}, ε_r = {}", num(*e), num(*er)),
        _ => String::new(),
    };
    let mut fig = Figure::new(
        &format!(
            "Ellipsoids 1 : α^β : α, CGW'15 Fig. 1b (N = {}{eps_note})",
            n_text.join("/")
        ),
        "long semi-axis α (semi-axes 1 : α^β : α)",
        "packing density φ",
    );
    fig.series = curves
        .iter()
        .map(|c| {
            let mut points: Vec<Point> = rows
                .iter()
                .filter(|(r, _)| curve(&r.key) == *c)
                .map(|(r, _)| Point {
                    x: get(&r.key, Param::Alpha).unwrap_or(f64::NAN),
                    y: r.phi.mean,
                    y_err: r.phi.sem.unwrap_or(0.0),
                })
                .collect();
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            let label = if eps.len() > 1 {
                format!("β = {}, ε = {}, ε_r = {}", num(c[0]), num(c[1]), num(c[2]))
            } else {
                format!("β = {}", num(c[0]))
            };
            Series { label, points }
        })
        .collect();
    Ok((fig, left))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_stats::aggregate::{GroupRow, Stats};

    fn row(alpha: Option<f64>, beta: f64, n_tau: f64, count: u64, phi: f64) -> GroupRow {
        GroupRow {
            key: vec![
                alpha,
                alpha.map(|_| beta),
                Some(0.1),
                Some(0.6),
                Some(1000.0),
                Some(n_tau),
                Some(0.8),
            ],
            count,
            phi: Stats {
                count,
                mean: phi,
                std: None,
                sem: (count > 1).then_some(0.001 * count as f64),
            },
            nematic_s: None,
            iterations_mean: 500.0,
            cpu_seconds_mean: 1.0,
        }
    }

    #[test]
    fn one_curve_per_beta_sorted_by_alpha_one_schedule_per_point() {
        let table = QueryTable {
            by: CGW15_BY.to_vec(),
            rows: vec![
                row(None, 0.0, 4000.0, 3, 0.64), // a sphere job: not drawn
                row(Some(1.8), 0.0, 4000.0, 2, 0.673),
                row(Some(1.2), 0.0, 4000.0, 2, 0.652),
                row(Some(1.69), 0.5, 4000.0, 2, 0.689),
                row(Some(1.69), 0.5, 1000.0, 1, 0.70), // fewer seeds: left out
                row(Some(1.44), 0.5, 4000.0, 2, 0.677),
            ],
        };
        let (fig, left) = cgw15_figure(&table).unwrap();
        assert_eq!(left, 1);
        let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["β = 0", "β = 0.5"]);
        let pts = |k: usize| -> Vec<(f64, f64, f64)> {
            fig.series[k]
                .points
                .iter()
                .map(|p| (p.x, p.y, p.y_err))
                .collect()
        };
        assert_eq!(pts(0), [(1.2, 0.652, 0.002), (1.8, 0.673, 0.002)]);
        assert_eq!(pts(1), [(1.44, 0.677, 0.002), (1.69, 0.689, 0.002)]);
        assert!(
            fig.title.contains("N = 1000, ε = 0.1, ε_r = 0.6"),
            "{}",
            fig.title
        );
        let spheres = QueryTable {
            by: CGW15_BY.to_vec(),
            rows: vec![row(None, 0.0, 4000.0, 3, 0.64)],
        };
        assert!(cgw15_figure(&spheres).is_err());
    }
}
