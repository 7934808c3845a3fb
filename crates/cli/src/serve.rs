//! `fbpack serve`: a live local web page of a results database (crate `fbpack-serve`,
//! which draws the study figures with `fbpack-plot`, as `fbpack plot` does).

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use fbpack_serve::Options;

/// Flags of `fbpack serve`.
#[derive(Args, Debug)]
pub struct ServeArgs {
    /// Database file. It is opened read-only and may be written by `fbpack run` workers
    /// meanwhile; a missing file, a file that is not an fbpack database and a newer
    /// schema are refused at start.
    #[arg(long, default_value = "fbpack.sqlite")]
    pub db: PathBuf,
    /// Port to listen on; 0 takes any free port (the address is printed on start).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Address to listen on. The default serves this machine only. Any other address
    /// (e.g. 0.0.0.0 for every interface) makes every study and packing of the database
    /// readable from the network, without a password; serve says so on start.
    #[arg(long, default_value = "127.0.0.1", value_name = "IP")]
    pub bind: IpAddr,
}

/// Runs `fbpack serve`.
pub fn run(a: ServeArgs) -> Result<ExitCode> {
    let opts = Options {
        db: a.db.clone(),
        bind: a.bind,
        port: a.port,
    };
    let server = fbpack_serve::bind(&opts)?;
    let addr = server.local_addr();
    let open = if addr.ip().is_unspecified() {
        format!("http://127.0.0.1:{}/", addr.port())
    } else {
        format!("http://{addr}/")
    };
    println!(
        "fbpack serve: {open} (database {}, read-only; Ctrl-C stops)",
        a.db.display()
    );
    if !addr.ip().is_loopback() {
        eprintln!(
            "warning: listening on {addr} (--bind {}): the pages, with every study and packing \
             of {}, are reachable from other machines, without a password; the default \
             --bind 127.0.0.1 serves this machine only",
            a.bind,
            a.db.display()
        );
    }
    server.run()?;
    Ok(ExitCode::SUCCESS)
}
