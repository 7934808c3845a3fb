//! Why a request fails ([`Fail`]: not found, bad request, server error) and how each kind
//! of answer says so: an HTML error page, a JSON `{"error": …}` object, or plain text.

use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use fbpack_scheduler::storage::store::StoreError;
use serde_json::{json, Value};

use crate::html;

/// Why a request is answered with an error.
#[derive(Debug)]
pub enum Fail {
    /// 404: names what was not found.
    NotFound(String),
    /// 404 with the pages there are instead (`(path, name)`, shown as links).
    NotFoundOf(String, Vec<(String, String)>),
    /// 400: names the bad value and where it came from.
    Bad(String),
    /// 500.
    Internal(String),
}

impl From<StoreError> for Fail {
    fn from(e: StoreError) -> Fail {
        match &e {
            StoreError::NoStudy { .. } => Fail::NotFound(e.to_string()),
            StoreError::NoPacking { .. } => Fail::NotFound(e.to_string()),
            StoreError::JobId { what: "no", .. } => Fail::NotFound(e.to_string()),
            StoreError::JobId { .. } => Fail::Bad(format!("{e}: give more of its digits")),
            _ => Fail::Internal(e.to_string()),
        }
    }
}

impl Fail {
    /// The HTTP status it is answered with.
    pub fn status(&self) -> StatusCode {
        match self {
            Fail::NotFound(_) | Fail::NotFoundOf(..) => StatusCode::NOT_FOUND,
            Fail::Bad(_) => StatusCode::BAD_REQUEST,
            Fail::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    /// What went wrong, for the reader.
    pub fn message(&self) -> &str {
        match self {
            Fail::NotFound(m) | Fail::NotFoundOf(m, _) | Fail::Bad(m) | Fail::Internal(m) => m,
        }
    }

    fn heading(&self) -> &'static str {
        match self {
            Fail::NotFound(_) | Fail::NotFoundOf(..) => "Not found",
            Fail::Bad(_) => "Bad request",
            Fail::Internal(_) => "Server error",
        }
    }
}

/// The headers of an HTML page: never cached.
pub fn html_headers() -> [(header::HeaderName, &'static str); 2] {
    [
        (header::CONTENT_TYPE, "text/html; charset=utf-8"),
        (header::CACHE_CONTROL, "no-store"),
    ]
}

/// `f` as an HTML error page of the database labelled `db_label`.
pub fn page_error(f: &Fail, db_label: &str) -> Response {
    let links: &[(String, String)] = match f {
        Fail::NotFoundOf(_, links) => links,
        _ => &[],
    };
    let body = html::error_page(
        f.status().as_u16(),
        f.heading(),
        f.message(),
        links,
        db_label,
    );
    (f.status(), html_headers(), body).into_response()
}

/// `v` as a JSON answer with this status, never cached.
pub fn json_response(status: StatusCode, v: &Value) -> Response {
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

/// `f` as a JSON answer: `{"error": message}`.
pub fn json_error(f: &Fail) -> Response {
    json_response(f.status(), &json!({ "error": f.message() }))
}

/// `f` as plain text (where an image was asked for).
pub fn text_error(f: &Fail) -> Response {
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
