//! What the kernel's hard-case tests of the packer (`hard_packings.rs`, `hard_params.rs`)
//! share: their parameters and the checks of a finished packing and of a configuration.

// Each including test file uses a part of it.
#![allow(dead_code)]

use fbpack_kernel::check::{all_finite, find_overlap, find_overlap_brute_force};
use fbpack_kernel::{Packer, Packing, Params, Species};
use nalgebra::Vector3;

/// The parameters of these species at `eta0` and `n_tau`, with the default iteration
/// limit.
pub fn params(species: Vec<Species>, eta0: f64, n_tau: f64) -> Params {
    let mut p = Params::with_species(species);
    p.eta0 = eta0;
    p.n_tau = n_tau;
    p.with_default_max_iter()
}

/// Asserts that a finished packing is finite and passes both overlap checks. Relative
/// tolerance 1e-9 on the contact distance: the packing is reported at the inner scale,
/// found by a root search stopped at a relative bracket of 1e-13, well inside it.
pub fn assert_valid(p: &Packing) {
    assert!(all_finite(p), "non-finite packing");
    if let Some(o) = find_overlap(p, 1e-9) {
        panic!("neighbour-list check: {o}");
    }
    if let Some(o) = find_overlap_brute_force(p, 1e-9) {
        panic!("O(N²) check: {o}");
    }
    let l = p.box_len;
    for q in &p.particles {
        assert!(
            q.center.iter().all(|&x| (0.0..l).contains(&x)),
            "centre outside the box: {:?}",
            q.center
        );
        let n = Vector3::from(q.axis).norm();
        assert!((n - 1.0).abs() <= 1e-12, "|u| = {n}");
    }
}

/// Whether every centre and axis coordinate of the packer's configuration is finite.
pub fn all_finite_config(p: &Packer) -> bool {
    let (c, a) = p.configuration();
    c.iter()
        .chain(a.iter())
        .all(|v| v.iter().all(|x| x.is_finite()))
}
