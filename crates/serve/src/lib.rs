//! # fbpack-serve
//!
//! `fbpack serve`: a local web page that watches a results database while `fbpack run`
//! workers fill it. Three views, each at a URL that can be bookmarked:
//!
//! - `/` — the studies, each with its jobs by state, CPU seconds and an ETA;
//! - `/study/NAME` — the `fbpack query` table of a study (`?by=`, `?where=` as the
//!   flags), its figure (`?figure=`; drawn by the caller's [`Figures`], which the CLI
//!   backs with the code of `fbpack plot`), its running jobs and all its jobs;
//! - `/job/ID` (or an id prefix) — a job's parameters, result, history plot and its
//!   final packing in a 3D view (three.js, vendored and embedded: no network needed).
//!
//! The pages are shells that the embedded script fills from a JSON API under `/api/`
//! and polls, so they stay live without a reload.
//!
//! **Invariants.** The database is opened read-only ([`Store::open_reader`]:
//! `SQLITE_OPEN_READ_ONLY` and `query_only`), one connection per concurrent request,
//! each query one read transaction in WAL mode, so writers are never blocked and never
//! block it (SQLite may create the `-wal` and `-shm` files beside a WAL database, as for
//! any reader; the database file itself is never written). Nothing from a URL becomes SQL text ([`params`]). Assets come from a fixed
//! table in the binary ([`assets`]), never from the file system. Served only to the
//! addresses given; on a loopback address, requests whose `Host` is not a loopback name
//! are refused (a page of another site reaching the server through DNS rebinding).

#![warn(missing_docs)]

pub mod assets;
mod html;
pub mod params;

use std::collections::HashMap;
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use axum::body::Body;
use axum::extract::{Path, RawQuery, Request, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use base64::Engine as _;
use fbpack_kernel::HistoryPoint;
use fbpack_scheduler::query::{query, QueryTable, Selection};
use fbpack_scheduler::store::{JobStatus, StudyStatus};
use fbpack_scheduler::watch::{self, Estimate, JobSummary};
use fbpack_scheduler::{Store, StoreError};
use serde_json::{json, Value};
use sha2::{Digest, Sha256};

use crate::html::Trail;
use crate::params::UrlParams;

/// What draws the figures: `fbpack serve` passes the code of `fbpack plot`.
pub trait Figures: Send + Sync + 'static {
    /// The figures a study can be drawn as: the name taken by `?figure=`, and what it
    /// shows.
    fn kinds(&self) -> Vec<(String, String)>;
    /// The figure a study's page shows first.
    fn default_kind(&self, store: &Store, study: &str) -> Result<String>;
    /// Study `study`'s figure `kind` (one of [`Figures::kinds`]) as SVG text; an error
    /// says why it cannot be drawn (no finished jobs, no rods for S, ...).
    fn study_svg(&self, store: &Store, study: &str, kind: &str) -> Result<String>;
    /// A job's convergence history, η_nom and η_act against the iteration, as SVG text.
    fn history_svg(&self, job: &str, history: &[HistoryPoint]) -> Result<String>;
}

/// Where to serve what.
#[derive(Clone, Debug)]
pub struct Options {
    /// The results database (read-only).
    pub db: PathBuf,
    /// The address to listen on.
    pub bind: IpAddr,
    /// The port (0: any free one; [`Server::local_addr`] tells which).
    pub port: u16,
}

/// A bound server, not yet serving.
pub struct Server {
    listener: std::net::TcpListener,
    app: Arc<App>,
}

/// Opens the database (refusing a missing file, a file that is not an fbpack database
/// and a newer schema, each with its own message) and binds the address.
pub fn bind(opts: &Options, figures: Arc<dyn Figures>) -> Result<Server> {
    let store = Store::open_reader(&opts.db)
        .with_context(|| format!("cannot serve --db {}", opts.db.display()))?;
    let listener = std::net::TcpListener::bind((opts.bind, opts.port)).with_context(|| {
        format!(
            "cannot listen on {} port {} (--bind {}, --port {})",
            opts.bind, opts.port, opts.bind, opts.port
        )
    })?;
    listener
        .set_nonblocking(true)
        .context("setting the listening socket non-blocking")?;
    let addr = listener.local_addr().context("reading the bound address")?;
    let hosts = addr.ip().is_loopback().then(|| {
        let p = addr.port();
        vec![
            format!("127.0.0.1:{p}"),
            format!("localhost:{p}"),
            format!("[::1]:{p}"),
            format!("{}:{p}", fmt_ip(addr.ip())),
        ]
    });
    let etags = assets::ASSETS
        .iter()
        .map(|a| {
            let h = Sha256::digest(a.bytes);
            let hex: String = h[..8].iter().map(|b| format!("{b:02x}")).collect();
            (a.name, format!("\"{hex}\""))
        })
        .collect();
    let csp = format!(
        "default-src 'self'; script-src 'self' 'sha256-{}'; img-src 'self' blob: data:; \
         style-src 'self'; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; \
         form-action 'self'",
        base64::engine::general_purpose::STANDARD.encode(Sha256::digest(assets::IMPORT_MAP))
    );
    Ok(Server {
        listener,
        app: Arc::new(App {
            db_label: opts.db.display().to_string(),
            db: opts.db.clone(),
            pool: Mutex::new(vec![store]),
            figures,
            figure_cache: Mutex::new(HashMap::new()),
            estimate: Mutex::new(None),
            hosts,
            etags,
            csp,
        }),
    })
}

fn fmt_ip(ip: IpAddr) -> String {
    match ip {
        IpAddr::V4(v) => v.to_string(),
        IpAddr::V6(v) => format!("[{v}]"),
    }
}

impl Server {
    /// The address it listens on.
    pub fn local_addr(&self) -> SocketAddr {
        self.listener
            .local_addr()
            .expect("a bound listener has an address")
    }

    /// Serves until Ctrl-C or SIGTERM (blocking the calling thread).
    pub fn run(self) -> Result<()> {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .enable_all()
            .thread_name("fbpack-serve")
            .build()
            .context("starting the server's runtime")?;
        rt.block_on(async move {
            let listener = tokio::net::TcpListener::from_std(self.listener)
                .context("handing the socket to the runtime")?;
            axum::serve(listener, router(self.app))
                .with_graceful_shutdown(shutdown())
                .await
                .context("serving")
        })
    }
}

async fn shutdown() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}

/// The figure cache's key: study, figure, and the done count and CPU seconds of the
/// study's finished jobs (they change whenever a job finishes).
type FigureKey = (String, String, u64, u64);

struct App {
    db: PathBuf,
    db_label: String,
    /// Idle read-only connections.
    pool: Mutex<Vec<Store>>,
    figures: Arc<dyn Figures>,
    figure_cache: Mutex<HashMap<FigureKey, Arc<String>>>,
    /// The CPU-time estimate, with the finished jobs' count and CPU seconds it was
    /// calibrated on (it changes only when a job finishes).
    estimate: Mutex<Option<(u64, u64, Arc<Estimate>)>>,
    /// The `Host` values taken (on a loopback address), or `None`: any.
    hosts: Option<Vec<String>>,
    etags: HashMap<&'static str, String>,
    csp: String,
}

/// Why a request is answered with an error.
#[derive(Debug)]
enum Fail {
    /// 404: names what was not found.
    NotFound(String),
    /// 400: names the bad value and where it came from.
    Bad(String),
    /// 500.
    Internal(String),
}

impl From<StoreError> for Fail {
    fn from(e: StoreError) -> Fail {
        match &e {
            StoreError::NoStudy { .. } => Fail::NotFound(e.to_string()),
            StoreError::JobId { what: "no", .. } => Fail::NotFound(e.to_string()),
            StoreError::JobId { .. } => Fail::Bad(format!("{e}: give more of its digits")),
            _ => Fail::Internal(e.to_string()),
        }
    }
}

impl Fail {
    fn status(&self) -> StatusCode {
        match self {
            Fail::NotFound(_) => StatusCode::NOT_FOUND,
            Fail::Bad(_) => StatusCode::BAD_REQUEST,
            Fail::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }
    fn message(&self) -> &str {
        match self {
            Fail::NotFound(m) | Fail::Bad(m) | Fail::Internal(m) => m,
        }
    }
    fn heading(&self) -> &'static str {
        match self {
            Fail::NotFound(_) => "Not found",
            Fail::Bad(_) => "Bad request",
            Fail::Internal(_) => "Server error",
        }
    }
}

/// The most jobs a study's page lists (the running and failed ones first).
const JOB_LIST: usize = 500;

/// The allowed query parameters of the pages and calls.
const TABLE_PARAMS: &[&str] = &["by", "where", "figure"];
const FIGURE_PARAMS: &[&str] = &["figure", "v"];

impl App {
    /// Runs `f` with a read-only connection on a blocking thread.
    async fn with_store<T, F>(self: &Arc<Self>, f: F) -> Result<T, Fail>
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
    fn job(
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
    fn estimate(&self, store: &Store, statuses: &[StudyStatus]) -> Result<Arc<Estimate>, Fail> {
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

    fn figure_names(&self) -> Vec<String> {
        self.figures.kinds().into_iter().map(|(n, _)| n).collect()
    }

    fn params(&self, raw: Option<&str>, allowed: &[&str]) -> Result<UrlParams, Fail> {
        let names = self.figure_names();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        params::parse(raw, allowed, &names).map_err(Fail::Bad)
    }

    fn page_error(&self, f: &Fail) -> Response {
        let body = html::error_page(
            f.status().as_u16(),
            f.heading(),
            f.message(),
            &self.db_label,
        );
        (f.status(), html_headers(), body).into_response()
    }
}

fn html_headers() -> [(header::HeaderName, &'static str); 2] {
    [
        (header::CONTENT_TYPE, "text/html; charset=utf-8"),
        (header::CACHE_CONTROL, "no-store"),
    ]
}

fn json_response(status: StatusCode, v: &Value) -> Response {
    (
        status,
        [
            (header::CONTENT_TYPE, "application/json"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        v.to_string(),
    )
        .into_response()
}

fn api(result: Result<Value, Fail>) -> Response {
    match result {
        Ok(v) => json_response(StatusCode::OK, &v),
        Err(f) => json_response(f.status(), &json!({ "error": f.message() })),
    }
}

fn router(app: Arc<App>) -> Router {
    Router::new()
        .route("/", get(studies_page))
        .route("/study/{name}", get(study_page))
        .route("/study/{name}/figure.svg", get(study_figure))
        .route("/job/{prefix}", get(job_page))
        .route("/job/{prefix}/history.svg", get(job_history))
        .route("/api/studies", get(api_studies))
        .route("/api/study/{name}", get(api_study))
        .route("/api/job/{prefix}", get(api_job))
        .route("/api/job/{prefix}/packing", get(api_packing))
        .route("/assets/{*path}", get(asset))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .fallback(not_found)
        .layer(middleware::from_fn_with_state(app.clone(), guard))
        .with_state(app)
}

/// Refuses a foreign `Host` on a loopback address and sets the security headers.
async fn guard(State(app): State<Arc<App>>, req: Request, next: Next) -> Response {
    if let Some(hosts) = &app.hosts {
        let host = req
            .headers()
            .get(header::HOST)
            .and_then(|h| h.to_str().ok())
            .unwrap_or("");
        if !hosts.iter().any(|h| h.eq_ignore_ascii_case(host)) {
            let f = Fail::Bad(format!(
                "the request's Host `{host}` is not this server's address ({}): it serves \
                 only pages opened at a loopback address (a page of another site may be \
                 trying to reach it)",
                hosts[0]
            ));
            let mut r = app.page_error(&f);
            *r.status_mut() = StatusCode::FORBIDDEN;
            return r;
        }
    }
    let mut resp = next.run(req).await;
    let h = resp.headers_mut();
    h.insert(
        "x-content-type-options",
        HeaderValue::from_static("nosniff"),
    );
    h.insert("x-frame-options", HeaderValue::from_static("DENY"));
    h.insert("referrer-policy", HeaderValue::from_static("no-referrer"));
    if let Ok(v) = HeaderValue::from_str(&app.csp) {
        h.insert("content-security-policy", v);
    }
    resp
}

async fn not_found(State(app): State<Arc<App>>, req: Request) -> Response {
    let path = req.uri().path().to_string();
    app.page_error(&Fail::NotFound(format!(
        "no page at `{path}` (the pages: /, /study/NAME, /job/ID)"
    )))
}

async fn asset(
    State(app): State<Arc<App>>,
    Path(path): Path<String>,
    headers: HeaderMap,
) -> Response {
    let Some(a) = assets::find(&path) else {
        return app.page_error(&Fail::NotFound(format!(
            "no asset `{path}` (the assets: {})",
            assets::ASSETS
                .iter()
                .map(|a| a.name)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    let etag = app.etags[a.name].clone();
    let cache = [
        (header::ETAG, etag.clone()),
        (header::CACHE_CONTROL, "no-cache".to_string()),
    ];
    if headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v == etag)
    {
        return (StatusCode::NOT_MODIFIED, cache).into_response();
    }
    (
        cache,
        [(header::CONTENT_TYPE, a.content_type)],
        Body::from(a.bytes),
    )
        .into_response()
}

// --- pages -----------------------------------------------------------------------------

async fn studies_page(State(app): State<Arc<App>>, RawQuery(q): RawQuery) -> Response {
    if let Err(f) = app.params(q.as_deref(), &[]) {
        return app.page_error(&f);
    }
    let trail = Trail {
        study: None,
        job: None,
    };
    let body = html::page(
        "Studies",
        &app.db_label,
        &trail,
        "studies",
        &[],
        html::STUDIES_MAIN,
    );
    (html_headers(), body).into_response()
}

async fn study_page(
    State(app): State<Arc<App>>,
    Path(name): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            store.study_id(&name)?;
            let p = app.params(q.as_deref(), TABLE_PARAMS)?;
            let figure = match p.figure.clone() {
                Some(f) => f,
                None => app
                    .figures
                    .default_kind(store, &name)
                    .map_err(|e| Fail::Internal(format!("{e:#}")))?,
            };
            let by =
                p.by.as_ref()
                    .map(|b| b.iter().map(|p| p.name()).collect::<Vec<_>>().join(","))
                    .unwrap_or_default();
            let where_ = params::where_text(&p.filters);
            let main = html::study_main(&name, &by, &where_);
            let trail = Trail {
                study: Some(&name),
                job: None,
            };
            Ok(html::page(
                &format!("Study {name}"),
                &app.db_label,
                &trail,
                "study",
                &[
                    ("study", &name),
                    ("by", &by),
                    ("where", &where_),
                    ("figure", &figure),
                ],
                &main,
            ))
        })
        .await;
    match res {
        Ok(body) => (html_headers(), body).into_response(),
        Err(f) => app.page_error(&f),
    }
}

async fn job_page(
    State(app): State<Arc<App>>,
    Path(prefix): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            let (id, detail) = app.job(store, q.as_deref(), &[], &prefix)?;
            Ok((id, detail.studies))
        })
        .await;
    match res {
        Ok((id, studies)) => {
            let trail = Trail {
                study: studies.first().map(String::as_str),
                job: Some(&id),
            };
            let body = html::page(
                &format!("Job {}", &id[..12]),
                &app.db_label,
                &trail,
                "job",
                &[("job", &id)],
                &html::job_main(&id),
            );
            (html_headers(), body).into_response()
        }
        Err(f) => app.page_error(&f),
    }
}

// --- figures ---------------------------------------------------------------------------

fn svg(text: Arc<String>) -> Response {
    (
        [
            (header::CONTENT_TYPE, "image/svg+xml"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        Body::from(text.as_str().to_owned()),
    )
        .into_response()
}

fn text_error(f: &Fail) -> Response {
    (
        f.status(),
        [
            (header::CONTENT_TYPE, "text/plain; charset=utf-8"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        f.message().to_owned(),
    )
        .into_response()
}

async fn study_figure(
    State(app): State<Arc<App>>,
    Path(name): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            store.study_id(&name)?;
            let p = app.params(q.as_deref(), FIGURE_PARAMS)?;
            let kind = match p.figure {
                Some(f) => f,
                None => app
                    .figures
                    .default_kind(store, &name)
                    .map_err(|e| Fail::Internal(format!("{e:#}")))?,
            };
            let st = status_of(&store.status()?, &name);
            let key = (
                name.clone(),
                kind.clone(),
                st.done,
                st.cpu_seconds_done.to_bits(),
            );
            if let Some(hit) = app.figure_cache.lock().expect("cache lock").get(&key) {
                return Ok(hit.clone());
            }
            let text = app.figures.study_svg(store, &name, &kind).map_err(|e| {
                Fail::NotFound(format!("no figure {kind} of study `{name}`: {e:#}"))
            })?;
            let text = Arc::new(text);
            let mut cache = app.figure_cache.lock().expect("cache lock");
            if cache.len() > 64 {
                cache.clear();
            }
            cache.insert(key, text.clone());
            Ok(text)
        })
        .await;
    match res {
        Ok(text) => svg(text),
        Err(f) => text_error(&f),
    }
}

async fn job_history(
    State(app): State<Arc<App>>,
    Path(prefix): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            app.params(q.as_deref(), FIGURE_PARAMS)?;
            let id = store.find_job(&prefix)?;
            let history = store.history(&id)?;
            if history.is_empty() {
                return Err(Fail::NotFound(format!(
                    "job {id} has no history yet (it is stored when the job finishes)"
                )));
            }
            let text = app
                .figures
                .history_svg(&id, &history)
                .map_err(|e| Fail::Internal(format!("drawing the history of job {id}: {e:#}")))?;
            Ok(Arc::new(text))
        })
        .await;
    match res {
        Ok(text) => svg(text),
        Err(f) => text_error(&f),
    }
}

// --- the JSON API ----------------------------------------------------------------------

/// A query table as `fbpack query --format json` lays it out: the grouping parameters
/// and one object per row ([`fbpack_scheduler::json::table_rows`]).
fn table_json(t: &QueryTable) -> Value {
    json!({
        "by": t.by.iter().map(|p| p.name()).collect::<Vec<_>>(),
        "rows": fbpack_scheduler::json::table_rows(t),
    })
}

fn status_of(statuses: &[StudyStatus], name: &str) -> StudyStatus {
    statuses
        .iter()
        .find(|s| s.name == name)
        .cloned()
        .unwrap_or_else(|| StudyStatus {
            name: name.to_string(),
            ..Default::default()
        })
}

/// A study's counts and ETA; `unfinished`: its pending and running jobs.
fn status_json(s: &StudyStatus, unfinished: &[JobSummary], est: &Estimate) -> Value {
    let remaining = est.remaining(unfinished);
    let eta = (s.running > 0).then(|| remaining / s.running as f64);
    json!({
        "name": s.name,
        "description": s.description,
        "pending": s.pending,
        "running": s.running,
        "done": s.done,
        "failed": s.failed,
        "total": s.total(),
        "cpu_seconds_done": s.cpu_seconds_done,
        "remaining_cpu_seconds": remaining,
        "eta_seconds": eta,
    })
}

fn job_json(j: &JobSummary) -> Value {
    json!({
        "id": j.id,
        "status": j.status.as_str(),
        "params": serde_json::to_value(&j.params).unwrap_or(Value::Null),
        "attempts": j.attempts,
        "iteration": j.iteration,
        "eta_act": j.eta_act,
        "age_seconds": j.age_seconds,
        "phi": j.phi,
        "nematic_s": j.nematic_s,
        "cpu_seconds": j.cpu_seconds,
        "error": j.error,
        "runner": j.runner,
    })
}

async fn api_studies(State(app): State<Arc<App>>, RawQuery(q): RawQuery) -> Response {
    let res = app
        .with_store(move |app, store| {
            app.params(q.as_deref(), &[])?;
            let statuses = store.status()?;
            let est = app.estimate(store, &statuses)?;
            let mut studies = Vec::new();
            for s in &statuses {
                let unfinished = watch::unfinished_jobs(store, &s.name)?;
                studies.push(status_json(s, &unfinished, &est));
            }
            Ok(json!({ "db": app.db_label, "studies": studies }))
        })
        .await;
    api(res)
}

async fn api_study(
    State(app): State<Arc<App>>,
    Path(name): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            store.study_id(&name)?;
            let p = app.params(q.as_deref(), TABLE_PARAMS)?;
            let statuses = store.status()?;
            let st = status_of(&statuses, &name);
            let est = app.estimate(store, &statuses)?;
            let mut jobs = watch::study_jobs(store, &name)?;
            let unfinished: Vec<JobSummary> = jobs
                .iter()
                .filter(|j| matches!(j.status, JobStatus::Pending | JobStatus::Running))
                .cloned()
                .collect();
            let running: Vec<Value> = unfinished
                .iter()
                .filter(|j| j.status == JobStatus::Running)
                .map(job_json)
                .collect();
            // the list shows the running and failed jobs first, and at most JOB_LIST jobs
            let jobs_total = jobs.len();
            jobs.sort_by_key(|j| match j.status {
                JobStatus::Running => 0,
                JobStatus::Failed => 1,
                JobStatus::Pending | JobStatus::Done => 2,
            });
            jobs.truncate(JOB_LIST);
            let sel = Selection {
                study: Some(name.clone()),
                filters: p.filters.clone(),
            };
            let table = query(store, &sel, p.by.as_deref())?;
            let grid: Vec<&str> = store.grid_keys(&name)?.iter().map(|p| p.name()).collect();
            let default_figure = app
                .figures
                .default_kind(store, &name)
                .map_err(|e| Fail::Internal(format!("{e:#}")))?;
            let figures: Vec<Value> = app
                .figures
                .kinds()
                .into_iter()
                .map(|(n, d)| json!({"name": n, "description": d}))
                .collect();
            Ok(json!({
                "study": status_json(&st, &unfinished, &est),
                "grid": grid,
                "where": params::where_text(&p.filters),
                "table": table_json(&table),
                "figures": figures,
                "default_figure": default_figure,
                "running": running,
                "jobs": jobs.iter().map(job_json).collect::<Vec<_>>(),
                "jobs_total": jobs_total,
            }))
        })
        .await;
    api(res)
}

async fn api_job(
    State(app): State<Arc<App>>,
    Path(prefix): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            let (_, d) = app.job(store, q.as_deref(), &[], &prefix)?;
            let result = d.result.as_ref().map(fbpack_scheduler::json::result);
            let mut v = job_json(&d.summary);
            v["canonical"] = json!(d.canonical);
            v["studies"] = json!(d.studies);
            v["result"] = result.unwrap_or(Value::Null);
            Ok(v)
        })
        .await;
    api(res)
}

async fn api_packing(
    State(app): State<Arc<App>>,
    Path(prefix): Path<String>,
    RawQuery(q): RawQuery,
) -> Response {
    let res = app
        .with_store(move |app, store| {
            let (id, d) = app.job(store, q.as_deref(), &[], &prefix)?;
            if d.summary.status != JobStatus::Done {
                return Err(Fail::NotFound(format!(
                    "job {id} has no packing yet (it is {})",
                    d.summary.status.as_str()
                )));
            }
            let p = store.packing(&id)?;
            Ok(fbpack_format::PackingDoc::from_packing(&p).to_json_value())
        })
        .await;
    api(res)
}

#[cfg(test)]
mod tests {
    use super::html::{escape, segment};

    #[test]
    fn escaping_leaves_no_markup() {
        assert_eq!(
            escape(r#"<script>alert("x")</script> & 'y'"#),
            "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;y&#39;"
        );
        assert_eq!(segment("fig3-quick"), "fig3-quick");
        assert_eq!(segment("a b/../c"), "a%20b%2F..%2Fc");
    }
}
