//! # fbpack-scheduler
//!
//! Parameter studies of force-biased packings, in four concerns:
//!
//! - [`study`]: what a study is — sweep files ([`study::sweep`]) and their expansion into
//!   jobs ([`study::grid`], [`study::job`]); pure, no I/O;
//! - [`stats`]: statistics computed from plain rows, with no SQL — per-grid-point
//!   aggregates ([`stats::table`]) of a selection of jobs ([`stats::select`]) from any
//!   source of rows ([`stats::source`]), what their accuracy costs in time
//!   ([`stats::accuracy`]), the predicted CPU time of jobs ([`stats::forecast`]) and the
//!   JSON forms of rows ([`stats::json`]);
//! - [`storage`]: the SQLite store of jobs, checkpoints and results ([`storage::store`]),
//!   the reads that feed the statistics ([`storage::query`]), the stored analyses, the
//!   shipped dataset, cluster shards and read-only views for a live page
//!   ([`storage::watch`]);
//! - [`exec`]: running jobs — the bounded worker pool ([`exec::pool`]), the memory check
//!   ([`exec::memory`]) and Slurm submission ([`exec::slurm`], [`exec::submit`]).
//!
//! The papers' claims are measured on these rows by the crate `fbpack-paper`.
//!
//! **Architecture invariant:** this is the only crate that knows about SQLite; it never
//! touches the terminal (the CLI renders what [`exec::pool::Event`]s and rows it gets).

// Invariant as a lint: the scheduler reports through return values and `tracing` events, never by printing.
#![deny(clippy::print_stdout, clippy::print_stderr)]
#![warn(missing_docs)]

pub mod exec;
pub mod stats;
pub mod storage;
pub mod study;
