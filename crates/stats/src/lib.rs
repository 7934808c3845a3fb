//! # fbpack-stats
//!
//! Statistics of finished jobs, computed from plain rows, with no database: which jobs
//! ([`select`]), where their rows come from ([`source`]: a database implements it, so do
//! rows in memory), their per-grid-point aggregates ([`aggregate`]: mean, sd and sem of φ and
//! S), the stored contacts folded per point ([`contacts`]), and what accuracy costs in
//! time ([`accuracy`]).
//!
//! **Architecture invariant:** pure functions of rows: no I/O, no SQL. The scheduler's
//! storage produces the rows; `fbpack-paper` measures the papers' claims on them.

#![deny(clippy::print_stdout, clippy::print_stderr)]
#![warn(missing_docs)]

pub mod accuracy;
pub mod aggregate;
pub mod contacts;
pub mod select;
pub mod source;
