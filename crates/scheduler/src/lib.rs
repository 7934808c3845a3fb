//! # fbpack-scheduler
//!
//! Parameter studies of force-biased packings. With the statistics (crate `fbpack-stats`,
//! which computes from plain rows and knows no database), a study has four concerns; this
//! crate holds three:
//!
//! - [`study`]: what a study is — sweep files ([`study::sweep`]) and their expansion into
//!   jobs ([`study::grid`], [`study::job`]); pure, no I/O;
//! - [`storage`]: the SQLite store of jobs, checkpoints and results ([`storage::store`]),
//!   the reads that feed the statistics ([`storage::query`]: `fbpack_stats::source::RowSource`
//!   for a store), the JSON forms of rows ([`storage::json`]), the stored analyses, the
//!   shipped dataset, cluster shards and read-only views for a live page
//!   ([`storage::watch`]);
//! - [`exec`]: running jobs — one packing's run loop ([`exec::run`]), the bounded worker
//!   pool ([`exec::pool`]), the memory check ([`exec::memory`]), the predicted CPU time of
//!   jobs ([`exec::forecast`]) and Slurm submission ([`exec::slurm`], [`exec::submit`]).
//!
//! The papers' claims are measured on these rows by the crate `fbpack-paper`.
//!
//! **Architecture invariant:** this is the only crate that knows about SQLite; it never
//! touches the terminal (the CLI renders what [`exec::pool::Event`]s and rows it gets).

// Invariant as a lint: the scheduler reports through return values and `tracing` events, never by printing.
#![deny(clippy::print_stdout, clippy::print_stderr)]
#![warn(missing_docs)]

pub mod exec;
pub mod storage;
pub mod study;
