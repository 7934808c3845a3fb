//! The packing file end to end (crate fbpack-format): `pack --out` and `--xyz` give the
//! bytes that `fbpack pack` built at commit 6a67690 wrote (the fixtures in
//! tests/fixtures/packing/, made with the flags below), and a stored job's packing is one
//! document through `export --job` and `serve`'s packing API.

use std::path::Path;

use crate::support::*;

#[test]
fn pack_out_and_xyz_are_the_bytes_of_the_fixtures() {
    let dir = tempdir();
    let d = dir.path();
    let fixtures = repo().join("tests/fixtures/packing");
    for (name, flags) in [
        (
            "pack-n40-mixture",
            "--n 40 --gamma 0.5 --gamma2 0 --x1 0.5 --n-tau 300 --seed 7",
        ),
        ("pack-n30-spheres", "--n 30 --n-tau 300 --seed 7"),
    ] {
        let (json, xyz) = (format!("{name}.json"), format!("{name}.xyz"));
        let mut args: Vec<&str> = std::iter::once("pack").chain(flags.split(' ')).collect();
        args.extend(["--out", &json, "--xyz", &xyz]);
        ok(&args, d);
        for file in [&json, &xyz] {
            let (got, want) = (read(&d.join(file)), read(&fixtures.join(file)));
            assert!(got == want, "{file} differs from the fixture");
        }
    }
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn export_and_serve_give_a_job_the_same_packing_document() {
    let dir = tempdir();
    let db = study_db(dir.path());
    let s = Serve::start(&db, &[]);
    let jobs = s.get("/api/study/watch").json();
    let id = jobs["jobs"][0]["id"].as_str().unwrap().to_string();
    let served = s.get(&format!("/api/job/{id}/packing"));
    assert_eq!(served.status, 200, "{}", served.text());
    let exported = json_of(&["export", "--db", word(&db), "--job", &id], dir.path());
    assert_eq!(served.json(), exported);
    assert_eq!(exported["particles"].as_array().map(Vec::len), Some(150));
}
