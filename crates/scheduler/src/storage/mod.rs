//! Storage: the SQLite store ([`store`]), the reads behind the statistics ([`query`]),
//! the JSON forms of query tables and result rows ([`json`]),
//! the stored forms of packings and snapshots ([`blob`]), the analyses it stores beside
//! results ([`analyses`]), the shipped results dataset and
//! its import ([`dataset`]), one shard file per cluster task and their merge ([`shard`]),
//! and read-only views for a live page ([`watch`]).

pub mod analyses;
pub mod blob;
pub mod dataset;
pub mod edited;
pub mod json;
pub mod query;
pub mod shard;
pub(crate) mod shipped;
pub mod store;
pub mod watch;
