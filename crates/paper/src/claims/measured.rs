//! A value with its standard error, and the verdict of a difference in standard errors.
//!
//! The error bars are computed in Rust (the bundled SQLite has no `sqrt`): the standard
//! error of one value is `query`'s `sem`; two fbpack values are compared with the
//! combined error `√(se₁² + se₂²)`; the paper's numbers carry no error bars.

use std::fmt;

use fbpack_stats::aggregate::Stats;

/// A value with its standard error (`None`: a single seed, no error bar).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// The value (a mean over seeds, or a function of one).
    pub value: f64,
    /// Its standard error.
    pub se: Option<f64>,
}

impl Measured {
    /// The mean and standard error of the mean of `s`.
    pub fn of(s: &Stats) -> Measured {
        Measured {
            value: s.mean,
            se: s.sem,
        }
    }

    /// A value without an error bar.
    pub fn exact(value: f64) -> Measured {
        Measured { value, se: None }
    }

    /// `self − other`, with the combined error `√(se₁² + se₂²)`.
    pub fn minus(self, other: Measured) -> Measured {
        Measured {
            value: self.value - other.value,
            se: combined(self.se, other.se),
        }
    }

    /// `k · self` (error `|k| · se`).
    pub fn scaled(self, k: f64) -> Measured {
        Measured {
            value: k * self.value,
            se: self.se.map(|e| k.abs() * e),
        }
    }
}

/// `√(a² + b²)`, or `None` if either is missing.
pub fn combined(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    Some(a?.hypot(b?))
}

/// How far a difference lies from zero in units of its error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// `|diff| ≤ se`.
    Within1,
    /// `se < |diff| ≤ 2 se`.
    Within2,
    /// `|diff| > 2 se`, with `|diff| / se`.
    Outside(f64),
    /// No error bar (one seed, or no spread at all).
    NoError,
}

impl Verdict {
    /// The verdict of `diff` with error `se`.
    pub fn of(diff: f64, se: Option<f64>) -> Verdict {
        match se {
            Some(se) if se > 0.0 && se.is_finite() => {
                let k = diff.abs() / se;
                if k <= 1.0 {
                    Verdict::Within1
                } else if k <= 2.0 {
                    Verdict::Within2
                } else {
                    Verdict::Outside(k)
                }
            }
            _ => Verdict::NoError,
        }
    }

    /// The verdict of a difference.
    pub fn of_diff(d: Measured) -> Verdict {
        Verdict::of(d.value, d.se)
    }

    /// Within two standard errors.
    pub fn within2(self) -> bool {
        matches!(self, Verdict::Within1 | Verdict::Within2)
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Within1 => write!(f, "within 1 se"),
            Verdict::Within2 => write!(f, "within 2 se"),
            Verdict::Outside(k) => write!(f, "outside ({k:.1} se)"),
            Verdict::NoError => write!(f, "no error bar"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn verdicts_count_standard_errors() {
        assert_eq!(Verdict::of(0.001, Some(0.001)), Verdict::Within1);
        assert_eq!(Verdict::of(-0.0015, Some(0.001)), Verdict::Within2);
        assert_eq!(Verdict::of(0.0035, Some(0.001)), Verdict::Outside(3.5));
        assert_eq!(
            Verdict::of(0.0035, Some(0.001)).to_string(),
            "outside (3.5 se)"
        );
        assert_eq!(Verdict::of(0.1, None), Verdict::NoError);
        assert_eq!(Verdict::of(0.1, Some(0.0)), Verdict::NoError);
        // combined error of 0.003 and 0.004 is 0.005
        let d = Measured {
            value: 1.0,
            se: Some(0.003),
        }
        .minus(Measured {
            value: 0.99,
            se: Some(0.004),
        });
        assert!(close(d.value, 0.01) && close(d.se.unwrap(), 0.005));
        assert_eq!(combined(Some(1.0), None), None);
        let s = Measured {
            value: 0.3,
            se: Some(0.01),
        }
        .scaled(15.0);
        assert!(close(s.value, 4.5) && close(s.se.unwrap(), 0.15));
    }
}
