//! Fuzz target: the Perram–Wertheim contact scale of two ellipsoids against the
//! independent oracle (`fbpack_kernel::shape::oracle::touch_scale`).
//!
//! Input: 3 f64 of the centre offset, 2 × 3 semi-axes and 2 × 4 quaternion components,
//! read as little-endian bytes, and a mode byte that makes the ellipsoids nearly
//! spherical, equal, parallel, or their centres coincident, so that the degenerate cases
//! are found often. Non-finite or absurd numbers are mapped into range (the kernel's
//! contract: semi-axes within a ratio of 10 of each other after scaling, unit
//! quaternions; the parameter table refuses the rest).
//!
//! Checks: no NaN, a bounded number of steps, and agreement with the oracle to 1e-9
//! relative.
#![no_main]

use fbpack_kernel::shape::ellipsoid::{contact, shape_matrix, MAX_STEPS};
use fbpack_kernel::shape::oracle::touch_scale;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

fn tame(x: f64, lo: f64, hi: f64, fallback: f64) -> f64 {
    if x.is_finite() {
        x.abs().clamp(lo, hi)
    } else {
        fallback
    }
}

fn quat(q: [f64; 4]) -> [f64; 4] {
    let q = q.map(|x| if x.is_finite() { x.clamp(-1e6, 1e6) } else { 0.0 });
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n > 1e-100 && n.is_finite() {
        q.map(|x| x / n)
    } else {
        [1.0, 0.0, 0.0, 0.0]
    }
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 17 * 8 + 1 {
        return;
    }
    let f = |k: usize| f64::from_le_bytes(data[8 * k..8 * k + 8].try_into().unwrap());
    let mode = data[136];
    let r = Vector3::new(f(0), f(1), f(2)).map(|x| if x.is_finite() { x.clamp(-30.0, 30.0) } else { 0.0 });
    let mut sa = [tame(f(3), 0.1, 1.0, 1.0), tame(f(4), 0.1, 1.0, 1.0), tame(f(5), 0.1, 1.0, 1.0)];
    let mut sb = [tame(f(6), 0.1, 1.0, 1.0), tame(f(7), 0.1, 1.0, 1.0), tame(f(8), 0.1, 1.0, 1.0)];
    let qa = quat([f(9), f(10), f(11), f(12)]);
    let mut qb = quat([f(13), f(14), f(15), f(16)]);
    let mut r = r;
    match mode % 8 {
        1 => sa = [1.0, 1.0, 1.0 + 1e-9],
        2 => sb = sa,
        3 => qb = qa,
        4 => r = Vector3::zeros(),
        5 => {
            sb = sa;
            qb = qa;
        }
        _ => {}
    }
    let (ma, mb) = (shape_matrix(qa, sa), shape_matrix(qb, sb));
    let c = contact(r, &ma, &mb);
    assert!(c.f.is_finite() && c.lambda.is_finite(), "{c:?} r {r:?} {sa:?} {sb:?}");
    assert!(c.steps <= MAX_STEPS);
    let pw = c.f.sqrt();
    let or = touch_scale(r, &ma, &mb);
    assert!(
        (pw - or).abs() <= 1e-9 * or.max(1e-12),
        "PW {pw:e} oracle {or:e} (r {r:?} {sa:?} {qa:?} {sb:?} {qb:?})"
    );
});
