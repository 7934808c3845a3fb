//! Scheduler benchmarks (issue 3), printed as three figures:
//!
//! - `scheduler::overhead`: 1000 tiny jobs (N = 64 spheres) on one worker; the wall time
//!   of storing and running the study minus the kernel's own time (the jobs' recorded
//!   wall seconds), per job. Target ≤ 5 ms.
//! - `scheduler::scaling`: 20 equal jobs on 1 and on 2 workers; throughput ratio.
//!   Target ≥ 1.8 (needs 2 idle cores).
//! - `scheduler::status_query`: `status` and `query` on a database of 100 000 jobs
//!   (synthesised through the Store API: every job claimed and finished with a stored
//!   packing). Target < 200 ms each.
//!
//! `cargo bench -p fbpack-scheduler --bench scheduler`; set `FBPACK_BENCH_DB` to keep the
//! 100 000-job database at that path (scripts/bench-scheduler then times the CLI on it).

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use fbpack_kernel::{Packer, Params};
use fbpack_scheduler::exec::pool::{self, PoolOptions};
use fbpack_scheduler::storage::query::query;
use fbpack_scheduler::storage::store::{Finished, Store};
use fbpack_scheduler::study::sweep::{Param, Study};
use fbpack_stats::select::Selection;

fn run_study(db: &Path, text: &str, workers: usize) -> (Duration, f64, usize) {
    let t0 = Instant::now();
    let study = Study::parse(text, "bench.toml").unwrap();
    let jobs = study.expand().unwrap();
    let mut store = Store::open(db).unwrap();
    let id = store.sync_study(&study, &jobs).unwrap();
    let opts = PoolOptions {
        workers,
        ..PoolOptions::default()
    };
    let stop = AtomicBool::new(false);
    let summary = pool::run(&mut store, id, &opts, &stop, &mut |_| {}).unwrap();
    let total = t0.elapsed();
    assert_eq!(summary.finished as usize, jobs.len(), "{summary:?}");
    let rows = store
        .results(&Selection {
            study: Some(study.name.clone()),
            filters: vec![],
        })
        .unwrap();
    let kernel: f64 = rows.iter().map(|r| r.wall_seconds).sum();
    (total, kernel, jobs.len())
}

fn overhead(dir: &Path) {
    let text = "name = \"tiny\"\nn = 64\nn_tau = 100\nreplicas = 1000\n";
    let (total, kernel, n) = run_study(&dir.join("tiny.sqlite"), text, 1);
    let per_job = (total.as_secs_f64() - kernel) / n as f64 * 1e3;
    println!(
        "scheduler::overhead      {n} jobs, 1 worker: total {:.3} s, kernel {:.3} s, overhead {per_job:.3} ms/job (target <= 5)",
        total.as_secs_f64(),
        kernel
    );
}

fn scaling(dir: &Path) {
    let text = "name = \"equal\"\nn = 500\nn_tau = 20000\nreplicas = 20\n";
    let (t1, _, _) = run_study(&dir.join("w1.sqlite"), text, 1);
    let (t2, _, _) = run_study(&dir.join("w2.sqlite"), text, 2);
    println!(
        "scheduler::scaling       20 equal jobs: 1 worker {:.3} s, 2 workers {:.3} s, throughput ratio {:.3} (target >= 1.8; {} cores available)",
        t1.as_secs_f64(),
        t2.as_secs_f64(),
        t1.as_secs_f64() / t2.as_secs_f64(),
        pool::default_workers()
    );
}

fn status_query(db: &Path) {
    let _ = std::fs::remove_file(db);
    let t0 = Instant::now();
    let study = Study::parse("name = \"big\"\nn = 64\nn_tau = 100\nreplicas = 1000\n[grid]\ngamma1 = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6, 2.7, 2.8, 2.9, 3.0, 3.1, 3.2, 3.3, 3.4, 3.5, 3.6, 3.7, 3.8, 3.9, 4.0, 4.1, 4.2, 4.3, 4.4, 4.5, 4.6, 4.7, 4.8, 4.9]\neps_r = [0.0, 0.02]\n", "big.toml").unwrap();
    let jobs = study.expand().unwrap();
    assert_eq!(jobs.len(), 100_000);
    let mut store = Store::open(db).unwrap();
    let id = store.sync_study(&study, &jobs).unwrap();
    // one real packing, stored for every job (the store does not look inside it)
    let mut p = Params::monodisperse(64, 0.0);
    p.n_tau = 100.0;
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    packer.run_to_end();
    let mut packing = packer.packing().unwrap();
    let runner = store.register_runner("bench", std::process::id()).unwrap();
    let mut k = 0u64;
    while let Some(c) = store.claim(id, runner).unwrap() {
        k += 1;
        if k.is_multiple_of(20) {
            continue; // leave 5 % running
        }
        packing.phi = 0.6 + 1e-6 * (k % 1000) as f64;
        let f = Finished {
            packing: &packing,
            cpu_seconds: 0.01,
            wall_seconds: 0.01,
            attempts: c.attempt,
            host: "bench",
            started_at: 0.0,
        };
        store.finish(&c.job.id, runner, &f).unwrap();
    }
    let build = t0.elapsed();
    let time = |f: &mut dyn FnMut()| {
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            f();
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
        best
    };
    let store = Store::open_existing(db).unwrap();
    let st = time(&mut || {
        let s = store.status().unwrap();
        assert_eq!(s[0].total(), 100_000);
        let r = store.running_jobs().unwrap();
        assert_eq!(r.len(), 5000);
    });
    let sel = Selection {
        study: Some("big".into()),
        filters: vec![],
    };
    let q = time(&mut || {
        let t = query(&store, &sel, None).unwrap();
        assert_eq!(t.rows.len(), 100);
    });
    let sel2 = Selection {
        study: Some("big".into()),
        filters: vec!["eps_r=0.02".parse().unwrap()],
    };
    let q2 = time(&mut || {
        let t = query(&store, &sel2, Some(&[Param::Gamma1])).unwrap();
        assert_eq!(t.rows.len(), 50);
    });
    println!(
        "scheduler::status_query  100000 jobs (built in {:.1} s): status + running list {st:.1} ms, query (100 points) {q:.1} ms, query --where eps_r=0.02 --by gamma1 {q2:.1} ms (target < 200; best of 5, in process)",
        build.as_secs_f64()
    );
    // the runner stays registered with its 5000 running jobs for the CLI timing
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` passes nothing: run only on --bench
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let only = std::env::var("FBPACK_BENCH_ONLY").unwrap_or_default();
    if only.is_empty() || only == "overhead" {
        overhead(dir.path());
    }
    if only.is_empty() || only == "scaling" {
        scaling(dir.path());
    }
    if !(only.is_empty() || only == "status") {
        return;
    }
    let big = std::env::var_os("FBPACK_BENCH_DB")
        .map_or_else(|| dir.path().join("big.sqlite"), Into::into);
    status_query(Path::new(&big));
}
