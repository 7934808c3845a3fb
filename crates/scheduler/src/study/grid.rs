//! Grid expansion: a [`Study`] into its jobs, every "auto" and every absent key resolved
//! by the kernel's one resolution ([`Settings::resolve`], the same as `fbpack pack`'s:
//! defaults, eq. 17 for `n = "auto"`, the scene's `eta0`, the iteration budget), and a
//! kernel refusal mapped to the key responsible.

use std::collections::{BTreeMap, HashSet};

use fbpack_kernel::param::{ParamError, Settings};

use crate::study::error::SweepError;
use crate::study::job::{JobParams, JobSpec};
use crate::study::sweep::{Param, Study, Value};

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
            if let Some(file) = &self.size_file {
                return Err(SweepError::Missing {
                    origin: self.origin.clone(),
                    key: "size_file".into(),
                    what: if file.is_empty() {
                        "the size file's content (read by Study::load)"
                    } else {
                        "the size file's content (read by Study::load, not Study::parse)"
                    },
                });
            }
            let resolved = resolve(&self.origin, pt, self.size_table.as_ref())?;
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

fn describe(pt: &Point) -> String {
    if pt.is_empty() {
        return "(all defaults)".into();
    }
    pt.iter()
        .map(|(p, (v, _))| format!("{p} = {}", p.spec().show(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Resolves one grid point (all but the seed) to numbers and validates it.
fn resolve(
    origin: &str,
    pt: &Point,
    size_table: Option<&fbpack_kernel::sizes::SizeTable>,
) -> Result<JobParams, SweepError> {
    let mut settings = Settings::new();
    if let Some(t) = size_table {
        settings.set_size_table(t.clone());
    }
    for (p, (v, _)) in pt {
        settings.set(*p, *v);
    }
    if !pt.contains_key(&Param::Seed) {
        // a study's seeds come from `replicas`/`seeds` (set per job by the caller)
        settings.set(Param::Seed, Value::Int(0));
    }
    let conflict = |param: Param, needs: Param, why| SweepError::Conflict {
        origin: origin.into(),
        key: pt
            .get(&param)
            .map_or_else(|| param.name().to_string(), |(_, k)| k.clone()),
        other: needs.name().into(),
        why,
    };
    let params = match settings.resolve_numbers() {
        Ok(r) => JobParams::new(r),
        Err(ParamError::Conflict { param, needs, why }) => return Err(conflict(param, needs, why)),
        Err(e) => return Err(invalid(origin, pt, None, e)),
    };
    match params.scene() {
        Ok(_) => Ok(params),
        Err(e) => Err(invalid(origin, pt, Some(&params), e)),
    }
}

/// Maps a kernel refusal to the key responsible for it.
fn invalid(origin: &str, pt: &Point, params: Option<&JobParams>, e: ParamError) -> SweepError {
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
        Some((v, key)) => (key.clone(), param.spec().show(*v)),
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

fn resolved_value(p: Option<&JobParams>, param: Param) -> String {
    let Some(p) = p else {
        return format!("the default of {param}");
    };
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
        assert_eq!(j.history_stride, 50);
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
