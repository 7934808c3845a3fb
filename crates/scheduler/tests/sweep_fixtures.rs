//! Data-driven sweep-file tests: every file in tests/fixtures/sweeps/bad must be refused
//! with the error its first line gives (`# error: ...`), every file in good/ must expand
//! to the number of jobs its first line gives (`# jobs: N`), each a valid kernel scene.

use std::path::{Path, PathBuf};

use fbpack_scheduler::study::sweep::Study;

fn fixtures(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/sweeps")
        .join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no fixtures in {}", dir.display());
    files
}

fn header(path: &Path, tag: &str) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let first = text.lines().next().unwrap_or_default();
    first
        .strip_prefix(&format!("# {tag}: "))
        .unwrap_or_else(|| panic!("{}: the first line must be `# {tag}: ...`", path.display()))
        .to_string()
}

#[test]
fn bad_sweep_files_give_their_error() {
    for path in fixtures("bad") {
        let want = header(&path, "error");
        let got = Study::load(&path).and_then(|s| s.expand().map(|_| ()));
        let e = got.expect_err(&format!("{} was accepted", path.display()));
        let msg = e.to_string();
        assert!(
            msg.contains(&want),
            "{}:\n  want `{want}`\n  got  `{msg}`",
            path.display()
        );
        assert!(
            msg.starts_with(&path.display().to_string()),
            "{msg} does not name the file"
        );
    }
}

#[test]
fn good_sweep_files_expand_to_their_job_count() {
    for path in fixtures("good") {
        let want: usize = header(&path, "jobs").parse().unwrap();
        let study = Study::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let jobs = study.expand().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(jobs.len(), want, "{}", path.display());
        let mut ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), want, "{}: duplicate ids", path.display());
        for j in &jobs {
            assert!(
                j.params.to_kernel().validate().is_ok(),
                "{}: {:?}",
                path.display(),
                j.params
            );
        }
    }
}

#[test]
fn fig3_pattern_gives_each_table_its_n() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/sweeps/good/fig3_like.toml");
    let jobs = Study::load(&path).unwrap().expand().unwrap();
    let n_of = |g: f64| jobs.iter().find(|j| j.params.gamma1 == g).unwrap().params.n;
    assert_eq!(n_of(40.0), 6000);
    assert_eq!(n_of(80.0), 15000);
    assert_eq!(n_of(0.0), 2000);
    // the auto eta0 of the long rods respects eq. (17) at their n
    let j80 = jobs.iter().find(|j| j.params.gamma1 == 80.0).unwrap();
    assert!(j80.params.eta0 < 0.8);
}
