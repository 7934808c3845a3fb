//! The job ids of every committed sweep file are frozen: a change that keeps results the
//! same must not change a job's id (its parameters' hash), or a study's finished jobs would
//! be run again. `tests/fixtures/job-ids.txt` lists, per sweep file, every job id it
//! expanded to at commit 354c267 (the list was written by this test's bless mode,
//! `FBPACK_BLESS_IDS=1 cargo test -p fbpack-scheduler --test job_ids`, on that commit).

use std::collections::BTreeMap;
use std::path::Path;

use fbpack_scheduler::study::sweep::Study;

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
        frozen
            .entry(file.to_string())
            .or_default()
            .push(id.to_string());
    }
    assert!(
        frozen.len() >= 17,
        "the fixture lists {} sweep files",
        frozen.len()
    );
    for (file, ids) in &frozen {
        let got = now
            .get(file)
            .unwrap_or_else(|| panic!("sweeps/{file} is in the fixture but gone"));
        assert_eq!(got, ids, "sweeps/{file}: its job ids changed");
    }
}

/// No job of the committed sweeps is refused by the contraction rule's prediction
/// (docs/PARAMETERS.md): every job's eta0 is at least `min_eta0` of its species. Prints
/// the five jobs closest to the line, with their margin eta0 / min_eta0
/// (`cargo test -p fbpack-scheduler --test job_ids -- --nocapture closest`).
#[test]
fn sweep_jobs_closest_to_the_contraction_rule() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../sweeps");
    let mut rows: Vec<(f64, String)> = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let f = e.unwrap().path();
        if f.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        for j in Study::load(&f).unwrap().expand().unwrap() {
            let p = j.params.to_kernel();
            let margin = p.eta0 / fbpack_kernel::contraction::min_eta0(&p.species);
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            rows.push((
                margin,
                format!(
                    "{name}: n {} gamma1 {} gamma2 {:?} eta0 {:.4}",
                    j.params.n, j.params.gamma1, j.params.gamma2, j.params.eta0
                ),
            ));
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    rows.dedup_by(|a, b| a.1.split(':').nth(1) == b.1.split(':').nth(1));
    for (m, what) in rows.iter().take(5) {
        println!("margin {m:.3}  {what}");
    }
    assert!(rows[0].0 >= 1.0, "{:?}", rows[0]);
}
