//! Shards and their merge, without Slurm: a study split into shards, each run by the
//! ordinary pool, merged into the main database, must equal a local run bit for bit;
//! merging again must change nothing; a stopped worker's checkpoint must reach the main
//! database and let the next submission finish the job to the same bits.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use fbpack_scheduler::exec::pool::{self, Event, PoolOptions};
use fbpack_scheduler::storage::shard::{self, merge_shard, Submission};
use fbpack_scheduler::storage::store::JobStatus;
use fbpack_scheduler::storage::store::Store;
use fbpack_scheduler::study::job::JobSpec;
use fbpack_scheduler::study::sweep::Study;
use fbpack_stats::select::Selection;

#[macro_use]
#[path = "../../../tests/common/sweep.rs"]
mod sweep;

const TINY: &str = gamma1_sweep!(
    "tiny",
    "shard tests",
    replicas = 2,
    n = 100,
    n_tau = 1000,
    gamma1 = "[0.0, 0.4, 1.0]"
);

fn opts() -> PoolOptions {
    PoolOptions {
        workers: 1,
        checkpoint_every: Duration::from_secs(3600),
        ..PoolOptions::default()
    }
}

fn study(text: &str) -> (Study, Vec<JobSpec>) {
    let s = Study::parse(text, "t.toml").unwrap();
    let jobs = s.expand().unwrap();
    (s, jobs)
}

/// Runs a study's pending jobs in `path` with the pool; returns the pool's events.
fn run_pool(path: &Path, name: &str, stop: &AtomicBool, stop_at_start: bool) -> Vec<Event> {
    let mut store = Store::open(path).unwrap();
    let id = store.study_id(name).unwrap();
    let mut events = Vec::new();
    pool::run(&mut store, id, &opts(), stop, &mut |e| {
        if stop_at_start && matches!(e, Event::Started { .. }) {
            stop.store(true, Ordering::SeqCst);
        }
        events.push(e);
    })
    .unwrap();
    events
}

fn local_run(dir: &Path, text: &str) -> Store {
    let (st, jobs) = study(text);
    let path = dir.join("local.sqlite");
    let mut s = Store::open(&path).unwrap();
    s.sync_study(&st, &jobs).unwrap();
    run_pool(&path, &st.name, &AtomicBool::new(false), false);
    Store::open(&path).unwrap()
}

/// Everything merge may write, as text (floats and blobs exactly).
fn dump(path: &Path) -> String {
    let c = rusqlite::Connection::open(path).unwrap();
    let mut out = String::new();
    for sql in [
        "SELECT j.id, r.* FROM results r JOIN jobs j ON j.key = r.job_key ORDER BY j.id",
        "SELECT j.id, hex(p.packing) FROM packings p JOIN jobs j ON j.key = p.job_key ORDER BY j.id",
        "SELECT j.id, h.* FROM histories h JOIN jobs j ON j.key = h.job_key ORDER BY j.id, h.idx",
        "SELECT j.id, c.iteration, hex(c.snapshot), c.cpu_seconds, c.wall_seconds, c.saved_at FROM checkpoints c JOIN jobs j ON j.key = c.job_key ORDER BY j.id",
        "SELECT id, status, attempts, last_error, first_started_at FROM jobs ORDER BY id",
    ] {
        let mut st = c.prepare(sql).unwrap();
        let n = st.column_count();
        let mut rows = st.query([]).unwrap();
        while let Some(r) = rows.next().unwrap() {
            for k in 0..n {
                let v: rusqlite::types::Value = r.get(k).unwrap();
                out.push_str(&format!("{v:?}|"));
            }
            out.push('\n');
        }
        out.push_str("--\n");
    }
    out
}

/// φ, S and iterations of every result, and every packing, as exact text.
fn results(store: &Store, name: &str) -> Vec<String> {
    let sel = Selection {
        study: Some(name.into()),
        filters: vec![],
    };
    store
        .results(&sel)
        .unwrap()
        .iter()
        .map(|r| {
            format!(
                "{} {:?} {:?} {} {:?}",
                r.id,
                r.phi.to_bits(),
                r.nematic_s.map(f64::to_bits),
                r.iterations,
                store.packing(&r.id).unwrap()
            )
        })
        .collect()
}

#[test]
fn split_deals_every_job_once_and_balances_the_cost() {
    let (_, jobs) = study(TINY);
    for tasks in [1, 2, 4, 6, 50] {
        let groups = shard::split(&jobs, tasks);
        assert_eq!(groups.len(), tasks.min(jobs.len()));
        let mut ids: Vec<&str> = groups.iter().flatten().map(|j| j.id.as_str()).collect();
        ids.sort();
        let mut want: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
        want.sort();
        assert_eq!(ids, want, "{tasks} tasks");
        // greedy longest-first: no task exceeds the least loaded by more than the costliest job
        let costs: Vec<f64> = groups
            .iter()
            .map(|g| g.iter().map(|j| j.params.cost()).sum())
            .collect();
        let max_job = jobs.iter().map(|j| j.params.cost()).fold(0.0, f64::max);
        let (lo, hi) = costs
            .iter()
            .fold((f64::MAX, 0.0f64), |(l, h), &c| (l.min(c), h.max(c)));
        assert!(hi - lo <= max_job, "{tasks} tasks: {costs:?}");
        assert_eq!(shard::split(&jobs, tasks), groups, "deterministic");
    }
}

#[test]
fn sharded_run_equals_a_local_run_and_merging_twice_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let local = local_run(dir.path(), TINY);

    let (st, jobs) = study(TINY);
    let main_path = dir.path().join("main.sqlite");
    let mut main = Store::open(&main_path).unwrap();
    main.sync_study(&st, &jobs).unwrap();
    let groups = shard::split(&jobs, 4);
    let sub_dir = dir.path().join("sub");
    let shards = shard::create_shards(&main, &st, &groups, &sub_dir).unwrap();
    assert_eq!(shards.len(), 4);
    // a submission directory is written once
    assert!(shard::create_shards(&main, &st, &groups, &sub_dir).is_err());
    for p in &shards {
        run_pool(p, &st.name, &AtomicBool::new(false), false);
    }
    // nothing is in the main database until the merge
    assert!(results(&main, "tiny").is_empty());
    let mut first = shard::MergeReport::default();
    for p in &shards {
        first.add(&merge_shard(&mut main, p).unwrap());
    }
    assert_eq!((first.results, first.already_done), (6, 0), "{first:?}");
    let once = dump(&main_path);
    let mut second = shard::MergeReport::default();
    for p in &shards {
        second.add(&merge_shard(&mut main, p).unwrap());
    }
    assert_eq!((second.results, second.already_done), (0, 6), "{second:?}");
    assert!(!second.changed());
    assert_eq!(dump(&main_path), once, "merging twice changed the database");

    let st_main = &main.status().unwrap()[0];
    assert_eq!((st_main.done, st_main.total()), (6, 6));
    assert_eq!(results(&main, "tiny"), results(&local, "tiny"));
}

#[test]
fn a_stopped_worker_checkpoints_into_its_shard_and_the_next_submission_finishes_the_job() {
    let text =
        "name = \"one\"\nn = 300\nn_tau = 20000\neps = 0.1\neps_r = 0.02\ngamma1 = 0.4\nseed = 7\n";
    let dir = tempfile::tempdir().unwrap();
    let local = local_run(dir.path(), text);

    let (st, jobs) = study(text);
    let main_path = dir.path().join("main.sqlite");
    let mut main = Store::open(&main_path).unwrap();
    main.sync_study(&st, &jobs).unwrap();
    let first =
        shard::create_shards(&main, &st, &shard::split(&jobs, 1), &dir.path().join("a")).unwrap();
    // the stop flag (what SIGUSR1 sets in `fbpack worker`) is raised as the job starts
    let events = run_pool(&first[0], "one", &AtomicBool::new(false), true);
    let it = events
        .iter()
        .find_map(|e| match e {
            Event::Released { iteration, .. } => Some(*iteration),
            _ => None,
        })
        .expect("the job was checkpointed and given back");
    assert!(it > 0);
    let r = merge_shard(&mut main, &first[0]).unwrap();
    assert_eq!((r.checkpoints, r.results), (1, 0), "{r:?}");
    let once = dump(&main_path);
    assert!(once.contains(&format!("Integer({it})")), "{once}");
    assert_eq!(merge_shard(&mut main, &first[0]).unwrap().checkpoints, 0);
    assert_eq!(dump(&main_path), once, "merging twice changed the database");
    let states = main.job_states(&[jobs[0].id.as_str()]).unwrap();
    assert_eq!(states[&jobs[0].id], JobStatus::Pending);

    // the next submission starts from the merged checkpoint and finishes the job
    let second =
        shard::create_shards(&main, &st, &shard::split(&jobs, 1), &dir.path().join("b")).unwrap();
    let events = run_pool(&second[0], "one", &AtomicBool::new(false), false);
    assert!(
        events.iter().any(
            |e| matches!(e, Event::Started { resumed_from: Some(f), attempt: 2, .. } if *f == it)
        ),
        "resumed from iteration {it}"
    );
    // merging the old shard after the new one changes nothing either
    assert_eq!(merge_shard(&mut main, &second[0]).unwrap().results, 1);
    let done = dump(&main_path);
    assert_eq!(merge_shard(&mut main, &first[0]).unwrap().already_done, 1);
    assert_eq!(dump(&main_path), done);
    assert_eq!(
        done.split("--\n").nth(3),
        Some(""),
        "no checkpoint left once done"
    );
    assert_eq!(results(&main, "one"), results(&local, "one"));
}

#[test]
fn a_failure_is_carried_once_and_a_retry_is_not_undone_by_merging_again() {
    // the iteration limit fails the job
    let text = "name = \"f\"\nn = 100\nn_tau = 1000\nmax_iter = 20\n";
    let dir = tempfile::tempdir().unwrap();
    let (st, jobs) = study(text);
    let main_path = dir.path().join("main.sqlite");
    let mut main = Store::open(&main_path).unwrap();
    main.sync_study(&st, &jobs).unwrap();
    let sub_dir = dir.path().join("s");
    let shards = shard::create_shards(&main, &st, &shard::split(&jobs, 1), &sub_dir).unwrap();
    Submission {
        study: "f".into(),
        db: main_path.clone(),
        tasks: 1,
        jobs: vec![vec![jobs[0].id.clone()]],
        created_at: 0.0,
        array_job: None,
        merge_job: None,
    }
    .save(&sub_dir)
    .unwrap();
    run_pool(&shards[0], "f", &AtomicBool::new(false), false);
    let (r, each) = shard::merge_submission(&mut main, &sub_dir).unwrap();
    assert_eq!((r.failed, each.len()), (1, 1), "{r:?}");
    assert_eq!(main.failed_jobs(Some("f")).unwrap().len(), 1);
    assert_eq!(
        shard::merge_submission(&mut main, &sub_dir)
            .unwrap()
            .0
            .failed,
        0
    );
    assert_eq!(main.retry(Some("f"), &[]).unwrap(), 1);
    assert_eq!(
        shard::merge_submission(&mut main, &sub_dir)
            .unwrap()
            .0
            .failed,
        0
    );
    let states = main.job_states(&[jobs[0].id.as_str()]).unwrap();
    assert_eq!(states[&jobs[0].id], JobStatus::Pending, "the retry stands");
}

#[test]
fn status_sums_the_cpu_seconds_of_finished_jobs_only() {
    let dir = tempfile::tempdir().unwrap();
    let store = local_run(dir.path(), TINY);
    // A second study over part of the same jobs plus one that never ran.
    let (wide, wjobs) = study(
        &TINY
            .replace("gamma1 = [0.0, 0.4, 1.0]", "gamma1 = [0.4, 2.0]")
            .replace("\"tiny\"", "\"wide\""),
    );
    let mut s = store;
    s.sync_study(&wide, &wjobs).unwrap();
    let sum = |name: &str| -> f64 {
        let sel = Selection {
            study: Some(name.into()),
            filters: vec![],
        };
        s.results(&sel).unwrap().iter().map(|r| r.cpu_seconds).sum()
    };
    let (tiny_sum, wide_sum) = (sum("tiny"), sum("wide"));
    assert!(tiny_sum > 0.0 && wide_sum > 0.0 && wide_sum < tiny_sum);
    for st in s.status().unwrap() {
        let want = if st.name == "tiny" {
            tiny_sum
        } else {
            wide_sum
        };
        assert!(
            (st.cpu_seconds_done - want).abs() <= 1e-9 * want,
            "{}: {} vs {want}",
            st.name,
            st.cpu_seconds_done
        );
    }
}
