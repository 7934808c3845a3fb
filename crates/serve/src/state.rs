//! What every request shares ([`App`]): the database and its pool of read-only
//! connections, the figure cache, the CPU-time estimate, and what the guard checks.
//! [`App::with_store`] runs a request's work with a connection on a blocking thread.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use fbpack_plot::study::KINDS;
use fbpack_scheduler::storage::store::Store;
use fbpack_scheduler::storage::store::StudyStatus;
use fbpack_scheduler::storage::watch::{self, Estimate};

use crate::error::Fail;
use crate::params::{self, UrlParams};

/// The figure cache's key: study, figure and conditions, and the done count and CPU seconds of the
/// study's finished jobs (they change whenever a job finishes).
pub type FigureKey = (String, String, u64, u64);

/// The state of a server, shared by its requests.
pub struct App {
    /// The database file.
    pub db: PathBuf,
    /// The database as the pages name it.
    pub db_label: String,
    /// Idle read-only connections.
    pub pool: Mutex<Vec<Store>>,
    /// The study figures drawn, as SVG text.
    pub figure_cache: Mutex<HashMap<FigureKey, Arc<String>>>,
    /// The figures each study can be drawn as (same key; the figure is its conditions).
    pub kinds_cache: Mutex<HashMap<FigureKey, Arc<Vec<&'static str>>>>,
    /// The CPU-time estimate, with the finished jobs' count and CPU seconds it was
    /// calibrated on (it changes only when a job finishes).
    pub estimate: Mutex<Option<(u64, u64, Arc<Estimate>)>>,
    /// The `Host` values taken (on a loopback address), or `None`: any.
    pub hosts: Option<Vec<String>>,
    /// The entity tag of each asset, by name.
    pub etags: HashMap<&'static str, String>,
    /// The `Content-Security-Policy` of every answer.
    pub csp: String,
}

impl App {
    /// Runs `f` with a read-only connection on a blocking thread.
    pub async fn with_store<T, F>(self: &Arc<Self>, f: F) -> Result<T, Fail>
    where
        T: Send + 'static,
        F: FnOnce(&App, &Store) -> Result<T, Fail> + Send + 'static,
    {
        let app = Arc::clone(self);
        tokio::task::spawn_blocking(move || {
            let store = match app.pool.lock().expect("pool lock").pop() {
                Some(s) => s,
                None => Store::open_reader(&app.db).map_err(|e| Fail::Internal(e.to_string()))?,
            };
            let out = f(&app, &store);
            let mut pool = app.pool.lock().expect("pool lock");
            if pool.len() < 32 {
                pool.push(store);
            }
            out
        })
        .await
        .map_err(|e| Fail::Internal(format!("a request's task failed: {e}")))?
    }

    /// The job a URL names by an id prefix, with its detail, once the query parameters
    /// are checked against `allowed`.
    pub fn job(
        &self,
        store: &Store,
        q: Option<&str>,
        allowed: &[&str],
        prefix: &str,
    ) -> Result<(String, watch::JobDetail), Fail> {
        self.params(q, allowed)?;
        let id = store.find_job(prefix)?;
        let detail = watch::job_detail(store, &id)?;
        Ok((id, detail))
    }

    /// The CPU-time estimate, recalibrated when a job has finished since the last one.
    pub fn estimate(&self, store: &Store, statuses: &[StudyStatus]) -> Result<Arc<Estimate>, Fail> {
        let done: u64 = statuses.iter().map(|s| s.done).sum();
        let cpu: f64 = statuses.iter().map(|s| s.cpu_seconds_done).sum();
        let mut cached = self.estimate.lock().expect("estimate lock");
        if let Some((d, c, e)) = cached.as_ref() {
            if *d == done && *c == cpu.to_bits() {
                return Ok(e.clone());
            }
        }
        let e = Arc::new(Estimate::load(store)?);
        *cached = Some((done, cpu.to_bits(), e.clone()));
        Ok(e)
    }

    /// The query parameters of a request, taking only those in `allowed` and the figure
    /// names there are.
    pub fn params(&self, raw: Option<&str>, allowed: &[&str]) -> Result<UrlParams, Fail> {
        let names: Vec<&str> = KINDS.iter().map(|(n, _)| *n).collect();
        params::parse(raw, allowed, &names).map_err(Fail::Bad)
    }
}
