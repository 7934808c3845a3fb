//! Logging: `tracing` events of the library crates (study, job, checkpoint, retry, merge)
//! on stderr, filtered by `RUST_LOG` or `-v`/`-vv`, written around the progress bar so
//! that neither garbles the other.

use std::io::Write;
use std::sync::Mutex;

use indicatif::ProgressBar;
use tracing_subscriber::fmt::MakeWriter;
use tracing_subscriber::EnvFilter;

/// The progress bar being drawn, if any: log lines are printed above it.
static BAR: Mutex<Option<ProgressBar>> = Mutex::new(None);

/// Makes log lines print above `bar` while it is drawn (`None`: no bar).
pub fn set_bar(bar: Option<&ProgressBar>) {
    *BAR.lock().unwrap_or_else(|e| e.into_inner()) = bar.cloned();
}

/// One log event, buffered and written whole to stderr when dropped.
pub struct Line(Vec<u8>);

impl Write for Line {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Drop for Line {
    fn drop(&mut self) {
        let bytes = std::mem::take(&mut self.0);
        let write = || {
            let _ = std::io::stderr().lock().write_all(&bytes);
        };
        match BAR.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
            Some(bar) if !bar.is_hidden() => bar.suspend(write),
            _ => write(),
        }
    }
}

/// The writer of the log subscriber.
pub struct Stderr;

impl<'a> MakeWriter<'a> for Stderr {
    type Writer = Line;
    fn make_writer(&'a self) -> Line {
        Line(Vec::with_capacity(160))
    }
}

/// Sets up the log subscriber: `RUST_LOG` if set (for example `RUST_LOG=info` or
/// `RUST_LOG=fbpack_scheduler=debug`), else `warn`, `info` or `debug` for 0, 1 or 2+
/// `-v`.
pub fn init(verbose: u8) {
    let default = match verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = match std::env::var("RUST_LOG") {
        Ok(v) if !v.trim().is_empty() && verbose == 0 => EnvFilter::new(v),
        _ => EnvFilter::new(default),
    };
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(Stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_target(false)
        .try_init();
}
