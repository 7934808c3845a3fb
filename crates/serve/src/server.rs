//! Starting and stopping: [`bind`] opens the database and the socket, [`Server::run`]
//! serves until Ctrl-C or SIGTERM.

use std::collections::HashMap;
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use fbpack_scheduler::storage::store::Store;

use crate::assets::etags;
use crate::guard::{csp, loopback_hosts};
use crate::router::router;
use crate::state::App;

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
pub fn bind(opts: &Options) -> Result<Server> {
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
    Ok(Server {
        listener,
        app: Arc::new(App {
            db_label: opts.db.display().to_string(),
            db: opts.db.clone(),
            pool: Mutex::new(vec![store]),
            figure_cache: Mutex::new(HashMap::new()),
            kinds_cache: Mutex::new(HashMap::new()),
            estimate: Mutex::new(None),
            hosts: loopback_hosts(addr),
            etags: etags(),
            csp: csp(),
        }),
    })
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
