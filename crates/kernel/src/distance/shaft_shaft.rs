//! Closest points of two shafts (segments), eq. (7)–(10).
//!
//! Shaft `i` is centred at the origin with unit axis `u_i` and half-length `a`; shaft `j`
//! is centred at `r` (the minimum-image vector `r_j − r_i`) with axis `u_j`, half-length
//! `b`. Points are `λ_i u_i` and `r + λ_j u_j` with `|λ_i| ≤ a`, `|λ_j| ≤ b`.
//!
//! Numerics (see docs/ALGORITHM.md, "Numerical hard cases"):
//! - `1 − (u_i·u_j)²` is computed as `|u_i × u_j|²` and the unconstrained line parameter
//!   as `r·(u_j × (u_i × u_j)) / |u_i × u_j|²`: both keep their relative accuracy as the
//!   shafts turn parallel, where `1 − c²` would cancel catastrophically.
//! - For `sin θ < 10⁻⁴`, `u_i × u_j` is computed as `u_i × (u_j ∓ u_i)`, which does not
//!   cancel, so the exact closest points keep their accuracy down to `sin θ ~ 10⁻¹⁵⁰`.
//! - The squared distance is evaluated explicitly at the chosen points (never by a
//!   closed formula), so it is the distance of two real points on the shafts.
//! - Below a parallel tolerance scaled to the lengths, `sin θ (1 + a + b) < 10⁻⁶`, the
//!   shafts are treated as parallel (eq. 10) and the contact is the midpoint of the
//!   interval where their projections overlap; the distance is still the true minimum
//!   (the smallest of the midpoint's, the four end–shaft distances and the exact closest
//!   points'; tested against parry and a brute-force minimum in `tests/hard_distance.rs`).
//! - Between that tolerance and `sin θ = 10⁻⁴` the *contact points* (used for the force
//!   direction and the torque arm) are blended smoothly from the exact closest points to
//!   the parallel midpoint, so they are continuous as the angle passes through zero; the
//!   *distance* stays the exact minimum.

use nalgebra::Vector3;

/// Upper edge of the blend band, in `sin θ`.
const BLEND_SIN: f64 = 1e-4;

/// The result of [`shaft_shaft`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Squared minimum distance between the shafts.
    pub dist2: f64,
    /// Contact parameter `λ_i ∈ [−a, a]` on shaft `i`.
    pub s: f64,
    /// Contact parameter `λ_j ∈ [−b, b]` on shaft `j`.
    pub t: f64,
    /// `q_j − q_i` at the contact points (eq. 8). Its length equals `dist2.sqrt()` except
    /// for nearly parallel shafts (`sin θ < 10⁻⁴`: the blend band and the parallel switch),
    /// where it may exceed it by at most `2·10⁻⁴ (a+b)`.
    pub delta: Vector3<f64>,
}

/// `if c { x } else { y }`, compiled without a branch (`c` is random from call to call).
#[inline(always)]
fn select(c: bool, x: f64, y: f64) -> f64 {
    std::hint::select_unpredictable(c, x, y)
}

/// `x` clamped to `[lo, hi]` (`lo ≤ hi`), written as two comparisons so that each
/// compiles to one `maxsd`/`minsd` (`f64::max`/`min` add NaN handling; a NaN `x` gives
/// `lo` here as with them, and NaN does not arise for finite input).
#[inline(always)]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let y = if x > lo { x } else { lo };
    if y < hi {
        y
    } else {
        hi
    }
}

/// Closest points of two shafts. Never returns NaN for finite input with unit axes and
/// non-negative half-lengths (zero lengths, parallel and crossing shafts included).
///
/// The common case (two shafts of positive length, `sin θ ≥ 10⁻⁴`) is a short inlined
/// path; everything else goes to an out-of-line function. Both give the same bits as
/// one function would: the fast path is the general path's last branch.
#[inline(always)]
pub fn shaft_shaft(r: Vector3<f64>, ui: Vector3<f64>, a: f64, uj: Vector3<f64>, b: f64) -> Contact {
    if a > 0.0 && b > 0.0 {
        let w = ui.cross(&uj);
        let w2 = w.norm_squared();
        if w2 >= BLEND_SIN * BLEND_SIN {
            let c = ui.dot(&uj);
            let e = ui.dot(&r);
            let f = uj.dot(&r);
            let (s, t, dist2) = exact_closest(r, ui, a, uj, b, w, w2, c, e, f);
            return Contact {
                dist2,
                s,
                t,
                delta: r + uj * t - ui * s,
            };
        }
    }
    shaft_shaft_general(r, ui, a, uj, b)
}

/// [`shaft_shaft`] for every case: zero lengths, (nearly) parallel shafts.
#[cold]
#[inline(never)]
fn shaft_shaft_general(
    r: Vector3<f64>,
    ui: Vector3<f64>,
    a: f64,
    uj: Vector3<f64>,
    b: f64,
) -> Contact {
    if a == 0.0 && b == 0.0 {
        return Contact {
            dist2: r.norm_squared(),
            s: 0.0,
            t: 0.0,
            delta: r,
        };
    }
    if a == 0.0 {
        let t = clamp(-uj.dot(&r), -b, b);
        let delta = r + uj * t;
        return Contact {
            dist2: delta.norm_squared(),
            s: 0.0,
            t,
            delta,
        };
    }
    if b == 0.0 {
        let s = clamp(ui.dot(&r), -a, a);
        let delta = r - ui * s;
        return Contact {
            dist2: delta.norm_squared(),
            s,
            t: 0.0,
            delta,
        };
    }
    let c = ui.dot(&uj);
    let mut w = ui.cross(&uj);
    let mut w2 = w.norm_squared();
    if w2 < BLEND_SIN * BLEND_SIN {
        // Nearly (anti)parallel: each component of u_i × u_j cancels, leaving an absolute
        // error ~10⁻¹⁶ (relative 10⁻¹⁶ / sin θ). u_i × (u_j ∓ u_i) is the same vector, and
        // u_j ∓ u_i is formed without error (Sterbenz), so it keeps its relative accuracy.
        let d = if c >= 0.0 { uj - ui } else { uj + ui };
        w = ui.cross(&d);
        w2 = w.norm_squared();
    }
    let e = ui.dot(&r);
    let f = uj.dot(&r);
    let scale = 1.0 + a + b;
    let sin_sw2 = 1e-12 / (scale * scale);
    if w2 <= sin_sw2 {
        let (s, t) = parallel_midpoint(a, b, c, e, f);
        let delta = r + uj * t - ui * s;
        // The contact is the midpoint (continuous through θ = 0); the distance is the true
        // minimum: the smallest of the midpoint's, the four end–shaft distances (the
        // minimum when the lines cross outside the shafts, where the distance varies
        // linearly along them: the midpoint alone overestimates it by up to sin θ · 2a) and,
        // unless the axes are exactly parallel, the exact closest points (the minimum when
        // it is interior to both shafts).
        let mut dist2 = delta
            .norm_squared()
            .min(parallel_ends_dist2(r, ui, a, uj, b, c, e, f));
        if w2 >= f64::MIN_POSITIVE {
            dist2 = dist2.min(exact_closest(r, ui, a, uj, b, w, w2, c, e, f).2);
        }
        return Contact { dist2, s, t, delta };
    }
    let (s, t, dist2) = exact_closest(r, ui, a, uj, b, w, w2, c, e, f);
    let exact = r + uj * t - ui * s;
    if w2 >= BLEND_SIN * BLEND_SIN {
        return Contact {
            dist2,
            s,
            t,
            delta: exact,
        };
    }
    // Blend band: contact points move smoothly to the parallel midpoint.
    let sin_sw = sin_sw2.sqrt();
    let x = ((w2.sqrt() - sin_sw) / (BLEND_SIN - sin_sw)).clamp(0.0, 1.0);
    let weight = x * x * (3.0 - 2.0 * x);
    let (sm, tm) = parallel_midpoint(a, b, c, e, f);
    // The convex combination can round one ulp past an end: clamp back onto the shafts.
    let sb = clamp(weight * s + (1.0 - weight) * sm, -a, a);
    let tb = clamp(weight * t + (1.0 - weight) * tm, -b, b);
    Contact {
        dist2,
        s: sb,
        t: tb,
        delta: r + uj * tb - ui * sb,
    }
}

/// Exact closest points `(s, t, dist²)` of non-parallel shafts (`w = u_i × u_j`,
/// `w2 = |w|² > 0`), in Ericson's clamping order with the unconstrained line parameter
/// `r·(u_j × w) / |w|²`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn exact_closest(
    r: Vector3<f64>,
    ui: Vector3<f64>,
    a: f64,
    uj: Vector3<f64>,
    b: f64,
    w: Vector3<f64>,
    w2: f64,
    c: f64,
    e: f64,
    f: f64,
) -> (f64, f64, f64) {
    let s0 = r.dot(&uj.cross(&w)) / w2;
    let s = clamp(s0, -a, a);
    let t = s * c - f;
    // When t leaves [−b, b] it is clamped and s is projected again. Written as selects,
    // not branches: which case applies is random from pair to pair, and a mispredicted
    // branch here cost more than the whole distance.
    let tc = clamp(t, -b, b);
    let s2 = clamp(e + tc * c, -a, a);
    let s = select(tc != t, s2, s);
    (s, tc, (r + uj * tc - ui * s).norm_squared())
}

/// The smallest of the four distances from an end of one shaft to the other shaft
/// (squared; each a clamped projection, exact up to rounding).
#[allow(clippy::too_many_arguments)]
#[inline]
fn parallel_ends_dist2(
    r: Vector3<f64>,
    ui: Vector3<f64>,
    a: f64,
    uj: Vector3<f64>,
    b: f64,
    c: f64,
    e: f64,
    f: f64,
) -> f64 {
    let mut best = f64::INFINITY;
    for sign in [-1.0, 1.0] {
        // end s = ±a of shaft i against shaft j
        let t = clamp(sign * a * c - f, -b, b);
        best = best.min((r + uj * t - ui * (sign * a)).norm_squared());
        // end t = ±b of shaft j against shaft i
        let s = clamp(e + sign * b * c, -a, a);
        best = best.min((r + uj * (sign * b) - ui * s).norm_squared());
    }
    best
}

/// Contact of (nearly) parallel shafts: the midpoint of the interval of shaft `i` onto
/// which shaft `j` projects, or the nearest end when the projections do not overlap.
#[inline]
fn parallel_midpoint(a: f64, b: f64, c: f64, e: f64, f: f64) -> (f64, f64) {
    let half = b * c.abs();
    let lo = (e - half).max(-a);
    let hi = (e + half).min(a);
    let s = if lo <= hi {
        0.5 * (lo + hi)
    } else if e - half > a {
        a
    } else {
        -a
    };
    let t = clamp(s * c - f, -b, b);
    // With t fixed, the best s (matters when the projections do not overlap).
    let s = if lo <= hi { s } else { clamp(e + t * c, -a, a) };
    (s, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(r: Vector3<f64>, ui: Vector3<f64>, a: f64, uj: Vector3<f64>, b: f64) -> f64 {
        let n = 400;
        let mut best = f64::INFINITY;
        for k in 0..=n {
            let s = -a + 2.0 * a * k as f64 / n as f64;
            // For fixed s the best t is a clamp: exact 1-D minimum.
            let t = clamp(uj.dot(&(ui * s - r)), -b, b);
            best = best.min((r + uj * t - ui * s).norm_squared());
        }
        best
    }

    #[test]
    fn perpendicular_crossing_is_zero_and_finite() {
        let c = shaft_shaft(Vector3::zeros(), Vector3::x(), 1.0, Vector3::y(), 1.0);
        assert_eq!(c.dist2, 0.0);
        assert!(c.delta.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn parallel_side_by_side_takes_midpoint() {
        let r = Vector3::new(0.5, 0.3, 0.0);
        let c = shaft_shaft(r, Vector3::x(), 1.0, Vector3::x(), 1.0);
        assert!((c.dist2 - 0.09).abs() < 1e-15);
        // overlap of projections: [-0.5, 1] on i -> midpoint 0.25
        assert!((c.s - 0.25).abs() < 1e-15, "{c:?}");
        assert!((c.t + 0.25).abs() < 1e-15, "{c:?}");
    }

    #[test]
    fn collinear_end_to_end() {
        let r = Vector3::new(3.0, 0.0, 0.0);
        for uj in [Vector3::x(), -Vector3::x()] {
            let c = shaft_shaft(r, Vector3::x(), 1.0, uj, 0.5);
            assert!((c.dist2 - 1.5 * 1.5).abs() < 1e-12, "{c:?}");
        }
    }

    #[test]
    fn random_cases_agree_with_brute_force() {
        let mut rng = crate::rng::PortableRng::new(3);
        for _ in 0..2000 {
            let ui = rng.unit_vector();
            let uj = rng.unit_vector();
            let r = Vector3::new(
                rng.uniform() - 0.5,
                rng.uniform() - 0.5,
                rng.uniform() - 0.5,
            ) * 4.0;
            let (a, b) = (rng.uniform() * 2.0, rng.uniform() * 2.0);
            let c = shaft_shaft(r, ui, a, uj, b);
            let bf = brute(r, ui, a, uj, b);
            assert!(c.dist2 <= bf + 1e-12, "{c:?} vs {bf}");
            // brute samples s every 2a/400 and the distance is 1-Lipschitz in s
            assert!(
                c.dist2.sqrt() >= bf.sqrt() - a / 400.0 - 1e-9,
                "{c:?} vs {bf}"
            );
        }
    }
}
