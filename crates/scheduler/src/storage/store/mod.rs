//! The SQLite store: studies, jobs, runners, checkpoints, results and histories.
//!
//! One [`Store`] is one connection. The database runs in WAL mode with a busy timeout,
//! and every write is one short transaction, so `status` and `query` read while a study
//! runs. The schema is the append-only list [`MIGRATIONS`] (files `migrations/NNNN_*.sql`),
//! tracked by `PRAGMA user_version` and applied in one exclusive transaction.
//!
//! Claiming: [`Store::claim`] picks the costliest pending job of a study and marks it
//! running under the caller's runner id in one `BEGIN IMMEDIATE` transaction, so two
//! processes never get the same job. A runner whose process is gone (dead pid on this
//! host, or a heartbeat older than the stale limit) has its jobs requeued by
//! [`Store::reclaim_stale`]; they resume from their latest checkpoint.
//!
//! One idea per file: [`Store`] itself here; its errors (`error`), opening a connection
//! (`open`), the schema and its migrations (`schema`), studies and their jobs
//! (`studies`), the job lifecycle of claim, checkpoint, finish, fail and retry
//! (`lifecycle`), runner liveness (`runners`), what this host can tell (`host`), status
//! reports (`reports`), finished results (`results`) and the calibration of the cost
//! estimate (`calibration`). Everything public is re-exported here.

use rusqlite::{Connection, Transaction, TransactionBehavior};

use crate::study::job::JobParams;

mod calibration;
mod error;
mod host;
mod lifecycle;
mod open;
mod reports;
mod results;
mod runners;
mod schema;
mod studies;
#[cfg(test)]
mod tests;

pub(crate) use error::sqlite_error;
use error::Ctx;
pub use error::StoreError;
pub use host::{host_name, now};
pub(crate) use lifecycle::write_checkpoint;
pub use lifecycle::{Checkpoint, Claim, Finished, JobStatus, FBPACK_COMMIT, MAX_ATTEMPTS};
pub use open::{database_files, BUSY_TIMEOUT};
pub use reports::{FailedJob, RunningJob, StudyStatus};
pub use results::ResultRow;
pub(crate) use results::RESULT_COLUMNS;
pub(crate) use results::{read_history, write_history};
pub use schema::{MIGRATIONS, SCHEMA_VERSION};
pub(crate) use studies::insert_job;

/// One connection to an fbpack database.
pub struct Store {
    conn: Connection,
    path: String,
}

impl std::fmt::Debug for Store {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Store").field("path", &self.path).finish()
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
    fn begin(&mut self, doing: &str) -> Result<Transaction<'_>, StoreError> {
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
