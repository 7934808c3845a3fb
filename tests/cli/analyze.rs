//! `fbpack analyze` end to end: a packing file, a stored job by prefix (an ambiguous one
//! lists its matches), the stored analyses in `query` and `export` (checked against each
//! other), the fill, `plot contacts`, and bad input refused with a message.

use crate::support::*;

const SWEEP: &str = gamma1_sweep!(
    "tiny",
    "analyze tests",
    replicas = 6,
    n = 120,
    n_tau = 300,
    gamma1 = "[0.0, 0.5, 1.0]"
);

#[test]
fn analyze_query_export_and_fill_agree() {
    let dir = tempdir();
    let d = dir.path();
    study(d, SWEEP, "t.sqlite");

    // export carries each job's stored <z>; query folds it per gamma
    let export = stdout(&["export", "--db", "t.sqlite", "--study", "tiny"], d);
    let ids = column(&export, "job");
    let gammas = numbers(&export, "gamma1");
    let z = numbers(&export, "z_1e-2");
    assert_eq!(ids.len(), 18);
    let q = stdout(
        &[
            "query", "--db", "t.sqlite", "--study", "tiny", "--by", "gamma1", "--format", "csv",
        ],
        d,
    );
    let qg = numbers(&q, "gamma1");
    let qz = numbers(&q, "z_1e-2_mean");
    let qse = numbers(&q, "z_1e-2_sem");
    assert_eq!(qg, vec![0.0, 0.5, 1.0]);
    for k in 0..3 {
        let mine: Vec<f64> = (0..18)
            .filter(|&i| gammas[i] == qg[k])
            .map(|i| z[i])
            .collect();
        let (m, _, sem) = mean_std_sem(&mine);
        assert_eq!(mine.len(), 6);
        assert!(
            (qz[k] - m).abs() < 1e-9,
            "gamma {}: {} vs {m}",
            qg[k],
            qz[k]
        );
        assert!((qse[k] - sem).abs() < 1e-9);
    }
    // the table shows the column, JSON nests it
    let table = stdout(
        &[
            "query", "--db", "t.sqlite", "--study", "tiny", "--by", "gamma1",
        ],
        d,
    );
    assert!(
        table.lines().next().unwrap().contains("<z> d=1e-2"),
        "{table}"
    );
    let json = json_of(
        &[
            "query", "--db", "t.sqlite", "--study", "tiny", "--by", "gamma1", "--format", "json",
        ],
        d,
    );
    assert_eq!(json[0]["contacts"]["analysed"], 6);

    // a job by its full id: the same <z> as stored
    let rep = json_of(
        &[
            "analyze", &ids[0], "--db", "t.sqlite", "--format", "json", "--gap", "0.01",
        ],
        d,
    );
    assert_eq!(rep["contacts"][0]["z_mean"].as_f64().unwrap(), z[0]);
    assert_eq!(rep["particles"], 120);

    // an ambiguous prefix lists its matches; 18 ids share some first digit
    let first = ids
        .iter()
        .map(|i| &i[..1])
        .find(|p| ids.iter().filter(|i| i.starts_with(*p)).count() >= 2)
        .unwrap();
    let e = refused(&["analyze", first, "--db", "t.sqlite"], d);
    assert!(e.contains("matches several jobs"), "{e}");
    for id in ids.iter().filter(|i| i.starts_with(first)).take(10) {
        assert!(e.contains(id.as_str()), "{e} lacks {id}");
    }
    let e = refused(&["analyze", "abcdef0123456789", "--db", "t.sqlite"], d);
    assert!(e.contains("no job id starts with"), "{e}");

    // every job already has its analysis; --all recomputes them to the same values
    assert!(stdout(&["analyze", "--db", "t.sqlite"], d).contains("analysed 0 finished jobs"));
    let again = stdout(&["analyze", "--fill", "--all", "--db", "t.sqlite"], d);
    assert!(again.contains("analysed 18 finished jobs"), "{again}");
    let export2 = stdout(&["export", "--db", "t.sqlite", "--study", "tiny"], d);
    assert_eq!(column(&export2, "z_1e-3"), column(&export, "z_1e-3"));

    // plot contacts: spheres and short rods only, so one figure
    let out = stdout(
        &[
            "plot", "contacts", "--db", "t.sqlite", "--study", "tiny", "--out", "c.svg",
        ],
        d,
    );
    assert!(out.contains("wrote c.svg"), "{out}");
    let svg = std::fs::read_to_string(d.join("c.svg")).unwrap();
    assert!(
        svg.contains("δ = 1e-2") && svg.contains("isostatic"),
        "svg lacks labels"
    );
    let e = refused(
        &[
            "plot", "contacts", "--db", "t.sqlite", "--out", "c.svg", "--gap", "0.5",
        ],
        d,
    );
    assert!(e.contains("stored gap tolerances"), "{e}");
}

#[test]
fn analyze_reads_a_packing_file_and_refuses_bad_input() {
    let dir = tempdir();
    let d = dir.path();
    stdout(
        &[
            "pack", "--n", "300", "--gamma", "1", "--n-tau", "300", "--out", "p.json",
        ],
        d,
    );
    let text = stdout(&["analyze", "p.json"], d);
    for want in [
        "contacts",
        "P(z)",
        "random contact equation",
        "g(r)",
        "local nematic",
        "crystallinity",
    ] {
        assert!(text.contains(want), "report lacks {want}:\n{text}");
    }
    let rep = json_of(&["analyze", "p.json", "--format", "json"], d);
    for c in rep["contacts"].as_array().unwrap() {
        let hist: u64 = c["z_hist"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .sum();
        assert_eq!(hist, 300);
    }
    assert_eq!(
        rep["contacts"].as_array().unwrap().len(),
        11,
        "the default delta scan"
    );

    for (gap, want) in [
        ("-0.1", "negative"),
        ("nan", "not a finite number"),
        ("inf", "not a finite number"),
        ("2", "above 1"),
    ] {
        let e = refused(&["analyze", "p.json", "--gap", gap], d);
        assert!(e.contains("--gap") && e.contains(want), "{gap}: {e}");
    }
    // a broken packing file names the particle and the field
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("p.json")).unwrap()).unwrap();
    doc["particles"][7]["diameter"] = serde_json::json!(-1.0);
    std::fs::write(d.join("bad.json"), doc.to_string()).unwrap();
    let e = refused(&["analyze", "bad.json"], d);
    assert!(
        e.contains("bad.json") && e.contains("particle 7: field `diameter` = -1"),
        "{e}"
    );
    doc["particles"][7]["diameter"] = serde_json::json!(1.0);
    doc["particles"][0]["length"] = serde_json::json!("__NAN__");
    let nan = doc.to_string().replace("\"__NAN__\"", "NaN");
    std::fs::write(d.join("nan.json"), nan).unwrap();
    let e = refused(&["analyze", "nan.json"], d);
    assert!(e.contains("particle 0: field `length` = NaN"), "{e}");
    let e = refused(&["analyze", "no-such-file.json"], d);
    assert!(e.contains("no such file"), "{e}");
    let e = refused(&["analyze", "abc123", "--db", "none.sqlite"], d);
    assert!(
        e.contains("none.sqlite") && e.contains("does not exist"),
        "{e}"
    );
}
