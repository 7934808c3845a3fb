//! `fbpack`: the command-line tool. Glue only: parse flags, call the kernel and the
//! scheduler, print.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod pack;

/// Dense random packings of spheres and spherocylinders (force-biased algorithm), and
/// whole parameter studies of them.
#[derive(Parser)]
#[command(name = "fbpack", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Make one packing from flags and print phi, S, iterations and CPU time.
    Pack(pack::PackArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Pack(args) => pack::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
