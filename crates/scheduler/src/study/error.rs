//! Why a sweep file is refused ([`SweepError`]), and where in the file a TOML mistake
//! lies: the key whose statement holds it, found in the document as far as `toml`
//! recovers it, with the spans of its keys and values.

use thiserror::Error;
use toml::de::{DeTable, DeValue};

/// Why a sweep file is refused. Every variant names the file (`origin`) and, where
/// there is one, the key and the value.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The file could not be read.
    #[error("{origin}: cannot read the sweep file: {cause}")]
    Io {
        /// The path.
        origin: String,
        /// The cause, written into the message (not a chained source, which would
        /// print it twice).
        cause: std::io::Error,
    },
    /// The text is not TOML.
    #[error("{origin}: line {line}{}: not valid TOML: {message}", key.as_ref().map(|k| format!(", key `{k}`")).unwrap_or_default())]
    Toml {
        /// The path.
        origin: String,
        /// The line (from 1) of the mistake: where the parser stopped, or the line of a
        /// list it found unclosed.
        line: usize,
        /// The key whose value holds the mistake, where it can be known.
        key: Option<String>,
        /// The parser's message.
        message: String,
    },
    /// A key the format does not know.
    #[error("{origin}: unknown key `{key}`{hint}")]
    UnknownKey {
        /// The path.
        origin: String,
        /// The key.
        key: String,
        /// A suggestion, or the list of valid keys (starting with ": ").
        hint: String,
    },
    /// A required key is missing.
    #[error("{origin}: missing key `{key}` ({what})")]
    Missing {
        /// The path.
        origin: String,
        /// The key.
        key: String,
        /// What it is for.
        what: &'static str,
    },
    /// A value of the wrong type.
    #[error("{origin}: key `{key}`: {value} is not {expected}")]
    WrongType {
        /// The path.
        origin: String,
        /// The key.
        key: String,
        /// The value as written in TOML.
        value: String,
        /// The type it should have, in words.
        expected: String,
    },
    /// A value out of its range.
    #[error("{origin}: key `{key}`: {value} is out of range: it must be {expected}")]
    OutOfRange {
        /// The path.
        origin: String,
        /// The key.
        key: String,
        /// The value.
        value: String,
        /// The valid range, in words.
        expected: String,
    },
    /// A grid table or list without values.
    #[error("{origin}: key `{key}`: empty grid: {why}")]
    EmptyGrid {
        /// The path.
        origin: String,
        /// The key (`grid`, `grid.gamma1`).
        key: String,
        /// What is empty.
        why: &'static str,
    },
    /// Two keys that exclude each other.
    #[error("{origin}: key `{key}` conflicts with `{other}`: {why}")]
    Conflict {
        /// The path.
        origin: String,
        /// The key.
        key: String,
        /// The other key.
        other: String,
        /// Why, in words.
        why: &'static str,
    },
    /// The grid expands to too many jobs.
    #[error(
        "{origin}: key `grid`: the study expands to {count} jobs, more than the limit of {max}"
    )]
    TooManyJobs {
        /// The path.
        origin: String,
        /// The number of jobs (saturated at `u64::MAX`).
        count: u64,
        /// [`MAX_JOBS`](crate::study::sweep::MAX_JOBS).
        max: u64,
    },
    /// A grid point the kernel refuses (e.g. an `n` that breaks eq. 17).
    #[error("{origin}: key `{key}` = {value}: {cause} (at grid point {point})")]
    Invalid {
        /// The path.
        origin: String,
        /// The key responsible.
        key: String,
        /// Its value.
        value: String,
        /// The grid point, as `name = value` pairs.
        point: String,
        /// The kernel's refusal (in the message, not a separate error source, so that a
        /// chain printer shows it once).
        cause: Box<fbpack_kernel::ParamError>,
    },
}

impl SweepError {
    /// The error of file `origin`, whose `text` `toml` refused with `e`.
    pub(crate) fn toml(origin: &str, text: &str, e: &toml::de::Error) -> SweepError {
        let offset = e.span().map_or(text.len(), |s| s.start);
        let (line, key) = locate_toml_error(text, offset);
        SweepError::Toml {
            origin: origin.into(),
            line,
            key,
            message: e.message().trim_end().to_string(),
        }
    }

    /// The key the error is about, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            SweepError::Io { .. } => None,
            SweepError::Toml { key, .. } => key.as_deref(),
            SweepError::TooManyJobs { .. } => Some("grid"),
            SweepError::UnknownKey { key, .. }
            | SweepError::Missing { key, .. }
            | SweepError::WrongType { key, .. }
            | SweepError::OutOfRange { key, .. }
            | SweepError::EmptyGrid { key, .. }
            | SweepError::Conflict { key, .. }
            | SweepError::Invalid { key, .. } => Some(key),
        }
    }
}

/// Where a TOML parse error lies, as (line from 1, key). `toml` reports the byte at which
/// it stopped, which for an unclosed list is the start of the next statement; the
/// document as `toml` recovers it holds that list's key with its value running on to
/// there. So: the innermost key whose statement (from the key to the end of the line its
/// value ends on) holds the byte names the key, at the line of that key; a byte outside
/// any statement is reported at its own line.
fn locate_toml_error(text: &str, offset: usize) -> (usize, Option<String>) {
    let (doc, _) = DeTable::parse_recoverable(text);
    match holder(text, doc.get_ref(), "", offset) {
        Some((key, start)) => (line_of(text, start), Some(key)),
        None => (line_of(text, offset), None),
    }
}

/// The line (from 1) of a byte.
fn line_of(text: &str, offset: usize) -> usize {
    let before = &text.as_bytes()[..offset.min(text.len())];
    before.iter().filter(|b| **b == b'\n').count() + 1
}

/// The innermost key of table `t` (dotted, under `prefix`) whose statement holds byte
/// `offset`, and where that key starts. Tables are searched, not matched: a `[table]`
/// header is no statement.
fn holder(text: &str, t: &DeTable<'_>, prefix: &str, offset: usize) -> Option<(String, usize)> {
    t.iter().find_map(|(k, v)| {
        let name = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        let tables: Vec<&DeTable<'_>> = match v.get_ref() {
            DeValue::Table(t) => vec![t],
            DeValue::Array(a) => a
                .iter()
                .filter_map(|x| match x.get_ref() {
                    DeValue::Table(t) => Some(t),
                    _ => None,
                })
                .collect(),
            _ => Vec::new(),
        };
        if !tables.is_empty() {
            return tables
                .into_iter()
                .find_map(|t| holder(text, t, &name, offset));
        }
        let (key, value) = (k.span(), v.span());
        let holds = key.start <= offset
            && (offset <= value.end || line_of(text, offset) == line_of(text, value.end));
        holds.then_some((name, key.start))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toml_error(text: &str) -> (usize, Option<String>) {
        match crate::study::sweep::Study::parse(text, "t.toml") {
            Err(SweepError::Toml { line, key, .. }) => (line, key),
            other => panic!("expected a TOML error, got {other:?}"),
        }
    }

    #[test]
    fn a_toml_mistake_is_located_at_the_statement_that_holds_it() {
        // a bad value: its own line and key
        assert_eq!(
            toml_error("name = \"x\"\neps = 0.1.2\n[grid]\ngamma1 = [1]\n"),
            (2, Some("eps".into()))
        );
        // inside a table, with the table's name
        assert_eq!(
            toml_error("name = \"x\"\n[grid]\ngamma1 = [1, 2,, 3]\n"),
            (3, Some("grid.gamma1".into()))
        );
        // a list left open: the line of its key, not of the statement after it
        assert_eq!(
            toml_error("name = \"x\"\n[[grid]]\ngamma1 = [1, 2\neps = [0.1]\n"),
            (3, Some("grid.gamma1".into()))
        );
        // a list over several lines: the line of its key
        assert_eq!(
            toml_error("name = \"x\"\ngamma1 = [1,\n  2\n  3]\n"),
            (2, Some("gamma1".into()))
        );
        // a broken table header: no key
        assert_eq!(
            toml_error("name = \"x\"\n[grid\ngamma1 = [0.0]\n"),
            (2, None)
        );
    }
}
