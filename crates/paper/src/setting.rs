//! A grid point is measured at one setting. Where the jobs of a point (its γ1, γ2, or
//! the other parameters a paper file's `point` names)
//! span several N, N_τ or η_0, the row with the most finished jobs is kept and the others
//! are counted as left out, never averaged in: a mean over different schedules, sizes or
//! start densities is no grid point. `compare`, `plot` and the contact figures all go
//! through [`most_seeds_per_point`].

use fbpack_kernel::param::Param;
use fbpack_stats::aggregate::{GroupRow, QueryTable};

/// The grouping of a dataset's points: one row per (γ1, γ2), the default point
/// parameters ([`by_setting`] and [`by_setting_eta0`] make the groupings of others).
pub const BY_POINT: [Param; 2] = [Param::Gamma1, Param::Gamma2];

/// The grouping of a dataset's settings: the point, then x1, N and N_τ.
pub const BY_SETTING: [Param; 5] = [
    Param::Gamma1,
    Param::Gamma2,
    Param::X1,
    Param::N,
    Param::NTau,
];

/// What a point's jobs must share: [`BY_SETTING`] and η_0.
pub const BY_SETTING_ETA0: [Param; 6] = [
    Param::Gamma1,
    Param::Gamma2,
    Param::X1,
    Param::N,
    Param::NTau,
    Param::Eta0,
];

/// A point (γ1, γ2), or its coordinates of other point parameters, and the number of
/// its finished jobs left out.
pub type LeftOut = (f64, Option<f64>, u64);

/// The grouping of a dataset's settings for the point parameters `point`: the point,
/// then x1, N and N_τ ([`BY_SETTING`] for (γ1, γ2)).
pub fn by_setting(point: &[Param]) -> Vec<Param> {
    let mut by = point.to_vec();
    by.extend([Param::X1, Param::N, Param::NTau]);
    by
}

/// What a point's jobs must share: [`by_setting`] and η_0 ([`BY_SETTING_ETA0`] for
/// (γ1, γ2)).
pub fn by_setting_eta0(point: &[Param]) -> Vec<Param> {
    let mut by = by_setting(point);
    by.push(Param::Eta0);
    by
}

/// Per point (the values of the `point` parameters in a row's key), the row of `t` with
/// the most finished jobs; on a tie the larger N_τ, then the larger N, then the first.
/// Returns the kept rows in the order their points first appear, each with the number
/// of jobs in the other rows of its point (left out).
pub fn most_seeds_per_point<'t>(t: &'t QueryTable, point: &[Param]) -> Vec<(&'t GroupRow, u64)> {
    let ix = |p: Param| t.by.iter().position(|b| *b == p);
    let get = |r: &GroupRow, p: Param| ix(p).and_then(|i| r.key.get(i).copied().flatten());
    let key = |r: &GroupRow| point.iter().map(|&p| get(r, p)).collect::<Vec<_>>();
    let rank = |r: &GroupRow| {
        (
            r.count,
            get(r, Param::NTau).unwrap_or(0.0),
            get(r, Param::N).unwrap_or(0.0),
        )
    };
    let mut kept: Vec<(&GroupRow, u64)> = Vec::new();
    for r in &t.rows {
        match kept.iter().position(|(c, _)| key(c) == key(r)) {
            None => kept.push((r, 0)),
            Some(k) => {
                let (c, left) = kept[k];
                let (a, b) = (rank(r), rank(c));
                let better = a.0 > b.0 || (a.0 == b.0 && (a.1 > b.1 || (a.1 == b.1 && a.2 > b.2)));
                kept[k] = if better {
                    (r, left + c.count)
                } else {
                    (c, left + r.count)
                };
            }
        }
    }
    kept
}

/// From rows grouped by [`by_setting_eta0`] of the point parameters `point` (one or
/// two; [`BY_SETTING_ETA0`] for [`BY_POINT`]), per point the one setting (x1, N, N_τ,
/// η_0) with the most finished jobs ([`most_seeds_per_point`]). Returns the chosen rows
/// grouped by `point` and by [`by_setting`], and per point the number of jobs left out
/// (points without any are not listed).
pub fn one_setting_per_point(
    full: &QueryTable,
    point: &[Param],
) -> (QueryTable, QueryTable, Vec<LeftOut>) {
    let ix = |p: Param| full.by.iter().position(|b| *b == p);
    let get = |r: &GroupRow, p: Option<&Param>| {
        p.and_then(|&p| ix(p).and_then(|i| r.key.get(i).copied().flatten()))
    };
    let chosen = most_seeds_per_point(full, point);
    let left_out = chosen
        .iter()
        .filter(|(_, left)| *left > 0)
        .filter_map(|(r, left)| Some((get(r, point.first())?, get(r, point.get(1)), *left)))
        .collect();
    let keyed = |by: &[Param]| QueryTable {
        by: by.to_vec(),
        rows: chosen
            .iter()
            .map(|(r, _)| GroupRow {
                key: by.iter().map(|p| get(r, Some(p))).collect(),
                ..(*r).clone()
            })
            .collect(),
    };
    (keyed(point), keyed(&by_setting(point)), left_out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_stats::aggregate::Stats;

    pub(crate) fn gr(key: Vec<Option<f64>>, n: u64, phi: f64) -> GroupRow {
        GroupRow {
            key,
            count: n,
            phi: Stats {
                count: n,
                mean: phi,
                std: None,
                sem: None,
            },
            nematic_s: None,
            iterations_mean: 100.0,
            cpu_seconds_mean: 1.0,
        }
    }

    #[test]
    fn a_point_is_measured_at_one_setting_the_one_with_most_jobs() {
        // keys: γ1, γ2, x1, N, n_tau, η0
        let k = |g1: f64, n: f64, nt: f64, e: f64| {
            vec![Some(g1), None, None, Some(n), Some(nt), Some(e)]
        };
        let full = QueryTable {
            by: BY_SETTING_ETA0.to_vec(),
            rows: vec![
                // γ 0.4: 3 seeds at n_tau 1e5, 5 at 1e4, 2 at 1e4 from η0 0.5
                gr(k(0.4, 2000.0, 1e5, 0.7), 3, 0.70),
                gr(k(0.4, 2000.0, 1e4, 0.7), 5, 0.69),
                gr(k(0.4, 2000.0, 1e4, 0.5), 2, 0.68),
                // γ 1: a tie of 4 and 4: the larger n_tau wins
                gr(k(1.0, 2000.0, 1e4, 0.7), 4, 0.66),
                gr(k(1.0, 2000.0, 1e5, 0.7), 4, 0.67),
                // γ 2: one setting
                gr(k(2.0, 500.0, 1e3, 0.7), 2, 0.62),
            ],
        };
        let (points, settings, left) = one_setting_per_point(&full, &BY_POINT);
        assert_eq!(points.by, BY_POINT.to_vec());
        assert_eq!(settings.by, BY_SETTING.to_vec());
        let got: Vec<(Vec<Option<f64>>, u64, f64)> = points
            .rows
            .iter()
            .map(|r| (r.key.clone(), r.count, r.phi.mean))
            .collect();
        assert_eq!(
            got,
            vec![
                (vec![Some(0.4), None], 5, 0.69),
                (vec![Some(1.0), None], 4, 0.67),
                (vec![Some(2.0), None], 2, 0.62),
            ]
        );
        assert_eq!(
            settings.rows[0].key,
            vec![Some(0.4), None, None, Some(2000.0), Some(1e4)]
        );
        assert_eq!(settings.rows[1].key[4], Some(1e5));
        assert_eq!(left, vec![(0.4, None, 5), (1.0, None, 4)]);
    }

    #[test]
    fn on_a_tie_of_seeds_the_larger_n_wins_after_n_tau() {
        let k = |n: f64| vec![Some(0.4), None, None, Some(n), Some(1e4), Some(0.7)];
        let t = QueryTable {
            by: BY_SETTING_ETA0.to_vec(),
            rows: vec![gr(k(500.0), 3, 0.6), gr(k(2000.0), 3, 0.7)],
        };
        let kept = most_seeds_per_point(&t, &BY_POINT);
        assert_eq!(kept.len(), 1);
        assert_eq!((kept[0].0.phi.mean, kept[0].1), (0.7, 3));
    }

    #[test]
    fn other_point_parameters_group_their_settings_and_keep_one_per_point() {
        assert_eq!(by_setting(&BY_POINT), BY_SETTING.to_vec());
        assert_eq!(by_setting_eta0(&BY_POINT), BY_SETTING_ETA0.to_vec());
        let point = [Param::Alpha, Param::Beta];
        let by = by_setting_eta0(&point);
        assert_eq!(
            by,
            vec![
                Param::Alpha,
                Param::Beta,
                Param::X1,
                Param::N,
                Param::NTau,
                Param::Eta0
            ]
        );
        // keys: α, β, x1, N, n_tau, η0; (1.69, 0.5) at two rates, (1.69, 0.25) at one
        let k =
            |a: f64, b: f64, nt: f64| vec![Some(a), Some(b), None, Some(1e3), Some(nt), Some(0.8)];
        let full = QueryTable {
            by,
            rows: vec![
                gr(k(1.69, 0.25, 4e3), 2, 0.68),
                gr(k(1.69, 0.5, 1e3), 1, 0.70),
                gr(k(1.69, 0.5, 4e3), 2, 0.69),
            ],
        };
        let (points, settings, left) = one_setting_per_point(&full, &point);
        assert_eq!(points.by, point.to_vec());
        let got: Vec<(Vec<Option<f64>>, f64)> = points
            .rows
            .iter()
            .map(|r| (r.key.clone(), r.phi.mean))
            .collect();
        assert_eq!(
            got,
            vec![
                (vec![Some(1.69), Some(0.25)], 0.68),
                (vec![Some(1.69), Some(0.5)], 0.69)
            ]
        );
        assert_eq!(settings.rows[1].key[4], Some(4e3));
        assert_eq!(left, vec![(1.69, Some(0.5), 1)]);
    }
}
