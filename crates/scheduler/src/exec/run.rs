//! One packing from parameters to a checked result: the run loop that `fbpack pack` and
//! every worker of the pool use.
//!
//! [`prepare`] validates the parameters and checks the machine's memory; [`drive`] steps
//! a packer in chunks of about [`CHUNK_TARGET`] until it finishes, a non-finite density
//! appears, or the caller asks it to stop (its hook sees every chunk: progress lines,
//! checkpoints); [`finish`] applies the contraction rule and the overlap guard.

use std::time::{Duration, Instant};

use fbpack_kernel::check::{verify, Unsound};
use fbpack_kernel::param::{ParamError, Resolved};
use fbpack_kernel::{NotPacked, Packer, Packing, Progress, RunState, Scene};
use thiserror::Error;

use crate::exec::memory::{check_machine, MemoryError};

/// Wall time one `Packer::step` call aims at: long enough that the loop's overhead does
/// not count, short enough that a stop request or a checkpoint waits at most about this.
pub const CHUNK_TARGET: Duration = Duration::from_millis(100);

/// Why a run does not start.
#[derive(Debug, Error)]
pub enum Refused {
    /// The parameters are refused by the kernel (the refusal is in the message, not a
    /// chained source, which would print it twice).
    #[error("invalid parameters: {0}")]
    Params(ParamError),
    /// The scene would not fit this machine's memory.
    #[error(transparent)]
    Memory(#[from] MemoryError),
}

/// The validated scene of these parameters, if this machine's memory holds it.
pub fn prepare(params: &Resolved) -> Result<Scene, Refused> {
    let scene = params.scene().map_err(Refused::Params)?;
    check_machine(&scene)?;
    Ok(scene)
}

/// How [`drive`] ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ended {
    /// The packer finished (converged, or reached its iteration limit): see [`finish`].
    Finished(Progress),
    /// The caller's hook asked to stop; the packer can be snapshotted and resumed.
    Stopped(Progress),
    /// A density became NaN or infinite.
    NonFinite(Progress),
}

/// What the hook of [`drive`] tells it after a chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// Go on.
    Continue,
    /// Stop now (the packer is between iterations).
    Stop,
}

/// Steps `packer` until it finishes, in chunks adapted to take about [`CHUNK_TARGET`];
/// after every unfinished chunk `hook` sees the packer and its progress.
pub fn drive(packer: &mut Packer, mut hook: impl FnMut(&mut Packer, &Progress) -> Next) -> Ended {
    let mut chunk: u64 = 16;
    loop {
        let t = Instant::now();
        let pr = packer.step(chunk);
        let dt = t.elapsed();
        if dt < CHUNK_TARGET / 2 {
            chunk = (chunk * 2).min(1 << 20);
        } else if dt > CHUNK_TARGET * 2 {
            chunk = (chunk / 2).max(1);
        }
        if !(pr.eta_act.is_finite() && pr.eta_nom.is_finite()) {
            return Ended::NonFinite(pr);
        }
        if pr.state.is_finished() {
            return Ended::Finished(pr);
        }
        if hook(packer, &pr) == Next::Stop {
            return Ended::Stopped(pr);
        }
    }
}

/// Why a finished run has no packing to report.
#[derive(Debug, Clone, Error)]
pub enum Failure {
    /// The iteration limit came first.
    #[error(
        "reached the iteration limit (max_iter = {max_iter}) before converging, at eta_nom = {}, eta_act = {}",
        progress.eta_nom, progress.eta_act
    )]
    IterationLimit {
        /// The limit.
        max_iter: u64,
        /// Where the run stood.
        progress: Progress,
    },
    /// A density became NaN or infinite.
    #[error(
        "non-finite density at iteration {}: eta_nom = {}, eta_act = {}",
        progress.iteration, progress.eta_nom, progress.eta_act
    )]
    NonFinite {
        /// Where the run stood.
        progress: Progress,
    },
    /// The packer ended without a packing in some other state.
    #[error("the packer stopped in state {state:?} without a packing")]
    NoPacking {
        /// Its state.
        state: RunState,
    },
    /// It converged without contracting: nothing was packed (docs/PARAMETERS.md).
    #[error("{0}")]
    NotPacked(NotPacked),
    /// The packing failed the overlap guard.
    #[error("{0}")]
    Unsound(Unsound),
}

/// The checked packing of a finished run: the contraction rule ([`Packer::packed`]) and
/// the overlap guard ([`verify`]; over all pairs as well with `all_pairs`).
pub fn finish(packer: &Packer, ended: &Ended, all_pairs: bool) -> Result<Packing, Failure> {
    let progress = match ended {
        Ended::Finished(p) => p,
        Ended::NonFinite(p) => return Err(Failure::NonFinite { progress: *p }),
        Ended::Stopped(p) => return Err(Failure::NoPacking { state: p.state }),
    };
    if progress.state == RunState::IterationLimit {
        return Err(Failure::IterationLimit {
            max_iter: packer.scene().params().max_iter,
            progress: *progress,
        });
    }
    let packing = match packer.packed() {
        None => {
            return Err(Failure::NoPacking {
                state: progress.state,
            })
        }
        Some(Err(why)) => return Err(Failure::NotPacked(why)),
        Some(Ok(p)) => p,
    };
    verify(&packing, all_pairs).map_err(Failure::Unsound)?;
    Ok(packing)
}
