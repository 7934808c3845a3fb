//! `fbpack.pack`: one packing, on the path of `fbpack pack` (the kernel's resolution of
//! the parameters, the scheduler's `prepare`, `drive` and `finish`), so that the packing
//! is bit-identical to the command's for the same parameters. The GIL is released while
//! the packer runs; after every chunk of iterations (about 0.1 s, the run loop's
//! `CHUNK_TARGET`) the hook takes it back for a moment to let Python handle signals
//! (Ctrl-C: `KeyboardInterrupt`) and to call the progress callback.

use std::ffi::CString;

use fbpack_format::PackingDoc;
use fbpack_kernel::param::eps_warning;
use fbpack_kernel::Packer;
use fbpack_scheduler::exec::run::{drive, finish, prepare, Ended, Failure, Next, Refused};
use pyo3::exceptions::{PyMemoryError, PyUserWarning};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;

use crate::document::Document;
use crate::errors::{value_err, NoPacking};
use crate::params::resolve_numbers;

/// Makes one packing, as `fbpack pack` with the same parameters does.
///
/// `settings`: the parameters by keyword (see `param_table`); `threads`: threads inside
/// each iteration (the packing is the same for any number); `sort_period`: `fbpack pack
/// --sort-period`; `check`: also check all N(N-1)/2 pairs for overlaps; `progress`: a
/// callable `progress(iteration, eta_nom, eta_act)` called after every chunk of
/// iterations (about ten times a second), or None.
#[pyfunction]
#[pyo3(signature = (settings, threads=1, sort_period=fbpack_kernel::fb::DEFAULT_SORT_PERIOD, check=false, progress=None))]
pub fn pack(
    py: Python<'_>,
    settings: &Bound<'_, PyDict>,
    threads: usize,
    sort_period: u64,
    check: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Document> {
    let r = resolve_numbers(settings)?;
    let scene = prepare(&r).map_err(|e| match e {
        Refused::Params(_) => value_err(&e),
        Refused::Memory(_) => PyMemoryError::new_err(e.to_string()),
    })?;
    if let Some(w) = eps_warning(r.eps) {
        let text = CString::new(w).expect("a warning has no NUL");
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 1)?;
    }
    let mut stopped_by: Option<PyErr> = None;
    let (packer, ended, cpu, wall) = py.detach(|| {
        let start = cpu_time::ProcessTime::now();
        let wall = std::time::Instant::now();
        let mut packer = Packer::new(scene, r.seed);
        packer.set_threads(threads.max(1));
        packer.set_sort_period(sort_period);
        let ended = drive(&mut packer, |_, pr| {
            Python::attach(|py| {
                let called = py.check_signals().and_then(|()| match &progress {
                    Some(f) => f
                        .call1(py, (pr.iteration, pr.eta_nom, pr.eta_act))
                        .map(drop),
                    None => Ok(()),
                });
                match called {
                    Ok(()) => Next::Continue,
                    Err(e) => {
                        stopped_by = Some(e);
                        Next::Stop
                    }
                }
            })
        });
        let cpu = start.elapsed().as_secs_f64();
        (packer, ended, cpu, wall.elapsed().as_secs_f64())
    });
    if let Some(e) = stopped_by {
        return Err(e);
    }
    let (outcome, iterations) = py.detach(|| {
        let outcome = finish(&packer, &ended, check);
        let iterations = match &ended {
            Ended::Finished(p) | Ended::Stopped(p) | Ended::NonFinite(p) => p.iteration,
        };
        (outcome, iterations)
    });
    drop(packer);
    let packing = match outcome {
        Ok(p) => p,
        Err(Failure::Unsound(why)) => {
            return Err(NoPacking::new_err(format!("overlap check failed: {why}")))
        }
        Err(why) => return Err(NoPacking::new_err(format!("no packing: {why}"))),
    };
    let info = json!({
        "params": r,
        "converged": true,
        "iterations": iterations,
        "contraction_iterations": packing.contraction_iterations,
        "phi_contraction": packing.phi_contraction,
        "cpu_seconds": cpu,
        "wall_seconds": wall,
        "threads": threads.max(1),
    });
    Ok(Document {
        doc: PackingDoc::from_packing(&packing).with_sizes(&r, &packing),
        source: "fbpack.pack".into(),
        stored_phi: false,
        info: Some(info.to_string()),
    })
}
