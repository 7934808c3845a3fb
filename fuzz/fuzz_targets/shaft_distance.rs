//! Fuzz target: the shaft distance against a brute-force minimum.
//!
//! Input: 9 f64 (r, u_i, u_j, three each) and 2 f64 half-lengths, read as little-endian
//! bytes, plus a mode byte that makes the axes parallel, antiparallel or nearly so and the
//! lengths zero, so that the degenerate cases are found often. Non-finite or absurd
//! numbers are mapped into range (the kernel's contract: finite input, unit axes,
//! non-negative half-lengths; the packer guarantees it).
//!
//! Checks: the contact is finite and on the shafts; the distance is never above the
//! brute-force minimum by more than rounding, nor below it by more than half a sample step
//! (the distance is 1-Lipschitz in the parameter), with the brute force refined by
//! golden-section search on the convex function `min_t |r + t u_j − s u_i|²`.
#![no_main]

use fbpack_kernel::distance::shaft_shaft;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

type V = Vector3<f64>;

fn brute(r: V, ui: V, a: f64, uj: V, b: f64) -> f64 {
    let g = |s: f64| -> f64 {
        let t = uj.dot(&(ui * s - r)).clamp(-b, b);
        (r + uj * t - ui * s).norm_squared()
    };
    if a == 0.0 {
        return g(0.0).sqrt();
    }
    let n = 512;
    let step = 2.0 * a / n as f64;
    let mut best = (f64::INFINITY, 0usize);
    for k in 0..=n {
        let v = g((-a + step * k as f64).min(a));
        if v < best.0 {
            best = (v, k);
        }
    }
    let mut lo = (-a + step * (best.1 as f64 - 1.0)).max(-a);
    let mut hi = (-a + step * (best.1 as f64 + 1.0)).min(a);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
    let (mut f1, mut f2) = (g(x1), g(x2));
    for _ in 0..120 {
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

/// Maps any f64 into a finite number of magnitude at most `max`.
fn tame(x: f64, max: f64) -> f64 {
    if x.is_finite() {
        x.clamp(-max, max)
    } else {
        0.0
    }
}

fn unit(v: V, fallback: V) -> V {
    let n = v.norm();
    if n > 1e-150 && n.is_finite() {
        v / n
    } else {
        fallback
    }
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 11 * 8 + 1 {
        return;
    }
    let f = |k: usize| f64::from_le_bytes(data[8 * k..8 * k + 8].try_into().unwrap());
    let mode = data[88];
    let r = V::new(tame(f(0), 1e4), tame(f(1), 1e4), tame(f(2), 1e4));
    let ui = unit(
        V::new(tame(f(3), 1e6), tame(f(4), 1e6), tame(f(5), 1e6)),
        V::x(),
    );
    let mut uj = unit(
        V::new(tame(f(6), 1e6), tame(f(7), 1e6), tame(f(8), 1e6)),
        V::y(),
    );
    let mut a = tame(f(9), 1e3).abs();
    let mut b = tame(f(10), 1e3).abs();
    // Degenerate modes.
    match mode % 8 {
        1 => uj = ui,
        2 => uj = -ui,
        3 | 4 => {
            // nearly parallel: tilt by 10^-(mode byte's high bits mapped to 1..16)
            let tilt = 10f64.powi(-1 - (mode as i32 >> 4));
            uj = unit(ui + uj.cross(&ui) * tilt, ui);
            if mode % 8 == 4 {
                uj = -uj;
            }
        }
        5 => a = 0.0,
        6 => b = 0.0,
        _ => {}
    }
    let c = shaft_shaft(r, ui, a, uj, b);
    assert!(
        c.dist2.is_finite()
            && c.s.is_finite()
            && c.t.is_finite()
            && c.delta.iter().all(|x| x.is_finite()),
        "non-finite {c:?}"
    );
    assert!(
        c.s.abs() <= a && c.t.abs() <= b,
        "off the shafts: {c:?} a {a} b {b}"
    );
    let d = c.dist2.sqrt();
    let bf = brute(r, ui, a, uj, b);
    let scale = 1.0 + r.norm() + a + b;
    assert!(
        d <= bf + 1e-12 * scale,
        "kernel {d:e} above the minimum {bf:e} (r {r:?} ui {ui:?} a {a:e} uj {uj:?} b {b:e})"
    );
    assert!(
        d >= bf - 1e-12 * scale,
        "kernel {d:e} below the minimum {bf:e} (r {r:?} ui {ui:?} a {a:e} uj {uj:?} b {b:e})"
    );
});
