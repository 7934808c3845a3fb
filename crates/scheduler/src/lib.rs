//! # fbpack-scheduler
//!
//! Parameter studies of force-biased packings: sweep files ([`sweep`]), their expansion
//! into jobs ([`grid`], [`job`]), a SQLite store of jobs, checkpoints and results
//! ([`store`]), a bounded worker pool that runs them ([`pool`]) and per-grid-point
//! aggregates ([`query`]) with what their accuracy costs in time ([`cost`]); read-only
//! views for a live page ([`watch`]). The papers' claims are measured on these rows by
//! the crate `fbpack-paper`.
//!
//! **Architecture invariant:** this is the only crate that knows about SQLite; it never
//! touches the terminal (the CLI renders what [`pool::Event`]s and rows it gets).

// Invariant as a lint: the scheduler reports through return values and `tracing` events, never by printing.
#![deny(clippy::print_stdout, clippy::print_stderr)]
#![warn(missing_docs)]

pub mod analysis;
pub mod cost;
pub mod dataset;
pub mod estimate;
pub mod grid;
pub mod job;
pub mod json;
pub mod memory;
pub mod pool;
pub mod query;
pub mod shard;
pub mod slurm;
pub mod store;
pub mod submit;
pub mod sweep;
pub mod watch;

pub use job::{JobParams, JobSpec};
pub use store::{Store, StoreError};
pub use sweep::{Param, Study, SweepError};
