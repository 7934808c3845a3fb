//! The HTML pages: `/` (the studies), `/study/NAME` and `/job/ID`, each a shell that the
//! page script fills from the JSON API ([`crate::api`]).

use std::sync::Arc;

use axum::extract::{RawQuery, State};
use axum::response::{IntoResponse, Response};
use fbpack_plot::study::default_kind;
use fbpack_scheduler::storage::store::Store;

use crate::error::{html_headers, page_error, Fail};
use crate::html::{self, Trail};
use crate::params::{where_text, TABLE_PARAMS};
use crate::reply::Page;
use crate::state::App;

/// `/`: the studies.
pub async fn studies(State(app): State<Arc<App>>, RawQuery(q): RawQuery) -> Response {
    if let Err(f) = app.params(q.as_deref(), &[]) {
        return page_error(&f, &app.db_label);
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

/// `/study/NAME`: a study's table, figure and jobs; a study not there is a 404 that
/// links the studies there are.
pub fn study(app: &App, store: &Store, name: &str, q: Option<&str>) -> Result<Page, Fail> {
    if let Err(e) = store.study_id(name) {
        let f = Fail::from(e);
        return Err(match f {
            Fail::NotFound(m) => {
                let links = store
                    .study_names()?
                    .into_iter()
                    .map(|s| (format!("/study/{}", html::segment(&s)), s))
                    .collect();
                Fail::NotFoundOf(m, links)
            }
            f => f,
        });
    }
    let p = app.params(q, TABLE_PARAMS)?;
    let figure = match p.figure.clone() {
        Some(f) => f,
        None => default_kind(store, name).map_err(|e| Fail::Internal(format!("{e:#}")))?,
    };
    let by =
        p.by.as_ref()
            .map(|b| b.iter().map(|p| p.name()).collect::<Vec<_>>().join(","))
            .unwrap_or_default();
    let where_ = where_text(&p.filters);
    let main = html::study_main(name, &by, &where_);
    let trail = Trail {
        study: Some(name),
        job: None,
    };
    Ok(Page(html::page(
        &format!("Study {name}"),
        &app.db_label,
        &trail,
        "study",
        &[
            ("study", name),
            ("by", &by),
            ("where", &where_),
            ("figure", &figure),
        ],
        &main,
    )))
}

/// `/job/ID` (or an id prefix): a job's parameters, result, history and packing.
pub fn job(app: &App, store: &Store, prefix: &str, q: Option<&str>) -> Result<Page, Fail> {
    let (id, detail) = app.job(store, q, &[], prefix)?;
    let trail = Trail {
        study: detail.studies.first().map(String::as_str),
        job: Some(&id),
    };
    Ok(Page(html::page(
        &format!("Job {}", &id[..12]),
        &app.db_label,
        &trail,
        "job",
        &[("job", &id)],
        &html::job_main(&id),
    )))
}
