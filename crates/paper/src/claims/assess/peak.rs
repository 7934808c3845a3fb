//! `statistic = "peak"`: per curve φ(γ1) of one γ2, whether it has a peak
//! ([`super::super::curve::peak_test`]); the paper has one only at γ2 = `at`.

use super::super::curve::peak_test;
use super::super::dataset::Point;
use super::super::measured::Measured;
use super::super::spec::ClaimSpec;
use super::super::text::{g, same, spm};
use super::builder::{Builder, On};

/// The rows of a peak claim on one dataset: one per γ2.
pub(super) fn rows(b: &mut Builder, claim: &ClaimSpec, on: &On<'_>, peak_at: f64) {
    let mix = on.ds.pts();
    let mut gamma2s: Vec<f64> = mix.iter().filter_map(|p| p.y).collect();
    gamma2s.dedup_by(|a, b| same(*a, *b));
    if gamma2s.is_empty() {
        if !on.optional {
            b.no_data(claim, claim.text_for(on.label), on.ds);
        }
        return;
    }
    for g2 in gamma2s {
        let curve: Vec<Point<'_>> = mix
            .iter()
            .copied()
            .filter(|p| p.y.is_some_and(|x| same(x, g2)))
            .collect();
        let expected = same(g2, peak_at);
        let paper = if expected { "peak" } else { "no peak" };
        let what = claim.row_text_for(on.label, &on.ds.point, [None, Some(g2)]);
        let data = on.ds.describe(&curve, true);
        let cv: Vec<(f64, Measured)> = curve.iter().map(|p| (p.x, p.phi())).collect();
        match peak_test(&cv) {
            None => b.push(
                claim.number,
                what,
                paper,
                format!("{} γ1 values: too few for a peak", cv.len()),
                "-",
                "-",
                data,
                None,
                None,
            ),
            Some(t) => {
                let fbpack = if t.is_peak {
                    format!("peak at γ1 = {}", g(t.at))
                } else if t.interior {
                    format!("no peak: max at γ1 = {}, not 2 se above both ends", g(t.at))
                } else {
                    format!("no peak: max at the end γ1 = {}", g(t.at))
                };
                b.push(
                    claim.number,
                    what,
                    paper,
                    fbpack,
                    if t.interior {
                        format!("prominence {}", spm(t.prominence, claim.digits))
                    } else {
                        "prominence 0 (max at an end)".into()
                    },
                    if t.is_peak == expected {
                        "agrees"
                    } else {
                        "disagrees"
                    },
                    data,
                    Some(t.prominence),
                    None,
                );
            }
        }
    }
}
