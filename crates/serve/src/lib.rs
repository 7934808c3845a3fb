//! # fbpack-serve
//!
//! `fbpack serve`: a local web page that watches a results database while `fbpack run`
//! workers fill it. Three views, each at a URL that can be bookmarked:
//!
//! - `/` — the studies, each with its jobs by state, CPU seconds and an ETA;
//! - `/study/NAME` — the `fbpack query` table of a study (`?by=`, `?where=` as the
//!   flags; the table as CSV and JSON files), its figure (`?figure=`, one of those the
//!   study can be drawn as; drawn by `fbpack_plot`, as `fbpack plot` draws it), its
//!   running jobs and its jobs (`?where=` selects the figure's and the lists' jobs too);
//! - `/job/ID` (or an id prefix) — a job's parameters, result, history plot and its
//!   final packing in a 3D view (three.js, vendored and embedded: no network needed).
//!
//! The pages are shells that the embedded script fills from a JSON API under `/api/`
//! and polls, so they stay live without a reload: every 1.5 s while a study has jobs
//! pending or running, every 10 s once it has none (a later `fbpack run` may add some);
//! an answer that has not changed is a 304 (entity tags, [`reply`]).
//!
//! **Invariants.** The database is opened read-only
//! ([`fbpack_scheduler::storage::store::Store::open_reader`]: `SQLITE_OPEN_READ_ONLY` and `query_only`),
//! one connection per concurrent request, each query one read transaction in WAL mode,
//! so writers are never blocked and never block it (SQLite may create the `-wal` and
//! `-shm` files beside a WAL database, as for any reader; the database file itself is
//! never written). Nothing from a URL becomes SQL text ([`params`]). Assets come from a
//! fixed table in the binary ([`assets`]), never from the file system. Served only to the
//! addresses given; on a loopback address, requests whose `Host` is not a loopback name
//! are refused (a page of another site reaching the server through DNS rebinding).
//!
//! **Layout, by role.** [`server`] binds and shuts down; [`router`] maps paths to
//! handlers behind the [`guard`] (the DNS-rebinding `Host` check and the security
//! headers); [`pages`] (HTML shells, from [`html`]), [`figure`] (SVG), [`download`]
//! (CSV and JSON files) and [`api`] (JSON) are the handlers, each a function of the request's state ([`state`]), a read-only
//! connection, its path segment and query, run by the one shape in [`reply`]; [`error`]
//! maps a failure to its answer.

#![warn(missing_docs)]

mod api;
pub mod assets;
mod download;
mod error;
mod figure;
mod guard;
mod html;
mod pages;
pub mod params;
mod reply;
mod router;
mod server;
mod state;

pub use server::{bind, Options, Server};
