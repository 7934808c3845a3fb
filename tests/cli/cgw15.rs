//! CGW'15 (ellipsoids 1 : α^β : α) end to end: a small study under the quick study's
//! name run by the real binary, `fbpack plot cgw15` drawing one curve per β, and
//! `fbpack compare --paper cgw15` judging the three claims on values worked out here
//! from the per-job rows of `fbpack export`.

use std::collections::HashMap;

use crate::support::*;

/// `sweeps/cgw15-quick.toml` in miniature: two β curves of three α, 2 seeds.
const SMALL: &str = r#"
name = "cgw15-quick"
replicas = 2
shape = "ellipsoid"
n = 200
eps = 0.1
eps_r = 0.6
n_tau = 1000
eta0 = 0.8
[[grid]]
beta = [0.0]
alpha = [1.2, 1.8, 2.6]
[[grid]]
beta = [0.5]
alpha = [1.44, 1.69, 2.56]
"#;

/// Per (α, β) (as text, the export's cells) the values of column `col` of its jobs.
fn per_point(rows: &[HashMap<String, String>], col: &str) -> Vec<((String, String), Vec<f64>)> {
    let mut out: Vec<((String, String), Vec<f64>)> = Vec::new();
    for r in rows {
        let key = (r["alpha"].clone(), r["beta"].clone());
        let v: f64 = r[col].parse().unwrap_or_else(|_| panic!("{col} of {r:?}"));
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, vs)) => vs.push(v),
            None => out.push((key, vec![v])),
        }
    }
    out
}

/// The largest mean of `col` over the points, its standard error, and the (α, β) of
/// every point with that mean (ties are the rule for a share that is 0 everywhere).
fn largest(rows: &[HashMap<String, String>], col: &str) -> (f64, f64, Vec<String>) {
    let means: Vec<((String, String), f64, f64)> = per_point(rows, col)
        .into_iter()
        .map(|(k, v)| {
            let (m, _, se) = mean_std_sem(&v);
            (k, m, se)
        })
        .collect();
    let top = means.iter().map(|m| m.1).fold(f64::NEG_INFINITY, f64::max);
    let at: Vec<&((String, String), f64, f64)> = means.iter().filter(|m| m.1 == top).collect();
    (
        top,
        at[0].2,
        at.iter()
            .map(|((a, b), ..)| format!("(α, β) = ({a}, {b})"))
            .collect(),
    )
}

#[test]
fn plot_cgw15_draws_a_curve_per_beta_and_compare_judges_its_claims() {
    let tmp = tempdir();
    let dir = tmp.path();
    write(dir, "small.toml", SMALL);
    run_sweep(dir, "small.toml", "e.sqlite", &[]);

    // no study cgw15: the database's only one, cgw15-quick, is drawn
    let out = ok(
        &["plot", "cgw15", "--db", "e.sqlite", "--out", "f.svg"],
        dir,
    );
    assert!(
        text(&out.stdout).contains("(2 series, 6 points)"),
        "{}",
        text(&out.stdout)
    );
    assert!(
        text(&out.stderr).contains("cgw15-quick"),
        "{}",
        text(&out.stderr)
    );
    let svg = std::fs::read_to_string(dir.join("f.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG is well-formed XML");
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    for label in ["β = 0", "β = 0.5", "packing density φ"] {
        assert!(texts.contains(&label), "no text {label:?} in {texts:?}");
    }
    assert!(!texts.contains(&"β = 1"), "{texts:?}");
    // the study by name gives the same figure
    ok(
        &[
            "plot",
            "cgw15",
            "--db",
            "e.sqlite",
            "--study",
            "cgw15-quick",
            "--out",
            "g.svg",
        ],
        dir,
    );
    assert_eq!(svg, std::fs::read_to_string(dir.join("g.svg")).unwrap());

    // the claims, against the per-job rows
    let rows = csv_records(&stdout(
        &["export", "--db", "e.sqlite", "--format", "csv"],
        dir,
    ));
    assert_eq!(rows.len(), 12);
    let (phi, se, phi_at) = largest(&rows, "phi");
    let (crystal, crystal_se, crystal_at) = largest(&rows, "crystal_share");
    let md = stdout(
        &[
            "compare", "--db", "e.sqlite", "--paper", "cgw15", "--format", "markdown",
        ],
        dir,
    );
    let claim =
        |k: u8| -> Vec<String> { claim_row(&md, k).split(" | ").map(str::to_string).collect() };
    let data = "study cgw15-quick, N 200, n_tau 1000, 6 points, 2 seeds |";
    // columns: #, claim, paper, fbpack, difference, verdict, data
    let c1 = claim(1);
    assert_eq!(phi_at.len(), 1, "a tie of mean φ: {phi_at:?}");
    assert_eq!(
        c1[3],
        format!("{} (φ = {phi:.4} ± {se:.4})", phi_at[0]),
        "{md}"
    );
    let at_paper = phi_at[0] == "(α, β) = (1.69, 0.5)";
    assert_eq!(c1[5].starts_with("max at (1.69, 0.5)"), at_paper, "{md}");
    assert!(c1[6].starts_with(data), "{md}");
    let c2 = claim(2);
    assert_eq!(c2[2], "0.719");
    assert_eq!(
        c2[4],
        format!("{:+.4} ± {se:.4}", phi - 0.719),
        "claim 2:\n{md}"
    );
    assert_eq!(
        c2[5],
        format!("outside ({:.1} se)", (phi - 0.719).abs() / se)
    );
    let c3 = claim(3);
    let (value, at) = c3[3].split_once(" ((").expect("value (location)");
    assert_eq!(value, format!("{crystal:.4} ± {crystal_se:.4}"), "{md}");
    let at = format!("({}", at.strip_suffix(')').expect("a closing parenthesis"));
    assert!(crystal_at.contains(&at), "{at} not among {crystal_at:?}");
    // below 0.02 when the mean + 2 se is; above when the mean − 2 se is
    let (hi, lo) = (crystal + 2.0 * crystal_se, crystal - 2.0 * crystal_se);
    let verdict = if hi < 0.02 {
        format!("holds: crystal share + 2 se = {hi:.4} < 0.02")
    } else if lo > 0.02 {
        format!("fails: crystal share − 2 se = {lo:.4} > 0.02")
    } else {
        format!("not shown: crystal share + 2 se = {hi:.4} ≥ 0.02")
    };
    assert_eq!(c3[5], verdict, "{md}");

    // `fbpack serve` offers the figure and shows an ellipsoid study as it first, whatever
    // its name
    write(
        dir,
        "other.toml",
        &SMALL
            .replace("cgw15-quick", "shapes")
            .replace("replicas = 2", "replicas = 1"),
    );
    run_sweep(dir, "other.toml", "e.sqlite", &[]);
    let s = Serve::start(&dir.join("e.sqlite"), &[]);
    for study in ["cgw15-quick", "shapes"] {
        let v = s.get(&format!("/api/study/{study}")).json();
        assert_eq!(v["default_figure"], "cgw15", "{study}: {v}");
        let figures = v["figures"].as_array().unwrap();
        assert!(
            figures.iter().any(|f| f["name"] == "cgw15"),
            "{study}: {figures:?}"
        );
        assert!(
            !figures.iter().any(|f| f["name"] == "fig5"),
            "{study}: {figures:?}"
        );
    }
    let svg = s.get("/study/shapes/figure.svg").text();
    assert!(svg.contains("β = 0.5"), "{svg}");
    drop(s);

    // the sphere database of another paper has no ellipsoids: no data, and which study
    // provides them
    write(
        dir,
        "spheres.toml",
        "name = \"s\"\nreplicas = 1\nn = 100\nn_tau = 200\n[grid]\ngamma1 = [0.0]\n",
    );
    run_sweep(dir, "spheres.toml", "s.sqlite", &[]);
    let md = stdout(
        &[
            "compare", "--db", "s.sqlite", "--paper", "cgw15", "--format", "markdown",
        ],
        dir,
    );
    for k in 1..=3 {
        let row = claim_row(&md, k);
        assert!(
            row.contains("no data") && row.contains("sweeps/cgw15.toml"),
            "{row}"
        );
    }
    let e = refused(
        &["plot", "cgw15", "--db", "s.sqlite", "--out", "h.svg"],
        dir,
    );
    assert!(e.contains("alpha"), "{e}");
}

/// The markdown row of claim `k`.
fn claim_row(md: &str, k: u8) -> String {
    md.lines()
        .find(|l| l.starts_with(&format!("| {k} | ")))
        .unwrap_or_else(|| panic!("no claim {k} in\n{md}"))
        .to_string()
}
