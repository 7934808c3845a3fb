//! The worker pool: a bounded set of worker threads fed by one coordinator.
//!
//! The coordinator (the calling thread) owns the [`Store`]: it claims a job only when a
//! worker is idle (so nothing claimed ever waits in a queue), hands it over a channel,
//! and writes every checkpoint, result, failure and heartbeat the workers report. The
//! workers never touch the database. Each worker steps its packer in chunks of about
//! [`crate::exec::run::CHUNK_TARGET`] (the run loop of [`crate::exec::run`]), checkpoints every `checkpoint_every`, and on a stop request
//! snapshots its job and gives it back.
//!
//! Determinism: a job starts from `Packer::new(scene, seed)` or resumes from its stored
//! snapshot with `Packer::from_snapshot`; the kernel makes both continue to the same bits,
//! so results do not depend on the number of workers or on interruptions.

use std::collections::HashMap;
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use crossbeam_channel::{unbounded, Receiver, RecvTimeoutError, Sender};
use fbpack_kernel::{Packer, Packing, Snapshot};

use crate::exec::run::{drive, finish, prepare, Ended, Next};
use crate::storage::store::{host_name, Checkpoint, Claim, Finished, Store, StoreError};
use crate::study::job::JobSpec;

/// How the pool runs.
#[derive(Clone, Debug)]
pub struct PoolOptions {
    /// Worker threads (at least 1).
    pub workers: usize,
    /// A running job saves its snapshot this often.
    pub checkpoint_every: Duration,
    /// The runner's heartbeat and progress are written this often.
    pub heartbeat_every: Duration,
    /// Another host's runner whose heartbeat is older than this is taken for dead.
    pub stale_after: Duration,
    /// When fewer jobs run than there are workers (the tail of a study), a job uses the
    /// idle workers' share of threads inside its iterations. Results are bit-identical
    /// for any number of threads (`Packer::set_threads`). Off by default: the job's CPU
    /// seconds are measured on its own thread and would undercount; the speedup is
    /// 1.4–1.5× for γ = 80 on 2 threads, none for short rods (docs/PERFORMANCE.md).
    pub tail_threads: bool,
    /// Threads inside each job (1: none; default 1). A job with more runs its iterations
    /// on a rayon pool of its own, and its CPU seconds are the sum over that pool's
    /// threads and the worker's, so they stay comparable with one-thread jobs. Results
    /// are bit-identical for any number. Takes the place of `tail_threads` when above 1.
    pub threads_per_job: usize,
    /// Also check every finished packing over all N(N−1)/2 pairs (O(N²)), besides the
    /// neighbour-list check every packing gets. Always on in debug builds.
    pub all_pairs_check: bool,
}

/// A running job whose runner has not reported for this long is taken to be dead, and
/// its job is requeued (from its last checkpoint).
pub const STALE_AFTER: Duration = Duration::from_secs(120);

impl Default for PoolOptions {
    fn default() -> Self {
        PoolOptions {
            workers: default_workers(),
            checkpoint_every: Duration::from_secs(30),
            heartbeat_every: Duration::from_secs(2),
            stale_after: STALE_AFTER,
            tail_threads: false,
            threads_per_job: 1,
            all_pairs_check: false,
        }
    }
}

/// The number of available cores (1 if unknown).
pub fn default_workers() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// What the pool reports as it goes (the CLI draws its progress bar from these).
#[derive(Clone, Debug)]
pub enum Event {
    /// A job was claimed and handed to a worker.
    Started {
        /// The job.
        job: JobSpec,
        /// Claim number (1 for the first).
        attempt: u32,
        /// Iteration of the checkpoint it resumes from.
        resumed_from: Option<u64>,
    },
    /// A job finished and its result was stored.
    Finished {
        /// The job.
        job: JobSpec,
        /// Packing fraction.
        phi: f64,
        /// Nematic order (rods).
        nematic_s: Option<f64>,
        /// CPU seconds over all attempts.
        cpu_seconds: f64,
    },
    /// A job failed; its message was stored.
    Failed {
        /// The job.
        job: JobSpec,
        /// The message.
        error: String,
    },
    /// A job was given back after a stop request, with its snapshot.
    Released {
        /// The job.
        job: JobSpec,
        /// Iteration of the snapshot.
        iteration: u64,
    },
    /// Another runner took the job over (this one was taken for dead); nothing stored.
    Lost {
        /// The job.
        job: JobSpec,
    },
}

/// What a pool run did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Jobs finished by this run.
    pub finished: u64,
    /// Jobs failed in this run.
    pub failed: u64,
    /// Jobs given back after a stop request.
    pub released: u64,
    /// Whether it stopped on request (before the study was done).
    pub stopped: bool,
}

enum Msg {
    Progress {
        id: String,
        iteration: u64,
        eta_act: f64,
    },
    Checkpoint {
        id: String,
        cp: Checkpoint,
        /// Seconds the worker spent taking and encoding the snapshot.
        encode_seconds: f64,
    },
    Finished {
        id: String,
        packing: Box<Packing>,
        cpu: f64,
        wall: f64,
        analysis: Option<Box<crate::storage::analyses::StoredAnalysis>>,
    },
    Failed {
        id: String,
        error: String,
    },
    Stopped {
        id: String,
        cp: Option<Checkpoint>,
    },
}

struct Running {
    claim: Claim,
    iteration: u64,
    eta_act: f64,
    /// Checkpoints saved in this run of the job, and their wall seconds (the worker's
    /// snapshot and encoding, and the store's write), logged when it finishes.
    checkpoints: u32,
    checkpoint_seconds: f64,
}

/// Runs the pending jobs of a study until none is left, or until `stop` is set (then
/// every running job is checkpointed and given back). Registers a runner for the
/// duration; requeues the jobs of dead runners first.
pub fn run(
    store: &mut Store,
    study: i64,
    opts: &PoolOptions,
    stop: &AtomicBool,
    on_event: &mut dyn FnMut(Event),
) -> Result<Summary, StoreError> {
    let host = host_name();
    let runner = store.register_runner(&host, std::process::id())?;
    let span = tracing::info_span!("study", study, runner, workers = opts.workers.max(1));
    let _entered = span.enter();
    tracing::info!(host = %host, pid = std::process::id(), "runner registered");
    let requeued = store.reclaim_stale(Some(runner), opts.stale_after.as_secs_f64())?;
    if requeued > 0 {
        tracing::info!(requeued, "jobs of dead runners requeued");
    }
    let abort = AtomicBool::new(false);
    let workers = opts.workers.max(1);
    let busy = AtomicUsize::new(0);
    let tail = Tail {
        workers,
        busy: &busy,
        enabled: opts.tail_threads,
        per_job: opts.threads_per_job.max(1),
    };
    let result = std::thread::scope(|s| {
        let (job_tx, job_rx) = unbounded::<Claim>();
        let (msg_tx, msg_rx) = unbounded::<Msg>();
        for k in 0..workers {
            let job_rx = job_rx.clone();
            let msg_tx = msg_tx.clone();
            let (stop, abort) = (&*stop, &abort);
            let every = opts.checkpoint_every;
            let all_pairs = opts.all_pairs_check || cfg!(debug_assertions);
            std::thread::Builder::new()
                .name(format!("fbpack-worker-{k}"))
                .spawn_scoped(s, move || {
                    worker(job_rx, msg_tx, stop, abort, every, tail, all_pairs)
                })
                .expect("spawning a worker thread");
        }
        drop(msg_tx);
        let mut c = Coordinator {
            store,
            study,
            runner,
            host: &host,
            opts,
            stop,
            on_event,
            running: HashMap::new(),
            summary: Summary::default(),
        };
        let r = c.coordinate(workers, &job_tx, &msg_rx);
        if r.is_err() {
            abort.store(true, Ordering::SeqCst);
            // let the workers give their jobs back (best effort: the store may be the problem)
            drop(job_tx);
            while let Ok(msg) = msg_rx.recv() {
                if let Msg::Stopped { id, cp } = msg {
                    let _ = c.store.release(&id, runner, cp.as_ref());
                }
            }
        }
        r.map(|()| c.summary)
    });
    let removed = store.remove_runner(runner);
    let summary = result?;
    removed?;
    Ok(summary)
}

struct Coordinator<'a, 'e> {
    store: &'a mut Store,
    study: i64,
    runner: i64,
    host: &'a str,
    opts: &'a PoolOptions,
    stop: &'a AtomicBool,
    on_event: &'a mut (dyn FnMut(Event) + 'e),
    running: HashMap<String, Running>,
    summary: Summary,
}

impl Coordinator<'_, '_> {
    fn coordinate(
        &mut self,
        workers: usize,
        job_tx: &Sender<Claim>,
        msg_rx: &Receiver<Msg>,
    ) -> Result<(), StoreError> {
        let mut exhausted = false;
        let mut last_beat = Instant::now();
        let mut last_reclaim = Instant::now();
        loop {
            let stopping = self.stop.load(Ordering::SeqCst);
            if stopping {
                self.summary.stopped = true;
            }
            while !stopping && !exhausted && self.running.len() < workers {
                match self.store.claim(self.study, self.runner)? {
                    Some(claim) => {
                        tracing::info!(
                            job = claim.job.short_id(),
                            attempt = claim.attempt,
                            resumed_from = claim.checkpoint.as_ref().map(|c| c.iteration),
                            "job started"
                        );
                        (self.on_event)(Event::Started {
                            job: claim.job.clone(),
                            attempt: claim.attempt,
                            resumed_from: claim.checkpoint.as_ref().map(|c| c.iteration),
                        });
                        let id = claim.job.id.clone();
                        let iteration = claim.checkpoint.as_ref().map_or(0, |c| c.iteration);
                        self.running.insert(
                            id,
                            Running {
                                claim: claim.clone(),
                                iteration,
                                eta_act: 0.0,
                                checkpoints: 0,
                                checkpoint_seconds: 0.0,
                            },
                        );
                        job_tx.send(claim).expect("workers outlive the coordinator");
                    }
                    None => exhausted = true,
                }
            }
            if self.running.is_empty() {
                return Ok(());
            }
            match msg_rx.recv_timeout(self.opts.heartbeat_every.min(Duration::from_millis(500))) {
                Ok(msg) => {
                    if self.handle(msg)? {
                        exhausted = false;
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => {
                    unreachable!("the coordinator holds the workers' channel open")
                }
            }
            if last_beat.elapsed() >= self.opts.heartbeat_every {
                let progress: Vec<(String, u64, f64)> = self
                    .running
                    .iter()
                    .map(|(id, r)| (id.clone(), r.iteration, r.eta_act))
                    .collect();
                self.store.heartbeat(self.runner, &progress)?;
                last_beat = Instant::now();
                exhausted = false;
            }
            if last_reclaim.elapsed() >= 5 * self.opts.heartbeat_every {
                let requeued = self
                    .store
                    .reclaim_stale(Some(self.runner), self.opts.stale_after.as_secs_f64())?;
                if requeued > 0 {
                    tracing::info!(requeued, "jobs of dead runners requeued");
                }
                last_reclaim = Instant::now();
            }
        }
    }

    /// Handles one worker message; returns whether a worker became idle.
    fn handle(&mut self, msg: Msg) -> Result<bool, StoreError> {
        match msg {
            Msg::Progress {
                id,
                iteration,
                eta_act,
            } => {
                if let Some(r) = self.running.get_mut(&id) {
                    r.iteration = iteration;
                    r.eta_act = eta_act;
                }
                Ok(false)
            }
            Msg::Checkpoint {
                id,
                cp,
                encode_seconds,
            } => {
                let t = Instant::now();
                self.store.save_checkpoint(&id, self.runner, &cp)?;
                let write_seconds = t.elapsed().as_secs_f64();
                if let Some(r) = self.running.get_mut(&id) {
                    r.iteration = cp.iteration;
                    r.checkpoints += 1;
                    r.checkpoint_seconds += encode_seconds + write_seconds;
                }
                tracing::debug!(
                    job = &id[..12],
                    iteration = cp.iteration,
                    bytes = cp.snapshot.len(),
                    encode_seconds,
                    write_seconds,
                    "checkpoint saved"
                );
                Ok(false)
            }
            Msg::Finished {
                id,
                packing,
                cpu,
                wall,
                analysis,
            } => {
                let r = self.running.remove(&id).expect("a running job");
                let f = Finished {
                    packing: &packing,
                    cpu_seconds: cpu,
                    wall_seconds: wall,
                    attempts: r.claim.attempt,
                    host: self.host,
                    started_at: r.claim.started_at,
                };
                if self.store.finish(&id, self.runner, &f)? {
                    tracing::info!(
                        job = &id[..12],
                        phi = packing.phi,
                        iterations = packing.iterations,
                        cpu_seconds = cpu,
                        wall_seconds = wall,
                        checkpoints = r.checkpoints,
                        checkpoint_seconds = r.checkpoint_seconds,
                        "job finished"
                    );
                    if let Some(a) = &analysis {
                        self.store.put_analysis(&id, a)?;
                    }
                    self.summary.finished += 1;
                    (self.on_event)(Event::Finished {
                        job: r.claim.job,
                        phi: packing.phi,
                        nematic_s: packing.nematic_s,
                        cpu_seconds: cpu,
                    });
                } else {
                    tracing::warn!(job = &id[..12], "job lost: another runner holds it now");
                    (self.on_event)(Event::Lost { job: r.claim.job });
                }
                Ok(true)
            }
            Msg::Failed { id, error } => {
                let r = self.running.remove(&id).expect("a running job");
                if self.store.fail(&id, self.runner, &error)? {
                    tracing::warn!(job = &id[..12], error = %error, "job failed");
                    self.summary.failed += 1;
                    (self.on_event)(Event::Failed {
                        job: r.claim.job,
                        error,
                    });
                } else {
                    (self.on_event)(Event::Lost { job: r.claim.job });
                }
                Ok(true)
            }
            Msg::Stopped { id, cp } => {
                let r = self.running.remove(&id).expect("a running job");
                self.store.release(&id, self.runner, cp.as_ref())?;
                self.summary.released += 1;
                let iteration = cp.as_ref().map_or(0, |c| c.iteration);
                tracing::info!(job = &id[..12], iteration, "job stopped and given back");
                (self.on_event)(Event::Released {
                    job: r.claim.job,
                    iteration,
                });
                Ok(true)
            }
        }
    }
}

/// How many threads a job may use inside its iterations: the workers' share of the
/// running jobs (all of them for the last job of a study).
#[derive(Clone, Copy)]
struct Tail<'a> {
    workers: usize,
    busy: &'a AtomicUsize,
    enabled: bool,
    /// [`PoolOptions::threads_per_job`].
    per_job: usize,
}

impl Tail<'_> {
    fn threads(&self) -> usize {
        if !self.enabled {
            return 1;
        }
        (self.workers / self.busy.load(Ordering::Relaxed).max(1)).max(1)
    }
}

fn worker(
    jobs: Receiver<Claim>,
    msgs: Sender<Msg>,
    stop: &AtomicBool,
    abort: &AtomicBool,
    every: Duration,
    tail: Tail,
    all_pairs: bool,
) {
    for claim in jobs {
        tail.busy.fetch_add(1, Ordering::SeqCst);
        let id = claim.job.id.clone();
        let stopped = || stop.load(Ordering::SeqCst) || abort.load(Ordering::SeqCst);
        let msg = std::panic::catch_unwind(AssertUnwindSafe(|| {
            run_job(&claim, &msgs, &stopped, every, tail, all_pairs)
        }))
        .unwrap_or_else(|payload| Msg::Failed {
            id,
            error: format!("panicked: {}", panic_message(&*payload)),
        });
        tail.busy.fetch_sub(1, Ordering::SeqCst);
        if msgs.send(msg).is_err() {
            return;
        }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(a panic without a message)".into()
    }
}

fn encode(snap: &Snapshot) -> Vec<u8> {
    crate::storage::blob::encode_snapshot(snap)
}

/// Runs one job to its end, a stop, or a failure; the returned message is the last the
/// coordinator gets about it.
fn run_job(
    claim: &Claim,
    msgs: &Sender<Msg>,
    stopped: &dyn Fn() -> bool,
    every: Duration,
    tail: Tail,
    all_pairs: bool,
) -> Msg {
    let id = claim.job.id.clone();
    let params = &claim.job.params;
    let fail = |error: String| Msg::Failed {
        id: id.clone(),
        error,
    };
    let scene = match prepare(params) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    let resumed = claim.checkpoint.as_ref().and_then(|cp| {
        let snap: Snapshot = crate::storage::blob::decode_snapshot(&cp.snapshot).ok()?;
        if snap.seed != params.seed {
            return None;
        }
        let packer = Packer::from_snapshot(scene.clone(), &snap).ok()?;
        Some((packer, cp.cpu_seconds, cp.wall_seconds))
    });
    // an unreadable checkpoint is dropped: the run from the seed reaches the same bits
    let (mut packer, base_cpu, base_wall) =
        resumed.unwrap_or_else(|| (Packer::new(scene, params.seed), 0.0, 0.0));
    // threads per job: a pool of the job's own, whose threads' CPU time is counted
    let own = (tail.per_job > 1)
        .then(|| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(tail.per_job)
                .thread_name(|k| format!("fbpack-job-{k}"))
                .build()
                .ok()
        })
        .flatten()
        .map(std::sync::Arc::new);
    let pool_cpu = || -> f64 {
        own.as_ref().map_or(0.0, |p| {
            p.broadcast(|_| cpu_time::ThreadTime::now().as_duration().as_secs_f64())
                .iter()
                .sum()
        })
    };
    if let Some(p) = &own {
        packer.set_thread_pool(p.clone());
    }
    let pool0 = pool_cpu();
    let cpu0 = cpu_time::ThreadTime::now();
    let wall0 = Instant::now();
    let cpu = || base_cpu + cpu0.elapsed().as_secs_f64() + (pool_cpu() - pool0);
    let wall = || base_wall + wall0.elapsed().as_secs_f64();
    let checkpoint = |packer: &Packer| {
        let snap = packer.snapshot();
        Checkpoint {
            iteration: snap.iteration,
            snapshot: encode(&snap),
            cpu_seconds: cpu(),
            wall_seconds: wall(),
        }
    };
    let mut last_cp = Instant::now();
    let mut last_report = Instant::now();
    if own.is_none() {
        packer.set_threads(tail.threads());
    }
    let ended = drive(&mut packer, |packer, pr| {
        if stopped() {
            return Next::Stop;
        }
        if last_cp.elapsed() >= every {
            let t = Instant::now();
            let cp = checkpoint(packer);
            let _ = msgs.send(Msg::Checkpoint {
                id: id.clone(),
                cp,
                encode_seconds: t.elapsed().as_secs_f64(),
            });
            last_cp = Instant::now();
        }
        if last_report.elapsed() >= Duration::from_millis(500) {
            let _ = msgs.send(Msg::Progress {
                id: id.clone(),
                iteration: pr.iteration,
                eta_act: pr.eta_act,
            });
            last_report = Instant::now();
        }
        if own.is_none() {
            packer.set_threads(tail.threads());
        }
        Next::Continue
    });
    if let Ended::Stopped(_) = ended {
        return Msg::Stopped {
            id: id.clone(),
            cp: Some(checkpoint(&packer)),
        };
    }
    let packing = match finish(&packer, &ended, all_pairs) {
        Ok(p) => p,
        Err(why) => return fail(why.to_string()),
    };
    // the job's CPU seconds end here; the analysis (docs/ANALYSIS.md: a few per cent of
    // the packing's time) is timed on its own
    let (cpu, wall) = (cpu(), wall());
    // a failure of the analysis never costs the packing: `fbpack analyze --db` retries it
    let analysis = std::panic::catch_unwind(AssertUnwindSafe(|| {
        Box::new(crate::storage::analyses::analyse(&packing))
    }))
    .ok();
    Msg::Finished {
        id,
        packing: Box::new(packing),
        cpu,
        wall,
        analysis,
    }
}
