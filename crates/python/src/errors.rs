//! The exceptions of the package beside Python's own (a refused parameter is a
//! `ValueError`, a file that cannot be read an `OSError`).

use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

create_exception!(
    _fbpack,
    NoPacking,
    PyRuntimeError,
    "A run ended without a packing to report: the iteration limit came first, a density \
     became non-finite, nothing was contracted, or the overlap check failed (the message \
     says which, as `fbpack pack` does)."
);

create_exception!(
    _fbpack,
    DatabaseError,
    PyRuntimeError,
    "A results database refused a request: no such file or study, a job id prefix that \
     matches no job or several, a packing that is not stored, or SQLite's own error."
);

/// A database error as Python sees it.
pub fn db_err(e: impl std::error::Error) -> PyErr {
    DatabaseError::new_err(chain(&e))
}

/// A refusal of a value: `ValueError` with the message.
pub fn value_err(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An error and its sources, `: `-separated (as the command line prints them).
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut at = e.source();
    while let Some(c) = at {
        s.push_str(": ");
        s.push_str(&c.to_string());
        at = c.source();
    }
    s
}

/// A packing file that cannot be read (`FileNotFoundError` or `OSError`) or is not a
/// packing (`ValueError`); the message names the file and, for a bad document, the
/// particle and the field.
pub fn format_err(e: fbpack_format::FormatError) -> PyErr {
    let text = chain(&e);
    match &e {
        fbpack_format::FormatError::Read { source, .. }
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            PyFileNotFoundError::new_err(text)
        }
        fbpack_format::FormatError::Read { .. } => PyOSError::new_err(text),
        _ => PyValueError::new_err(text),
    }
}

/// A file that cannot be written, named.
pub fn write_err(path: &std::path::Path, e: std::io::Error) -> PyErr {
    PyOSError::new_err(format!("writing {}: {e}", path.display()))
}
