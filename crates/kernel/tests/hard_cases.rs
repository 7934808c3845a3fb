//! The numerical hard cases of docs/ALGORITHM.md ("Numerical hard cases"), one
//! named test per case, each with the tolerance it holds and why.
//!
//! Public API only. Two references that the kernel does not share code with:
//! - `parry3d-f64`'s segment–segment closest points (Ericson's algorithm), an established
//!   geometry crate;
//! - a brute-force minimum (`oracle/mod.rs`, shared with `oracles_proptest.rs` and the
//!   fuzz target): dense sampling of `s` on shaft `i`, the exact 1-D minimum over `t` for
//!   each `s` (a clamp), then golden-section refinement around the best sample.
//!   `g(s) = min_t |r + t u_j − s u_i|²` is convex in `s` (the partial minimum of a jointly
//!   convex function over a convex set), so the refinement converges to the true minimum.
//!
//! Where parry is wrong (near-parallel segments: it tests `a e − b² > ε` with an absolute
//! `ε = f64::EPSILON` and then takes `s = 0`, the start of a segment, and its closed-form
//! `s` loses all precision as `a e − b²` cancels), its distance is larger than the true
//! minimum; both parry and the kernel return distances of real points on the shafts, so the
//! smaller of the two is the better answer. A case where the kernel's distance exceeds
//! parry's is therefore a kernel error; a case where parry's exceeds the kernel's is checked
//! against the brute-force minimum instead.
//!
//! The γ = 80, N = 15 000 packing is ignored by default (long): `scripts/long-tests` runs it.

use fbpack_kernel::check::{all_finite, find_overlap, find_overlap_brute_force};
use fbpack_kernel::distance::shaft_shaft;
use fbpack_kernel::periodic::minimum_image;
use fbpack_kernel::rng::PortableRng;
use fbpack_kernel::{ConfigError, Packer, Packing, ParamError, Params, RunState, Species};
use nalgebra::{Rotation3, Vector3};

mod oracle;
use oracle::brute_distance;

type V = Vector3<f64>;

// ---------------------------------------------------------------------------------------
// References
// ---------------------------------------------------------------------------------------

/// Parry's segment–segment closest points, as a distance.
fn parry_distance(r: V, ui: V, a: f64, uj: V, b: f64) -> f64 {
    use parry3d_f64::math::Vector as P;
    use parry3d_f64::query::details::closest_points_segment_segment_with_locations_nD as closest;
    use parry3d_f64::shape::SegmentPointLocation as Loc;
    let p = |v: V| P::new(v.x, v.y, v.z);
    let (i0, i1) = (p(-ui * a), p(ui * a));
    let (j0, j1) = (p(r - uj * b), p(r + uj * b));
    let (li, lj) = closest((&i0, &i1), (&j0, &j1));
    let at = |l: Loc, x0: P, x1: P| match l {
        Loc::OnVertex(0) => x0,
        Loc::OnVertex(_) => x1,
        Loc::OnEdge([u, v]) => x0 * u + x1 * v,
    };
    (at(lj, j0, j1) - at(li, i0, i1)).length()
}

fn rot(axis: V, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
}

fn dist(r: V, ui: V, a: f64, uj: V, b: f64) -> f64 {
    shaft_shaft(r, ui, a, uj, b).dist2.sqrt()
}

/// Asserts that the contact is finite and on the shafts.
fn assert_contact_finite(r: V, ui: V, a: f64, uj: V, b: f64) {
    oracle::checked_contact(r, ui, a, uj, b);
}

// ---------------------------------------------------------------------------------------
// Shaft distance
// ---------------------------------------------------------------------------------------

/// Exactly parallel shafts side by side: the distance is the perpendicular offset and the
/// contact is the midpoint of the overlap of the projections (eq. 10).
/// Tolerance 1e-15 (relative): every quantity is one or two roundings from exact.
#[test]
fn shaft_exactly_parallel_takes_distance_and_overlap_midpoint() {
    let u = V::new(1.0, 2.0, -0.5).normalize();
    let n = u.cross(&V::z()).normalize();
    for &(a, b, shift, h) in &[
        (1.0, 1.0, 0.5, 0.3),
        (2.0, 0.5, -1.0, 1.0),
        (40.0, 40.0, 13.0, 1e-3),
        (1.0, 3.0, 0.0, 0.7),
    ] {
        let r = u * shift + n * h;
        let c = shaft_shaft(r, u, a, u, b);
        assert!(
            (c.dist2.sqrt() - h).abs() <= 1e-15 * (1.0 + a + b),
            "{c:?} vs h {h}"
        );
        let (lo, hi) = ((shift - b).max(-a), (shift + b).min(a));
        let mid = 0.5 * (lo + hi);
        assert!(
            (c.s - mid).abs() <= 1e-15 * (1.0 + a + b),
            "s {} vs midpoint {mid}",
            c.s
        );
        assert!(
            (c.t - (mid - shift)).abs() <= 1e-15 * (1.0 + a + b),
            "t {} vs {}",
            c.t,
            mid - shift
        );
        // The direction of the push is the perpendicular (no component along the axis).
        assert!(c.delta.normalize().dot(&u).abs() <= 1e-14, "{c:?}");
    }
}

/// Shafts parallel within sin θ = 1e-15 … 1e-4 (the parallel switch at
/// sin θ (1 + a + b) < 1e-6 and the blend band up to 1e-4), in several arrangements (offset
/// in the plane of the tilt, so that the distance varies linearly along the shafts; offset
/// across it; end to end; crossing in projection; long and short): never NaN, contact on
/// the shafts, and the distance within 1e-12 × (1 + a + b) of the brute-force minimum
/// (rounding only: the kernel's distance is the true minimum there too).
///
/// Regressions, both found by this test:
/// - the parallel switch took the midpoint's distance alone: θ = 1e-7, a = b = 0.5,
///   r = 0.3 u + 1.0 n (n in the plane of the tilt) gave 1.0000000150 against a true
///   0.9999999800 — a hidden overlap of relative depth 3.5e-8 that check.rs (same
///   function) cannot see; up to sin θ · 2a ≈ 1e-6 in general;
/// - shafts whose projections cross inside the switch: distance up to sin θ · 2(a + b)
///   above the minimum (1.7e-9 here), until `u_i × u_j` was computed without
///   cancellation and the exact closest points were tried there too.
#[test]
fn shaft_nearly_parallel_from_1e15_to_1e6() {
    let u = V::new(0.3, -0.4, 0.8).normalize();
    let n1 = u.cross(&V::x()).normalize();
    let n2 = u.cross(&n1);
    let mut worst_offset: f64 = 0.0;
    let mut worst_cross: f64 = 0.0;
    for exp in 4..=15 {
        for &mant in &[1.0, 3.0, 7.0] {
            let theta = mant * 10f64.powi(-exp);
            for &(a, b) in &[(0.5, 0.5), (1.0, 0.2), (40.0, 40.0), (500.0, 1.0)] {
                for &sign in &[1.0, -1.0] {
                    let uj = rot(n1, sign * theta) * u;
                    for &(shift, h, y) in &[
                        (0.3, 1.0, 0.0),
                        (0.0, 0.5, 0.2),
                        (a + b + 0.5, 0.2, 0.0),
                        (0.7 * a, 1.0, 0.0),
                        (0.3, 0.6, 0.8),
                    ] {
                        let r = u * shift + n1 * y + n2 * h;
                        assert_contact_finite(r, u, a, uj, b);
                        let d = dist(r, u, a, uj, b);
                        let bf = brute_distance(r, u, a, uj, b, 4000);
                        worst_offset = worst_offset.max((d - bf) / (1.0 + a + b));
                        assert!(
                            (d - bf).abs() <= 1e-11 * (1.0 + a + b),
                            "θ {theta:e} a {a} b {b} shift {shift} h {h}: {d} vs brute {bf}"
                        );
                    }
                    // Crossing in projection (h = 0): the true distance is 0 or tiny.
                    let r = u * 0.1 * a.min(b) + n1 * (theta * 0.3 * a.min(b));
                    assert_contact_finite(r, u, a, uj, b);
                    let d = dist(r, u, a, uj, b);
                    let bf = brute_distance(r, u, a, uj, b, 4000);
                    worst_cross = worst_cross.max(d - bf);
                    assert!(
                        d >= bf - 1e-12 * (1.0 + a + b),
                        "kernel below the true minimum: {d} < {bf}"
                    );
                    assert!(
                        d - bf <= 1e-12 * (1.0 + a + b),
                        "θ {theta:e} a {a}: {d} vs {bf}"
                    );
                }
            }
        }
    }
    println!("nearly parallel: worst (d − brute)/(1+a+b) with offset {worst_offset:.3e}, crossing d − brute {worst_cross:.3e}");
}

/// Antiparallel shafts (`u_j = −u_i`) give the same distance as parallel ones with `t`
/// mirrored. Tolerance 1e-14 × (1 + a + b): the two evaluations differ by rounding only.
#[test]
fn shaft_antiparallel_mirrors_parallel() {
    let u = V::new(0.0, 0.6, 0.8);
    let n = V::x();
    for &(a, b, shift, h) in &[
        (1.0, 1.0, 0.5, 0.3),
        (2.0, 0.5, -1.0, 1.0),
        (40.0, 40.0, 79.5, 0.0),
        (1.0, 1.0, 0.0, 0.0),
    ] {
        let r = u * shift + n * h;
        let p = shaft_shaft(r, u, a, u, b);
        let q = shaft_shaft(r, u, a, -u, b);
        let tol = 1e-14 * (1.0 + a + b);
        assert!(
            (p.dist2.sqrt() - q.dist2.sqrt()).abs() <= tol,
            "{p:?} vs {q:?}"
        );
        assert!(
            (p.s - q.s).abs() <= tol && (p.t + q.t).abs() <= tol,
            "{p:?} vs {q:?}"
        );
        assert!((q.dist2.sqrt() - brute_distance(r, u, a, -u, b, 2000)).abs() <= tol);
    }
}

/// Collinear shafts end to end: gap `|shift| − a − b` when apart, 0 when they touch or
/// overlap. Tolerance 1e-13 × (1 + a + b) (rounding of the shift).
#[test]
fn shaft_collinear_end_to_end() {
    let u = V::new(1.0, 1.0, 1.0).normalize();
    for &(a, b) in &[(1.0f64, 0.5f64), (40.0, 40.0), (1e-9, 1e3)] {
        let tol = 1e-13 * (1.0 + a + b);
        for &gap in &[1.0, 1e-6, 0.0, -0.3 * a.min(b)] {
            for &dir in &[1.0, -1.0] {
                for &uj in &[u, -u] {
                    let r = u * dir * (a + b + gap);
                    assert_contact_finite(r, u, a, uj, b);
                    let d = dist(r, u, a, uj, b);
                    assert!(
                        (d - gap.max(0.0)).abs() <= tol,
                        "a {a} b {b} gap {gap}: {d}"
                    );
                }
            }
        }
    }
}

/// Crossing axes (the shafts intersect): distance 0 up to rounding, 1e-14 × (1 + |r| + a + b),
/// and the contact finite. The kernel's direction fallback (the normal to both axes) is
/// exercised by the packer tests below.
#[test]
fn shaft_crossing_axes_distance_zero() {
    let mut rng = PortableRng::new(11);
    for _ in 0..10_000 {
        let ui = rng.unit_vector();
        let uj = rng.unit_vector();
        let a = 0.01 + 5.0 * rng.uniform();
        let b = 0.01 + 5.0 * rng.uniform();
        let s = (2.0 * rng.uniform() - 1.0) * a;
        let t = (2.0 * rng.uniform() - 1.0) * b;
        let r = ui * s - uj * t; // the point s on i is the point t on j
        assert_contact_finite(r, ui, a, uj, b);
        let d = dist(r, ui, a, uj, b);
        assert!(
            d <= 1e-14 * (1.0 + r.norm() + a + b),
            "{d} for crossing shafts"
        );
    }
    // Identical shafts: distance exactly 0.
    let u = V::new(0.0, 0.0, 1.0);
    assert_eq!(shaft_shaft(V::zeros(), u, 1.0, u, 1.0).dist2, 0.0);
    assert_contact_finite(V::zeros(), u, 1.0, -u, 1.0);
}

/// One or both shafts of zero length (spheres): the point–segment and point–point
/// distances, exact up to 1e-14 × (1 + |r| + a + b); never NaN, coincident points
/// included.
#[test]
fn shaft_zero_length_one_or_both() {
    let mut rng = PortableRng::new(12);
    for _ in 0..10_000 {
        let ui = rng.unit_vector();
        let uj = rng.unit_vector();
        let r = V::new(
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
        ) * 6.0;
        let a = 3.0 * rng.uniform();
        let tol = 1e-14 * (1.0 + r.norm() + a);
        // Point j against shaft i: the clamped projection.
        let s = ui.dot(&r).clamp(-a, a);
        let want = (r - ui * s).norm();
        assert!((dist(r, ui, a, uj, 0.0) - want).abs() <= tol);
        // Shaft j against point i (the origin).
        let t = (-uj.dot(&r)).clamp(-a, a);
        let want = (r + uj * t).norm();
        assert!((dist(r, ui, 0.0, uj, a) - want).abs() <= tol);
        assert!((dist(r, ui, 0.0, uj, 0.0) - r.norm()).abs() <= tol);
    }
    for &(a, b) in &[(0.0, 0.0), (0.0, 1.0), (1.0, 0.0)] {
        assert_contact_finite(V::zeros(), V::x(), a, V::x(), b);
        assert_eq!(shaft_shaft(V::zeros(), V::x(), a, V::y(), b).dist2, 0.0);
    }
}

/// Lengths from 1e-9 to 1e3 diameters, against the brute-force minimum, random
/// orientations and offsets of the order of a diameter. Tolerance 1e-12 × (1 + a + b) in
/// distance plus the near-parallel bound of `shaft_nearly_parallel_from_1e15_to_1e6`
/// (random axes are never that parallel, so it does not arise here).
#[test]
fn shaft_lengths_from_1e9_to_1e3() {
    let mut rng = PortableRng::new(13);
    let mut worst: f64 = 0.0;
    let lengths = [1e-9, 1e-6, 1e-3, 0.1, 1.0, 10.0, 80.0, 1e3];
    for &la in &lengths {
        for &lb in &lengths {
            for _ in 0..40 {
                let ui = rng.unit_vector();
                let uj = rng.unit_vector();
                let r =
                    ui * (la * (rng.uniform() - 0.5)) + rng.unit_vector() * (2.0 * rng.uniform());
                let (a, b) = (0.5 * la, 0.5 * lb);
                assert_contact_finite(r, ui, a, uj, b);
                let d = dist(r, ui, a, uj, b);
                let bf = brute_distance(r, ui, a, uj, b, 2000);
                let err = (d - bf).abs() / (1.0 + a + b);
                worst = worst.max(err);
                assert!(err <= 1e-12, "la {la} lb {lb}: {d} vs {bf}");
            }
        }
    }
    println!("lengths 1e-9..1e3: worst |d − brute|/(1+a+b) = {worst:.3e}");
}

/// The contact points are continuous as the angle passes through 0 (no jump in torque).
/// The angle is swept from −3e-4 to 3e-4 in steps of 1e-7 (through the kernel's blend band
/// 1e-6/(1+a+b) < sin θ < 1e-4 and the parallel switch), for arrangements where the exact
/// closest point jumps from one end to the other at θ = 0. Tolerance: consecutive
/// contact parameters differ by at most 5e-3 × (a + b) (the blend's smoothstep has slope
/// 1.5 / 1e-4 per unit sin θ, times a parameter range of at most 2(a + b), times the step
/// 1e-7, gives 3e-3 (a + b)); the delta vector by the same. Parry's contact, for
/// comparison, jumps by the whole shaft: asserted too, so the sweep can see a jump.
#[test]
fn shaft_contact_continuous_through_parallel() {
    let u = V::x();
    for &(a, b, y, h) in &[
        (1.0, 1.0, 1e-5, 0.8),
        (1.0, 1.0, 0.0, 0.9),
        (3.0, 1.0, 2e-6, 0.5),
        (10.0, 10.0, 1e-8, 1.0),
    ] {
        let r = V::new(0.2, y, h);
        let mut prev: Option<fbpack_kernel::distance::Contact> = None;
        let mut max_jump: f64 = 0.0;
        let mut parry_jump: f64 = 0.0;
        let mut prev_parry: Option<f64> = None;
        let steps = 6000;
        for k in 0..=steps {
            let theta = -3e-4 + 6e-4 * k as f64 / steps as f64;
            let uj = rot(V::z(), theta) * u;
            let c = shaft_shaft(r, u, a, uj, b);
            assert!(c.delta.iter().all(|x| x.is_finite()));
            if let Some(p) = prev {
                let jump = (c.s - p.s)
                    .abs()
                    .max((c.t - p.t).abs())
                    .max((c.delta - p.delta).norm());
                max_jump = max_jump.max(jump);
                assert!(
                    jump <= 5e-3 * (a + b),
                    "θ {theta:e}: contact jumps {p:?} -> {c:?}"
                );
            }
            prev = Some(c);
            // Parry's contact point on shaft i.
            let ps = parry_contact_s(r, u, a, uj, b);
            if let Some(q) = prev_parry {
                parry_jump = parry_jump.max((ps - q).abs());
            }
            prev_parry = Some(ps);
        }
        println!(
            "a {a} b {b} y {y:e}: kernel max step jump {max_jump:.2e}, parry {parry_jump:.2e}"
        );
        if y != 0.0 {
            assert!(
                parry_jump > 0.5 * a,
                "the sweep should pass a discontinuity of the naive contact"
            );
        }
    }
}

/// Parry's contact parameter on shaft `i`, as `λ_i ∈ [−a, a]`.
fn parry_contact_s(r: V, ui: V, a: f64, uj: V, b: f64) -> f64 {
    use parry3d_f64::math::Vector as P;
    use parry3d_f64::query::details::closest_points_segment_segment_with_locations_nD as closest;
    use parry3d_f64::shape::SegmentPointLocation as Loc;
    let p = |v: V| P::new(v.x, v.y, v.z);
    let (i0, i1) = (p(-ui * a), p(ui * a));
    let (j0, j1) = (p(r - uj * b), p(r + uj * b));
    let (li, _) = closest((&i0, &i1), (&j0, &j1));
    match li {
        Loc::OnVertex(0) => -a,
        Loc::OnVertex(_) => a,
        Loc::OnEdge([_, v]) => -a + 2.0 * a * v,
    }
}

// ---------------------------------------------------------------------------------------
// The oracle: 10⁶ random cases
// ---------------------------------------------------------------------------------------

/// 10⁶ random cases, more than half of them degenerate (parallel within 1e-15 … 1e-3,
/// antiparallel, exactly parallel, zero lengths, crossing, coincident centres, collinear),
/// lengths 0 and 1e-9 … 1e3, compared with parry. Where the kernel and parry disagree by
/// more than 1e-13 × (1 + |r| + a + b), both are compared with the brute-force minimum
/// (parry's near-parallel weakness makes it wrong in a few per cent of these cases).
///
/// Tolerance: |d − reference| ≤ 1e-12 × (1 + |r| + a + b) — rounding in forming the
/// shafts' points and in the two evaluations, with margin. Prints the maximum errors of the
/// kernel and of parry.
#[test]
fn shaft_distance_matches_parry_oracle_on_1e6_cases() {
    let mut rng = PortableRng::new(2024);
    let n_cases = 1_000_000;
    let mut max_err: f64 = 0.0; // against the reference, relative to the scale
    let mut max_err_abs: f64 = 0.0;
    let mut disagreements = 0usize;
    let mut parry_wrong = 0usize;
    let mut parry_max_err: f64 = 0.0;
    let mut parry_wrong_kind = [0usize; 9];
    let mut max_err_brute: f64 = 0.0; // kernel against brute force where it and parry disagree
    let lengths = [0.0, 1e-9, 1e-6, 1e-3, 0.1, 0.5, 1.0, 3.0, 10.0, 80.0, 1e3];
    for case in 0..n_cases {
        let kind = case % 9;
        let ui = rng.unit_vector();
        let mut uj = rng.unit_vector();
        let pick = |rng: &mut PortableRng| {
            if rng.uniform() < 0.5 {
                lengths[(rng.uniform() * lengths.len() as f64) as usize]
            } else {
                10f64.powf(-9.0 + 12.0 * rng.uniform())
            }
        };
        let (mut a, mut b) = (0.5 * pick(&mut rng), 0.5 * pick(&mut rng));
        let mut r = rng.unit_vector() * ((a + b + 1.0) * 1.5 * rng.uniform());
        let mut theta = f64::NAN;
        match kind {
            0..=2 => {}
            3 => {
                // nearly parallel or antiparallel, 1e-15 ... 1e-3
                theta = 10f64.powf(-15.0 + 12.0 * rng.uniform());
                let n = ui.cross(&rng.unit_vector()).normalize();
                uj = rot(n, theta) * ui * if rng.uniform() < 0.5 { 1.0 } else { -1.0 };
            }
            4 => uj = if rng.uniform() < 0.5 { ui } else { -ui },
            5 => {
                // crossing
                let s = (2.0 * rng.uniform() - 1.0) * a;
                let t = (2.0 * rng.uniform() - 1.0) * b;
                r = ui * s - uj * t;
            }
            6 => r = V::zeros(),
            7 => {
                // collinear
                uj = if rng.uniform() < 0.5 { ui } else { -ui };
                r = ui * ((a + b) * 2.0 * (rng.uniform() - 0.25));
            }
            _ => {
                if rng.uniform() < 0.5 {
                    a = 0.0;
                } else {
                    b = 0.0;
                }
            }
        }
        let c = shaft_shaft(r, ui, a, uj, b);
        let d = c.dist2.sqrt();
        assert!(
            d.is_finite() && c.s.is_finite() && c.t.is_finite(),
            "case {case}: {c:?}"
        );
        let scale = 1.0 + r.norm() + a + b;
        let dp = parry_distance(r, ui, a, uj, b);
        let reference = if (d - dp).abs() <= 1e-13 * scale {
            dp
        } else {
            disagreements += 1;
            let bf = brute_distance(r, ui, a, uj, b, 2000);
            let perr = (dp - bf).abs() / scale;
            if perr > 1e-12 {
                parry_wrong += 1;
                parry_wrong_kind[kind] += 1;
            }
            max_err_brute = max_err_brute.max((d - bf).abs() / scale);
            parry_max_err = parry_max_err.max(perr);
            bf
        };
        let err = d - reference;
        max_err = max_err.max(err.abs() / scale);
        max_err_abs = max_err_abs.max(err.abs());
        assert!(
            err.abs() <= 1e-12 * scale,
            "case {case} (kind {kind}, θ {theta:e}): kernel {d:e}, reference {reference:e} (parry {dp:e}); \
             r {r:?} ui {ui:?} a {a:e} uj {uj:?} b {b:e}"
        );
    }
    println!(
        "oracle, {n_cases} cases: kernel max |d − ref|/(1+|r|+a+b) = {max_err:.3e}, max |d − ref| = {max_err_abs:.3e}; kernel and parry disagree (> 1e-13) in {disagreements} cases, \
         parry off the brute-force minimum (> 1e-12) in {parry_wrong}, parry's max error {parry_max_err:.3e} (relative); \
         kernel max error against brute force in those cases {max_err_brute:.3e}; parry wrong by case kind \
         (0-2 random, 3 near-parallel, 4 parallel, 5 crossing, 6 coincident, 7 collinear, 8 zero length) {parry_wrong_kind:?}"
    );
}

// ---------------------------------------------------------------------------------------
// Packer
// ---------------------------------------------------------------------------------------

fn params(species: Vec<Species>, eta0: f64, n_tau: f64) -> Params {
    let mut p = Params::with_species(species);
    p.eta0 = eta0;
    p.n_tau = n_tau;
    p.with_default_max_iter()
}

/// Asserts that a finished packing is finite and passes both overlap checks. Relative
/// tolerance 1e-9 on the contact distance: the packing is reported at the inner scale,
/// found by a root search stopped at a relative bracket of 1e-13, well inside it.
fn assert_valid(p: &Packing) {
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

fn all_finite_config(p: &Packer) -> bool {
    let (c, a) = p.configuration();
    c.iter()
        .chain(a.iter())
        .all(|v| v.iter().all(|x| x.is_finite()))
}

/// Coincident centres, spheres: eight spheres at one point, and identical rods (same centre,
/// same axis: `δ = 0` with parallel axes, the seeded per-pair direction) and crossing rods
/// (same centre, different axes: the normal to both axes). After one iteration every
/// coordinate is finite and the particles have moved apart by a finite push (at most
/// ε d per neighbour); two runs are bit-identical; the packing converges without overlap.
#[test]
fn coincident_centres_and_identical_particles_get_a_finite_deterministic_push() {
    /// One species of `count` particles at `eta0`, N_τ = 100.
    fn one_species(count: usize, gamma: f64, eta0: f64) -> fbpack_kernel::Scene {
        let species = Species {
            count,
            gamma,
            diameter: 1.0,
        };
        params(vec![species], eta0, 100.0)
            .validate_for_configuration()
            .unwrap()
    }
    /// Runs the configuration twice: one iteration (every coordinate finite), then to
    /// the end. Both runs must be bit-identical and converge without overlap; gives the
    /// configuration after the first iteration.
    fn run_twice(scene: &fbpack_kernel::Scene, c: &[[f64; 3]], ax: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let run = || {
            let mut p = Packer::with_configuration(scene.clone(), c, ax).unwrap();
            p.step(1);
            assert!(all_finite_config(&p));
            let first = p.configuration();
            p.run_to_end();
            (first, p)
        };
        let ((first, p1), (first2, p2)) = (run(), run());
        assert_eq!(
            format!("{first:?}"),
            format!("{first2:?}"),
            "not deterministic"
        );
        assert!(
            p1.snapshot().bit_identical(&p2.snapshot()),
            "not deterministic"
        );
        assert_eq!(p1.progress().state, RunState::Converged);
        assert_valid(&p1.packing().unwrap());
        first.0
    }

    // spheres
    let scene = one_species(8, 0.0, 0.3);
    let l = scene.box_len();
    let c = vec![[0.5 * l; 3]; 8];
    let ax = vec![[0.0, 0.0, 1.0]; 8];
    let first = run_twice(&scene, &c, &ax);
    for (k, x) in first.iter().enumerate() {
        let d = minimum_image(Vector3::from(*x) - Vector3::from(c[k]), l).norm();
        // 7 neighbours, each at most ε · d · (overlap ≤ 1) = 0.1
        assert!(d > 0.0 && d <= 7.0 * 0.1 + 1e-12, "sphere {k} moved {d}");
    }

    // rods: 20 identical (same centre, same axis) + 20 crossing at the same centre
    let scene = one_species(40, 1.0, 0.2);
    let l = scene.box_len();
    let c = vec![[0.25 * l; 3]; 40];
    let mut rng = PortableRng::new(5);
    let ax: Vec<[f64; 3]> = (0..40)
        .map(|k| {
            if k < 20 {
                [0.0, 0.0, 1.0]
            } else {
                rng.unit_vector().into()
            }
        })
        .collect();
    let first = run_twice(&scene, &c, &ax);
    let moved = first
        .iter()
        .filter(|x| minimum_image(Vector3::from(**x) - Vector3::from(c[0]), l).norm() > 0.0)
        .count();
    assert_eq!(moved, 40, "every particle gets a push");
}

/// Sphere–rod mixture (l = 0 for the spheres in eq. 11): with rotation on, a sphere's axis
/// never changes (bit for bit) while the rods' axes do; everything stays finite; the
/// packing passes both overlap checks.
#[test]
fn sphere_rod_mixture_spheres_never_rotate() {
    let mut p = Params::bidisperse_equal_volume(600, 0.0, 2.0, 0.5);
    p.eta0 = 0.7;
    p.n_tau = 300.0;
    p.eps_r = 0.05;
    let p = p.with_default_max_iter();
    let scene = p.validate().unwrap();
    assert!(scene.rotates());
    let n_spheres = p.species[0].count;
    let mut packer = Packer::new(scene, 3);
    let (_, axes0) = packer.configuration();
    let mut rods_turned;
    loop {
        let pr = packer.step(50);
        assert!(
            all_finite_config(&packer),
            "non-finite at iteration {}",
            pr.iteration
        );
        let (_, axes) = packer.configuration();
        for k in 0..n_spheres {
            assert_eq!(
                axes[k].map(f64::to_bits),
                axes0[k].map(f64::to_bits),
                "sphere {k} rotated"
            );
        }
        rods_turned = (n_spheres..axes.len())
            .filter(|&k| axes[k] != axes0[k])
            .count();
        if pr.state.is_finished() {
            break;
        }
    }
    assert!(
        rods_turned > 0,
        "no rod rotated: the test would not see a sphere rotating either"
    );
    let packing = packer.packing().expect("converged");
    assert_valid(&packing);
    for q in &packing.particles[..n_spheres] {
        assert_eq!(q.length, 0.0);
    }
}

/// γ = 80 rods at about the smallest N whose start eq. (17) lets be dense enough
/// (docs/PARAMETERS.md): converges, passes the O(N²) check. (The full N = 15 000 case is
/// the ignored test below.)
#[test]
fn long_rods_gamma80_small_n_pack_without_overlap() {
    let species = vec![Species {
        count: 4300,
        gamma: 80.0,
        diameter: 1.0,
    }];
    let eta0 = fbpack_kernel::auto_eta0(&species);
    let mut p = params(species, eta0, 200.0);
    p.eps_r = 0.02;
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    let pr = packer.run_to_end();
    assert_eq!(pr.state, RunState::Converged);
    let packing = packer.packing().unwrap();
    assert_valid(&packing);
    println!(
        "γ = 80, N = 4300: η0 {eta0:.4} φ {:.5} iterations {}",
        packing.phi, packing.iterations
    );
}

/// γ = 80 rods at N = 15 000 pack to completion and pass the O(N²) overlap check.
/// Long: run by `scripts/long-tests` (`cargo test --release -- --ignored`).
#[test]
#[ignore = "long: run by scripts/long-tests"]
fn long_rods_gamma80_n15000_pack_to_completion() {
    let species = vec![Species {
        count: 15_000,
        gamma: 80.0,
        diameter: 1.0,
    }];
    let eta0 = fbpack_kernel::auto_eta0(&species);
    let n_tau: f64 = std::env::var("FBPACK_LONG_NTAU")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e3);
    let p = params(species, eta0, n_tau);
    let start = std::time::Instant::now();
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    loop {
        let pr = packer.step(100);
        println!(
            "iteration {:>7}  eta_nom {:.6}  eta_act {:.6}  {:?}  {:.1} s  list builds {}",
            pr.iteration,
            pr.eta_nom,
            pr.eta_act,
            pr.state,
            start.elapsed().as_secs_f64(),
            packer.list_builds()
        );
        if pr.state.is_finished() {
            break;
        }
    }
    let packing = packer.packing().expect("converged");
    let t_pack = start.elapsed().as_secs_f64();
    assert_valid(&packing);
    println!(
        "γ = 80, N = 15000, η0 {eta0:.5}, N_τ {n_tau}: φ {:.6} S {:?} iterations {} pack {t_pack:.1} s, with checks {:.1} s",
        packing.phi,
        packing.nematic_s,
        packing.iterations,
        start.elapsed().as_secs_f64()
    );
}

/// Size ratio 1:10 polydisperse spheres: converges; both overlap checks pass (a large
/// sphere meets many small ones, and the cell size follows the largest).
#[test]
fn polydisperse_spheres_size_ratio_1_to_10() {
    let species = vec![
        Species {
            count: 10,
            gamma: 0.0,
            diameter: 10.0,
        },
        Species {
            count: 1500,
            gamma: 0.0,
            diameter: 1.0,
        },
    ];
    let p = params(species, 0.7, 200.0);
    let scene = p.validate().unwrap();
    assert!(scene.polydisperse());
    let mut packer = Packer::new(scene, 2);
    assert_eq!(packer.run_to_end().state, RunState::Converged);
    let packing = packer.packing().unwrap();
    assert_valid(&packing);
    println!(
        "1:10 spheres: φ {:.5} iterations {}",
        packing.phi, packing.iterations
    );
}

/// Centres displaced by many box lengths (±1, ±17, ±10⁴ L): folded into the box; the packer
/// converges without overlap, and the minimum image of a displacement by k L is the
/// displacement itself up to k L · 2⁻⁵² (one rounding of the fold).
#[test]
fn centres_displaced_by_many_box_lengths() {
    let scene = params(
        vec![Species {
            count: 300,
            gamma: 0.5,
            diameter: 1.0,
        }],
        0.7,
        200.0,
    )
    .validate_for_configuration()
    .unwrap();
    let l = scene.box_len();
    let mut rng = PortableRng::new(8);
    let shifts = [1.0, -1.0, 17.0, -17.0, 1e4, -1e4];
    let mut centres = Vec::new();
    let mut axes = Vec::new();
    for k in 0..300 {
        let x = [rng.uniform() * l, rng.uniform() * l, rng.uniform() * l];
        let s = shifts[k % shifts.len()] * l;
        centres.push([x[0] + s, x[1] - s, x[2] + 2.0 * s]);
        axes.push(rng.unit_vector().into());
        // minimum image of the displacement
        let d = minimum_image(V::new(s, -s, 2.0 * s) + V::new(0.1, 0.2, 0.3), l);
        assert!(
            (d - V::new(0.1, 0.2, 0.3)).norm() <= 4.0 * 2f64.powi(-52) * 2.0 * s.abs() + 1e-15,
            "{d:?}"
        );
    }
    let mut packer = Packer::with_configuration(scene, &centres, &axes).unwrap();
    let (c, _) = packer.configuration();
    assert!(
        c.iter().all(|p| p.iter().all(|&x| (0.0..l).contains(&x))),
        "not folded into the box"
    );
    assert_eq!(packer.run_to_end().state, RunState::Converged);
    assert_valid(&packer.packing().unwrap());
}

/// 10⁶ rotation updates keep |u| = 1 within 1e-12 (the kernel renormalises after each
/// update; without it the error would grow like √(updates) · 1e-16 at best). Counted as
/// axis changes between consecutive iterations of a rotating packer, checked after every
/// iteration.
#[test]
fn rotation_updates_keep_unit_axes_1e6() {
    let mut p = params(
        vec![Species {
            count: 1000,
            gamma: 1.0,
            diameter: 1.0,
        }],
        0.8,
        1e4,
    );
    p.eps_r = 0.05;
    p.max_iter = 1_000_000;
    let scene = p.validate().unwrap();
    let mut packer = Packer::new(scene, 4);
    let (_, mut prev) = packer.configuration();
    let mut updates = 0u64;
    let mut worst: f64 = 0.0;
    while updates < 1_000_000 {
        let pr = packer.step(1);
        let (_, axes) = packer.configuration();
        for (u, q) in axes.iter().zip(&prev) {
            if u != q {
                updates += 1;
            }
            worst = worst.max((Vector3::from(*u).norm() - 1.0).abs());
        }
        assert!(
            worst <= 1e-12,
            "|u| − 1 = {worst:e} after {updates} updates"
        );
        prev = axes;
        assert!(
            !pr.state.is_finished(),
            "finished after {updates} updates: too few to test"
        );
    }
    println!("{updates} rotation updates: max ||u| − 1| = {worst:.3e}");
}

/// `η_nom − η_act ≤ 0` where the schedule takes its logarithm (step 6): a configuration that
/// is overlap-free from the start (gap 0 at iteration 0), and a simple cubic lattice of
/// touching spheres (gap 0 up to rounding, possibly negative). Both converge with finite
/// densities, η_act ≤ η_nom (1 + 1e-12), and no NaN in the history.
#[test]
fn schedule_gap_zero_or_negative_is_finite() {
    // Simple cubic lattice: spacing L/k; diameter chosen so that spheres touch at ρ = 1.
    let k = 6usize;
    let n = k * k * k;
    let eta0 = std::f64::consts::PI / 6.0; // spacing == diameter
    for &(eta0, label) in &[(eta0, "touching"), (0.3, "apart")] {
        let scene = params(
            vec![Species {
                count: n,
                gamma: 0.0,
                diameter: 1.0,
            }],
            eta0,
            100.0,
        )
        .validate_for_configuration()
        .unwrap();
        let l = scene.box_len();
        let a = l / k as f64;
        let mut centres = Vec::new();
        for x in 0..k {
            for y in 0..k {
                for z in 0..k {
                    centres.push([
                        (x as f64 + 0.5) * a,
                        (y as f64 + 0.5) * a,
                        (z as f64 + 0.5) * a,
                    ]);
                }
            }
        }
        let mut packer =
            Packer::with_configuration(scene, &centres, &vec![[1.0, 0.0, 0.0]; n]).unwrap();
        let pr = packer.run_to_end();
        assert_eq!(pr.state, RunState::Converged, "{label}");
        assert!(
            pr.eta_nom.is_finite() && pr.eta_act.is_finite(),
            "{label}: {pr:?}"
        );
        let packing = packer.packing().unwrap();
        assert_valid(&packing);
        for h in &packing.history {
            assert!(
                h.eta_nom.is_finite() && h.eta_act.is_finite(),
                "{label}: {h:?}"
            );
            assert!(h.eta_act <= h.eta_nom * (1.0 + 1e-12), "{label}: {h:?}");
        }
        println!(
            "{label}: φ {:.12} after {} iterations",
            packing.phi, packing.iterations
        );
    }
}

/// A job that cannot converge (an iteration limit far below what the schedule needs) stops
/// exactly at the limit, reports `IterationLimit`, and has no packing to store.
#[test]
fn non_converging_job_stops_at_iteration_limit_without_result() {
    let mut p = params(
        vec![Species {
            count: 500,
            gamma: 0.4,
            diameter: 1.0,
        }],
        0.8,
        1e5,
    );
    p.max_iter = 25;
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    let pr = packer.run_to_end();
    assert_eq!(pr.state, RunState::IterationLimit);
    assert_eq!(pr.iteration, 25);
    assert!(
        packer.packing().is_none(),
        "a non-converged run must not yield a packing"
    );
    // Further steps change nothing.
    let snap = packer.snapshot();
    packer.step(10);
    assert!(packer.snapshot().bit_identical(&snap));
}

/// Non-finite or absurd input is refused up front, each with a message naming the value.
#[test]
fn absurd_input_is_refused_with_a_message() {
    let base = || {
        params(
            vec![Species {
                count: 100,
                gamma: 0.4,
                diameter: 1.0,
            }],
            0.5,
            100.0,
        )
    };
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
