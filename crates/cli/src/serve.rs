//! `fbpack serve`: a live local web page of a results database (crate `fbpack-serve`,
//! which draws the study figures with `fbpack-plot`, as `fbpack plot` does).

use std::net::IpAddr;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use fbpack_serve::Options;

use crate::store_args::DbArg;

/// Flags of `fbpack serve`.
#[derive(Args, Debug)]
#[command(mut_arg("db", |a| a.help(
    "Database file. It is opened read-only and may be written by `fbpack run` workers \
     meanwhile; a missing file, a file that is not an fbpack database and a newer schema \
     are refused at start"
)))]
pub struct ServeArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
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
        db: a.db.path.clone(),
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
        a.db.path.display()
    );
    if !addr.ip().is_loopback() {
        eprintln!(
            "warning: listening on {addr} (--bind {}): the pages, with every study and packing \
             of {}, are reachable from other machines, without a password; the default \
             --bind 127.0.0.1 serves this machine only",
            a.bind,
            a.db.path.display()
        );
    }
    server.run()?;
    Ok(ExitCode::SUCCESS)
}
