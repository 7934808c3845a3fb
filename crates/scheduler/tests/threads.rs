//! Threads inside a job (`PoolOptions::threads_per_job`): the same study run with one
//! thread per job and with three gives bit-identical packings, and a job's CPU seconds
//! count its pool's threads (they are at least the one-thread job's, less noise).

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use fbpack_scheduler::exec::pool::{self, PoolOptions};
use fbpack_scheduler::storage::store::ResultRow;
use fbpack_scheduler::storage::store::Store;
use fbpack_scheduler::study::sweep::Study;
use fbpack_stats::select::Selection;

// Two mixtures (spheres with rods, and two kinds of rods); N = 300 splits into several chunks of
// the packer's neighbour list, so three threads really share the work.
const STUDY: &str = r#"
name = "threads"
description = "threads per job"
replicas = 1
n = 300
n_tau = 2000
[grid]
gamma1 = [0.0, 1.0]
gamma2 = [0.5]
"#;

fn run(threads_per_job: usize) -> (Vec<ResultRow>, Vec<Vec<u8>>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.sqlite");
    let study = Study::parse(STUDY, "threads.toml").unwrap();
    let jobs = study.expand().unwrap();
    let mut store = Store::open(&path).unwrap();
    let id = store.sync_study(&study, &jobs).unwrap();
    let opts = PoolOptions {
        workers: 1,
        checkpoint_every: Duration::from_secs(3600),
        threads_per_job,
        ..PoolOptions::default()
    };
    let summary = pool::run(&mut store, id, &opts, &AtomicBool::new(false), &mut |_| {}).unwrap();
    assert_eq!(summary.finished as usize, jobs.len(), "every job finishes");
    let mut rows = store
        .results(&Selection {
            study: Some("threads".into()),
            filters: vec![],
        })
        .unwrap();
    rows.sort_by(|a, b| a.id.cmp(&b.id));
    let packings = rows
        .iter()
        .map(|r| serde_json::to_vec(&store.packing(&r.id).unwrap()).unwrap())
        .collect();
    (rows, packings)
}

#[test]
fn threads_per_job_change_no_bit_and_count_every_threads_cpu_time() {
    let (one, one_packings) = run(1);
    let (three, three_packings) = run(3);
    assert_eq!(one.len(), 2);
    assert_eq!(one.len(), three.len());
    for ((a, b), (pa, pb)) in one
        .iter()
        .zip(&three)
        .zip(one_packings.iter().zip(&three_packings))
    {
        assert_eq!(a.id, b.id);
        assert_eq!(a.phi.to_bits(), b.phi.to_bits(), "phi of {}", a.id);
        assert_eq!(a.iterations, b.iterations, "iterations of {}", a.id);
        assert_eq!(pa, pb, "the packing of {} changed with 3 threads", a.id);
        assert!(b.cpu_seconds > 0.0 && b.cpu_seconds.is_finite());
    }
    // The work is the same; spread over three threads it cannot cost much less CPU time
    // than on one (the worker thread alone would be a fraction of it).
    let cpu = |rows: &[ResultRow]| rows.iter().map(|r| r.cpu_seconds).sum::<f64>();
    assert!(
        cpu(&three) >= 0.5 * cpu(&one),
        "3 threads: {} CPU s against {} on one",
        cpu(&three),
        cpu(&one)
    );
}
