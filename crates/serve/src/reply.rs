//! The one shape of a request's handler: check and read on a read-only connection
//! ([`App::with_store`]), then answer in the form of what was asked for (an HTML page,
//! JSON or SVG), a failure in the same form ([`Reply`]). [`get_segment`] and
//! [`get_query`] make the route of such a work function.

use std::sync::Arc;

use axum::body::Body;
use axum::extract::{Path, RawQuery, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, MethodRouter};
use fbpack_scheduler::storage::store::Store;
use serde_json::Value;

use crate::error::{html_headers, json_error, json_response, page_error, text_error, Fail};
use crate::state::App;

/// An answer, and the form its failure takes.
pub trait Reply: Send + 'static {
    /// The answer.
    fn answer(self) -> Response;
    /// A failure, in the same form.
    fn failed(app: &App, f: &Fail) -> Response;
}

/// An HTML page; a failure is an error page.
pub struct Page(pub String);

/// A JSON value; a failure is `{"error": …}`.
pub struct Json(pub Value);

/// SVG text; a failure is plain text.
pub struct Svg(pub Arc<String>);

impl Reply for Page {
    fn answer(self) -> Response {
        (html_headers(), self.0).into_response()
    }
    fn failed(app: &App, f: &Fail) -> Response {
        page_error(f, &app.db_label)
    }
}

impl Reply for Json {
    fn answer(self) -> Response {
        json_response(StatusCode::OK, &self.0)
    }
    fn failed(_: &App, f: &Fail) -> Response {
        json_error(f)
    }
}

impl Reply for Svg {
    fn answer(self) -> Response {
        (
            [
                (header::CONTENT_TYPE, "image/svg+xml"),
                (header::CACHE_CONTROL, "no-store"),
            ],
            Body::from(self.0.as_str().to_owned()),
        )
            .into_response()
    }
    fn failed(_: &App, f: &Fail) -> Response {
        text_error(f)
    }
}

/// Runs `work` with a read-only connection and answers with what it gives.
pub async fn respond<R, F>(app: Arc<App>, work: F) -> Response
where
    R: Reply,
    F: FnOnce(&App, &Store) -> Result<R, Fail> + Send + 'static,
{
    match app.with_store(work).await {
        Ok(r) => r.answer(),
        Err(f) => R::failed(&app, &f),
    }
}

/// Work on one path segment (a study name, a job id prefix) and the raw query string.
pub type SegmentWork<R> = fn(&App, &Store, &str, Option<&str>) -> Result<R, Fail>;

/// Work on the raw query string alone.
pub type QueryWork<R> = fn(&App, &Store, Option<&str>) -> Result<R, Fail>;

/// The GET route of a path with one segment, answered by `work`.
pub fn get_segment<R: Reply>(work: SegmentWork<R>) -> MethodRouter<Arc<App>> {
    get(
        move |State(app): State<Arc<App>>, Path(segment): Path<String>, RawQuery(q): RawQuery| {
            respond(app, move |app, store| {
                work(app, store, &segment, q.as_deref())
            })
        },
    )
}

/// The GET route of a path without segments, answered by `work`.
pub fn get_query<R: Reply>(work: QueryWork<R>) -> MethodRouter<Arc<App>> {
    get(move |State(app): State<Arc<App>>, RawQuery(q): RawQuery| {
        respond(app, move |app, store| work(app, store, q.as_deref()))
    })
}
