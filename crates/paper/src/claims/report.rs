//! What a comparison gives: one [`Row`] per claim (several for claims made per curve or
//! per γ), and the [`Report`] of a paper, its rows and notes.

use super::measured::Measured;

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
