//! `fbpack compare` end to end: a tiny database made by the real binary (N = 250,
//! n_tau = 300, 2 seeds), compared with the paper; claims without data say so; a missing,
//! empty or result-less database is refused with a message naming the file.

use crate::support::*;

/// Figs. 2/4 in miniature: the three (eps, eps_r) curves at three gammas.
const FIG2: &str = r#"
name = "fig2"
replicas = 2
n = 250
n_tau = 300
[[grid]]
eps = [0.1]
eps_r = [0.0, 0.02]
gamma1 = [0.0, 0.4, 1.0]
[[grid]]
eps = [0.4]
eps_r = [0.02]
gamma1 = [0.0, 0.4, 1.0]
"#;

/// Fig. 5 in miniature: two gamma2 curves.
const FIG5: &str = r#"
name = "fig5"
replicas = 2
n = 250
n_tau = 300
eps = 0.1
eps_r = 0.02
x1 = 0.5
[grid]
gamma2 = [0.0, 0.4]
gamma1 = [0.0, 0.4, 1.0]
"#;

/// The markdown rows of claim `k` (`| k | ...`).
fn rows_of(md: &str, k: u8) -> Vec<&str> {
    let prefix = format!("| {k} | ");
    md.lines().filter(|l| l.starts_with(&prefix)).collect()
}

#[test]
fn compare_names_every_claim_and_says_no_data_where_it_has_none() {
    let tmp = tempdir();
    let dir = tmp.path();
    write(dir, "fig2.toml", FIG2);
    write(dir, "fig5.toml", FIG5);
    run_sweep(dir, "fig2.toml", "c.sqlite", &[]);

    // only fig2: claims 1, 2, 5 read it in place of fig3; the long rods (fig3 only) and
    // the mixtures (fig5) fall back to all jobs, which hold none of them
    let md = stdout(
        &["compare", "--db", "c.sqlite", "--format", "markdown"],
        dir,
    );
    assert!(md.starts_with("| # | claim | paper |"), "{md}");
    for (k, name) in [
        (1, "γ_m ≈ 0.4"),
        (2, "φ_max ≈ 0.705"),
        (3, "γ_m does not depend on ε_r"),
        (4, "φ·γ ≈ 4.5"),
        (5, "φ(γ = 0) ≈ 0.64"),
        (6, "S < 0.02"),
        (7, "only slightly higher"),
        (8, "almost 0.08"),
        (9, "densest mixture"),
        (10, "peak of φ(γ1)"),
    ] {
        let rows = rows_of(&md, k);
        assert!(!rows.is_empty(), "claim {k} missing:\n{md}");
        assert!(rows[0].contains(name), "claim {k}: {rows:?}");
    }
    for k in [1, 2, 5] {
        for r in rows_of(&md, k) {
            assert!(r.contains("study fig2"), "claim {k} source: {r}");
            assert!(r.contains("N 250") && r.contains("n_tau 300"), "{r}");
            assert!(r.contains("2 seeds"), "{r}");
        }
    }
    // the three curves of claim 3, the two sphere rows of claim 5
    assert_eq!(rows_of(&md, 3).len(), 3, "{md}");
    assert_eq!(rows_of(&md, 5).len(), 2, "{md}");
    for k in [3, 6, 7, 8] {
        for r in rows_of(&md, k) {
            assert!(r.contains("study fig2"), "claim {k} source: {r}");
            assert!(!r.contains("no data"), "{r}");
        }
    }
    // claim 6 and its finite-N baseline
    let six = rows_of(&md, 6);
    assert_eq!(six.len(), 2, "{six:?}");
    assert!(
        six[1].contains("N = 250 random isotropic axes"),
        "{}",
        six[1]
    );
    // the baseline is the kernel's, and Fig. 4 draws the same number
    let base = fbpack_kernel::order::random_axes_s(250);
    let cells: Vec<&str> = six[1].split(" | ").collect();
    assert_eq!(
        cells[3],
        format!("{:.4} ± {:.4} (500 draws)", base.mean, base.sem.unwrap()),
        "{}",
        six[1]
    );
    ok(
        &[
            "plot", "fig4", "--db", "c.sqlite", "--study", "fig2", "--out", "f4.svg",
        ],
        dir,
    );
    let svg = std::fs::read_to_string(dir.join("f4.svg")).unwrap();
    let legend = format!("random axes, N = 250 (S = {:.4})", base.mean);
    assert!(svg.contains(&legend), "{legend} not in Fig. 4");
    for k in [4, 9, 10] {
        for r in rows_of(&md, k) {
            assert!(r.contains("| no data |"), "claim {k}: {r}");
        }
    }
    assert!(
        rows_of(&md, 4)[0].contains("no study fig3 in the database"),
        "{md}"
    );
    assert!(
        rows_of(&md, 9)[0].contains("no study fig5 in the database"),
        "{md}"
    );
    assert!(md.contains("without error bars"), "{md}");

    // with fig5 the mixtures have data: one row per gamma2
    run_sweep(dir, "fig5.toml", "c.sqlite", &[]);
    let table = stdout(&["compare", "--db", "c.sqlite"], dir);
    let head: Vec<&str> = table.lines().next().unwrap().split_whitespace().collect();
    assert_eq!(head[..3], ["#", "claim", "paper"], "{table}");
    assert!(table.contains("\n(1) The paper gives"), "{table}");
    let md = stdout(
        &["compare", "--db", "c.sqlite", "--format", "markdown"],
        dir,
    );
    let nine = rows_of(&md, 9);
    assert!(
        nine[0].contains("(γ1, γ2) = (") && nine[0].contains("study fig5"),
        "{nine:?}"
    );
    let ten = rows_of(&md, 10);
    assert_eq!(ten.len(), 2, "{md}");
    assert!(
        ten[0].contains("γ2 = 0 |") && ten[1].contains("γ2 = 0.4 |"),
        "{ten:?}"
    );
    for r in ten {
        assert!(r.contains("agrees") || r.contains("disagrees"), "{r}");
    }
    assert!(rows_of(&md, 4)[0].contains("| no data |"), "{md}");
}

#[test]
fn compare_refuses_a_missing_empty_or_unfilled_database_naming_it() {
    let tmp = tempdir();
    let dir = tmp.path();
    std::fs::write(dir.join("empty.sqlite"), b"").unwrap();
    // an fbpack database with its schema but no finished job
    fbpack_scheduler::storage::store::Store::open(&dir.join("fresh.sqlite")).unwrap();
    for (file, why) in [
        ("missing.sqlite", "no such database"),
        ("empty.sqlite", "not an fbpack database"),
        ("fresh.sqlite", "no finished jobs"),
    ] {
        let out = run(&["compare", "--db", file], dir);
        let stderr = text(&out.stderr);
        assert_ne!(out.status.code(), Some(0), "{file} accepted");
        assert!(
            stderr.contains(file) && stderr.contains(why),
            "{file}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(out.stdout.is_empty(), "{file}: printed a table");
    }
    assert!(
        !dir.join("missing.sqlite").exists(),
        "compare created the file"
    );
}

#[test]
fn compare_help_lists_every_claim_of_the_paper_file_and_an_unknown_paper_is_refused() {
    let tmp = tempdir();
    let help = stdout(&["compare", "--help"], tmp.path());
    let paper = fbpack_paper::paper("bargiel2008").unwrap();
    assert_eq!(paper.claims.len(), 10);
    for c in &paper.claims {
        let label = &paper.dataset(&c.datasets[0]).unwrap().label;
        let line = format!("{}. {}", c.number, c.text_for(label));
        assert!(help.contains(&line), "{line:?} not in\n{help}");
    }
    // each claim's sources, as the file states them
    assert!(
        help.contains("from study fig5 (eps=0.1, eps_r=0.02, gamma2!=null)"),
        "{help}"
    );
    let err = refused(&["compare", "--paper", "nope"], tmp.path());
    assert!(err.contains("nope") && err.contains("bargiel2008"), "{err}");
}

/// A claim whose value depends on the contraction rate (claim 2, φ_max ≈ 0.705) is
/// judged at every rate the shipped dataset holds, each row naming its rate and its
/// study (issue 29).
#[test]
fn phi_max_is_judged_at_each_rate_of_the_shipped_dataset() {
    let dir = tempdir();
    let db = dir.path().join("shipped.sqlite");
    import_ok(&repo().join("results"), &db);
    let md = stdout(
        &["compare", "--db", word(&db), "--format", "markdown"],
        dir.path(),
    );
    let rows = rows_of(&md, 2);
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert!(rows[0].contains("at n_tau = 1e5"), "{}", rows[0]);
    assert!(
        rows[0].contains("| 0.6947 ± 0.0002 (γ1 = 0.5) |"),
        "{}",
        rows[0]
    );
    assert!(
        rows[0].contains("study fig3, N 2000, n_tau 100000"),
        "{}",
        rows[0]
    );
    assert!(rows[1].contains("at n_tau = 1e6"), "{}", rows[1]);
    assert!(
        rows[1].contains("| 0.7057 ± 0.0003 (γ1 = 0.5) |"),
        "{}",
        rows[1]
    );
    assert!(
        rows[1].contains("study fig2-1e6, N 2000, n_tau 1000000"),
        "{}",
        rows[1]
    );
    // claims that do not depend on the rate keep their one row
    assert_eq!(rows_of(&md, 1).len(), 1);
}
