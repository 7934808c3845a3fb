//! The engine: a pure function from a paper's claims and the query rows of its datasets
//! to the rows of the comparison. [`assess`] walks the claims in file order and hands
//! each to the module of its statistic: [`argmax`] (where φ is largest), [`values`]
//! (a quantity's maximum, its value at every point or at one point, each with its test
//! against the paper) and [`peak`] (whether a curve has a peak).

mod argmax;
mod builder;
mod peak;
mod values;

use super::inputs::Inputs;
use super::report::Report;
use super::spec::{Paper, Statistic};
use builder::{Builder, On};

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

#[cfg(test)]
mod tests;
