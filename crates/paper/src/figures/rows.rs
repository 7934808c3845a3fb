//! The rows a figure is drawn from: one per grid point, its parameters and the mean and
//! standard error of φ and S; made from the scheduler's query rows, one setting per
//! point ([`crate::setting`]).

use fbpack_kernel::param::Param;
use fbpack_stats::aggregate::{GroupRow, QueryTable};
use serde::{Deserialize, Serialize};

use crate::setting::most_seeds_per_point;

/// One aggregated grid point: the parameters that tell the figures' curves apart, and the
/// mean and standard error of φ and S over the `count` converged replicas.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Aspect ratio of species 1 (the only species of a monodisperse packing).
    pub gamma1: f64,
    /// Aspect ratio of species 2 of a bidisperse mixture; `None` when monodisperse.
    #[serde(default)]
    pub gamma2: Option<f64>,
    /// Number fraction of species 1 in a mixture; `None` when monodisperse or not recorded.
    #[serde(default)]
    pub x1: Option<f64>,
    /// Translation factor ε.
    pub eps: f64,
    /// Rotation factor ε_r.
    pub eps_r: f64,
    /// Number of particles.
    pub n: u64,
    /// Mean packing fraction.
    pub phi_mean: f64,
    /// Standard error of the mean packing fraction.
    pub phi_stderr: f64,
    /// Mean nematic order parameter (`None` for spheres, which have no axis).
    #[serde(default)]
    pub s_mean: Option<f64>,
    /// Standard error of the mean S.
    #[serde(default)]
    pub s_stderr: Option<f64>,
    /// Number of replicas averaged.
    pub count: u64,
}

/// The grouping of the rows a figure is drawn from: its point (the first [`POINT_KEYS`]:
/// γ1, γ2, x1, ε, ε_r, N), then the schedule and start, of which one per point is drawn.
pub const FIGURE_BY: [Param; 8] = [
    Param::Gamma1,
    Param::Gamma2,
    Param::X1,
    Param::Eps,
    Param::EpsR,
    Param::N,
    Param::NTau,
    Param::Eta0,
];

/// The point part of [`FIGURE_BY`].
pub const POINT_KEYS: usize = 6;

/// Per point of a table grouped by [`FIGURE_BY`], the one (n_tau, η_0) with the most
/// finished jobs (on a tie the slower n_tau; [`most_seeds_per_point`]): a mean over
/// several schedules is no point of a figure. Returns the rows kept and the number of
/// jobs left out.
pub fn one_schedule_per_point(table: &QueryTable) -> (Vec<&GroupRow>, u64) {
    let kept = most_seeds_per_point(table, &FIGURE_BY[..POINT_KEYS]);
    let left = kept.iter().map(|(_, l)| l).sum();
    (kept.into_iter().map(|(r, _)| r).collect(), left)
}

/// The figure rows of a table grouped by [`FIGURE_BY`], one schedule per point, and the
/// number of jobs left out.
pub fn rows_of(table: &QueryTable) -> (Vec<Row>, u64) {
    let (kept, left) = one_schedule_per_point(table);
    let rows = kept
        .into_iter()
        .map(|r| {
            let k = |i: usize| r.key.get(i).copied().flatten();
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
    (rows, left)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_stats::aggregate::Stats;

    fn row(gamma1: f64, n_tau: f64, count: u64, phi: f64, sem: Option<f64>) -> GroupRow {
        let st = Stats {
            count,
            mean: phi,
            std: None,
            sem,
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
            row(0.4, 1e5, 10, 0.694, Some(0.001)),
            row(0.4, 1e6, 5, 0.705, Some(0.001)),
            // a tie: the slower schedule
            row(1.0, 1e5, 5, 0.66, Some(0.001)),
            row(1.0, 1e6, 5, 0.67, Some(0.002)),
            row(2.0, 1e4, 1, 0.60, None),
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
        let (rows, left) = rows_of(&table);
        assert_eq!(left, 10);
        assert_eq!(
            (rows[1].gamma1, rows[1].phi_stderr, rows[1].n),
            (1.0, 0.002, 2000)
        );
        assert_eq!(
            (rows[1].eps, rows[1].eps_r, rows[1].gamma2),
            (0.1, 0.02, None)
        );
        // one seed: no error bar
        assert_eq!((rows[2].count, rows[2].phi_stderr), (1, 0.0));
    }
}
