//! Ellipsoids: the geometry the force-biased loop needs of them.
//!
//! An ellipsoid with semi-axes `s = (a, b, c)` (body frame) and orientation `q` (a unit
//! quaternion from the body frame to the box frame) is `{x : (x − x₀)ᵀ M⁻¹ (x − x₀) ≤ 1}`
//! with the shape matrix `M = R diag(a², b², c²) Rᵀ`.
//!
//! The pair quantity is Perram and Wertheim's contact function (J. Comput. Phys. 58, 409
//! (1985)): for centres `r = x_B − x_A` apart,
//! `F(λ) = λ (1 − λ) rᵀ C(λ)⁻¹ r`, `C(λ) = (1 − λ) M_A + λ M_B`, maximised over
//! `λ ∈ [0, 1]`. `√max F` is the factor by which both ellipsoids must be scaled about
//! their centres to touch (for two spheres, `dist / σ`): the pair overlaps when it is
//! below 1. `F` is concave on `[0, 1]` with `F(0) = F(1) = 0`, so its derivative has one
//! sign change; [`contact`] finds it by Newton's method kept inside a bracket that
//! shrinks at every step, in a bounded number of steps, and never divides by zero.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};

/// Newton steps [`contact`] takes at most (it usually needs 4–8).
pub const MAX_STEPS: u32 = 60;

/// Volume `4/3 π a b c`.
pub fn volume(s: [f64; 3]) -> f64 {
    4.0 / 3.0 * PI * s[0] * s[1] * s[2]
}

/// The rotation of a unit quaternion `[w, x, y, z]`.
pub fn rotation(q: [f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = q;
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// The shape matrix `M = R diag(s²) Rᵀ` of semi-axes `s` turned by `q`.
pub fn shape_matrix(q: [f64; 4], s: [f64; 3]) -> Matrix3<f64> {
    let r = rotation(q);
    let d = Matrix3::from_diagonal(&Vector3::new(s[0] * s[0], s[1] * s[1], s[2] * s[2]));
    r * d * r.transpose()
}

/// The body frame's `k`-th axis (`k = 2`: the semi-axis `c`) in the box frame.
pub fn body_axis(q: [f64; 4], k: usize) -> Vector3<f64> {
    rotation(q).column(k).into_owned()
}

/// `q` turned about the axis of `theta` (box frame) by the angle `atan |θ|`: the rule of
/// Bargieł's ellipsoid code, whose turn saturates at a right angle however large the
/// summed torque, and which needs only `+ − × ÷ √` (bit-portable): with `c = cos φ =
/// 1/√(1 + |θ|²)`, the half-angle quaternion is `(√((1 + c)/2), θ̂ sin φ / (2 cos(φ/2)))`.
/// The product is normalised.
pub fn turn(q: [f64; 4], theta: Vector3<f64>) -> [f64; 4] {
    let len = theta.norm();
    if !(len > 0.0 && len.is_finite()) {
        return q;
    }
    let cp = 1.0 / (1.0 + len * len).sqrt();
    let sp = len * cp;
    let cp2 = (0.5 * (1.0 + cp)).sqrt();
    let sp2 = 0.5 * sp / cp2;
    let (a, b, c) = (
        sp2 * theta.x / len,
        sp2 * theta.y / len,
        sp2 * theta.z / len,
    );
    let [w, x, y, z] = q;
    // (cp2, a, b, c) ⊗ (w, x, y, z)
    let t = [
        cp2 * w - (a * x + b * y + c * z),
        cp2 * x + a * w + b * z - c * y,
        cp2 * y + b * w + c * x - a * z,
        cp2 * z + c * w + a * y - b * x,
    ];
    let n = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3]).sqrt();
    if !(n > 0.0 && n.is_finite()) {
        return q;
    }
    [t[0] / n, t[1] / n, t[2] / n, t[3] / n]
}

/// The long axes and shape matrices of ellipsoids of orientations `quat` and reference
/// semi-axes `semi`.
pub fn orient(
    quat: &[[f64; 4]],
    semi: &[[f64; 3]],
    axis: &mut Vec<Vector3<f64>>,
    shape_m: &mut Vec<nalgebra::Matrix3<f64>>,
) {
    *axis = quat.iter().map(|&q| body_axis(q, 2)).collect();
    *shape_m = quat
        .iter()
        .zip(semi)
        .map(|(&q, &s)| shape_matrix(q, s))
        .collect();
}

/// The shape matrix of a particle of a finished packing: an ellipsoid's from its
/// semi-axes and orientation, any other particle's (a sphere among ellipsoids) that of
/// its bounding sphere, `(d/2)² I`.
pub fn particle_shape_matrix(p: &crate::fb::Particle) -> Matrix3<f64> {
    match (p.semi_axes, p.orientation) {
        (Some(s), Some(o)) => shape_matrix(o, s),
        _ => Matrix3::identity() * (0.25 * p.diameter * p.diameter),
    }
}

/// The maximum of the contact function and where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// `max F`: the squared scale at which the pair touches (below 1: they overlap).
    pub f: f64,
    /// The `λ` of the maximum.
    pub lambda: f64,
    /// `n = C(λ)⁻¹ r`: the normal of both surfaces at the contact point, from A to B.
    pub n: Vector3<f64>,
    /// Newton steps taken.
    pub steps: u32,
}

impl Contact {
    /// The contact point relative to A's centre, `(1 − λ) M_A n` (at the scale where the
    /// pair touches, shrunk or grown about the centres by `√f`).
    pub fn arm_a(&self, ma: &Matrix3<f64>) -> Vector3<f64> {
        ma * self.n * (1.0 - self.lambda)
    }

    /// The contact point relative to B's centre, `−λ M_B n`.
    pub fn arm_b(&self, mb: &Matrix3<f64>) -> Vector3<f64> {
        -(mb * self.n * self.lambda)
    }
}

/// `C⁻¹ r` for a symmetric positive definite `C`, by its adjugate ([`adjugate`]).
#[inline(always)]
fn solve(c: &Matrix3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    let ([c00, c01, c02, c11, c12, c22], det) = adjugate(c);
    let inv = 1.0 / det;
    Vector3::new(
        (c00 * r.x + c01 * r.y + c02 * r.z) * inv,
        (c01 * r.x + c11 * r.y + c12 * r.z) * inv,
        (c02 * r.x + c12 * r.y + c22 * r.z) * inv,
    )
}

/// The maximum over `λ ∈ [0, 1]` of Perram and Wertheim's `F(λ)` for centres `r` apart
/// and shape matrices `ma`, `mb` (symmetric positive definite).
///
/// `F(λ) = λ(1 − λ) q(λ) / p(λ)`, with `q = rᵀ adj(C) r` quadratic and `p = det C`
/// cubic in `λ` (`C = M_A + λ D`, `D = M_B − M_A`), so `F'` has the sign of the
/// polynomial `N(λ) = (1 − 2λ) q p + λ(1 − λ)(q' p − q p')`, which goes from `N(0) > 0`
/// to `N(1) < 0` with one sign change (F is concave). Newton steps on `N` start where
/// two spheres of the ellipsoids' extents along `r` would touch; a step that leaves the
/// current bracket (or a non-finite one) is replaced by bisection, and the bracket
/// shrinks at each step by the sign of `N`. It stops after a Newton step below 10⁻⁸ (relative; the error after it is of its square)
/// or the bracket below 10⁻¹³, or after [`MAX_STEPS`]. `F` and `n` are then computed
/// from `C(λ)` itself; the error in `λ` enters `max F` only to second order, and `F` at
/// any `λ` is a lower bound of `max F`. Coincident centres (`r = 0`) give `F = 0` at once.
pub fn contact(r: Vector3<f64>, ma: &Matrix3<f64>, mb: &Matrix3<f64>) -> Contact {
    contact_below(r, ma, mb, f64::INFINITY).unwrap_or_else(|| unreachable!("no cut-off"))
}

/// [`contact`] for the loop: `None` as soon as `F` at some `λ` reaches `cut` (then
/// `max F ≥ cut`: for `cut = 1`, the pair does not overlap). `F` at any `λ` is a lower
/// bound of `max F`, so the first evaluation, at the spheres' guess, usually settles a
/// pair that does not overlap at the price of one 3 × 3 solve.
#[inline]
pub fn contact_below(
    r: Vector3<f64>,
    ma: &Matrix3<f64>,
    mb: &Matrix3<f64>,
    cut: f64,
) -> Option<Contact> {
    let r2 = r.norm_squared();
    let scale2 = ma.trace() + mb.trace();
    if r2.is_nan() || r2 <= 1e-300 * scale2 {
        return Some(Contact {
            f: 0.0,
            lambda: 0.5,
            n: Vector3::zeros(),
            steps: 0,
        });
    }
    // extents along r: a sphere-pair guess, λ = e_A / (e_A + e_B)
    let ea = (r.dot(&(ma * r)) / r2).sqrt();
    let eb = (r.dot(&(mb * r)) / r2).sqrt();
    let mut lam = ea / (ea + eb);
    if !(lam > 0.0 && lam < 1.0) {
        lam = 0.5;
    }
    let d = mb - ma;
    // F at the guess: one solve settles most pairs that do not overlap
    let x0 = solve(&(ma + d * lam), &r);
    if lam * (1.0 - lam) * r.dot(&x0) >= cut {
        return None;
    }
    // F(λ) = λ(1−λ) q(λ) / p(λ) with q = rᵀ adj(C) r (quadratic) and p = det C (cubic):
    // adj(A + λD) = adj A + λ (adj B − adj A − adj D) + λ² adj D, and
    // det(A + λD) = p0 + p1 λ + p2 λ² + p3 λ³ with p0 = det A, p3 = det D and p1, p2
    // from det B = Σ p_k and det(A − D) = p0 − p1 + p2 − p3.
    let (adj_a, det_a) = adjugate(ma);
    let (adj_b, det_b) = adjugate(mb);
    let (adj_d, det_d) = adjugate(&d);
    let (_, det_amd) = adjugate(&(ma - d));
    let form = |m: &[f64; 6]| {
        m[0] * r.x * r.x
            + m[3] * r.y * r.y
            + m[5] * r.z * r.z
            + 2.0 * (m[1] * r.x * r.y + m[2] * r.x * r.z + m[4] * r.y * r.z)
    };
    let (q0, q2) = (form(&adj_a), form(&adj_d));
    let q1 = form(&adj_b) - q0 - q2;
    let (p0, p3) = (det_a, det_d);
    let sum = det_b - p0 - p3; // p1 + p2
    let alt = det_amd - p0 + p3; // p2 − p1
    let (p1, p2) = (0.5 * (sum - alt), 0.5 * (sum + alt));
    // N(λ) = (1 − 2λ) q p + λ(1 − λ)(q' p − q p') has the sign of F'(λ): N(0) > 0 > N(1)
    let n_of = |l: f64| {
        let q = q0 + l * (q1 + l * q2);
        let dq = q1 + 2.0 * l * q2;
        let ddq = 2.0 * q2;
        let p = p0 + l * (p1 + l * (p2 + l * p3));
        let dp = p1 + l * (2.0 * p2 + 3.0 * l * p3);
        let ddp = 2.0 * p2 + 6.0 * l * p3;
        let w = l * (1.0 - l);
        let n = (1.0 - 2.0 * l) * q * p + w * (dq * p - q * dp);
        let dn = -2.0 * q * p + 2.0 * (1.0 - 2.0 * l) * dq * p + w * (ddq * p - q * ddp);
        (n, dn)
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut steps = 0;
    loop {
        let (n, dn) = n_of(lam);
        if n > 0.0 {
            lo = lam;
        } else {
            hi = lam;
        }
        if steps >= MAX_STEPS || hi - lo <= 1e-13 || n == 0.0 {
            break;
        }
        steps += 1;
        let delta = n / dn;
        let next = lam - delta;
        // converged: the Newton step is below the tolerance (it may land on the bracket's
        // end, whose sign was decided by rounding: keep it inside)
        if delta.abs() <= 1e-8 * lam.max(1e-3) {
            lam = next.clamp(lo, hi);
            break;
        }
        lam = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
    }
    let x = solve(&(ma + d * lam), &r);
    let f = lam * (1.0 - lam) * r.dot(&x);
    if f >= cut {
        return None;
    }
    Some(Contact {
        f: if f.is_finite() { f.max(0.0) } else { f },
        lambda: lam,
        n: x,
        steps,
    })
}

/// The adjugate of a symmetric 3 × 3 matrix (upper triangle `[00, 01, 02, 11, 12, 22]`)
/// and its determinant.
#[inline(always)]
fn adjugate(c: &Matrix3<f64>) -> ([f64; 6], f64) {
    let (a, b, cc) = (c[(0, 0)], c[(0, 1)], c[(0, 2)]);
    let (d, e, f) = (c[(1, 1)], c[(1, 2)], c[(2, 2)]);
    let c00 = d * f - e * e;
    let c01 = cc * e - b * f;
    let c02 = b * e - cc * d;
    let c11 = a * f - cc * cc;
    let c12 = b * cc - a * e;
    let c22 = a * d - b * b;
    let det = a * c00 + b * c01 + cc * c02;
    ([c00, c01, c02, c11, c12, c22], det)
}

/// Volume, surface area and integrated mean curvature `M = 2π w̄` (`w̄` the mean width)
/// of an ellipsoid, for the Minkowski formula of the excluded volume. `S` by Cauchy's
/// formula (`S = (1/π) ∮ A_⊥(u) dΩ`, with the projected area `A_⊥(u) = π abc |diag(1/s) u|`)
/// and `w̄ = (1/2π) ∮ h(u) dΩ` with the support function `h(u) = |diag(s) u|`, both by a
/// Gauss–Legendre rule in `cos θ` (32 nodes, mapped to each half) and 64 equal steps in
/// `φ` (the integrands are smooth: the error is far below what the excluded volume is
/// used for).
pub fn minkowski(s: [f64; 3]) -> (f64, f64, f64) {
    let (nodes, weights) = gauss_legendre_16();
    let nphi = 64;
    let (mut area, mut width) = (0.0, 0.0);
    for half in [-1.0, 1.0] {
        for (x, w) in nodes.iter().zip(weights.iter()) {
            // map [-1, 1] to [0, 1] or [-1, 0]
            let ct = half * 0.5 * (1.0 + x);
            let wt = 0.5 * w;
            let st = (1.0 - ct * ct).max(0.0).sqrt();
            for k in 0..nphi {
                let phi = 2.0 * PI * (k as f64 + 0.5) / nphi as f64;
                let u = [st * phi.cos(), st * phi.sin(), ct];
                let inv = (0..3).map(|i| (u[i] / s[i]).powi(2)).sum::<f64>().sqrt();
                let sup = (0..3).map(|i| (u[i] * s[i]).powi(2)).sum::<f64>().sqrt();
                let dw = wt * 2.0 * PI / nphi as f64;
                area += dw * s[0] * s[1] * s[2] * inv;
                width += dw * sup;
            }
        }
    }
    (volume(s), area, width)
}

/// The 16-point Gauss–Legendre rule on `[-1, 1]` (nodes and weights).
fn gauss_legendre_16() -> ([f64; 16], [f64; 16]) {
    const X: [f64; 8] = [
        0.095_012_509_837_637_44,
        0.281_603_550_779_258_9,
        0.458_016_777_657_227_4,
        0.617_876_244_402_643_8,
        0.755_404_408_355_003,
        0.865_631_202_387_831_8,
        0.944_575_023_073_232_6,
        0.989_400_934_991_649_9,
    ];
    const W: [f64; 8] = [
        0.189_450_610_455_068_5,
        0.182_603_415_044_923_6,
        0.169_156_519_395_002_5,
        0.149_595_988_816_576_7,
        0.124_628_971_255_533_9,
        0.095_158_511_682_492_78,
        0.062_253_523_938_647_89,
        0.027_152_459_411_754_1,
    ];
    let mut x = [0.0; 16];
    let mut w = [0.0; 16];
    for i in 0..8 {
        x[i] = -X[7 - i];
        w[i] = W[7 - i];
        x[8 + i] = X[i];
        w[8 + i] = W[i];
    }
    (x, w)
}
