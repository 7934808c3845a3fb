//! What every statistic's rows are built with: the [`Builder`] of a report's rows, a
//! dataset as one claim sees it ([`On`]) and the texts they share.

use super::super::dataset::{Dataset, Point};
use super::super::measured::{Measured, Verdict};
use super::super::point::location_text;
use super::super::report::Row;
use super::super::spec::ClaimSpec;
use super::super::text::{g, pm, same, spm};

/// The rows so far, and the value of each claim that has one (for `versus`).
#[derive(Default)]
pub(super) struct Builder {
    pub(super) rows: Vec<Row>,
    values: Vec<(u8, Measured)>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn push(
        &mut self,
        claim: u8,
        what: impl Into<String>,
        paper: impl Into<String>,
        fbpack: impl Into<String>,
        difference: impl Into<String>,
        verdict: impl Into<String>,
        data: impl Into<String>,
        value: Option<Measured>,
        diff: Option<Measured>,
    ) {
        self.rows.push(Row {
            claim,
            what: what.into(),
            paper: paper.into(),
            fbpack: fbpack.into(),
            difference: difference.into(),
            verdict: verdict.into(),
            data: data.into(),
            value,
            diff,
        });
    }

    pub(super) fn no_data(&mut self, claim: &ClaimSpec, what: impl Into<String>, ds: &Dataset) {
        self.push(
            claim.number,
            what,
            claim.paper.clone(),
            "no data",
            "-",
            "-",
            ds.missing(),
            None,
            None,
        );
    }

    /// The first value measured for claim `k`.
    pub(super) fn value_of(&self, k: u8) -> Option<Measured> {
        self.values.iter().find(|(c, _)| *c == k).map(|(_, v)| *v)
    }

    pub(super) fn remember(&mut self, k: u8, v: Measured) {
        if self.value_of(k).is_none() {
            self.values.push((k, v));
        }
    }

    /// A number of the paper against an fbpack value.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn numeric(
        &mut self,
        claim: u8,
        what: impl Into<String>,
        paper: f64,
        value: Measured,
        digits: usize,
        at: &str,
        data: String,
    ) {
        let d = Measured {
            value: value.value - paper,
            se: value.se,
        };
        self.push(
            claim,
            what,
            g(paper),
            format!("{}{}", pm(value, digits), parens(at)),
            spm(d, digits),
            Verdict::of_diff(d).to_string(),
            data,
            Some(value),
            Some(d),
        );
    }
}

/// ` (at)`, or nothing for an empty `at`.
pub(super) fn parens(at: &str) -> String {
    if at.is_empty() {
        String::new()
    } else {
        format!(" ({at})")
    }
}

/// The verdict where a curve has too few points for a maximum.
pub(super) fn too_few(n: usize) -> String {
    format!(
        "{n} point{} measured: too few for a maximum",
        if n == 1 { "" } else { "s" }
    )
}

/// Where the maximum `best` of a curve lies when that says it may not be the curve's
/// maximum: the only point, or the largest γ1 (first point parameter) measured (or the
/// smallest above 0).
pub(super) fn edge_note(pts: &[Point<'_>], best: &Point<'_>) -> String {
    let lo = pts.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    let hi = pts.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
    let x = best.x_symbol();
    if pts.len() < 2 {
        format!("; the only {x} measured")
    } else if same(best.x, hi) {
        format!("; the largest {x} measured")
    } else if same(best.x, lo) && lo > 0.0 {
        format!("; the smallest {x} measured")
    } else {
        String::new()
    }
}

/// `γ1 = 0.4`, or `(γ1, γ2) = (0.4, 2)` for a mixture (`(α, β) = …` for other point
/// parameters).
pub(super) fn location(p: &Point<'_>) -> String {
    location_text(p.point, p.x, p.y)
}

/// A dataset as one claim sees it.
pub(super) struct On<'a> {
    pub(super) ds: &'a Dataset,
    pub(super) label: &'a str,
    pub(super) name: &'a str,
    pub(super) optional: bool,
}
