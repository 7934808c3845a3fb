//! The brute-force segment–segment distance that the kernel's shaft distance is checked
//! against, shared by the kernel's tests (`hard_distance.rs`, `oracles_proptest.rs`) and the
//! fuzz target `fuzz/fuzz_targets/shaft_distance.rs` (which includes this file by path).
//!
//! Shafts `i` (centre 0, axis `ui`, half-length `a`) and `j` (centre `r`, axis `uj`,
//! half-length `b`). For a parameter `s` on shaft `i` the best `t` on shaft `j` is exact
//! (a clamp), so `g(s) = min_t |r + t u_j − s u_i|²` is known; `g` is convex in `s` (the
//! partial minimum of a jointly convex function over a convex set), so dense sampling
//! followed by golden-section refinement around the best sample converges to the true
//! minimum. The brute force shares no code with the kernel; `checked_contact` calls the
//! kernel and checks the contract every contact keeps.

// Each including crate uses a part of it.
#![allow(dead_code)]

use fbpack_kernel::distance::{shaft_shaft, Contact};
use nalgebra::Vector3;

type V = Vector3<f64>;

/// The kernel's contact of the shafts, asserted finite and on the shafts (`|s| ≤ a`,
/// `|t| ≤ b`).
pub fn checked_contact(r: V, ui: V, a: f64, uj: V, b: f64) -> Contact {
    let c = shaft_shaft(r, ui, a, uj, b);
    assert!(
        c.dist2.is_finite()
            && c.s.is_finite()
            && c.t.is_finite()
            && c.delta.iter().all(|x| x.is_finite()),
        "non-finite contact {c:?} for r {r:?} ui {ui:?} a {a} uj {uj:?} b {b}"
    );
    assert!(
        c.s.abs() <= a && c.t.abs() <= b,
        "contact parameters off the shafts: {c:?} (a {a}, b {b})"
    );
    c
}

/// `min_t |r + t u_j − s u_i|²` over `t` in `[-b, b]`.
fn g(r: V, ui: V, uj: V, b: f64, s: f64) -> f64 {
    let t = uj.dot(&(ui * s - r)).clamp(-b, b);
    (r + uj * t - ui * s).norm_squared()
}

/// The smallest `g` over `samples + 1` equally spaced `s` in `[-a, a]`: (the value, the
/// index of its sample).
fn sampled_minimum(r: V, ui: V, a: f64, uj: V, b: f64, samples: usize) -> (f64, usize) {
    let step = 2.0 * a / samples as f64;
    let mut best = (f64::INFINITY, 0usize);
    for k in 0..=samples {
        let v = g(r, ui, uj, b, (-a + step * k as f64).min(a));
        if v < best.0 {
            best = (v, k);
        }
    }
    best
}

/// The distance of the shafts sampled at `samples + 1` values of `s`: never below the
/// true minimum, and above it by at most half a sample step, `a / samples` (the distance
/// is 1-Lipschitz in `s`).
pub fn sampled_distance(r: V, ui: V, a: f64, uj: V, b: f64, samples: usize) -> f64 {
    sampled_minimum(r, ui, a, uj, b, samples).0.sqrt()
}

/// The brute-force minimum distance: `samples` values of `s`, the exact best `t` for
/// each, then 200 golden-section steps in the bracket around the best sample.
pub fn brute_distance(r: V, ui: V, a: f64, uj: V, b: f64, samples: usize) -> f64 {
    let g = |s: f64| g(r, ui, uj, b, s);
    if a == 0.0 {
        return g(0.0).sqrt();
    }
    let step = 2.0 * a / samples as f64;
    let best = sampled_minimum(r, ui, a, uj, b, samples);
    let mut lo = (-a + step * (best.1 as f64 - 1.0)).max(-a);
    let mut hi = (-a + step * (best.1 as f64 + 1.0)).min(a);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - phi * (hi - lo);
    let mut x2 = lo + phi * (hi - lo);
    let (mut f1, mut f2) = (g(x1), g(x2));
    for _ in 0..200 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - phi * (hi - lo);
            f1 = g(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + phi * (hi - lo);
            f2 = g(x2);
        }
    }
    best.0.min(f1).min(f2).min(g(-a)).min(g(a)).sqrt()
}
