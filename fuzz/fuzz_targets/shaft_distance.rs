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
//! golden-section search on the convex function `min_t |r + t u_j − s u_i|²` (the oracle
//! of the kernel's tests, `crates/kernel/tests/oracle/mod.rs`, included by path).
#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

// The brute-force minimum of the kernel's tests, the same code.
#[path = "../../crates/kernel/tests/oracle/mod.rs"]
mod oracle;

type V = Vector3<f64>;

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
    let c = oracle::checked_contact(r, ui, a, uj, b);
    let d = c.dist2.sqrt();
    let bf = oracle::brute_distance(r, ui, a, uj, b, 512);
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
