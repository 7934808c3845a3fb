//! An independent contact scale of two ellipsoids, computed without the Perram–Wertheim
//! function: the check of every finished ellipsoid packing and the oracle of the kernel's
//! tests.
//!
//! The affine map `y = L_A⁻¹ (x − x_A)` (`M_A = L_A L_Aᵀ`) turns A into the unit ball
//! and B into an ellipsoid B' with centre `c' = L_A⁻¹ r` and shape matrix
//! `L_A⁻¹ M_B L_A⁻ᵀ`. Affine maps keep scaling about the centres, so at the scale `s`
//! the pair touches when the distance from the origin to `c' + s B'` is `s`. That
//! distance is the point–ellipsoid distance in B''s eigenframe, the root of the
//! secular function `Σ (e_i p_i / (t + e_i²))² = 1` found by bisection (Eberly's method),
//! and the scale is the root of `h(s) = dist(s) − s`, which falls from `|c'|` at 0 to
//! `−|c'|` at `|c'|`, also by bisection. Slow and simple: about 60 × 60 steps a pair.

use nalgebra::{Matrix3, Vector3};

/// Distance from the point `p` (in the ellipsoid's eigenframe) to the surface of the
/// axis-aligned ellipsoid with semi-axes `e`, for `p` outside it (0 when inside).
fn point_distance(p: [f64; 3], e: [f64; 3]) -> f64 {
    let y = [p[0].abs(), p[1].abs(), p[2].abs()];
    let inside: f64 = (0..3).map(|i| (y[i] / e[i]).powi(2)).sum();
    if inside <= 1.0 {
        return 0.0;
    }
    // f(t) = Σ (e_i y_i / (t + e_i²))² − 1 falls from > 0 at t = 0 (outside) to −1.
    let f = |t: f64| -> f64 {
        (0..3)
            .map(|i| (e[i] * y[i] / (t + e[i] * e[i])).powi(2))
            .sum::<f64>()
            - 1.0
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let emax = e.iter().cloned().fold(0.0, f64::max);
    let ymax = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
    hi = hi.max(emax * ymax);
    while f(hi) > 0.0 {
        hi *= 2.0;
    }
    let emin2 = e.iter().cloned().fold(f64::INFINITY, f64::min).powi(2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi || hi - lo <= 1e-17 * (hi + emin2) {
            break;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = 0.5 * (lo + hi);
    (0..3)
        .map(|i| {
            let x = e[i] * e[i] * y[i] / (t + e[i] * e[i]);
            (y[i] - x).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// The Cholesky factor `L` (lower) of a symmetric positive definite 3 × 3 matrix.
fn cholesky(m: &Matrix3<f64>) -> Matrix3<f64> {
    let mut l = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..=i {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = if i == j {
                s.max(0.0).sqrt()
            } else {
                s / l[(j, j)]
            };
        }
    }
    l
}

/// The factor by which two ellipsoids (shape matrices `ma`, `mb`, centres `r = x_B − x_A`
/// apart) must be scaled about their centres to touch: below 1 they overlap.
pub fn touch_scale(r: Vector3<f64>, ma: &Matrix3<f64>, mb: &Matrix3<f64>) -> f64 {
    let l = cholesky(ma);
    let Some(li) = l.try_inverse() else {
        return f64::NAN;
    };
    let c = li * r;
    let mp = li * mb * li.transpose();
    let mp = 0.5 * (mp + mp.transpose());
    let eig = mp.symmetric_eigen();
    let e = [
        eig.eigenvalues[0].max(0.0).sqrt(),
        eig.eigenvalues[1].max(0.0).sqrt(),
        eig.eigenvalues[2].max(0.0).sqrt(),
    ];
    // the origin seen from B''s centre, in its eigenframe
    let p = eig.eigenvectors.transpose() * (-c);
    let p = [p.x, p.y, p.z];
    let h = |s: f64| point_distance(p, [s * e[0], s * e[1], s * e[2]]) - s;
    let cn = c.norm();
    if cn == 0.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0f64, cn);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi || hi - lo <= 1e-16 * hi {
            break;
        }
        if h(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
