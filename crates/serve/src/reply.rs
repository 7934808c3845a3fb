//! The one shape of a request's handler: check and read on a read-only connection
//! ([`App::with_store`]), then answer in the form of what was asked for (an HTML page,
//! JSON or SVG), a failure in the same form ([`Reply`]). [`get_segment`] and
//! [`get_query`] make the route of such a work function. A JSON or SVG answer carries
//! an entity tag (a hash of its body) and is answered 304 when the request names it in
//! `If-None-Match`: a page that polls what has not changed gets headers only.

use std::sync::Arc;

use axum::body::Body;
use axum::extract::{Path, RawQuery, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, MethodRouter};
use fbpack_scheduler::storage::store::Store;
use serde_json::Value;
use sha2::{Digest, Sha256};

use crate::error::{html_headers, json_error, page_error, text_error, Fail};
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

/// The entity tag of a body: the first 8 bytes of its SHA-256, quoted.
pub fn etag_of(body: &[u8]) -> String {
    let h = Sha256::digest(body);
    let hex: String = h[..8].iter().map(|b| format!("{b:02x}")).collect();
    format!("\"{hex}\"")
}

/// `body` with its content type, an entity tag, and `no-cache` (keep, but ask first).
fn tagged(content_type: &'static str, body: String) -> Response {
    let etag = etag_of(body.as_bytes());
    (
        [
            (header::CONTENT_TYPE, content_type.to_string()),
            (header::CACHE_CONTROL, "no-cache".to_string()),
            (header::ETAG, etag),
        ],
        body,
    )
        .into_response()
}

impl Reply for Json {
    fn answer(self) -> Response {
        tagged("application/json", self.0.to_string())
    }
    fn failed(_: &App, f: &Fail) -> Response {
        json_error(f)
    }
}

impl Reply for Svg {
    fn answer(self) -> Response {
        tagged("image/svg+xml", self.0.as_str().to_owned())
    }
    fn failed(_: &App, f: &Fail) -> Response {
        text_error(f)
    }
}

/// A file to download (`Content-Disposition: attachment`); a failure is plain text.
pub struct Download {
    /// Its `Content-Type`.
    pub content_type: &'static str,
    /// The file name offered.
    pub filename: String,
    /// Its bytes.
    pub body: String,
}

impl Reply for Download {
    fn answer(self) -> Response {
        let mut r = tagged(self.content_type, self.body);
        // the name is made of a study name, which the page's own links percent-encode
        let name: String = self
            .filename
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if let Ok(v) = HeaderValue::from_str(&format!("attachment; filename=\"{name}\"")) {
            r.headers_mut().insert(header::CONTENT_DISPOSITION, v);
        }
        r
    }
    fn failed(_: &App, f: &Fail) -> Response {
        text_error(f)
    }
}

/// Runs `work` with a read-only connection and answers with what it gives: 304 where
/// the answer's entity tag is the one the request's `If-None-Match` names.
pub async fn respond<R, F>(app: Arc<App>, headers: HeaderMap, work: F) -> Response
where
    R: Reply,
    F: FnOnce(&App, &Store) -> Result<R, Fail> + Send + 'static,
{
    let r = match app.with_store(work).await {
        Ok(r) => r.answer(),
        Err(f) => return R::failed(&app, &f),
    };
    let asked = headers.get(header::IF_NONE_MATCH);
    match r.headers().get(header::ETAG) {
        Some(tag) if asked == Some(tag) => not_modified(tag.clone()),
        _ => r,
    }
}

fn not_modified(tag: HeaderValue) -> Response {
    (
        StatusCode::NOT_MODIFIED,
        [
            (header::ETAG, tag),
            (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        ],
        Body::empty(),
    )
        .into_response()
}

/// Work on one path segment (a study name, a job id prefix) and the raw query string.
pub type SegmentWork<R> = fn(&App, &Store, &str, Option<&str>) -> Result<R, Fail>;

/// Work on the raw query string alone.
pub type QueryWork<R> = fn(&App, &Store, Option<&str>) -> Result<R, Fail>;

/// The GET route of a path with one segment, answered by `work`.
pub fn get_segment<R: Reply>(work: SegmentWork<R>) -> MethodRouter<Arc<App>> {
    get(
        move |State(app): State<Arc<App>>,
              Path(segment): Path<String>,
              RawQuery(q): RawQuery,
              headers: HeaderMap| {
            respond(app, headers, move |app, store| {
                work(app, store, &segment, q.as_deref())
            })
        },
    )
}

/// The GET route of a path without segments, answered by `work`.
pub fn get_query<R: Reply>(work: QueryWork<R>) -> MethodRouter<Arc<App>> {
    get(
        move |State(app): State<Arc<App>>, RawQuery(q): RawQuery, headers: HeaderMap| {
            respond(app, headers, move |app, store| {
                work(app, store, q.as_deref())
            })
        },
    )
}
