//! The property of docs/PARAMETERS.md for ellipsoids: every parameter set with `alpha`
//! (random, and near the edges of `alpha`, `beta` and the rest) is either refused with a
//! message that names a parameter, or gives a packing by the contraction rule that the
//! independent check (`check::verify`, by the contact oracle, not Perram–Wertheim) finds
//! overlap-free over all pairs.

use fbpack_kernel::param::{Param, Settings, Value};
use fbpack_kernel::Packer;
use proptest::prelude::*;

/// Mostly inside the parameter's domain, often at or just beyond an edge.
fn around(p: Param) -> impl Strategy<Value = f64> {
    let d = p.spec();
    let step = 1e-9 * d.hi.abs().max(1.0);
    prop_oneof![
        20 => d.lo..=d.hi,
        1 => Just(d.lo),
        1 => Just(d.lo - step),
        1 => Just(d.hi),
        1 => Just(d.hi + step),
    ]
}

#[derive(Debug, Clone)]
struct Case {
    n: u64,
    alpha: f64,
    beta: f64,
    spheres: Option<f64>,
    eps_r: f64,
    n_tau: f64,
    eta0: Option<f64>,
    growth_g0: f64,
}

fn cases() -> impl Strategy<Value = Case> {
    (
        prop_oneof![1 => Just(1u64), 20 => 60u64..250],
        prop_oneof![4 => 1.0f64..3.5, 1 => around(Param::Alpha)],
        around(Param::Beta),
        proptest::option::weighted(0.25, prop_oneof![5 => 0.2f64..0.8, 1 => around(Param::X1)]),
        prop_oneof![3 => 0.0f64..0.5, 1 => around(Param::EpsR)],
        100.0f64..800.0,
        proptest::option::weighted(0.3, prop_oneof![3 => 0.5f64..1.0, 1 => around(Param::Eta0)]),
        prop_oneof![5 => Just(0.0), 1 => 0.0f64..0.05],
    )
        .prop_map(
            |(n, alpha, beta, spheres, eps_r, n_tau, eta0, growth_g0)| Case {
                n,
                alpha,
                beta,
                spheres,
                eps_r,
                n_tau,
                eta0,
                growth_g0,
            },
        )
}

fn settings(c: &Case) -> Settings {
    let mut s = Settings::new()
        .with(Param::N, Value::Int(c.n))
        .with(Param::Alpha, Value::Float(c.alpha))
        .with(Param::Beta, Value::Float(c.beta))
        .with(Param::EpsR, Value::Float(c.eps_r))
        .with(Param::NTau, Value::Float(c.n_tau))
        .with(Param::GrowthG0, Value::Float(c.growth_g0))
        .with(Param::GrowthIter, Value::Int(30))
        .with(Param::GrowthTol, Value::Float(0.01))
        .with(Param::MaxIter, Value::Int(100_000))
        .with(Param::Seed, Value::Int(5));
    if let Some(x1) = c.spheres {
        s.set(Param::Gamma2, Value::Float(0.0));
        s.set(Param::X1, Value::Float(x1));
    }
    if let Some(e) = c.eta0 {
        s.set(Param::Eta0, Value::Float(e));
    }
    s
}

const NAMES: [&str; 10] = [
    "n =",
    "alpha",
    "beta",
    "x1",
    "eps_r",
    "eta0",
    "growth",
    "semi_axes",
    "species",
    "gamma",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, rng_seed: proptest::test_runner::RngSeed::Fixed(29), .. ProptestConfig::default() })]

    #[test]
    fn every_ellipsoid_scene_is_refused_by_name_or_packs(c in cases()) {
        let scene = match settings(&c).resolve().and_then(|r| r.scene()) {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(NAMES.iter().any(|n| msg.contains(n)), "a refusal must name a parameter: {msg}");
                return Ok(());
            }
            Ok(s) => s,
        };
        let eta0 = scene.params().eta0;
        let mut packer = Packer::new(scene, 5);
        let end = packer.run_to_end();
        prop_assert!(end.eta_act.is_finite() && end.eta_nom.is_finite());
        match packer.packed() {
            None => prop_assert_eq!(end.state, fbpack_kernel::RunState::IterationLimit),
            Some(Err(why)) => {
                let msg = why.to_string();
                prop_assert!(msg.contains("eta0") || msg.contains("n_tau"), "{msg}");
            }
            Some(Ok(pk)) => {
                prop_assert!(pk.contraction_iterations >= 10);
                prop_assert!(pk.phi_contraction <= 0.92 * eta0);
                prop_assert!(pk.phi.is_finite() && pk.phi > 0.0);
                let ok = fbpack_kernel::check::verify(&pk, true);
                prop_assert!(ok.is_ok(), "{c:?}: {ok:?}");
            }
        }
    }
}
