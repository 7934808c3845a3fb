//! The study definition: a sweep file ([`sweep`]), why one is refused ([`error`]), its
//! expansion into a grid of points ([`grid`]) and the jobs with their content-addressed
//! ids ([`job`]). Pure: no I/O.

pub mod error;
pub mod grid;
pub mod job;
pub mod size_file;
pub mod sweep;
