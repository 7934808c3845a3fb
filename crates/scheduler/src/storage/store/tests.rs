//! The store's unit tests: migrations, WAL mode, syncing studies, claiming and
//! reclaiming, the cost calibration and pid liveness.

use std::path::{Path, PathBuf};

use rusqlite::{params, Connection};

use super::host::pid_alive;
use super::*;
use crate::study::job::{setting_key, JobSpec};
use crate::study::sweep::Study;

fn tmp() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("t.sqlite");
    (dir, p)
}

#[test]
fn migrating_twice_is_a_no_op() {
    let (_d, path) = tmp();
    let mut s = Store::open(&path).unwrap();
    assert_eq!(s.schema_version().unwrap(), SCHEMA_VERSION);
    assert_eq!(s.migrate().unwrap(), 0);
    let schema = |s: &Store| -> Vec<String> {
        let mut st = s
            .conn
            .prepare("SELECT sql FROM sqlite_master WHERE sql IS NOT NULL ORDER BY name")
            .unwrap();
        st.query_map([], |r| r.get(0))
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap()
    };
    let before = schema(&s);
    drop(s);
    let mut s = Store::open(&path).unwrap();
    assert_eq!(s.migrate().unwrap(), 0);
    assert_eq!(schema(&s), before);
    assert!(before.iter().any(|t| t.contains("CREATE TABLE results")));
}

#[test]
fn a_fresh_database_applies_every_migration() {
    let (_d, path) = tmp();
    let conn = Connection::open(&path).unwrap();
    drop(conn);
    let s = Store::open(&path).unwrap();
    assert_eq!(s.schema_version().unwrap() as usize, MIGRATIONS.len());
}

#[test]
fn a_newer_schema_is_refused() {
    let (_d, path) = tmp();
    drop(Store::open(&path).unwrap());
    let conn = Connection::open(&path).unwrap();
    conn.pragma_update(None, "user_version", SCHEMA_VERSION + 1)
        .unwrap();
    drop(conn);
    let e = Store::open(&path).unwrap_err();
    assert!(
        matches!(e, StoreError::TooNew { found, .. } if found == SCHEMA_VERSION + 1),
        "{e}"
    );
    assert!(e.to_string().contains("newer than this fbpack"), "{e}");
}

#[test]
fn wal_mode_is_on() {
    let (_d, path) = tmp();
    let s = Store::open(&path).unwrap();
    let mode: String = s
        .conn
        .query_row("PRAGMA journal_mode", [], |r| r.get(0))
        .unwrap();
    assert_eq!(mode, "wal");
}

fn study(text: &str) -> (Study, Vec<JobSpec>) {
    let s = Study::parse(text, "t.toml").unwrap();
    let jobs = s.expand().unwrap();
    (s, jobs)
}

/// Every settable parameter is a column named as the kernel's table names it; a column the
/// database lacks (a parameter added after it was made) is added by the next writer and
/// filled with the parameter's default for the jobs stored before.
#[test]
fn every_parameter_has_its_column_and_a_missing_one_is_added_with_its_default() {
    let (_d, path) = tmp();
    let mut s = Store::open(&path).unwrap();
    assert!(s.missing_param_columns().unwrap().is_empty());
    let (st, jobs) = study("name = \"c\"\nn = 300\nreplicas = 2\n");
    s.sync_study(&st, &jobs).unwrap();
    let stored: f64 = s
        .conn
        .query_row("SELECT eps_r FROM jobs LIMIT 1", [], |r| r.get(0))
        .unwrap();
    assert_eq!(stored, jobs[0].params.eps_r);
    s.conn
        .execute_batch("ALTER TABLE jobs DROP COLUMN growth_tol")
        .unwrap();
    assert_eq!(
        s.missing_param_columns().unwrap(),
        vec![fbpack_kernel::param::Param::GrowthTol]
    );
    drop(s);
    let s = Store::open(&path).unwrap();
    assert!(s.missing_param_columns().unwrap().is_empty());
    let filled: Vec<f64> = s
        .conn
        .prepare("SELECT growth_tol FROM jobs")
        .unwrap()
        .query_map([], |r| r.get(0))
        .unwrap()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(filled, vec![1e-4, 1e-4]);
}

/// A writer folds the WAL into the main file as it closes, even while a reader (as
/// `fbpack serve` is) holds the database open: a copy of the `.sqlite` file alone then has
/// every row.
#[test]
fn a_copy_of_the_main_file_alone_has_every_row_after_a_writer_closes_beside_a_reader() {
    let (d, path) = tmp();
    let mut s = Store::open(&path).unwrap();
    let reader = Store::open_reader(&path).unwrap();
    let (st, jobs) = study("name = \"w\"\nn = 300\nreplicas = 3\n");
    s.sync_study(&st, &jobs).unwrap();
    assert_eq!(reader.study_names().unwrap(), vec!["w".to_string()]);
    drop(s);
    let copy = d.path().join("copy.sqlite");
    std::fs::copy(&path, &copy).unwrap();
    let c = Connection::open(&copy).unwrap();
    let n: i64 = c
        .query_row("SELECT COUNT(*) FROM jobs", [], |r| r.get(0))
        .unwrap();
    assert_eq!(n, 3, "the copy lacks the jobs the writer stored");
    drop(reader);
}

#[test]
fn syncing_again_never_duplicates_and_widening_keeps_states() {
    let (_d, path) = tmp();
    let mut s = Store::open(&path).unwrap();
    let (st, jobs) = study("name = \"a\"\nn = 100\n[grid]\ngamma1 = [0.0, 1.0]\n");
    let id = s.sync_study(&st, &jobs).unwrap();
    assert_eq!(s.sync_study(&st, &jobs).unwrap(), id);
    let r = s.register_runner("h", std::process::id()).unwrap();
    let c = s.claim(id, r).unwrap().unwrap();
    assert_eq!(c.job.params.gamma1, 1.0, "costliest first");
    assert!(s.fail(&c.job.id, r, "boom").unwrap());
    let (wide, wjobs) = study("name = \"a\"\nn = 100\n[grid]\ngamma1 = [0.0, 1.0, 2.0]\n");
    assert_eq!(s.sync_study(&wide, &wjobs).unwrap(), id);
    let st = &s.status().unwrap()[0];
    assert_eq!((st.pending, st.failed, st.total()), (2, 1, 3));
    let count: i64 = s
        .conn
        .query_row("SELECT count(*) FROM jobs", [], |r| r.get(0))
        .unwrap();
    assert_eq!(count, 3);
    assert_eq!(s.retry(Some("a"), &[]).unwrap(), 1);
    assert_eq!(s.status().unwrap()[0].pending, 3);
}

#[test]
fn a_claimed_job_is_not_claimed_again_and_dead_runners_are_reclaimed() {
    let (_d, path) = tmp();
    let mut a = Store::open(&path).unwrap();
    let mut b = Store::open(&path).unwrap();
    let (st, jobs) = study("name = \"a\"\nn = 100\nreplicas = 3\n");
    let id = a.sync_study(&st, &jobs).unwrap();
    let ra = a.register_runner(&host_name(), std::process::id()).unwrap();
    let rb = b.register_runner(&host_name(), std::process::id()).unwrap();
    let mut got = vec![];
    while let Some(c) = if got.len() % 2 == 0 {
        a.claim(id, ra).unwrap()
    } else {
        b.claim(id, rb).unwrap()
    } {
        got.push(c.job.id);
    }
    got.sort();
    got.dedup();
    assert_eq!(got.len(), 3);
    // live runners are left alone
    assert_eq!(a.reclaim_stale(Some(ra), 60.0).unwrap(), 0);
    // a runner whose heartbeat is old is gone
    b.conn
        .execute("UPDATE runners SET heartbeat_at = 0 WHERE id = ?1", [rb])
        .unwrap();
    assert_eq!(a.reclaim_stale(Some(ra), 60.0).unwrap(), 1);
    // a runner whose pid is dead is gone at once
    a.conn
        .execute("UPDATE runners SET pid = 999999999 WHERE id = ?1", [ra])
        .unwrap();
    assert_eq!(b.reclaim_stale(None, 60.0).unwrap(), 2);
    assert_eq!(a.claim(id, ra).unwrap().unwrap().attempt, 2);
}

#[test]
fn cpu_by_setting_averages_the_replicas_of_each_setting() {
    let (_d, path) = tmp();
    let mut s = Store::open(&path).unwrap();
    let (st, jobs) = study("name = \"a\"\nn = 100\nreplicas = 3\n[grid]\ngamma1 = [0.0, 1.0]\n");
    s.sync_study(&st, &jobs).unwrap();
    // seeds 0 and 1 of γ = 0 took 2 s and 4 s, seed 0 of γ = 1 took 10 s
    let done = [(0.0, 0, 2.0), (0.0, 1, 4.0), (1.0, 0, 10.0)];
    for (g, seed, cpu) in done {
        let j = jobs
            .iter()
            .find(|j| j.params.gamma1 == g && j.params.seed == seed)
            .unwrap();
        s.conn
            .execute(
                "INSERT INTO results (job_key, phi, iterations, contraction_iterations, \
                 phi_contraction, converged, cpu_seconds, wall_seconds, attempts, \
                 fbpack_version, host, started_at, finished_at) \
                 SELECT key, 0.6, 1, 1, 0.6, 1, ?2, 1, 1, 'v', 'h', 0, 0 FROM jobs WHERE id = ?1",
                params![j.id, cpu],
            )
            .unwrap();
    }
    let by = s.cpu_by_setting().unwrap();
    assert_eq!(by.len(), 2);
    let key = |g: f64, seed: u64| {
        let j = jobs
            .iter()
            .find(|j| j.params.gamma1 == g && j.params.seed == seed)
            .unwrap();
        setting_key(&j.params)
    };
    // the pending seed 2 finds its replicas' mean
    assert_eq!(by[&key(0.0, 2)], (3.0, 2));
    assert_eq!(by[&key(1.0, 2)], (10.0, 1));
    assert_ne!(key(0.0, 2), key(1.0, 2));
}

#[test]
fn pid_liveness() {
    if Path::new("/proc/self/stat").exists() {
        assert_eq!(pid_alive(std::process::id()), Some(true));
        assert_eq!(pid_alive(999_999_999), Some(false));
    }
}
