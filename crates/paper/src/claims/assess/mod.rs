//! The engine: a pure function from a paper's claims and the query rows of its datasets
//! to the rows of the comparison. [`assess`] walks the claims in file order and hands
//! each to the module of its statistic: [`argmax`] (where φ is largest), [`values`]
//! (a quantity's maximum, its value at every point or at one point, each with its test
//! against the paper) and [`peak`] (whether a curve has a peak).

mod argmax;
mod peak;
mod values;

use super::dataset::{Dataset, Point};
use super::gather::Inputs;
use super::measured::{Measured, Verdict};
use super::spec::{ClaimSpec, Paper, Statistic};
use super::text::{g, pm, same, spm};

/// One line of the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The claim's number; claims made per curve or per γ have several rows.
    pub claim: u8,
    /// What the paper says, and of which data.
    pub what: String,
    /// The paper's value.
    pub paper: String,
    /// fbpack's value, or `no data`.
    pub fbpack: String,
    /// fbpack − paper (or what the claim compares).
    pub difference: String,
    /// Whether the difference lies within the error bars.
    pub verdict: String,
    /// Which jobs: the source, N, N_τ, number of grid points and seeds.
    pub data: String,
    /// fbpack's value as a number, where it is one.
    pub value: Option<Measured>,
    /// The difference as a number, where it is one.
    pub diff: Option<Measured>,
}

/// The comparison: rows, and the notes printed under them.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The rows, in claim order.
    pub rows: Vec<Row>,
    /// Footnotes.
    pub notes: Vec<String>,
}

/// The rows so far, and the value of each claim that has one (for `versus`).
#[derive(Default)]
struct Builder {
    rows: Vec<Row>,
    values: Vec<(u8, Measured)>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(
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

    fn no_data(&mut self, claim: &ClaimSpec, what: impl Into<String>, ds: &Dataset) {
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
    fn value_of(&self, k: u8) -> Option<Measured> {
        self.values.iter().find(|(c, _)| *c == k).map(|(_, v)| *v)
    }

    fn remember(&mut self, k: u8, v: Measured) {
        if self.value_of(k).is_none() {
            self.values.push((k, v));
        }
    }

    /// A number of the paper against an fbpack value.
    #[allow(clippy::too_many_arguments)]
    fn numeric(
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
fn parens(at: &str) -> String {
    if at.is_empty() {
        String::new()
    } else {
        format!(" ({at})")
    }
}

/// The verdict where a curve has too few points for a maximum.
fn too_few(n: usize) -> String {
    format!(
        "{n} point{} measured: too few for a maximum",
        if n == 1 { "" } else { "s" }
    )
}

/// Where the maximum `best` of a curve lies when that says it may not be the curve's
/// maximum: the only point, or the largest γ1 measured (or the smallest above 0).
fn edge_note(pts: &[Point<'_>], best: &Point<'_>) -> &'static str {
    let lo = pts.iter().map(|p| p.gamma1).fold(f64::INFINITY, f64::min);
    let hi = pts
        .iter()
        .map(|p| p.gamma1)
        .fold(f64::NEG_INFINITY, f64::max);
    if pts.len() < 2 {
        "; the only γ1 measured"
    } else if same(best.gamma1, hi) {
        "; the largest γ1 measured"
    } else if same(best.gamma1, lo) && lo > 0.0 {
        "; the smallest γ1 measured"
    } else {
        ""
    }
}

/// `γ1 = 0.4`, or `(γ1, γ2) = (0.4, 2)` for a mixture.
fn location(p: &Point<'_>) -> String {
    match p.gamma2 {
        None => format!("γ1 = {}", g(p.gamma1)),
        Some(g2) => format!("(γ1, γ2) = ({}, {})", g(p.gamma1), g(g2)),
    }
}

/// The rows of every claim of `paper`, measured on `inputs` (the datasets by name).
pub fn assess(paper: &Paper, inputs: &Inputs) -> Report {
    let mut b = Builder::default();
    for claim in &paper.claims {
        for name in &claim.datasets {
            let (Some(spec), Some((_, ds))) =
                (paper.dataset(name), inputs.iter().find(|(n, _)| n == name))
            else {
                continue;
            };
            let optional = claim.optional.contains(name);
            let at = On {
                ds,
                label: &spec.label,
                name,
                optional,
            };
            match &claim.statistic {
                Statistic::Argmax { .. } => argmax::rows(&mut b, claim, &at, inputs),
                Statistic::Peak { at: g2 } => peak::rows(&mut b, claim, &at, *g2),
                Statistic::Max { .. } | Statistic::EachPoint { .. } | Statistic::AtPoint { .. } => {
                    values::rows(&mut b, claim, &at)
                }
            }
        }
    }
    Report {
        rows: b.rows,
        notes: paper.notes.clone(),
    }
}

/// A dataset as one claim sees it.
struct On<'a> {
    ds: &'a Dataset,
    label: &'a str,
    name: &'a str,
    optional: bool,
}

#[cfg(test)]
mod tests;
