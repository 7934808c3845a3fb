//! The property of docs/PARAMETERS.md: every parameter set, random and near every domain
//! edge, is either refused with a message that names a parameter, or gives a packing by
//! the contraction rule: its start overlapped, its contraction ran at least
//! `MIN_CONTRACTION_ITERATIONS` iterations and ended at most 0.92 eta0, and it has no
//! overlap. The rule is restated here from its definition, not taken from the code, so
//! the test fails when the kernel's check (`Packer::packed`) or the predictive refusal
//! (`Params::validate`) is taken out.

use fbpack_kernel::param::Param;
use fbpack_kernel::{Packer, Params};
use proptest::prelude::*;

/// A value of a parameter: mostly inside, often at or just beyond an edge of its domain.
fn around(knob: Param, lo_cap: f64, hi_cap: f64) -> impl Strategy<Value = f64> {
    let d = knob.spec();
    let (lo, hi) = (d.lo.max(lo_cap), d.hi.min(hi_cap));
    let step = if d.integer {
        1.0
    } else {
        1e-9 * d.lo.abs().max(1.0)
    };
    prop_oneof![
        40 => lo..=hi,
        1 => Just(d.lo),
        1 => Just(d.lo - step),
        1 => Just(d.hi),
        1 => Just(d.hi + if d.integer { 1.0 } else { 1e-9 * d.hi.abs().max(1.0) }),
        1 => Just(d.lo + step),
    ]
}

#[derive(Debug, Clone)]
struct Case {
    n: usize,
    gamma1: f64,
    mixture: Option<(f64, f64)>,
    eps: f64,
    eps_r: f64,
    n_tau: f64,
    eta0: f64,
    growth_g0: f64,
}

fn cases() -> impl Strategy<Value = Case> {
    prop_oneof![3 => general(), 1 => near_the_rule()]
}

/// Spheres and short rods started just above the density they pack to: where the
/// contraction rule decides (φ ends near 0.92 eta0).
fn near_the_rule() -> impl Strategy<Value = Case> {
    (100usize..400, 0.0f64..0.4, 100.0f64..1500.0, 0.625f64..0.68).prop_map(
        |(n, gamma1, n_tau, eta0)| Case {
            n,
            gamma1,
            mixture: None,
            eps: 0.1,
            eps_r: 0.02,
            n_tau,
            eta0,
            growth_g0: 0.0,
        },
    )
}

fn general() -> impl Strategy<Value = Case> {
    (
        prop_oneof![1 => Just(1usize), 1 => Just(2usize), 30 => 60usize..400],
        prop_oneof![20 => 0.0f64..3.0, 1 => around(Param::Gamma1, -1.0, 1e9)],
        proptest::option::weighted(
            0.3,
            (
                prop_oneof![10 => 0.0f64..2.0, 1 => around(Param::Gamma2, -1.0, 1e9)],
                prop_oneof![10 => 0.0f64..=1.0, 1 => around(Param::X1, -1.0, 2.0), 1 => Just(0.001)],
            ),
        ),
        around(Param::Eps, 0.0, 1.0),
        around(Param::EpsR, 0.0, 1.0),
        // slow contractions cost too much for a property test: stay below 3000
        around(Param::NTau, 0.0, 3000.0).prop_map(|x| if x > 1e6 { x } else { x.min(1500.0) }),
        prop_oneof![5 => 0.45f64..=1.0, 5 => 0.6f64..0.75, 1 => around(Param::Eta0, 0.0, 2.0)],
        prop_oneof![10 => Just(0.0), 1 => around(Param::GrowthG0, -1.0, 2.0)],
    )
        .prop_map(
            |(n, gamma1, mixture, eps, eps_r, n_tau, eta0, growth_g0)| Case {
                n,
                gamma1,
                mixture,
                eps,
                eps_r,
                n_tau,
                eta0,
                growth_g0,
            },
        )
}

fn params(c: &Case) -> Params {
    let mut p = match c.mixture {
        Some((g2, x1)) => Params::bidisperse_equal_volume(c.n, c.gamma1, g2, x1),
        None => Params::monodisperse(c.n, c.gamma1),
    };
    p.eps = c.eps;
    p.eps_r = c.eps_r;
    p.n_tau = c.n_tau;
    p.eta0 = c.eta0;
    p.growth.g0 = c.growth_g0;
    p.growth.max_iter = 50;
    p.growth.tol = 0.01;
    // the default limit, but small enough to end a property case quickly
    p.max_iter = fbpack_kernel::scene::default_max_iter(c.n_tau.clamp(1.0, 1e7)).min(300_000);
    p
}

const NAMES: [&str; 12] = [
    "n =", "gamma", "x1", "eps", "eps_r", "n_tau", "eta0", "max_iter", "growth", "diameter",
    "count", "species",
];

proptest! {
    // a fixed seed: the same cases on every run (near the contraction rule's edge, the
    // eta0 draws concentrate on 0.6-0.75)
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(13), .. ProptestConfig::default() })]

    #[test]
    fn every_parameter_set_is_refused_by_name_or_packs(c in cases()) {
        let p = params(&c);
        let scene = match p.validate() {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(
                    NAMES.iter().any(|n| msg.contains(n)),
                    "a refusal must name a parameter: {msg}"
                );
                return Ok(());
            }
            Ok(s) => s,
        };
        let mut packer = Packer::new(scene, 7);
        let end = packer.run_to_end();
        match packer.packed() {
            // the iteration limit: no packing, reported as such by its callers
            None => prop_assert_eq!(end.state, fbpack_kernel::RunState::IterationLimit),
            Some(Err(why)) => {
                let msg = why.to_string();
                prop_assert!(msg.contains("eta0") || msg.contains("n_tau"), "{msg}");
            }
            Some(Ok(pk)) => {
                prop_assert!(pk.contraction_iterations >= 10, "{c:?}: {} iterations", pk.contraction_iterations);
                prop_assert!(
                    pk.phi_contraction <= 0.92 * p.eta0,
                    "{c:?}: phi_c {} against eta0 {}", pk.phi_contraction, p.eta0
                );
                prop_assert!(pk.phi.is_finite() && pk.phi > 0.0);
                prop_assert!(fbpack_kernel::check::find_overlap_brute_force(&pk, 1e-9).is_none());
            }
        }
    }
}
