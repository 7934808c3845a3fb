//! The job ids of every committed sweep file are frozen: a change that keeps results the
//! same must not change a job's id (its parameters' hash), or a study's finished jobs would
//! be run again. `tests/fixtures/job-ids.txt` lists, per sweep file, every job id it
//! expanded to at commit 354c267 (the list was written by this test's bless mode,
//! `FBPACK_BLESS_IDS=1 cargo test -p fbpack-scheduler --test job_ids`, on that commit).

use std::collections::BTreeMap;
use std::path::Path;

use fbpack_scheduler::Study;

fn current() -> BTreeMap<String, Vec<String>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps");
    let mut out = BTreeMap::new();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    for f in files {
        let study = Study::load(&f).unwrap_or_else(|e| panic!("{e}"));
        let mut ids: Vec<String> = study
            .expand()
            .unwrap_or_else(|e| panic!("{e}"))
            .into_iter()
            .map(|j| j.id)
            .collect();
        ids.sort();
        out.insert(f.file_name().unwrap().to_string_lossy().into_owned(), ids);
    }
    out
}

#[test]
fn sweep_files_expand_to_their_frozen_job_ids() {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/job-ids.txt");
    let now = current();
    if std::env::var_os("FBPACK_BLESS_IDS").is_some() {
        let mut text = String::new();
        for (file, ids) in &now {
            for id in ids {
                text.push_str(&format!("{file} {id}\n"));
            }
        }
        std::fs::write(&fixture, text).unwrap();
        return;
    }
    let text = std::fs::read_to_string(&fixture).unwrap();
    let mut frozen: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for line in text.lines() {
        let (file, id) = line.split_once(' ').expect("`file id` lines");
        frozen.entry(file.to_string()).or_default().push(id.to_string());
    }
    assert!(frozen.len() >= 17, "the fixture lists {} sweep files", frozen.len());
    for (file, ids) in &frozen {
        let got = now
            .get(file)
            .unwrap_or_else(|| panic!("sweeps/{file} is in the fixture but gone"));
        assert_eq!(got, ids, "sweeps/{file}: its job ids changed");
    }
}
