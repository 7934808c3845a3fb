//! What can go wrong reading a packing file.

use std::path::PathBuf;

use thiserror::Error;

/// What is wrong inside a packing document, naming the particle and the field
/// (`particle 7: field `diameter` = -1 is not positive`).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct DocError(pub String);

/// A packing file that could not be read.
#[derive(Debug, Error)]
pub enum FormatError {
    /// The file could not be read.
    #[error("reading {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file starts like gzip but does not decompress.
    #[error("{}: not a valid gzip file", path.display())]
    Gzip {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The bytes are not a valid packing document.
    #[error("{what} is not a valid packing")]
    Invalid {
        /// The file, or words for where the bytes came from.
        what: String,
        /// What is wrong, and where.
        source: DocError,
    },
}
