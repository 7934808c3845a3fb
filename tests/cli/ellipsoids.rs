//! Ellipsoids through the command line: `pack --shape ellipsoid` and its packing file
//! (semi-axes, orientations, φ from the particles' volumes), the extended XYZ, `analyze`,
//! `render`, a study with the sweep keys `shape` and `semi_axes`, its export and import
//! as a dataset, and `serve`'s packing.

use std::f64::consts::PI;

use crate::support::*;

fn pack_file(d: &std::path::Path) -> serde_json::Value {
    ok(
        &[
            "pack",
            "--shape",
            "ellipsoid",
            "--semi-axes",
            "1,1.3,1.69",
            "--n",
            "300",
            "--n-tau",
            "500",
            "--eps-r",
            "0.6",
            "--seed",
            "2",
            "--out",
            "e.json",
            "--xyz",
            "e.xyz",
        ],
        d,
    );
    serde_json::from_slice(&std::fs::read(d.join("e.json")).unwrap()).unwrap()
}

#[test]
fn pack_writes_semi_axes_and_orientations_and_phi_is_their_volume_over_the_box() {
    let dir = tempdir();
    let d = dir.path();
    let doc = pack_file(d);
    let l = doc["box"].as_f64().unwrap();
    let parts = doc["particles"].as_array().unwrap();
    assert_eq!(parts.len(), 300);
    let mut volume = 0.0;
    for p in parts {
        let s: Vec<f64> = p["semi_axes"]
            .as_array()
            .expect("semi_axes")
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let q: Vec<f64> = p["orientation"]
            .as_array()
            .expect("orientation")
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!((s.len(), q.len()), (3, 4));
        // the ratios asked for: 1 : 1.3 : 1.69
        assert!(
            (s[1] / s[0] - 1.3).abs() < 1e-9 && (s[2] / s[0] - 1.69).abs() < 1e-9,
            "{s:?}"
        );
        assert!((q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
        assert!((p["diameter"].as_f64().unwrap() - 2.0 * s[2]).abs() < 1e-12);
        volume += 4.0 / 3.0 * PI * s[0] * s[1] * s[2];
    }
    let phi = doc["phi"].as_f64().unwrap();
    assert!((phi - volume / (l * l * l)).abs() < 1e-12 * phi, "{phi}");
    let xyz = std::fs::read_to_string(d.join("e.xyz")).unwrap();
    assert!(
        xyz.lines()
            .nth(1)
            .unwrap()
            .contains(":aspherical_shape:R:3"),
        "{xyz:.300}"
    );
    // a particle line: species, 3 pos, 3 axis, d, l, 4 orientation, 3 semi-axes
    assert_eq!(
        xyz.lines().nth(2).unwrap().split(' ').count(),
        1 + 3 + 3 + 2 + 4 + 3
    );
    // analyze reads it (contacts by the contact scale)
    let a = json_of(&["analyze", "e.json", "--format", "json"], d);
    assert_eq!(a["particles"].as_u64(), Some(300));
    assert!((a["phi"].as_f64().unwrap() - phi).abs() < 1e-12);
    // render draws scaled, turned spheres
    ok(&["render", "e.json", "--out", "e.pov", "--no-png"], d);
    let pov = std::fs::read_to_string(d.join("e.pov")).unwrap();
    assert!(pov.matches("scale <").count() >= 300, "{:.400}", pov);
}

#[test]
fn a_study_of_ellipsoids_runs_exports_imports_and_serves_its_packings() {
    let dir = tempdir();
    let d = dir.path();
    let sweep = "name = \"ell\"\nshape = \"ellipsoid\"\nsemi_axes = [1.0, 1.0, 1.5]\n\
                 n = 200\nn_tau = 400\neps_r = 0.6\nreplicas = 2\n";
    let db = study(d, sweep, "e.sqlite");
    let rows = json_of(
        &[
            "query",
            "--db",
            word(&db),
            "--by",
            "alpha,beta",
            "--format",
            "json",
        ],
        d,
    );
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 1, "{rows:?}");
    // the packings stored are the pack file's: export --job gives semi-axes back
    let s = Serve::start(&db, &[]);
    let jobs = s.get("/api/study/ell").json();
    let id = jobs["jobs"][0]["id"].as_str().unwrap().to_string();
    let served = s.get(&format!("/api/job/{id}/packing"));
    assert_eq!(served.status, 200, "{}", served.text());
    let exported = json_of(&["export", "--db", word(&db), "--job", &id], d);
    assert_eq!(served.json(), exported);
    assert!(exported["particles"][0]["semi_axes"].is_array());
    drop(s);
    // the dataset: export then import into a new database, the same phi
    let status = std::process::Command::new("python3")
        .arg(repo().join("scripts/export-dataset"))
        .arg(&db)
        .arg(d.join("ds"))
        .args(["--analysis-commit", "0000000"])
        .status()
        .expect("python3 runs scripts/export-dataset");
    assert!(status.success());
    let back = d.join("back.sqlite");
    let said = text(&import(&d.join("ds"), &back).stdout);
    assert!(said.contains("2 results new"), "{said}");
    let again = json_of(
        &[
            "query",
            "--db",
            word(&back),
            "--by",
            "alpha,beta",
            "--format",
            "json",
        ],
        d,
    );
    assert_eq!(again, serde_json::Value::Array(rows.clone()));
}
