//! End-to-end tests of the built `fbpack` binary: studies run, killed, resumed, queried.
//! Each test names what it guards. The studies are tiny (N ≈ 64–200).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use fbpack_scheduler::storage::store::ResultRow;
use fbpack_scheduler::storage::store::Store;
use fbpack_stats::select::Selection;

use crate::support::*;

fn fixtures(kind: &str) -> Vec<PathBuf> {
    let dir = repo().join("tests/fixtures/sweeps").join(kind);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// The bytes of a database and its WAL companions (absent ones as None).
fn db_bytes(db: &Path) -> Vec<Option<Vec<u8>>> {
    fbpack_scheduler::storage::store::database_files(db)
        .iter()
        .map(|p| std::fs::read(p).ok())
        .collect()
}

fn results(db: &Path, study: &str) -> Vec<ResultRow> {
    let store = Store::open_existing(db).unwrap();
    store
        .results(&Selection {
            study: Some(study.into()),
            filters: vec![],
        })
        .unwrap()
}

/// Every bit of a job's result that must not depend on interruptions or workers.
fn fingerprint(db: &Path, study: &str) -> Vec<(String, Vec<u64>)> {
    let store = Store::open_existing(db).unwrap();
    results(db, study)
        .into_iter()
        .map(|r| {
            let p = store.packing(&r.id).unwrap();
            let mut bits = vec![
                r.phi.to_bits(),
                r.nematic_s.map_or(u64::MAX, f64::to_bits),
                r.iterations,
                r.contraction_iterations,
                r.phi_contraction.to_bits(),
            ];
            bits.extend([p.phi.to_bits(), p.box_len.to_bits(), p.iterations]);
            for q in &p.particles {
                bits.extend(q.center.iter().chain(&q.axis).map(|x| x.to_bits()));
                bits.extend([q.diameter.to_bits(), q.length.to_bits(), q.species as u64]);
            }
            for h in &p.history {
                bits.extend([h.iteration, h.eta_nom.to_bits(), h.eta_act.to_bits()]);
            }
            (r.id, bits)
        })
        .collect()
}

const SMALL: &str =
    "name = \"small\"\nn = 64\nn_tau = 200\nreplicas = 3\n[grid]\ngamma1 = [0.0, 0.4]\n";

/// Issue 3: a bad sweep file exits non-zero, names the key, and leaves the database
/// exactly as it was (and creates none where there was none).
#[test]
fn bad_sweep_files_are_refused_and_the_database_is_unchanged() {
    let tmp = sweep_dir("small.toml", SMALL);
    let dir = tmp.path();
    run_sweep(dir, "small.toml", "db.sqlite", &["--jobs", "2"]);
    let before = db_bytes(&dir.join("db.sqlite"));
    let bad = fixtures("bad");
    assert!(bad.len() >= 10);
    for path in bad {
        let text = std::fs::read_to_string(&path).unwrap();
        let want = text
            .lines()
            .next()
            .unwrap()
            .strip_prefix("# error: ")
            .expect("first line `# error: ...`");
        let p = word(&path);
        for db in ["db.sqlite", "none.sqlite"] {
            let err = refused(&["run", p, "--db", db], dir);
            assert!(err.contains(want), "{p}: stderr lacks `{want}`:\n{err}");
            assert!(
                err.contains(path.file_name().unwrap().to_str().unwrap()),
                "{p}: the message does not name the file:\n{err}"
            );
        }
        assert_eq!(
            db_bytes(&dir.join("db.sqlite")),
            before,
            "{p} changed the database"
        );
        assert!(!dir.join("none.sqlite").exists(), "{p} created a database");
    }
}

/// Issue 3: kill -9 in the middle of a study, again and again; every job ends with
/// exactly one result, the database is sound, and every result equals the
/// uninterrupted run's bit for bit (whatever the number of workers).
#[test]
fn kill_9_and_resume_gives_the_uninterrupted_results_bit_for_bit() {
    let tmp = sweep_dir(
        "kill.toml",
        "name = \"kill\"\nn = 200\nn_tau = 30000\nreplicas = 3\n[grid]\ngamma1 = [0.0, 1.0]\n",
    );
    let dir = tmp.path();
    let t0 = Instant::now();
    run_sweep(dir, "kill.toml", "ref.sqlite", &["--jobs", "1"]);
    let reference = fingerprint(&dir.join("ref.sqlite"), "kill");
    let full = t0.elapsed();
    assert_eq!(reference.len(), 6);

    // kill at fractions of the uninterrupted time, so kills land mid-job
    let mut kills = 0;
    for k in 0..6 {
        let mut child = background(
            &[
                "run",
                "kill.toml",
                "--db",
                "killed.sqlite",
                "--quiet",
                "--jobs",
                "2",
                "--checkpoint-every",
                "0.05",
            ],
            dir,
        )
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
        std::thread::sleep(
            full.mul_f64(0.12 + 0.03 * k as f64)
                .max(Duration::from_millis(150)),
        );
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap(); // SIGKILL
            kills += 1;
        }
        child.wait().unwrap();
    }
    assert!(kills >= 3, "only {kills} runs were still going when killed");
    run_sweep(dir, "kill.toml", "killed.sqlite", &["--jobs", "2"]);

    let db = dir.join("killed.sqlite");
    let store = Store::open_existing(&db).unwrap();
    assert_eq!(store.integrity_check().unwrap(), "ok");
    let st = store.status().unwrap();
    assert_eq!((st[0].done, st[0].total()), (6, 6), "{st:?}");
    let rows = results(&db, "kill");
    assert_eq!(rows.len(), 6, "exactly one result per job");
    assert!(
        rows.iter().any(|r| r.attempts > 1),
        "no job was interrupted: {rows:?}"
    );
    assert_eq!(fingerprint(&db, "kill"), reference);
}

/// Issue 3: Ctrl-C / SIGTERM stops the pool gracefully: the running jobs are
/// checkpointed and requeued (none is left "running"), and a new run completes them.
#[test]
fn sigterm_checkpoints_and_requeues_running_jobs() {
    let tmp = sweep_dir(
        "term.toml",
        "name = \"term\"\nn = 200\nn_tau = 200000\nreplicas = 2\ngamma1 = 1.0\n",
    );
    let dir = tmp.path();
    let run_args = [
        "run",
        "term.toml",
        "--db",
        "t.sqlite",
        "--quiet",
        "--jobs",
        "2",
    ];
    let child = background(&run_args, dir).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(700));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("stopped"), "{err}");
    let store = Store::open_existing(&dir.join("t.sqlite")).unwrap();
    let st = &store.status().unwrap()[0];
    assert_eq!(st.running, 0, "{st:?}");
    assert!(store.running_jobs().unwrap().is_empty());
    drop(store);
    assert!(stdout(&["status", "--db", "t.sqlite"], dir).contains("term"));
    ok(&run_args, dir);
    assert_eq!(results(&dir.join("t.sqlite"), "term").len(), 2);
}

/// Issue 3: two `fbpack run` processes on one database never run the same job twice.
#[test]
fn two_runners_on_one_database_share_the_jobs() {
    let tmp = sweep_dir(
        "two.toml",
        "name = \"two\"\nn = 64\nn_tau = 2000\nreplicas = 8\n[grid]\ngamma1 = [0.0, 0.4]\n",
    );
    let dir = tmp.path();
    // create the database first so both start on an existing file
    ok(&["run", "two.toml", "--db", "two.sqlite", "--dry-run"], dir);
    let run_args = [
        "run",
        "two.toml",
        "--db",
        "two.sqlite",
        "--quiet",
        "--jobs",
        "1",
    ];
    let spawn = || background(&run_args, dir).spawn().unwrap();
    let (a, b) = (spawn(), spawn());
    for c in [a, b] {
        succeeded(&run_args, c.wait_with_output().unwrap());
    }
    let rows = results(&dir.join("two.sqlite"), "two");
    assert_eq!(rows.len(), 16);
    assert!(
        rows.iter().all(|r| r.attempts == 1),
        "a job was claimed twice: {rows:?}"
    );
}

/// `fbpack ARGS` in `dir`, which must fail with exit code 1; its stderr.
fn fails_with_1(args: &[&str], dir: &Path) -> String {
    let out = run(args, dir);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    err
}

/// Issue 3: a job that reaches its iteration limit is recorded as failed with its
/// message, the rest of the study goes on, and `fbpack retry` requeues it.
#[test]
fn failures_are_recorded_and_retry_requeues_them() {
    let tmp = sweep_dir(
        "f.toml",
        "name = \"f\"\nn = 64\nn_tau = 200\n[grid]\nmax_iter = [3, 100000]\n",
    );
    let dir = tmp.path();
    let err = fails_with_1(&["run", "f.toml", "--db", "f.sqlite", "--jobs", "2"], dir);
    assert!(
        err.contains("reached the iteration limit (max_iter = 3)"),
        "{err}"
    );
    let store = Store::open_existing(&dir.join("f.sqlite")).unwrap();
    let st = &store.status().unwrap()[0];
    assert_eq!((st.done, st.failed), (1, 1));
    let failed = store.failed_jobs(Some("f")).unwrap();
    assert!(failed[0].error.contains("iteration limit"), "{failed:?}");
    drop(store);
    let status = stdout(&["status", "--db", "f.sqlite"], dir);
    assert!(
        status.contains("failed jobs") && status.contains("iteration limit"),
        "{status}"
    );
    let retry = stdout(&["retry", "--db", "f.sqlite", "--study", "f"], dir);
    assert!(retry.contains("requeued 1 failed jobs"), "{retry}");
    let st = &Store::open_existing(&dir.join("f.sqlite"))
        .unwrap()
        .status()
        .unwrap()[0];
    assert_eq!((st.pending, st.failed), (1, 0));
}

/// A job whose contraction ends too close to its start (spheres from eta0 = 0.63, just
/// above the predicted bound, end near 0.59 > 0.92 eta0) is not a packing: it ends
/// `failed` with the reason, `status` shows it, and nothing is stored as its result.
#[test]
fn a_run_that_packed_nothing_is_failed_never_done() {
    let tmp = sweep_dir(
        "s.toml",
        "name = \"s\"\nn = 300\nn_tau = 10000\neta0 = 0.63\nseeds = [1, 2]\n",
    );
    let dir = tmp.path();
    let err = fails_with_1(&["run", "s.toml", "--db", "s.sqlite", "--jobs", "2"], dir);
    let store = Store::open_existing(&dir.join("s.sqlite")).unwrap();
    let st = &store.status().unwrap()[0];
    assert_eq!((st.done, st.failed), (0, 2), "{err}");
    for f in store.failed_jobs(Some("s")).unwrap() {
        assert!(
            f.error.contains("not a packing") && f.error.contains("raise eta0"),
            "{f:?}"
        );
    }
    assert!(results(&dir.join("s.sqlite"), "s").is_empty());
    drop(store);
    let status = stdout(&["status", "--db", "s.sqlite"], dir);
    assert!(status.contains("not a packing"), "{status}");
}

/// Issue 3: query output agrees with means computed here from the exported rows;
/// --where filters, --by groups, and a widened grid reuses every finished job.
#[test]
fn query_matches_independent_means_and_widening_reuses_jobs() {
    let tmp = sweep_dir("q.toml", "name = \"q\"\nn = 64\nn_tau = 300\nreplicas = 4\n[grid]\ngamma1 = [0.0, 0.4]\neps_r = [0.0, 0.02]\n");
    let dir = tmp.path();
    run_sweep(dir, "q.toml", "q.sqlite", &[]);
    let rows = csv_records(&stdout(
        &[
            "export", "--db", "q.sqlite", "--study", "q", "--format", "csv",
        ],
        dir,
    ));
    assert_eq!(rows.len(), 16);

    let got = json_of(
        &[
            "query",
            "--db",
            "q.sqlite",
            "--study",
            "q",
            "--where",
            "eps_r=0.02",
            "--by",
            "gamma1",
            "--format",
            "json",
        ],
        dir,
    );
    let got = got.as_array().unwrap();
    assert_eq!(got.len(), 2);
    for g in got {
        let gamma: f64 = g["gamma1"].as_f64().unwrap();
        let sel: Vec<_> = rows
            .iter()
            .filter(|r| r["gamma1"].parse::<f64>().unwrap() == gamma && r["eps_r"] == "0.02")
            .collect();
        assert_eq!(g["count"].as_u64().unwrap() as usize, sel.len());
        let phi: Vec<f64> = sel.iter().map(|r| r["phi"].parse().unwrap()).collect();
        let (m, s, e) = mean_std_sem(&phi);
        for (key, want) in [("mean", m), ("std", s), ("sem", e)] {
            let v = g["phi"][key].as_f64().unwrap();
            assert!(
                (v - want).abs() <= 1e-12 * want.abs().max(1e-3),
                "phi {key} at gamma {gamma}: {v} vs {want}"
            );
        }
        if gamma == 0.0 {
            assert!(g["s"].is_null(), "spheres have no S");
        } else {
            let sv: Vec<f64> = sel
                .iter()
                .map(|r| r["nematic_s"].parse().unwrap())
                .collect();
            let (m, _, e) = mean_std_sem(&sv);
            assert!((g["s"]["mean"].as_f64().unwrap() - m).abs() <= 1e-12);
            assert!((g["s"]["sem"].as_f64().unwrap() - e).abs() <= 1e-12);
        }
    }
    // the table format names the grid columns
    let table = stdout(&["query", "--db", "q.sqlite", "--study", "q"], dir);
    assert!(
        table.lines().next().unwrap().contains("gamma1")
            && table.lines().next().unwrap().contains("eps_r"),
        "{table}"
    );
    assert_eq!(table.lines().count(), 5, "{table}");

    // widen the grid: the 16 finished jobs are reused, only 8 new ones run
    let before = results(&dir.join("q.sqlite"), "q");
    write(dir, "q.toml", "name = \"q\"\nn = 64\nn_tau = 300\nreplicas = 4\n[grid]\ngamma1 = [0.0, 0.4, 1.0]\neps_r = [0.0, 0.02]\n");
    let dry = stdout(&["run", "q.toml", "--db", "q.sqlite", "--dry-run"], dir);
    assert!(
        dry.contains("24 jobs (8 new, 0 pending, 0 running, 16 done, 0 failed)"),
        "{dry}"
    );
    run_sweep(dir, "q.toml", "q.sqlite", &[]);
    let after = results(&dir.join("q.sqlite"), "q");
    assert_eq!(after.len(), 24);
    for r in &before {
        let same = after.iter().find(|a| a.id == r.id).unwrap();
        assert_eq!(same.finished_at, r.finished_at, "job {} ran again", r.id);
    }
}

/// Issue 3: export writes a job's final packing in the `fbpack pack --out` format, and
/// --dry-run writes nothing.
#[test]
fn export_writes_a_packing_in_the_pack_format() {
    let tmp = sweep_dir(
        "e.toml",
        "name = \"e\"\nn = 64\nn_tau = 200\ngamma1 = 0.4\n",
    );
    let dir = tmp.path();
    ok(&["run", "e.toml", "--db", "e.sqlite", "--dry-run"], dir);
    assert!(
        !dir.join("e.sqlite").exists(),
        "--dry-run created the database"
    );
    run_sweep(dir, "e.toml", "e.sqlite", &[]);
    let row = &results(&dir.join("e.sqlite"), "e")[0];
    ok(
        &[
            "export",
            "--db",
            "e.sqlite",
            "--job",
            &row.id[..10],
            "--out",
            "p.json",
        ],
        dir,
    );
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("p.json")).unwrap()).unwrap();
    assert_eq!(doc["phi"].as_f64().unwrap().to_bits(), row.phi.to_bits());
    let particles = doc["particles"].as_array().unwrap();
    assert_eq!(particles.len(), 64);
    for key in ["center", "axis", "diameter", "length"] {
        assert!(!particles[0][key].is_null(), "no {key}");
    }
    assert!(doc["box"].as_f64().unwrap() > 0.0);
    let bad = run(&["export", "--db", "e.sqlite", "--job", "zz"], dir);
    assert!(!bad.status.success() && text(&bad.stderr).contains("no job id `zz`"));
}
