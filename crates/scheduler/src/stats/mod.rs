//! Statistics of finished jobs, computed from plain rows: which jobs ([`select`]), where
//! their rows come from ([`source`]), their per-grid-point aggregates ([`table`]), what
//! accuracy costs in time ([`accuracy`]), the predicted CPU seconds of jobs before they run
//! ([`forecast`]) and the JSON forms of rows ([`json`]).

pub mod accuracy;
pub mod forecast;
pub mod json;
pub mod select;
pub mod source;
pub mod table;
