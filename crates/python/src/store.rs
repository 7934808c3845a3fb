//! A results database from Python (`fbpack.Database`: the JSON of `fbpack query` and
//! `fbpack export`, a stored job's packing) and `fbpack.run`, a study run as `fbpack run`
//! runs it: the pool runs on a thread of its own while the calling thread, the GIL
//! released, waits on its events and takes the GIL back every 50 ms to hand them to the
//! progress callback and to let Python handle signals. Ctrl-C sets the pool's stop flag,
//! which checkpoints every running job and releases it, then raises `KeyboardInterrupt`.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use fbpack_scheduler::exec::pool::{self, Event, PoolOptions, Summary};
use fbpack_scheduler::storage::json;
use fbpack_scheduler::storage::store::{Store, StoreError};
use fbpack_scheduler::study::sweep::{Param, Study};
use fbpack_stats::select::{Filter, Selection};
use pyo3::prelude::*;
use serde_json::{json, Value as Json};

use crate::document::Document;
use crate::errors::{chain, db_err, value_err};

/// How often the waiting thread looks at signals and events during `run`.
const POLL: Duration = Duration::from_millis(50);

/// The selection of `study=` and `where=` (conditions as `fbpack query --where`, each
/// string comma-separated).
fn selection(study: Option<String>, conditions: &[String]) -> PyResult<Selection> {
    let mut filters = Vec::new();
    for part in conditions.iter().flat_map(|c| c.split(',')).map(str::trim) {
        if !part.is_empty() {
            let f = part
                .parse::<Filter>()
                .map_err(|e| value_err(format!("where: {e}")))?;
            filters.push(f);
        }
    }
    Ok(Selection { study, filters })
}

/// The parameters of `by=`, by name.
fn parse_by(by: &[String]) -> PyResult<Vec<Param>> {
    by.iter()
        .map(|name| {
            Param::from_name(name.trim()).ok_or_else(|| {
                let known: Vec<&str> = Param::SETTABLE.iter().map(|p| p.name()).collect();
                value_err(format!(
                    "by: unknown parameter `{name}`: the parameters are {}",
                    known.join(", ")
                ))
            })
        })
        .collect()
}

/// Pretty JSON with a final newline: the bytes the command line prints.
fn printed(v: &[Json]) -> String {
    let mut s = serde_json::to_string_pretty(v).expect("plain values serialise");
    s.push('\n');
    s
}

/// A results database (opened for each request, read-only where it reads).
#[pyclass(module = "fbpack._fbpack", frozen)]
pub struct Database {
    path: PathBuf,
}

impl Database {
    fn open(&self) -> PyResult<Store> {
        Store::open_existing(&self.path).map_err(db_err)
    }
}

#[pymethods]
impl Database {
    /// Opens the database at `path`, which must exist (`fbpack run` or `fbpack import`
    /// creates one).
    #[new]
    fn new(path: PathBuf) -> PyResult<Database> {
        let db = Database { path };
        db.open()?;
        Ok(db)
    }

    /// The database file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The studies' names, in the order `fbpack status` lists them.
    fn studies(&self) -> PyResult<Vec<String>> {
        let s = self.open()?.status().map_err(db_err)?;
        Ok(s.into_iter().map(|s| s.name).collect())
    }

    /// `fbpack status`'s table as JSON: per study its jobs by state and the CPU seconds
    /// of the finished ones.
    fn status_json(&self) -> PyResult<String> {
        let rows: Vec<Json> = (self.open()?.status().map_err(db_err)?)
            .iter()
            .map(|s| {
                json!({
                    "study": s.name, "description": s.description, "total": s.total(),
                    "pending": s.pending, "running": s.running, "done": s.done,
                    "failed": s.failed, "cpu_seconds_done": s.cpu_seconds_done,
                })
            })
            .collect();
        Ok(printed(&rows))
    }

    /// The output of `fbpack query --format json` for `study`, `by` (None: the study's
    /// grid parameters) and `conditions` (`--where`).
    #[pyo3(signature = (study=None, by=None, conditions=Vec::new()))]
    fn query_json(
        &self,
        py: Python<'_>,
        study: Option<String>,
        by: Option<Vec<String>>,
        conditions: Vec<String>,
    ) -> PyResult<String> {
        let sel = selection(study, &conditions)?;
        let by = by.as_deref().map(parse_by).transpose()?;
        py.detach(|| {
            let store = Store::open_existing(&self.path)?;
            let table = fbpack_scheduler::storage::query::query(&store, &sel, by.as_deref())?;
            let contacts =
                fbpack_scheduler::storage::analyses::query_contacts(&store, &sel, &table.by)?;
            let mut rows = json::table_rows(&table);
            json::json_rows(&mut rows, &table, &contacts);
            Ok::<_, StoreError>(printed(&rows))
        })
        .map_err(db_err)
    }

    /// The output of `fbpack export --format json` for `study` and `conditions`: one
    /// object per finished job.
    #[pyo3(signature = (study=None, conditions=Vec::new()))]
    fn jobs_json(
        &self,
        py: Python<'_>,
        study: Option<String>,
        conditions: Vec<String>,
    ) -> PyResult<String> {
        let sel = selection(study, &conditions)?;
        py.detach(|| {
            let store = Store::open_existing(&self.path)?;
            let rows = store.results(&sel)?;
            let an = store.analyses(&sel)?;
            let v: Vec<Json> = rows
                .iter()
                .map(|r| json::export_json(json::result(r), an.get(&r.id)))
                .collect();
            Ok::<_, StoreError>(printed(&v))
        })
        .map_err(db_err)
    }

    /// The final packing of the job whose id starts with `job` (a unique prefix).
    fn packing(&self, job: &str) -> PyResult<Document> {
        let store = self.open()?;
        let id = store.find_job(job).map_err(db_err)?;
        let p = store.packing(&id).map_err(db_err)?;
        Ok(Document {
            doc: fbpack_format::PackingDoc::from_packing(&p),
            source: format!("job {id} in {}", self.path.display()),
            stored_phi: true,
            info: None,
        })
    }
}

/// One event of the pool as the progress callback gets it.
fn event_json(e: &Event) -> Json {
    match e {
        Event::Started {
            job,
            attempt,
            resumed_from,
        } => json!({
            "event": "started", "job": job.id, "describe": job.describe(),
            "attempt": attempt, "resumed_from": resumed_from,
        }),
        Event::Finished {
            job,
            phi,
            nematic_s,
            cpu_seconds,
        } => json!({
            "event": "finished", "job": job.id, "describe": job.describe(),
            "phi": phi, "nematic_s": nematic_s, "cpu_seconds": cpu_seconds,
        }),
        Event::Failed { job, error } => json!({
            "event": "failed", "job": job.id, "describe": job.describe(), "error": error,
        }),
        Event::Released { job, iteration } => json!({
            "event": "released", "job": job.id, "describe": job.describe(),
            "iteration": iteration,
        }),
        Event::Lost { job } => json!({
            "event": "lost", "job": job.id, "describe": job.describe(),
        }),
    }
}

/// Runs a study as `fbpack run SWEEP --db DB` does; returns a JSON object of what the run
/// did and where the study stands. See `fbpack.run` for the arguments.
#[pyfunction]
#[pyo3(signature = (sweep, db, jobs=None, checkpoint_every=30.0, threads_per_job=1, tail_threads=false, check_all_pairs=false, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    sweep: PathBuf,
    db: PathBuf,
    jobs: Option<usize>,
    checkpoint_every: f64,
    threads_per_job: usize,
    tail_threads: bool,
    check_all_pairs: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    if jobs == Some(0) {
        return Err(value_err("jobs must be at least 1"));
    }
    if threads_per_job == 0 {
        return Err(value_err("threads_per_job must be at least 1"));
    }
    if !(checkpoint_every.is_finite() && checkpoint_every > 0.0) {
        return Err(value_err(format!(
            "checkpoint_every must be a positive number of seconds, not {checkpoint_every}"
        )));
    }
    let study = Study::load(&sweep).map_err(|e| value_err(chain(&e)))?;
    let specs = study.expand().map_err(|e| value_err(chain(&e)))?;
    fbpack_scheduler::exec::memory::check_jobs(&specs)
        .map_err(|e| value_err(format!("{}: {}", sweep.display(), chain(&e))))?;
    let mut store = Store::open(&db).map_err(db_err)?;
    let study_id = store.sync_study(&study, &specs).map_err(db_err)?;
    if let Some(f) = &progress {
        let all = store.status().map_err(db_err)?;
        let st = all.iter().find(|s| s.name == study.name);
        let begin = json!({
            "event": "begin", "study": study.name,
            "total": st.map_or(0, |s| s.total()), "done": st.map_or(0, |s| s.done),
            "todo": st.map_or(0, |s| s.pending + s.running),
        });
        f.call1(py, (pythonize_event(py, &begin)?,))?;
    }
    let opts = PoolOptions {
        workers: jobs.unwrap_or_else(pool::default_workers),
        checkpoint_every: Duration::from_secs_f64(checkpoint_every),
        tail_threads,
        threads_per_job,
        all_pairs_check: check_all_pairs,
        ..PoolOptions::default()
    };
    let stop = AtomicBool::new(false);
    let mut interrupted: Option<PyErr> = None;
    let summary: Result<Summary, _> = py.detach(|| {
        let (tx, rx) = mpsc::channel::<Json>();
        std::thread::scope(|s| {
            let (store, opts, stop) = (&mut store, &opts, &stop);
            let pool = s.spawn(move || {
                pool::run(store, study_id, opts, stop, &mut |e| {
                    let _ = tx.send(event_json(&e));
                })
            });
            loop {
                let next = rx.recv_timeout(POLL);
                let done = matches!(next, Err(mpsc::RecvTimeoutError::Disconnected));
                Python::attach(|py| {
                    if let (Ok(ev), Some(f)) = (&next, &progress) {
                        let called = pythonize_event(py, ev).and_then(|d| f.call1(py, (d,)));
                        if let Err(e) = called {
                            interrupted.get_or_insert(e);
                            stop.store(true, Ordering::SeqCst);
                        }
                    }
                    if let Err(e) = py.check_signals() {
                        interrupted.get_or_insert(e);
                        stop.store(true, Ordering::SeqCst);
                    }
                });
                if done {
                    break;
                }
            }
            pool.join().expect("the pool does not panic")
        })
    });
    let summary = summary.map_err(db_err)?;
    if let Some(e) = interrupted {
        return Err(e);
    }
    let after = store.status().map_err(db_err)?;
    let st = after.iter().find(|s| s.name == study.name);
    let out = json!({
        "study": study.name,
        "finished": summary.finished,
        "failed": summary.failed,
        "released": summary.released,
        "stopped": summary.stopped,
        "total": st.map(|s| s.total()),
        "done": st.map(|s| s.done),
        "pending": st.map(|s| s.pending),
        "failed_total": st.map(|s| s.failed),
    });
    Ok(out.to_string())
}

/// An event as a Python dict (through `json.loads`, which reads every number back
/// exactly).
fn pythonize_event<'py>(py: Python<'py>, ev: &Json) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (ev.to_string(),))
}
