//! The guard in front of every route: on a loopback address, a request whose `Host` is
//! not a loopback name of this server is refused (a page of another site reaching the
//! server through DNS rebinding); every answer gets the security headers, the content
//! security policy among them.

use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;

use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::Response;
use base64::Engine as _;
use sha2::{Digest, Sha256};

use crate::assets::IMPORT_MAP;
use crate::error::{page_error, Fail};
use crate::state::App;

/// The `Host` values taken on `addr`: its loopback names when it is a loopback address,
/// `None` (any) otherwise.
pub fn loopback_hosts(addr: SocketAddr) -> Option<Vec<String>> {
    addr.ip().is_loopback().then(|| {
        let p = addr.port();
        vec![
            format!("127.0.0.1:{p}"),
            format!("localhost:{p}"),
            format!("[::1]:{p}"),
            format!("{}:{p}", fmt_ip(addr.ip())),
        ]
    })
}

fn fmt_ip(ip: IpAddr) -> String {
    match ip {
        IpAddr::V4(v) => v.to_string(),
        IpAddr::V6(v) => format!("[{v}]"),
    }
}

/// The content security policy: this server's own files only, and the page's inline
/// import map by its hash.
pub fn csp() -> String {
    format!(
        "default-src 'self'; script-src 'self' 'sha256-{}'; img-src 'self' blob: data:; \
         style-src 'self'; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; \
         form-action 'self'",
        base64::engine::general_purpose::STANDARD.encode(Sha256::digest(IMPORT_MAP))
    )
}

/// Refuses a foreign `Host` on a loopback address and sets the security headers.
pub async fn guard(State(app): State<Arc<App>>, req: Request, next: Next) -> Response {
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
            let mut r = page_error(&f, &app.db_label);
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
