//! The refused parameter edges of docs/ALGORITHM.md ("Numerical hard cases"): non-finite
//! or absurd parameters and start configurations are refused up front, by name. Public
//! API only.

use fbpack_kernel::{ConfigError, Packer, ParamError, Params, Species};

mod common;
use common::{all_finite_config, params};

/// Non-finite or absurd input is refused up front, each with a message naming the value.
#[test]
fn absurd_input_is_refused_with_a_message() {
    let base = || params(vec![Species::rod(100, 0.4, 1.0)], 0.5, 100.0);
    type Edit = Box<dyn Fn(&mut Params)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            Box::new(|p| p.species[0].diameter = f64::NAN),
            "species[0].diameter = NaN",
        ),
        (
            Box::new(|p| p.species[0].diameter = f64::INFINITY),
            "species[0].diameter = inf",
        ),
        (
            Box::new(|p| p.species[0].diameter = -1.0),
            "species[0].diameter = -1",
        ),
        (
            Box::new(|p| p.species[0].diameter = 0.0),
            "species[0].diameter = 0",
        ),
        (
            Box::new(|p| p.species[0].gamma = f64::NEG_INFINITY),
            "species[0].gamma = -inf",
        ),
        (
            Box::new(|p| p.species[0].gamma = f64::NAN),
            "species[0].gamma = NaN",
        ),
        (
            Box::new(|p| p.species[0].gamma = -2.0),
            "species[0].gamma = -2",
        ),
        (Box::new(|p| p.eta0 = f64::NAN), "eta0 = NaN"),
        (Box::new(|p| p.eta0 = -0.1), "eta0 = -0.1"),
        (Box::new(|p| p.eta0 = 0.0), "eta0 = 0"),
        (Box::new(|p| p.eps = f64::INFINITY), "eps = inf"),
        (Box::new(|p| p.eps = -0.1), "eps = -0.1"),
        (Box::new(|p| p.eps_r = f64::NAN), "eps_r = NaN"),
        (Box::new(|p| p.n_tau = f64::NEG_INFINITY), "n_tau = -inf"),
        (Box::new(|p| p.n_tau = 0.0), "n_tau = 0"),
        (Box::new(|p| p.max_iter = 0), "max_iter"),
        (Box::new(|p| p.growth.g0 = f64::NAN), "growth_g0 = NaN"),
        (Box::new(|p| p.species.clear()), "no particles"),
        (Box::new(|p| p.species[0].count = 0), "species[0].count"),
        (Box::new(|p| p.species[0].count = 1), "n = 1"),
        // a box smaller than a particle: one long rod among few
        (
            Box::new(|p| p.species[0].gamma = 1e3),
            "species[0].gamma = 1000.0 is out of range: it must be in [0, 100]",
        ),
        // the volume overflows: refused by name, not stored as an infinite box
        (
            Box::new(|p| p.species[0].diameter = 1e300),
            "species[0].diameter = 1e300 is out of range",
        ),
    ];
    for (edit, want) in cases {
        let mut p = base();
        edit(&mut p);
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains(want), "message {e:?} lacks {want:?}");
    }
    // A single particle longer than the box: the typed error, with the smallest valid N.
    let mut p = base();
    p.species[0].gamma = 50.0;
    match p.validate() {
        Err(ParamError::BoxTooSmall { min_n, .. }) => assert!(min_n > 100),
        other => panic!("{other:?}"),
    }
    // Start configurations.
    let scene = base().validate_for_configuration().unwrap();
    let good_c = vec![[1.0, 1.0, 1.0]; 100];
    let good_a = vec![[0.0, 0.0, 1.0]; 100];
    let mut c = good_c.clone();
    c[7][1] = f64::NAN;
    assert_eq!(
        Packer::with_configuration(scene.clone(), &c, &good_a).unwrap_err(),
        ConfigError::NonFinite {
            index: 7,
            what: "centre"
        }
    );
    c[7][1] = f64::INFINITY;
    assert!(Packer::with_configuration(scene.clone(), &c, &good_a).is_err());
    let mut a = good_a.clone();
    a[3] = [0.0; 3];
    assert_eq!(
        Packer::with_configuration(scene.clone(), &good_c, &a).unwrap_err(),
        ConfigError::ZeroAxis { index: 3 }
    );
    a[3] = [1e-320, 0.0, 0.0]; // subnormal: normalises to a unit vector or is refused, never NaN
    match Packer::with_configuration(scene.clone(), &good_c, &a) {
        Ok(p) => assert!(all_finite_config(&p)),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
    a[3] = [f64::MAX, f64::MAX, 0.0]; // the norm overflows
    match Packer::with_configuration(scene.clone(), &good_c, &a) {
        Ok(p) => assert!(all_finite_config(&p)),
        Err(e) => assert!(e.to_string().contains("axis"), "{e}"),
    }
    let e = Packer::with_configuration(scene, &good_c[..99], &good_a)
        .unwrap_err()
        .to_string();
    assert!(e.contains("99") && e.contains("100"), "{e}");
}
