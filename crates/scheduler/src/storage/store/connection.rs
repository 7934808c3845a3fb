//! One connection to an fbpack database ([`Store`]): its path, its transactions and the
//! error context of its statements, and the decoding of a job's stored parameters.

use rusqlite::{Connection, Transaction, TransactionBehavior};

use super::error::{sqlite_error, Ctx, StoreError};
use crate::study::job::JobParams;

/// One connection to an fbpack database.
pub struct Store {
    pub(super) conn: Connection,
    pub(super) path: String,
}

impl std::fmt::Debug for Store {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Store").field("path", &self.path).finish()
    }
}

impl Drop for Store {
    /// A writer folds the write-ahead log into the main file as it closes
    /// (`wal_checkpoint(TRUNCATE)`), whoever else has the database open: SQLite does so
    /// only when the last connection closes, and a read-only one (`fbpack serve`) cannot,
    /// so a database copied after `run` (or `import`, `merge`, `analyze`) beside `serve`
    /// would hold its results only in the `-wal` file. A reader mid-query makes the
    /// checkpoint wait the busy timeout and then copy what it can; errors are ignored
    /// (the WAL stays valid, and the next writer or the last close folds it in).
    fn drop(&mut self) {
        if self.conn.is_readonly(rusqlite::MAIN_DB).unwrap_or(true) {
            return;
        }
        let _ = self
            .conn
            .query_row("PRAGMA wal_checkpoint(TRUNCATE)", [], |_| Ok(()));
    }
}

/// The columns that name a job in `jobs j`: its id, then its canonical parameters.
pub(crate) const JOB_COLUMNS: &str = "j.id, j.canonical";

impl Store {
    /// The path it was opened with.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The connection, for the crate's modules that read or write beside the store.
    pub(crate) fn conn(&self) -> &Connection {
        &self.conn
    }

    /// Starts a `BEGIN IMMEDIATE` transaction (it takes the write lock at once, so it
    /// never fails midway on a lock another writer holds).
    pub(super) fn begin(&mut self, doing: &str) -> Result<Transaction<'_>, StoreError> {
        self.conn
            .transaction_with_behavior(TransactionBehavior::Immediate)
            .ctx(&self.path, doing)
    }
}

/// Decodes a job's stored canonical parameters; unreadable ones are
/// [`StoreError::Corrupt`] of database `path`, job `id`.
pub(crate) fn decode_params(
    path: &str,
    id: &str,
    canonical: &str,
) -> Result<JobParams, StoreError> {
    JobParams::from_canonical(canonical).map_err(|e| StoreError::Corrupt {
        path: path.to_string(),
        job: id.into(),
        what: format!("unreadable canonical parameters: {e}"),
    })
}

impl Store {
    /// [`sqlite_error`] for this database: for `map_err` on the crate's own statements.
    pub(crate) fn sql_err(&self, doing: &str) -> impl Fn(rusqlite::Error) -> StoreError {
        sqlite_error(&self.path, doing)
    }
}
