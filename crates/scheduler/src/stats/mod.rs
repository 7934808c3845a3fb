//! Statistics of finished jobs: per-grid-point aggregates ([`query`]), what accuracy
//! costs in time ([`accuracy`]), the predicted CPU seconds of jobs before they run
//! ([`forecast`]) and the JSON forms of rows ([`json`]).

pub mod accuracy;
pub mod forecast;
pub mod json;
pub mod query;
