//! Tests of the parameter model: the table's edges, the defaults, and the one resolution.

use super::*;
use crate::scene::{auto_eta0, default_max_iter, min_n_eq17};
use crate::species::Species;

#[test]
fn every_domain_has_its_edges() {
    for d in SPECS {
        assert!(d.contains(d.lo) != d.lo_open, "{} lower edge", d.name);
        assert!(d.contains(d.hi) != d.hi_open, "{} upper edge", d.name);
        let below = if d.integer {
            d.lo - 1.0
        } else {
            d.lo - 1e-9 * d.lo.abs().max(1.0)
        };
        let above = if d.integer {
            d.hi + 1e6
        } else {
            d.hi + 1e-9 * d.hi.abs().max(1.0)
        };
        assert!(!d.contains(below), "{} below {}", d.name, below);
        assert!(!d.contains(above), "{} above {}", d.name, above);
        assert!(!d.contains(f64::NAN) && !d.contains(f64::INFINITY));
    }
}

#[test]
fn every_row_is_its_parameter_and_its_help_states_its_domain() {
    for (k, p) in Param::ALL.into_iter().enumerate() {
        assert_eq!(p as usize, k);
        assert_eq!(p.spec(), &SPECS[k]);
        let core = p.spec().text.split(" (").next().unwrap();
        assert!(
            p.spec().help.contains(core),
            "{p}: help {:?} lacks {core:?}",
            p.spec().help
        );
        if let Some(x) = p.default_number() {
            assert!(p.spec().contains(x), "{p}: default {x} outside its domain");
        }
    }
    assert_eq!(Param::from_name("n_tau"), Some(Param::NTau));
    assert_eq!(Param::from_name("history_stride"), None);
    assert!(!Param::SETTABLE.contains(&Param::HistoryStride));
    assert_eq!(Param::SETTABLE.len() + 1, Param::ALL.len());
}

#[test]
fn eps_above_the_steady_range_is_warned_and_names_its_value() {
    for eps in [0.01, 0.1, 0.3, EPS_STEADY_MAX] {
        assert_eq!(eps_warning(eps), None, "eps = {eps}");
    }
    for eps in [0.41, 0.5] {
        let w = eps_warning(eps).expect("a warning");
        assert!(w.starts_with(&format!("eps = {eps} is above 0.4")), "{w}");
    }
}

#[test]
fn nothing_given_resolves_to_the_table_defaults() {
    let r = Settings::new().resolve().unwrap();
    assert_eq!((r.n, r.gamma1, r.gamma2, r.x1), (2000, 0.0, None, None));
    assert_eq!((r.eps, r.eps_r, r.n_tau, r.seed), (0.1, 0.02, 1e4, 1));
    assert_eq!(r.max_iter, default_max_iter(1e4));
    assert_eq!((r.growth_g0, r.growth_iter, r.growth_tol), (0.0, 200, 1e-4));
    assert_eq!(r.history_stride, 50);
    let one = [Species::rod(2000, 0.0, 1.0)];
    assert_eq!(r.eta0, auto_eta0(&one));
}

#[test]
fn auto_n_follows_eq17_and_an_explicit_eta0() {
    let r = Settings::new()
        .with(Param::Gamma1, Value::Float(20.0))
        .resolve()
        .unwrap();
    assert_eq!(r.n, 3652, "gamma 20 at eta0 0.8 needs 3652");
    let r = Settings::new()
        .with(Param::Gamma1, Value::Float(20.0))
        .with(Param::Eta0, Value::Float(0.4))
        .resolve()
        .unwrap();
    let rod = [Species::rod(1, 20.0, 1.0)];
    assert_eq!(r.eta0, 0.4);
    assert_eq!(r.n, 2000.max(min_n_eq17(&rod, 0.4).1 as u64));
    // an explicit n is kept and refused by eq. (17), naming the smallest valid n
    let e = Settings::new()
        .with(Param::Gamma1, Value::Float(20.0))
        .with(Param::N, Value::Int(2000))
        .with(Param::Eta0, Value::Float(0.8))
        .resolve()
        .unwrap_err();
    assert_eq!(e.param(), Param::N);
    assert!(e.to_string().contains("smallest valid n is 3652"), "{e}");
}

#[test]
fn x1_goes_with_gamma2() {
    let e = Settings::new()
        .with(Param::X1, Value::Float(0.3))
        .resolve()
        .unwrap_err();
    assert_eq!(e.param(), Param::X1);
    assert!(e.to_string().contains("`x1`") && e.to_string().contains("gamma2"));
    let r = Settings::new()
        .with(Param::Gamma1, Value::Float(0.4))
        .with(Param::Gamma2, Value::Float(2.0))
        .with(Param::N, Value::Int(300))
        .resolve()
        .unwrap();
    assert_eq!((r.gamma2, r.x1), (Some(2.0), Some(0.5)));
    assert_eq!(r.species().len(), 2);
}

#[test]
fn values_outside_the_table_are_refused_by_name() {
    for (p, v, want) in [
        (Param::Eps, Value::Float(0.0), "eps = 0.0 is out of range"),
        (
            Param::NTau,
            Value::Float(f64::NAN),
            "n_tau = NaN is not a finite",
        ),
        (
            Param::GrowthIter,
            Value::Int(0),
            "growth_iter = 0.0 is out of range",
        ),
        (
            Param::Seed,
            Value::Int(1 << 63),
            "seed = 9.223372036854776e18 is out of range",
        ),
    ] {
        let e = Settings::new().with(p, v).resolve().unwrap_err();
        assert_eq!(e.param(), p);
        assert!(e.to_string().starts_with(want), "{e}");
    }
}

#[test]
fn resolved_values_round_trip_through_get_and_set() {
    let r = Settings::new()
        .with(Param::Gamma2, Value::Float(1.0))
        .with(Param::N, Value::Int(500))
        .resolve()
        .unwrap();
    let copy = Resolved::from_fn(|p| r.get(p));
    assert_eq!(copy, r);
    let mut s = r.clone();
    s.set(Param::Gamma2, None);
    assert_eq!(s.gamma2, None);
    s.set(Param::Seed, Some(Value::Int(7)));
    assert_eq!(s.seed, 7);
}
