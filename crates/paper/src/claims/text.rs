//! How the engine writes numbers: a value ± its error, signed differences, grid values.

use super::measured::Measured;

/// Tolerance of "the same grid value" (γ is stored as the sweep file's f64).
pub const SAME: f64 = 1e-9;

/// The same grid value.
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME
}

/// `0.5444 ± 0.0004`, or `0.5444 (1 seed)` without an error bar.
pub fn pm(m: Measured, digits: usize) -> String {
    match m.se {
        Some(e) => format!("{:.digits$} ± {e:.digits$}", m.value),
        None => format!("{:.digits$} (1 seed)", m.value),
    }
}

/// A signed value ± its error.
pub fn spm(m: Measured, digits: usize) -> String {
    match m.se {
        Some(e) => format!("{:+.digits$} ± {e:.digits$}", m.value),
        None => format!("{:+.digits$}", m.value),
    }
}

/// The shortest text of a grid value (`0.4`, `2`).
pub fn g(x: f64) -> String {
    format!("{x}")
}

/// A signed difference of grid values (`0` within [`SAME`]).
pub fn signed_g(x: f64) -> String {
    if x.abs() <= SAME {
        "0".into()
    } else {
        format!("{:+}", (x * 1e9).round() / 1e9)
    }
}

/// Distinct values joined by `/`, in increasing order.
pub fn range_text(values: &mut Vec<f64>, integer: bool) -> String {
    values.sort_by(f64::total_cmp);
    values.dedup_by(|a, b| same(*a, *b));
    let t: Vec<String> = values
        .iter()
        .map(|v| {
            if integer {
                format!("{}", *v as i64)
            } else {
                g(*v)
            }
        })
        .collect();
    t.join("/")
}

/// `s` after a count other than one.
pub fn plural(n: impl Into<u64>) -> &'static str {
    if n.into() == 1 {
        ""
    } else {
        "s"
    }
}
