//! What the engine measures on: a paper's datasets as queried, by name.

use super::dataset::Dataset;

/// The datasets of a paper, by name, in the paper file's order.
pub type Inputs = Vec<(String, Dataset)>;
