//! The routes: each path to its handler ([`crate::pages`], [`crate::figure`],
//! [`crate::api`]), behind the [`crate::guard`]; and the answers that need no database:
//! the embedded assets, the favicon and the 404 page.

use std::sync::Arc;

use axum::body::Body;
use axum::extract::{Path, Request, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::middleware;
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;

use crate::assets::{self, ASSETS};
use crate::error::{page_error, Fail};
use crate::guard::guard;
use crate::reply::{get_query, get_segment};
use crate::state::App;
use crate::{api, download, figure, pages};

/// Every route of the server.
pub fn router(app: Arc<App>) -> Router {
    Router::new()
        .route("/", get(pages::studies))
        .route("/study/{name}", get_segment(pages::study))
        .route("/study/{name}/figure.svg", get_segment(figure::study))
        .route("/study/{name}/query.csv", get_segment(download::query_csv))
        .route(
            "/study/{name}/query.json",
            get_segment(download::query_json),
        )
        .route("/job/{prefix}", get_segment(pages::job))
        .route("/job/{prefix}/history.svg", get_segment(figure::history))
        .route("/api/studies", get_query(api::studies))
        .route("/api/study/{name}", get_segment(api::study))
        .route("/api/job/{prefix}", get_segment(api::job))
        .route("/api/job/{prefix}/packing", get_segment(api::packing))
        .route("/assets/{*path}", get(asset))
        .route("/favicon.ico", get(|| async { StatusCode::NO_CONTENT }))
        .fallback(not_found)
        .layer(middleware::from_fn_with_state(app.clone(), guard))
        .with_state(app)
}

async fn not_found(State(app): State<Arc<App>>, req: Request) -> Response {
    let path = req.uri().path().to_string();
    let f = Fail::NotFound(format!(
        "no page at `{path}` (the pages: /, /study/NAME, /job/ID)"
    ));
    page_error(&f, &app.db_label)
}

/// An embedded asset by its exact name, with its entity tag (304 when it matches).
async fn asset(
    State(app): State<Arc<App>>,
    Path(path): Path<String>,
    headers: HeaderMap,
) -> Response {
    let Some(a) = assets::find(&path) else {
        let names: Vec<&str> = ASSETS.iter().map(|a| a.name).collect();
        let f = Fail::NotFound(format!(
            "no asset `{path}` (the assets: {})",
            names.join(", ")
        ));
        return page_error(&f, &app.db_label);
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
