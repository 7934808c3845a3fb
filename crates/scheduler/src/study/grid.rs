//! Grid expansion: a [`Study`] into its jobs, every "auto" resolved to a number.
//!
//! Defaults of absent keys: `eps` 0.1, `eps_r` 0.02, `n_tau` 10⁴, `eta0` auto
//! ([`fbpack_kernel::auto_eta0`]), `max_iter` auto
//! ([`fbpack_kernel::scene::default_max_iter`]), `growth_g0` 0 (off), `growth_iter` 200,
//! `growth_tol` 10⁻⁴, `x1` 0.5 (with `gamma2` only), `gamma1` 0, `n` auto.
//!
//! `n = "auto"` is `max(2000, N_min)` with `N_min` the smallest N eq. (17) allows at the
//! job's `eta0` (0.8 when `eta0` is auto too; the auto `eta0` is then computed at that N,
//! which always satisfies eq. 17).

use std::collections::{BTreeMap, HashSet};

use fbpack_kernel::scene::defaults;
use fbpack_kernel::{ParamError, Settings};

use crate::study::error::SweepError;
use crate::study::job::{JobParams, JobSpec, CANONICAL_FORMAT, HISTORY_STRIDE};
use crate::study::sweep::{Param, Study, Value};

/// The smallest N `n = "auto"` gives.
pub const AUTO_N_MIN: u64 = 2000;

type Point = BTreeMap<Param, (Value, String)>;

impl Study {
    /// Every job of the study: each grid table's combinations times the seeds, resolved,
    /// validated by the kernel, duplicates removed (first occurrence kept). Refuses the
    /// whole study at the first grid point the kernel refuses.
    pub fn expand(&self) -> Result<Vec<JobSpec>, SweepError> {
        let mut base: Point = Point::new();
        for (p, v) in &self.fixed {
            base.insert(*p, (*v, p.name().to_string()));
        }
        let mut points: Vec<Point> = Vec::new();
        if self.grids.is_empty() {
            points.push(base.clone());
        }
        for g in &self.grids {
            let mut partial = vec![base.clone()];
            for (p, values) in &g.axes {
                let key = format!("{}.{}", g.key, p.name());
                let mut next = Vec::with_capacity(partial.len() * values.len());
                for pt in &partial {
                    for v in values {
                        let mut q = pt.clone();
                        q.insert(*p, (*v, key.clone()));
                        next.push(q);
                    }
                }
                partial = next;
            }
            points.extend(partial);
        }
        let mut seen = HashSet::new();
        let mut jobs = Vec::new();
        for pt in &points {
            let seeds: Vec<Option<u64>> = match &self.seeds {
                Some(s) => s.iter().map(|&s| Some(s)).collect(),
                None => vec![None],
            };
            let resolved = resolve(&self.origin, pt)?;
            for seed in seeds {
                let mut params = resolved.clone();
                if let Some(s) = seed {
                    params.seed = s;
                }
                let spec = JobSpec::new(params);
                if seen.insert(spec.id.clone()) {
                    jobs.push(spec);
                }
            }
        }
        Ok(jobs)
    }
}

fn float(pt: &Point, p: Param, default: f64) -> f64 {
    match pt.get(&p) {
        Some((Value::Float(x), _)) => *x,
        _ => default,
    }
}

fn int(pt: &Point, p: Param) -> Option<u64> {
    match pt.get(&p) {
        Some((Value::Int(x), _)) => Some(*x),
        _ => None,
    }
}

fn describe(pt: &Point) -> String {
    if pt.is_empty() {
        return "(all defaults)".into();
    }
    pt.iter()
        .map(|(p, (v, _))| format!("{p} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The species of `n` particles of these shapes (the mixture rule is the kernel's).
fn species(n: usize, gamma1: f64, gamma2: Option<f64>, x1: f64) -> Vec<fbpack_kernel::Species> {
    Settings {
        gamma2,
        x1,
        ..Settings::new(n, gamma1)
    }
    .species()
}

/// Resolves one grid point (all but the seed) to numbers and validates it.
fn resolve(origin: &str, pt: &Point) -> Result<JobParams, SweepError> {
    let gamma1 = float(pt, Param::Gamma1, 0.0);
    let gamma2 = match pt.get(&Param::Gamma2) {
        Some((Value::Float(x), _)) => Some(*x),
        _ => None,
    };
    let x1 = match (pt.get(&Param::X1), gamma2) {
        (Some((_, key)), None) => {
            return Err(SweepError::Conflict {
                origin: origin.into(),
                key: key.clone(),
                other: "gamma2".into(),
                why: "x1 (the number fraction of species 1) is meaningful only with gamma2",
            })
        }
        (_, Some(_)) => Some(float(pt, Param::X1, defaults::X1)),
        (None, None) => None,
    };
    let n_tau = float(pt, Param::NTau, defaults::N_TAU);
    let eta0_given = match pt.get(&Param::Eta0) {
        Some((Value::Float(x), _)) => Some(*x),
        _ => None,
    };
    let n = match int(pt, Param::N) {
        Some(n) => n,
        None => {
            // the number fractions are what matter to eq. (17): take them at N = 2000
            let species = species(
                AUTO_N_MIN as usize,
                gamma1,
                gamma2,
                x1.unwrap_or(defaults::X1),
            );
            let eta = eta0_given.unwrap_or(fbpack_kernel::scene::DEFAULT_ETA0);
            let (_, min_n) = fbpack_kernel::min_n_eq17(&species, eta);
            (min_n as u64).max(AUTO_N_MIN)
        }
    };
    let mut params = JobParams {
        format: CANONICAL_FORMAT,
        n,
        gamma1,
        gamma2,
        x1,
        eps: float(pt, Param::Eps, defaults::EPS),
        eps_r: float(pt, Param::EpsR, defaults::EPS_R),
        n_tau,
        eta0: 0.0,
        max_iter: int(pt, Param::MaxIter)
            .unwrap_or_else(|| fbpack_kernel::scene::default_max_iter(n_tau)),
        growth_g0: float(pt, Param::GrowthG0, defaults::GROWTH_G0),
        growth_iter: int(pt, Param::GrowthIter).unwrap_or(defaults::GROWTH_ITER),
        growth_tol: float(pt, Param::GrowthTol, defaults::GROWTH_TOL),
        history_stride: HISTORY_STRIDE,
        seed: int(pt, Param::Seed).unwrap_or(0),
    };
    let species = species(n as usize, gamma1, gamma2, x1.unwrap_or(defaults::X1));
    params.eta0 = eta0_given.unwrap_or_else(|| fbpack_kernel::auto_eta0(&species));
    if int(pt, Param::N).is_none() {
        // rounding x1·N may shift the fractions a little: step N up until eq. (17) holds
        for _ in 0..64 {
            match params.to_kernel().validate() {
                Err(ParamError::BoxTooSmall { .. }) => params.n += 1,
                _ => break,
            }
        }
    }
    params
        .to_kernel()
        .validate()
        .map_err(|e| invalid(origin, pt, &params, e))?;
    Ok(params)
}

/// Maps a kernel refusal to the key responsible for it.
fn invalid(origin: &str, pt: &Point, params: &JobParams, e: ParamError) -> SweepError {
    // the kernel names the parameter; species-level values map to gamma1/gamma2
    let mut param = Some(e.param())
        .filter(|k| Param::SETTABLE.contains(k))
        .unwrap_or(Param::N);
    // a start too dilute for an automatic eta0 is the fault of n (eq. 17 caps eta0)
    if matches!(e, ParamError::StartTooDilute { .. })
        && pt.get(&Param::Eta0).is_none_or(|(v, _)| *v == Value::Auto)
    {
        param = Param::N;
    }
    let (key, value) = match pt.get(&param) {
        Some((v, key)) => (key.clone(), v.to_string()),
        None => (param.name().to_string(), resolved_value(params, param)),
    };
    SweepError::Invalid {
        origin: origin.into(),
        key,
        value,
        point: describe(pt),
        cause: Box::new(e),
    }
}

fn resolved_value(p: &JobParams, param: Param) -> String {
    match param {
        Param::N => format!("\"auto\" (resolved to {})", p.n),
        Param::Eta0 => format!("\"auto\" (resolved to {})", p.eta0),
        Param::MaxIter => format!("\"auto\" (resolved to {})", p.max_iter),
        other => format!("the default of {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expand(text: &str) -> Vec<JobParams> {
        Study::parse(text, "test.toml")
            .unwrap()
            .expand()
            .unwrap()
            .into_iter()
            .map(|j| j.params)
            .collect()
    }

    #[test]
    fn scalars_are_fixed_and_defaults_fill_the_rest() {
        let jobs = expand("name = \"s\"\nn = 500\n");
        assert_eq!(jobs.len(), 1);
        let j = &jobs[0];
        assert_eq!(
            (j.n, j.gamma1, j.gamma2, j.x1, j.seed),
            (500, 0.0, None, None, 0)
        );
        assert_eq!((j.eps, j.eps_r, j.n_tau), (0.1, 0.02, 1e4));
        assert_eq!(j.max_iter, fbpack_kernel::scene::default_max_iter(1e4));
        assert_eq!((j.growth_g0, j.growth_iter, j.growth_tol), (0.0, 200, 1e-4));
        assert_eq!(
            j.eta0,
            fbpack_kernel::auto_eta0(&fbpack_kernel::Params::monodisperse(500, 0.0).species)
        );
    }

    #[test]
    fn auto_n_is_at_least_2000_and_satisfies_eq17() {
        let jobs = expand("name = \"s\"\n[grid]\ngamma1 = [0.0, 20.0, 80.0]\n");
        assert_eq!(jobs[0].n, 2000);
        for j in &jobs {
            assert!(j.to_kernel().validate().is_ok(), "{j:?}");
        }
        // gamma 20 at eta0 0.8 needs 3652 (see the kernel's eq. 17 test)
        assert_eq!(jobs[1].n, 3652);
        assert!(jobs[2].n > 3652);
        // an explicit eta0 is kept, and n follows it
        let jobs = expand("name = \"s\"\neta0 = 0.4\ngamma1 = 20.0\n");
        assert_eq!(jobs[0].eta0, 0.4);
        assert_eq!(
            jobs[0].n,
            2000.max(
                fbpack_kernel::min_n_eq17(
                    &fbpack_kernel::Params::monodisperse(1, 20.0).species,
                    0.4
                )
                .1 as u64
            )
        );
    }

    #[test]
    fn grid_is_the_cartesian_product_times_the_seeds() {
        let jobs = expand("name = \"s\"\nn = 300\nreplicas = 2\n[grid]\ngamma1 = [0.0, 0.4]\neps_r = [0.0, 0.02, 0.1]\n");
        assert_eq!(jobs.len(), 2 * 3 * 2);
        let mut combos: Vec<(u64, u64, u64)> = jobs
            .iter()
            .map(|j| (j.gamma1.to_bits(), j.eps_r.to_bits(), j.seed))
            .collect();
        combos.sort();
        combos.dedup();
        assert_eq!(combos.len(), 12);
        let jobs = expand("name = \"s\"\nn = 300\nseeds = [7, 9, 7]\n");
        assert_eq!(jobs.iter().map(|j| j.seed).collect::<Vec<_>>(), vec![7, 9]);
    }

    #[test]
    fn grid_tables_are_a_union_without_duplicates() {
        let jobs = expand(
            "name = \"s\"\nn = 400\n[[grid]]\ngamma1 = [0.0, 1.0]\n[[grid]]\ngamma1 = [1.0, 2.0]\n[[grid]]\ngamma1 = 40.0\nn = 6000\n",
        );
        let got: Vec<(f64, u64)> = jobs.iter().map(|j| (j.gamma1, j.n)).collect();
        assert_eq!(got, vec![(0.0, 400), (1.0, 400), (2.0, 400), (40.0, 6000)]);
    }

    #[test]
    fn seed_as_a_parameter() {
        let jobs = expand("name = \"s\"\nn = 300\n[grid]\nseed = [5, 6]\n");
        assert_eq!(jobs.iter().map(|j| j.seed).collect::<Vec<_>>(), vec![5, 6]);
    }

    #[test]
    fn mixtures_get_x1() {
        let jobs = expand("name = \"s\"\nn = 300\ngamma1 = 0.4\n[grid]\ngamma2 = [0.0, 2.0]\n");
        assert!(jobs.iter().all(|j| j.x1 == Some(0.5)));
        assert_eq!(jobs[1].gamma2, Some(2.0));
        let e = Study::parse("name = \"s\"\nx1 = 0.3\n", "t")
            .unwrap()
            .expand()
            .unwrap_err()
            .to_string();
        assert!(e.contains("`x1`") && e.contains("gamma2"), "{e}");
    }

    #[test]
    fn eq17_is_reported_with_the_key_and_the_smallest_n() {
        let e = Study::parse(
            "name = \"s\"\neta0 = 0.8\n[grid]\ngamma1 = [0.0, 20.0]\nn = [2000]\n",
            "fig.toml",
        )
        .unwrap()
        .expand()
        .unwrap_err();
        assert_eq!(e.key(), Some("grid.n"));
        let m = e.to_string();
        assert!(
            m.starts_with("fig.toml: key `grid.n` = 2000")
                && m.contains("smallest valid n is 3652"),
            "{m}"
        );
    }

    #[test]
    fn ids_do_not_depend_on_how_a_value_was_written() {
        let a = Study::parse("name = \"a\"\nn = 300\ngamma1 = 1\n", "a")
            .unwrap()
            .expand()
            .unwrap();
        let b = Study::parse(
            "name = \"b\"\nn = 300\n[grid]\ngamma1 = [1.0]\neps = [0.1]\n",
            "b",
        )
        .unwrap()
        .expand()
        .unwrap();
        assert_eq!(a[0].id, b[0].id);
    }
}
