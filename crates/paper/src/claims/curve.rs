//! Statistics of a curve φ(γ1) given as (γ1, value ± se) points: its maximum, whether
//! that is a peak, and its first clear local maximum.

use super::measured::Measured;

/// The fewest grid points whose maximum is called a γ_m (or a peak).
pub const MIN_CURVE: usize = 3;

/// The item with the largest `value` (the first of equal ones).
pub fn argmax_by<T>(items: &[T], value: impl Fn(&T) -> Option<f64>) -> Option<&T> {
    let mut best: Option<(&T, f64)> = None;
    for it in items {
        if let Some(v) = value(it) {
            if best.is_none_or(|(_, b)| v > b) {
                best = Some((it, v));
            }
        }
    }
    best.map(|(it, _)| it)
}

/// The result of the peak test of one curve φ(γ1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeakTest {
    /// γ1 of the largest mean φ.
    pub at: f64,
    /// The maximum lies strictly inside the γ1 range.
    pub interior: bool,
    /// The maximum minus the larger of the two end values, with the combined error
    /// (0 when the maximum is an end).
    pub prominence: Measured,
    /// Interior, and above each end by more than 2 combined standard errors.
    pub is_peak: bool,
}

/// A difference clearly above zero: more than 2 of its standard errors.
fn clear(d: Measured) -> bool {
    d.value > 0.0 && d.se.is_some_and(|se| d.value > 2.0 * se)
}

/// The peak test of a curve given as (γ1, φ) points (any order; at least [`MIN_CURVE`]).
pub fn peak_test(curve: &[(f64, Measured)]) -> Option<PeakTest> {
    if curve.len() < MIN_CURVE {
        return None;
    }
    let mut c = curve.to_vec();
    c.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (first, last) = (c[0], c[c.len() - 1]);
    let &(at, max) = argmax_by(&c, |p| Some(p.1.value))?;
    let interior = at > first.0 && at < last.0;
    if !interior {
        return Some(PeakTest {
            at,
            interior,
            prominence: Measured::exact(0.0),
            is_peak: false,
        });
    }
    let higher_end = if first.1.value >= last.1.value {
        first.1
    } else {
        last.1
    };
    Some(PeakTest {
        at,
        interior,
        prominence: max.minus(higher_end),
        is_peak: clear(max.minus(first.1)) && clear(max.minus(last.1)),
    })
}

/// The first interior point, in increasing γ1, of a curve given as (γ1, φ) points whose
/// φ lies above both neighbours by more than 2 combined standard errors: a local maximum
/// that the noise of the means alone does not make. Returns its γ1, φ and the smaller of
/// its two rises over the neighbours.
pub fn first_local_max(curve: &[(f64, Measured)]) -> Option<(f64, Measured, Measured)> {
    let mut c = curve.to_vec();
    c.sort_by(|a, b| a.0.total_cmp(&b.0));
    c.windows(3).find_map(|w| {
        let m = w[1].1;
        let (l, r) = (m.minus(w[0].1), m.minus(w[2].1));
        (clear(l) && clear(r)).then(|| (w[1].0, m, if l.value <= r.value { l } else { r }))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    fn m(v: f64, se: f64) -> Measured {
        Measured {
            value: v,
            se: Some(se),
        }
    }

    #[test]
    fn argmax_takes_the_largest_and_the_first_of_equals() {
        let v = [0.64, 0.70, 0.70, 0.66];
        let idx: Vec<usize> = (0..v.len()).collect();
        assert_eq!(argmax_by(&idx, |&i| Some(v[i])), Some(&1));
        assert_eq!(argmax_by(&idx[..0], |&i| Some(v[i])), None);
        // items without a value are passed over
        assert_eq!(argmax_by(&idx, |&i| (i != 1).then_some(v[i])), Some(&2));
    }

    #[test]
    fn peak_test_needs_an_interior_maximum_above_both_ends() {
        // interior max 0.70; ends 0.64 and 0.66; se 0.001 each → prominence 0.04 ± √2e-3
        let t = peak_test(&[
            (1.0, m(0.66, 0.001)),
            (0.0, m(0.64, 0.001)),
            (0.4, m(0.70, 0.001)),
        ])
        .unwrap();
        assert!(t.interior && t.is_peak);
        assert_eq!(t.at, 0.4);
        assert!(close(t.prominence.value, 0.04));
        assert!(close(t.prominence.se.unwrap(), 2f64.sqrt() * 0.001));
        // the same shape with large errors: 0.70 − 0.66 = 0.04 < 2 · √2 · 0.02
        let t = peak_test(&[
            (0.0, m(0.64, 0.02)),
            (0.4, m(0.70, 0.02)),
            (1.0, m(0.66, 0.02)),
        ])
        .unwrap();
        assert!(t.interior && !t.is_peak);
        // a monotone curve: the maximum is an end
        let t = peak_test(&[
            (0.0, m(0.70, 0.001)),
            (0.4, m(0.68, 0.001)),
            (1.0, m(0.60, 0.001)),
        ])
        .unwrap();
        assert!(!t.interior && !t.is_peak);
        assert_eq!((t.at, t.prominence.value), (0.0, 0.0));
        // above one end only
        let t = peak_test(&[
            (0.0, m(0.60, 0.001)),
            (0.4, m(0.70, 0.001)),
            (1.0, m(0.699, 0.001)),
        ])
        .unwrap();
        assert!(t.interior && !t.is_peak);
        assert!(peak_test(&[(0.0, m(0.6, 0.001)), (1.0, m(0.7, 0.001))]).is_none());
    }

    #[test]
    fn a_local_maximum_must_clear_both_neighbours_by_two_standard_errors() {
        // ε = 0.4's shape: a bump at 0.4, then a rise to the end of the grid
        let bump = [
            (5.0, m(0.695, 0.0005)),
            (0.3, m(0.685, 0.00025)),
            (0.4, m(0.6863, 0.00025)),
            (0.5, m(0.6855, 0.00025)),
            (0.0, m(0.643, 0.0003)),
            (1.0, m(0.688, 0.0003)),
        ];
        let (at, phi, rise) = first_local_max(&bump).unwrap();
        assert_eq!(at, 0.4);
        assert_eq!(phi.value, 0.6863);
        // the smaller rise is over 0.5: 0.0008 > 2 · √2 · 0.00025 = 0.00071
        assert!((rise.value - 0.0008).abs() < 1e-12, "{rise:?}");
        assert!(close(rise.se.unwrap(), 2f64.sqrt() * 0.00025));
        // the same bump with se 0.0006: 0.0008 < 2 · √2 · 0.0006, no maximum
        let noisy: Vec<(f64, Measured)> =
            bump.iter().map(|&(g, v)| (g, m(v.value, 0.0006))).collect();
        assert!(first_local_max(&noisy).is_none());
        // monotone curves and curves of two points have none
        assert!(first_local_max(&[
            (0.0, m(0.7, 0.001)),
            (1.0, m(0.6, 0.001)),
            (2.0, m(0.5, 0.001))
        ])
        .is_none());
        assert!(first_local_max(&[(0.0, m(0.6, 0.001)), (1.0, m(0.7, 0.001))]).is_none());
        // no error bar: not clear
        let bare = Measured::exact;
        assert!(first_local_max(&[(0.0, bare(0.6)), (1.0, bare(0.7)), (2.0, bare(0.6))]).is_none());
    }
}
