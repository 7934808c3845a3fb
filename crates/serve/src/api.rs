//! The JSON API the pages poll: `/api/studies`, `/api/study/NAME`, `/api/job/ID` and
//! `/api/job/ID/packing`.

use fbpack_plot::study::{default_kind, KINDS};
use fbpack_scheduler::storage::query::query;
use fbpack_scheduler::storage::store::Store;
use fbpack_scheduler::storage::store::{JobStatus, StoreError, StudyStatus};
use fbpack_scheduler::storage::watch::{self, Estimate, JobSummary};
use fbpack_stats::aggregate::QueryTable;
use fbpack_stats::select::Filter;
use fbpack_stats::select::Selection;
use serde_json::{json, Value};

use crate::error::Fail;
use crate::params::{where_text, TABLE_PARAMS};
use crate::reply::Json;
use crate::state::App;

/// The most jobs a study's page lists (the running and failed ones first).
const JOB_LIST: usize = 500;

/// A query table as `fbpack query --format json` lays it out: the grouping parameters
/// and one object per row ([`fbpack_scheduler::storage::json::table_rows`]).
fn table_json(t: &QueryTable) -> Value {
    json!({
        "by": t.by.iter().map(|p| p.name()).collect::<Vec<_>>(),
        "rows": fbpack_scheduler::storage::json::table_rows(t),
    })
}

/// The status of study `name` among `statuses` (all zero when it has no jobs).
pub fn status_of(statuses: &[StudyStatus], name: &str) -> StudyStatus {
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

/// A job's summary; how long ago it reported only while it runs (the age of a finished
/// job changes every second, and would change the answer's entity tag with it).
fn job_json(j: &JobSummary) -> Value {
    let age = (j.status == JobStatus::Running)
        .then_some(j.age_seconds)
        .flatten();
    json!({
        "id": j.id,
        "status": j.status.as_str(),
        "params": serde_json::to_value(&j.params).unwrap_or(Value::Null),
        "attempts": j.attempts,
        "iteration": j.iteration,
        "eta_act": j.eta_act,
        "age_seconds": age,
        "phi": j.phi,
        "nematic_s": j.nematic_s,
        "cpu_seconds": j.cpu_seconds,
        "error": j.error,
        "runner": j.runner,
    })
}

/// `/api/studies`: every study's counts and ETA.
pub fn studies(app: &App, store: &Store, q: Option<&str>) -> Result<Json, Fail> {
    app.params(q, &[])?;
    let statuses = store.status()?;
    let est = app.estimate(store, &statuses)?;
    let mut studies = Vec::new();
    for s in &statuses {
        let unfinished = watch::unfinished_jobs(store, &s.name)?;
        studies.push(status_json(s, &unfinished, &est));
    }
    Ok(Json(json!({ "db": app.db_label, "studies": studies })))
}

/// Whether job `j` meets every filter, as the SQL of a query decides it: `null` equals
/// an absent value only, and an absent value meets no comparison with a number.
fn meets(j: &JobSummary, filters: &[Filter]) -> bool {
    use fbpack_stats::select::Op;
    filters.iter().all(|f| {
        let v = j
            .params
            .get(f.param)
            .and_then(fbpack_scheduler::study::sweep::Value::number);
        match (f.value, v) {
            (None, v) => (f.op == Op::Eq) == v.is_none(),
            (Some(_), None) => false,
            (Some(x), Some(v)) => match f.op {
                Op::Eq => v == x,
                Op::Ne => v != x,
                Op::Lt => v < x,
                Op::Le => v <= x,
                Op::Gt => v > x,
                Op::Ge => v >= x,
            },
        }
    })
}

/// `/api/study/NAME`: a study's counts, its `fbpack query` table (`?by=`, `?where=`),
/// the figures it can be drawn as, its running jobs and (at most [`JOB_LIST`]) jobs;
/// `?where=` also selects the figures and the jobs listed.
pub fn study(app: &App, store: &Store, name: &str, q: Option<&str>) -> Result<Json, Fail> {
    store.study_id(name)?;
    let p = app.params(q, TABLE_PARAMS)?;
    let statuses = store.status()?;
    let st = status_of(&statuses, name);
    let est = app.estimate(store, &statuses)?;
    let all = watch::study_jobs(store, name)?;
    let mut jobs: Vec<JobSummary> = all.into_iter().filter(|j| meets(j, &p.filters)).collect();
    let unfinished = watch::unfinished_jobs(store, name)?;
    let running: Vec<Value> = jobs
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
        study: Some(name.to_string()),
        filters: p.filters.clone(),
    };
    let table = query(store, &sel, p.by.as_deref())?;
    let grid: Vec<&str> = store.grid_keys(name)?.iter().map(|p| p.name()).collect();
    let default_figure = default_kind(store, name).map_err(|e| Fail::Internal(format!("{e:#}")))?;
    let drawable = crate::figure::kinds(app, store, name, &p.filters)?;
    let figures: Vec<Value> = KINDS
        .iter()
        .filter(|(n, _)| drawable.contains(n))
        .map(|(n, d)| json!({"name": n, "description": d}))
        .collect();
    Ok(Json(json!({
        "study": status_json(&st, &unfinished, &est),
        "grid": grid,
        "where": where_text(&p.filters),
        "table": table_json(&table),
        "figures": figures,
        "default_figure": default_figure,
        "running": running,
        "jobs": jobs.iter().map(job_json).collect::<Vec<_>>(),
        "jobs_total": jobs_total,
        "jobs_in_study": st.total(),
    })))
}

/// `/api/job/ID`: a job's summary, canonical parameters, studies and result, and
/// whether its final packing and its history are stored here (a job imported from the
/// dataset has its result only, unless its packing was shipped).
pub fn job(app: &App, store: &Store, prefix: &str, q: Option<&str>) -> Result<Json, Fail> {
    let (id, d) = app.job(store, q, &[], prefix)?;
    let has_packing = match store.packing(&id) {
        Ok(_) => true,
        Err(StoreError::NoPacking { .. }) => false,
        Err(e) => return Err(e.into()),
    };
    let has_history = !store.history(&id)?.is_empty();
    let result = d
        .result
        .as_ref()
        .map(fbpack_scheduler::storage::json::result);
    let mut v = job_json(&d.summary);
    v["age_seconds"] = json!(d.summary.age_seconds);
    v["canonical"] = json!(d.canonical);
    v["studies"] = json!(d.studies);
    v["result"] = result.unwrap_or(Value::Null);
    v["has_packing"] = json!(has_packing);
    v["has_history"] = json!(has_history);
    Ok(Json(v))
}

/// `/api/job/ID/packing`: a finished job's packing (box, φ, S, iterations, particles).
pub fn packing(app: &App, store: &Store, prefix: &str, q: Option<&str>) -> Result<Json, Fail> {
    let (id, d) = app.job(store, q, &[], prefix)?;
    if d.summary.status != JobStatus::Done {
        return Err(Fail::NotFound(format!(
            "job {id} has no packing yet (it is {})",
            d.summary.status.as_str()
        )));
    }
    let p = store.packing(&id)?;
    Ok(Json(
        fbpack_format::PackingDoc::from_packing(&p).to_json_value(),
    ))
}
