//! The study definition: a sweep file ([`sweep`]), its expansion into a grid of points
//! ([`grid`]) and the jobs with their content-addressed ids ([`job`]). Pure: no I/O.

pub mod grid;
pub mod job;
pub mod sweep;
