//! The numerical hard cases of the shaft distance in docs/ALGORITHM.md ("Numerical hard
//! cases"), one named test per case, each with the tolerance it holds and why. The hard
//! cases of the packer are in `hard_packings.rs`, the refused parameters in
//! `hard_params.rs`.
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

use fbpack_kernel::distance::shaft_shaft;
use fbpack_kernel::rng::PortableRng;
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
/// exercised by the packer tests of `hard_packings.rs`.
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
