//! What accuracy costs in time: from per-grid-point aggregates ([`QueryTable`]) grouped
//! by `n`, `n_tau` and whatever else distinguishes the problems (e.g. `gamma1`), the bias
//! of each setting against a reference setting, the settings that no other beats in both
//! CPU time and error (the front), and the cheapest setting that meets targets on the
//! standard error and the bias.
//!
//! Definitions (per *family*: the rows that share every grouping value but `n` and
//! `n_tau`, e.g. one γ):
//!
//! - **reference**: the setting with the largest `n`, and among those the largest `n_tau`;
//! - **bias** = φ̄(setting) − φ̄(reference), with standard error
//!   √(sem(setting)² + sem(reference)²); the reference's bias is 0 by definition;
//! - **sd**: the standard deviation of φ over one setting's packings (replicas);
//! - **error** of one packing (the front's ordinate) = √(bias² + sd²): the root mean
//!   square distance of one packing's φ from the reference mean;
//! - **front**: the settings with an error for which no other setting of the family has
//!   both CPU seconds per packing ≤ and error ≤, one of them strictly;
//! - **recommendation** for targets (se*, b*): for each setting with |bias| ≤ b*, the
//!   replicas needed r = max(2, ⌈(sd/se*)²⌉) (two at least, so that a standard error
//!   exists), total CPU = r × CPU seconds per packing; the cheapest total wins.
//!
//! Everything here is a pure function of the rows: no database, no terminal.

use thiserror::Error;

use crate::aggregate::QueryTable;
use fbpack_kernel::param::Param;

/// Why a table cannot be costed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum CostError {
    /// The table is not grouped by a parameter the costing needs.
    #[error("the rows must be grouped by `{0}` (query --by ...,{0})")]
    MissingKey(&'static str),
    /// A row has no value for `n` or `n_tau`.
    #[error("a row has no value for `{0}`")]
    NullKey(&'static str),
    /// No rows.
    #[error("no finished jobs to cost")]
    Empty,
}

/// One setting (grid point) as measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// Number of particles.
    pub n: u64,
    /// Contraction parameter N_τ.
    pub n_tau: f64,
    /// Packings (replicas) measured.
    pub count: u64,
    /// Mean φ.
    pub phi_mean: f64,
    /// Standard deviation of φ over the packings (`None` for one packing).
    pub phi_sd: Option<f64>,
    /// Standard error of the mean φ (`None` for one packing).
    pub phi_se: Option<f64>,
    /// Mean CPU seconds per packing.
    pub cpu_seconds: f64,
    /// Mean iterations per packing.
    pub iterations: f64,
    /// φ̄ − φ̄(reference).
    pub bias: f64,
    /// Standard error of `bias` (`None` where a standard error is missing); 0 for the
    /// reference itself.
    pub bias_se: Option<f64>,
    /// √(bias² + sd²), the error of one packing (`None` without sd).
    pub error: Option<f64>,
    /// No other setting of the family is as cheap and as accurate, one strictly.
    pub on_front: bool,
    /// This is the family's reference setting.
    pub is_reference: bool,
}

/// The settings of one family (every grouping value but `n` and `n_tau` fixed).
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// The other grouping parameters and their values (`None`: NULL).
    pub key: Vec<(Param, Option<f64>)>,
    /// The reference setting's (n, n_tau).
    pub reference: (u64, f64),
    /// The settings, by `n` then `n_tau`.
    pub settings: Vec<Setting>,
}

/// Costs of every family in a table.
#[derive(Clone, Debug, PartialEq)]
pub struct CostReport {
    /// The families, in the order of the table.
    pub families: Vec<Family>,
}

/// Targets for [`recommend`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Targets {
    /// Wanted standard error of the mean φ.
    pub se: f64,
    /// Largest acceptable |bias|.
    pub bias: f64,
}

/// The cheapest way to meet the targets in one family.
#[derive(Clone, Debug, PartialEq)]
pub struct Recommendation {
    /// Index of the setting in [`Family::settings`].
    pub setting: usize,
    /// Particles.
    pub n: u64,
    /// Contraction parameter.
    pub n_tau: f64,
    /// Replicas needed.
    pub replicas: u64,
    /// Total CPU seconds: replicas × CPU seconds per packing.
    pub total_cpu_seconds: f64,
}

/// Splits a query table into families and computes bias, error and the front of each.
/// The table must be grouped by `n` and `n_tau` (and by whatever else tells the
/// families apart).
pub fn assess(table: &QueryTable) -> Result<CostReport, CostError> {
    let pos = |p: Param, name| {
        table
            .by
            .iter()
            .position(|&q| q == p)
            .ok_or(CostError::MissingKey(name))
    };
    let i_n = pos(Param::N, "n")?;
    let i_tau = pos(Param::NTau, "n_tau")?;
    if table.rows.is_empty() {
        return Err(CostError::Empty);
    }
    let mut families: Vec<Family> = Vec::new();
    for row in &table.rows {
        let n = row.key[i_n].ok_or(CostError::NullKey("n"))? as u64;
        let n_tau = row.key[i_tau].ok_or(CostError::NullKey("n_tau"))?;
        let key: Vec<(Param, Option<f64>)> = table
            .by
            .iter()
            .zip(&row.key)
            .enumerate()
            .filter(|(i, _)| *i != i_n && *i != i_tau)
            .map(|(_, (&p, &v))| (p, v))
            .collect();
        let setting = Setting {
            n,
            n_tau,
            count: row.count,
            phi_mean: row.phi.mean,
            phi_sd: row.phi.std,
            phi_se: row.phi.sem,
            cpu_seconds: row.cpu_seconds_mean,
            iterations: row.iterations_mean,
            bias: 0.0,
            bias_se: None,
            error: None,
            on_front: false,
            is_reference: false,
        };
        match families.iter_mut().find(|f| same_key(&f.key, &key)) {
            Some(f) => f.settings.push(setting),
            None => families.push(Family {
                key,
                reference: (0, 0.0),
                settings: vec![setting],
            }),
        }
    }
    for f in &mut families {
        f.settings
            .sort_by(|a, b| a.n.cmp(&b.n).then(a.n_tau.total_cmp(&b.n_tau)));
        // sorted by (n, n_tau): the last is the largest n with its largest n_tau
        let r = f.settings.len() - 1;
        f.reference = (f.settings[r].n, f.settings[r].n_tau);
        let (ref_mean, ref_se) = (f.settings[r].phi_mean, f.settings[r].phi_se);
        for (i, s) in f.settings.iter_mut().enumerate() {
            s.is_reference = i == r;
            if s.is_reference {
                s.bias = 0.0;
                s.bias_se = Some(0.0);
            } else {
                s.bias = s.phi_mean - ref_mean;
                s.bias_se = match (s.phi_se, ref_se) {
                    (Some(a), Some(b)) => Some(a.hypot(b)),
                    _ => None,
                };
            }
            s.error = s.phi_sd.map(|sd| s.bias.hypot(sd));
        }
        let points: Vec<Option<(f64, f64)>> = f
            .settings
            .iter()
            .map(|s| s.error.map(|e| (s.cpu_seconds, e)))
            .collect();
        for (i, s) in f.settings.iter_mut().enumerate() {
            let Some((t, e)) = points[i] else { continue };
            s.on_front = !points.iter().enumerate().any(|(j, q)| {
                j != i && q.is_some_and(|(t2, e2)| t2 <= t && e2 <= e && (t2 < t || e2 < e))
            });
        }
    }
    Ok(CostReport { families })
}

fn same_key(a: &[(Param, Option<f64>)], b: &[(Param, Option<f64>)]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.0 == y.0 && x.1.map(f64::to_bits) == y.1.map(f64::to_bits))
}

/// Replicas needed for a standard error of the mean `target_se` from a per-packing
/// standard deviation `sd`: max(2, ⌈(sd/target_se)²⌉).
pub fn replicas_needed(sd: f64, target_se: f64) -> u64 {
    let r = (sd / target_se).powi(2);
    // a hair of tolerance so that an exact square (sd = 2 se* → 4) is not rounded up by
    // the division's last bit
    (r * (1.0 - 1e-12)).ceil().max(2.0) as u64
}

/// The cheapest setting of `family` that meets `targets` (|bias| ≤ targets.bias, with
/// the replicas that bring the standard error to targets.se), or `None` if no setting
/// with a standard deviation meets the bias target. Ties go to the earlier setting.
pub fn recommend(family: &Family, targets: Targets) -> Option<Recommendation> {
    let mut best: Option<Recommendation> = None;
    for (i, s) in family.settings.iter().enumerate() {
        let Some(sd) = s.phi_sd else { continue };
        if s.bias.abs() > targets.bias {
            continue;
        }
        let replicas = replicas_needed(sd, targets.se);
        let total = replicas as f64 * s.cpu_seconds;
        if best.as_ref().is_none_or(|b| total < b.total_cpu_seconds) {
            best = Some(Recommendation {
                setting: i,
                n: s.n,
                n_tau: s.n_tau,
                replicas,
                total_cpu_seconds: total,
            });
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aggregate::{GroupRow, Stats};

    /// A row with the given key (gamma1, n, n_tau), mean, sd, count and CPU seconds.
    fn row(gamma: f64, n: u64, n_tau: f64, mean: f64, sd: f64, count: u64, cpu: f64) -> GroupRow {
        GroupRow {
            key: vec![Some(gamma), Some(n as f64), Some(n_tau)],
            count,
            phi: Stats {
                count,
                mean,
                std: Some(sd),
                sem: Some(sd / (count as f64).sqrt()),
            },
            nematic_s: None,
            iterations_mean: 1000.0,
            cpu_seconds_mean: cpu,
        }
    }

    fn table(rows: Vec<GroupRow>) -> QueryTable {
        QueryTable {
            by: vec![Param::Gamma1, Param::N, Param::NTau],
            rows,
        }
    }

    /// Spheres at four settings; γ = 0.4 at two. Numbers chosen so the answers are exact
    /// by hand.
    fn example() -> QueryTable {
        table(vec![
            // gamma 0: reference is (n 4000, n_tau 1000), phi 0.640, sd 0.002, 4 reps → se 0.001
            row(0.0, 1000, 100.0, 0.630, 0.004, 4, 1.0),
            row(0.0, 1000, 1000.0, 0.636, 0.004, 4, 3.0),
            row(0.0, 4000, 100.0, 0.6385, 0.002, 4, 4.0),
            row(0.0, 4000, 1000.0, 0.640, 0.002, 4, 12.0),
            row(0.4, 1000, 100.0, 0.690, 0.003, 9, 2.0),
            row(0.4, 1000, 1000.0, 0.700, 0.003, 9, 6.0),
        ])
    }

    #[test]
    fn bias_is_against_the_largest_n_with_its_largest_n_tau_per_family() {
        let rep = assess(&example()).unwrap();
        assert_eq!(rep.families.len(), 2);
        let f0 = &rep.families[0];
        assert_eq!(f0.key, vec![(Param::Gamma1, Some(0.0))]);
        assert_eq!(f0.reference, (4000, 1000.0));
        let s = &f0.settings[0]; // n 1000, n_tau 100
                                 // bias 0.630 - 0.640 = -0.010; se = hypot(0.004/2, 0.002/2) = hypot(0.002, 0.001)
        assert!((s.bias + 0.010).abs() < 1e-12, "{}", s.bias);
        let want_se = (0.002f64 * 0.002 + 0.001 * 0.001).sqrt();
        assert!((s.bias_se.unwrap() - want_se).abs() < 1e-15);
        // error = hypot(0.010, 0.004)
        let want_err = (0.0001f64 + 0.000016).sqrt();
        assert!((s.error.unwrap() - want_err).abs() < 1e-12);
        let r = &f0.settings[3];
        assert!(r.is_reference);
        assert_eq!((r.bias, r.bias_se, r.error), (0.0, Some(0.0), Some(0.002)));
        let f1 = &rep.families[1];
        assert_eq!(f1.reference, (1000, 1000.0));
        assert!((f1.settings[0].bias + 0.010).abs() < 1e-12);
    }

    #[test]
    fn the_front_keeps_only_settings_nobody_beats_in_time_and_error() {
        let rep = assess(&example()).unwrap();
        // gamma 0, (cpu, error):
        //   (1, hypot(.010,.004)=.01077), (3, hypot(.004,.004)=.00566),
        //   (4, hypot(.0015,.002)=.0025), (12, .002)
        // (3, .00566) is beaten by (4, .0025)? no: 4 > 3. Every point is cheaper than
        // the next and less accurate: all four are on the front.
        let on: Vec<bool> = rep.families[0]
            .settings
            .iter()
            .map(|s| s.on_front)
            .collect();
        assert_eq!(on, [true, true, true, true]);
        // make (n 1000, n_tau 1000) as slow as the (4000, 100) one: (4, .00566) is then
        // beaten by (4, .0025) and leaves the front
        let mut t = example();
        t.rows[1].cpu_seconds_mean = 4.0;
        let rep = assess(&t).unwrap();
        let on: Vec<bool> = rep.families[0]
            .settings
            .iter()
            .map(|s| s.on_front)
            .collect();
        assert_eq!(on, [true, false, true, true]);
    }

    #[test]
    fn replicas_round_up_and_never_fall_below_two() {
        assert_eq!(replicas_needed(0.002, 0.001), 4); // (2)² exactly
        assert_eq!(replicas_needed(0.0021, 0.001), 5); // 4.41 → 5
        assert_eq!(replicas_needed(0.0005, 0.001), 2); // 0.25 → at least 2
        assert_eq!(replicas_needed(0.01, 0.001), 100);
    }

    #[test]
    fn the_recommendation_is_the_cheapest_setting_within_the_bias_target() {
        let rep = assess(&example()).unwrap();
        let f0 = &rep.families[0];
        // targets se 0.001, bias 0.002: feasible are (4000,100) |bias| .0015 and the
        // reference (4000,1000) bias 0; sd .002 → r = 4 for both;
        // totals 4 × 4 = 16 and 4 × 12 = 48 → (4000, 100), 4 replicas, 16 s
        let t = Targets {
            se: 0.001,
            bias: 0.002,
        };
        let r = recommend(f0, t).unwrap();
        assert_eq!(
            (r.setting, r.n, r.n_tau, r.replicas, r.total_cpu_seconds),
            (2, 4000, 100.0, 4, 16.0)
        );
        // a looser bias target admits (1000, 1000): |bias| .004, sd .004 → r = 16,
        // total 16 × 3 = 48 > 16: still (4000, 100)
        let r = recommend(
            f0,
            Targets {
                se: 0.001,
                bias: 0.005,
            },
        )
        .unwrap();
        assert_eq!((r.n, r.n_tau), (4000, 100.0));
        // a loose se target: se .004 → r = max(2, 1) = 2 everywhere; bias .011 admits all;
        // totals 2, 6, 8, 24 → (1000, 100)
        let r = recommend(
            f0,
            Targets {
                se: 0.004,
                bias: 0.011,
            },
        )
        .unwrap();
        assert_eq!(
            (r.n, r.n_tau, r.replicas, r.total_cpu_seconds),
            (1000, 100.0, 2, 2.0)
        );
        // a bias target below every non-reference bias leaves the reference
        let r = recommend(
            f0,
            Targets {
                se: 0.001,
                bias: 0.0001,
            },
        )
        .unwrap();
        assert_eq!((r.n, r.n_tau, r.total_cpu_seconds), (4000, 1000.0, 48.0));
    }

    #[test]
    fn single_packings_have_no_error_and_are_never_recommended() {
        let mut t = example();
        t.rows[2].phi.std = None;
        t.rows[2].phi.sem = None;
        t.rows[2].count = 1;
        let rep = assess(&t).unwrap();
        let s = &rep.families[0].settings[2];
        assert_eq!((s.error, s.bias_se, s.on_front), (None, None, false));
        let r = recommend(
            &rep.families[0],
            Targets {
                se: 0.001,
                bias: 0.002,
            },
        )
        .unwrap();
        assert_eq!((r.n, r.n_tau), (4000, 1000.0));
    }

    #[test]
    fn tables_without_n_or_n_tau_are_refused() {
        let t = QueryTable {
            by: vec![Param::Gamma1, Param::N],
            rows: vec![],
        };
        assert_eq!(assess(&t), Err(CostError::MissingKey("n_tau")));
        assert_eq!(assess(&table(vec![])), Err(CostError::Empty));
    }
}
