//! Why a store operation failed ([`StoreError`]), and how an SQLite error gets the
//! database and what was being done attached to it.

use thiserror::Error;

/// Why a store operation failed. Each variant names the database, and the job or study
/// where there is one.
#[derive(Debug, Error)]
pub enum StoreError {
    /// An SQLite error, with what was being done.
    #[error("{path}: {doing}: {source}")]
    Sqlite {
        /// The database.
        path: String,
        /// What was being done.
        doing: String,
        /// The cause.
        source: rusqlite::Error,
    },
    /// The database was written by a newer fbpack.
    #[error(
        "{path}: the database has schema version {found}, newer than this fbpack knows \
         ({supported}): use a newer fbpack, or another --db"
    )]
    TooNew {
        /// The database.
        path: String,
        /// Its schema version.
        found: u32,
        /// [`SCHEMA_VERSION`].
        supported: u32,
    },
    /// No database file at the path.
    #[error("{path}: no such database (`fbpack run` creates it)")]
    Missing {
        /// The path.
        path: String,
    },
    /// The file is not an fbpack database (not SQLite, or without fbpack's tables).
    #[error("{path}: not an fbpack database: {why}")]
    NotFbpack {
        /// The path.
        path: String,
        /// What it is instead.
        why: String,
    },
    /// No study of that name.
    #[error("{path}: no study named `{name}` (studies: {known})")]
    NoStudy {
        /// The database.
        path: String,
        /// The name asked for.
        name: String,
        /// The names there are.
        known: String,
    },
    /// No study was named, and the database has no default study to fall back on.
    #[error("{path} {why}")]
    WhichStudy {
        /// The database.
        path: String,
        /// Why none can be chosen, with the studies there are.
        why: String,
    },
    /// No job, or more than one, matches an id prefix.
    #[error("{path}: {what} job id `{prefix}`")]
    JobId {
        /// The database.
        path: String,
        /// The prefix asked for.
        prefix: String,
        /// "no" or "more than one".
        what: &'static str,
    },
    /// A finished job whose final packing is not in the database (a job imported from a
    /// dataset, which carries results and only a few packings).
    #[error(
        "{path}: job {job} is finished but its final packing is not stored here (a job imported \
         from a dataset keeps its result, and its packing only where the dataset ships it in \
         packings/)"
    )]
    NoPacking {
        /// The database.
        path: String,
        /// The job.
        job: String,
    },
    /// A stored value could not be decoded.
    #[error("{path}: job {job}: {what}")]
    Corrupt {
        /// The database.
        path: String,
        /// The job.
        job: String,
        /// What is wrong.
        what: String,
    },
}

/// Attaches the database and what was being done to an SQLite result.
pub(super) trait Ctx<T> {
    /// The result, its error as [`StoreError::Sqlite`] of `path` while `doing`.
    fn ctx(self, path: &str, doing: &str) -> Result<T, StoreError>;
}

impl<T> Ctx<T> for rusqlite::Result<T> {
    fn ctx(self, path: &str, doing: &str) -> Result<T, StoreError> {
        self.map_err(sqlite_error(path, doing))
    }
}

/// Turns an SQLite error into [`StoreError::Sqlite`] of database `path` while `doing`.
pub(crate) fn sqlite_error(path: &str, doing: &str) -> impl Fn(rusqlite::Error) -> StoreError {
    let path = path.to_string();
    let doing = doing.to_string();
    move |source| StoreError::Sqlite {
        path: path.clone(),
        doing: doing.clone(),
        source,
    }
}
