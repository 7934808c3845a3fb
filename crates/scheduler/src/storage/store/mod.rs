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
//! One idea per file: [`Store`] itself, one connection (`connection`); its errors
//! (`error`), opening a connection (`open`), the schema and its migrations (`schema`),
//! studies and their jobs (`studies`), the job lifecycle of claim, checkpoint, finish,
//! fail and retry (`lifecycle`), runner liveness (`runners`), what this host can tell
//! (`host`), status reports (`reports`), finished results (`results`) and the
//! calibration of the cost estimate (`calibration`). Everything public is re-exported
//! here, and nothing else is defined here.

mod calibration;
mod connection;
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

pub use connection::Store;
pub(crate) use connection::{decode_params, JOB_COLUMNS};
pub(crate) use error::sqlite_error;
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
