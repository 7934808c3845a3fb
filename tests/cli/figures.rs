//! `fbpack plot` and `fbpack render` end to end: the files they write are checked as a
//! reader would check them (SVG parsed as XML, PNG decoded, the POV-Ray scene parsed and
//! rendered by povray in a test that needs povray: ignored by default, run by `.ci/run`).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::*;

/// Rows for Figs. 2/4 in the shape the scheduler's aggregation gives: three (ε, ε_r), a
/// few γ, spheres without S.
const ROWS_FIG2: &str = r#"[
 {"gamma1": 0.0, "gamma2": null, "eps": 0.1, "eps_r": 0.0, "n": 2000, "phi_mean": 0.636, "phi_stderr": 0.001, "s_mean": null, "s_stderr": null, "count": 10},
 {"gamma1": 0.4, "eps": 0.1, "eps_r": 0.0, "n": 2000, "phi_mean": 0.662, "phi_stderr": 0.001, "s_mean": 0.018, "s_stderr": 0.001, "count": 10},
 {"gamma1": 2.0, "eps": 0.1, "eps_r": 0.0, "n": 2000, "phi_mean": 0.60, "phi_stderr": 0.002, "s_mean": 0.019, "s_stderr": 0.001, "count": 10},
 {"gamma1": 0.0, "eps": 0.1, "eps_r": 0.02, "n": 2000, "phi_mean": 0.636, "phi_stderr": 0.001, "count": 10},
 {"gamma1": 0.4, "eps": 0.1, "eps_r": 0.02, "n": 2000, "phi_mean": 0.69, "phi_stderr": 0.001, "s_mean": 0.021, "s_stderr": 0.001, "count": 10},
 {"gamma1": 2.0, "eps": 0.1, "eps_r": 0.02, "n": 2000, "phi_mean": 0.63, "phi_stderr": 0.002, "s_mean": 0.024, "s_stderr": 0.002, "count": 9},
 {"gamma1": 0.0, "eps": 0.4, "eps_r": 0.02, "n": 2000, "phi_mean": 0.64, "phi_stderr": 0.001, "count": 10},
 {"gamma1": 0.4, "eps": 0.4, "eps_r": 0.02, "n": 2000, "phi_mean": 0.695, "phi_stderr": 0.001, "s_mean": 0.05, "s_stderr": 0.003, "count": 10},
 {"gamma1": 2.0, "eps": 0.4, "eps_r": 0.02, "n": 2000, "phi_mean": 0.64, "phi_stderr": 0.002, "s_mean": 0.08, "s_stderr": 0.004, "count": 10}
]"#;

/// The text content of every `<text>` element of an SVG document.
fn svg_texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "root element");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// Filled `<circle>` elements (the point markers; error bars draw open ones).
fn filled_circles(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("fill").is_some_and(|f| f != "none"))
        .count()
}

#[test]
fn plot_fig2_writes_an_svg_with_every_series_label() {
    let tmp = tempdir();
    let dir = tmp.path();
    let rows = dir.join("rows.json");
    std::fs::write(&rows, ROWS_FIG2).unwrap();
    let out = dir.join("fig2.svg");
    ok(
        &["plot", "fig2", "--rows", word(&rows), "--out", word(&out)],
        dir,
    );
    let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
    for label in [
        "ε = 0.1, ε_r = 0",
        "ε = 0.1, ε_r = 0.02",
        "ε = 0.4, ε_r = 0.02",
        "aspect ratio γ",
        "packing density φ",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "no text {label:?} in {texts:?}"
        );
    }
    // filled markers: one per point plus one per legend entry (3 series × 3 γ + 3); the
    // error bars add an open circle each
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(filled_circles(&svg), 12, "filled circles in the SVG");
}

#[test]
fn plot_fig4_from_csv_leaves_out_spheres_and_draws_the_random_baseline() {
    let tmp = tempdir();
    let dir = tmp.path();
    let rows = dir.join("rows.csv");
    std::fs::write(
        &rows,
        "gamma1,gamma2,eps,eps_r,n,phi_mean,phi_stderr,s_mean,s_stderr,count\n\
         0,,0.1,0.02,500,0.63,0.002,,,3\n\
         0.4,,0.1,0.02,500,0.66,0.002,0.04,0.003,3\n\
         1,,0.1,0.02,500,0.65,0.002,0.045,0.004,3\n",
    )
    .unwrap();
    let out = dir.join("fig4.svg");
    ok(
        &["plot", "fig4", "--rows", word(&rows), "--out", word(&out)],
        dir,
    );
    let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
    assert!(
        texts.iter().any(|t| t == "ε = 0.1, ε_r = 0.02"),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t.starts_with("random axes, N = 500")),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t == "nematic order parameter S"),
        "{texts:?}"
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        filled_circles(&svg),
        3,
        "two rods and one legend marker, no sphere point"
    );
}

#[test]
fn plot_fig3_and_fig5_write_pngs_of_the_requested_size() {
    let tmp = tempdir();
    let dir = tmp.path();
    let rows = dir.join("rows.json");
    let mut json = Vec::new();
    for (g, n, phi) in [
        (0.0, 2000, 0.636),
        (0.4, 2000, 0.69),
        (2.0, 2000, 0.63),
        (10.0, 2000, 0.45),
        (20.0, 2000, 0.225),
        (40.0, 6000, 0.112),
        (80.0, 15000, 0.056),
    ] {
        json.push(format!(r#"{{"gamma1": {g}, "eps": 0.1, "eps_r": 0.02, "n": {n}, "phi_mean": {phi}, "phi_stderr": 0.002, "count": 10}}"#));
    }
    for g2 in [0.0, 0.4, 2.0] {
        for g1 in [0.0, 0.4, 1.0, 2.0] {
            json.push(format!(r#"{{"gamma1": {g1}, "gamma2": {g2}, "x1": 0.5, "eps": 0.1, "eps_r": 0.02, "n": 2000, "phi_mean": 0.65, "phi_stderr": 0.002, "count": 10}}"#));
        }
    }
    std::fs::write(&rows, format!("[{}]", json.join(",\n"))).unwrap();
    for (fig, size, (w, h)) in [
        ("fig3", "800x560", (800, 560)),
        ("fig5", "640x480", (640, 480)),
    ] {
        let out = dir.join(format!("{fig}.png"));
        ok(
            &[
                "plot",
                fig,
                "--rows",
                word(&rows),
                "--out",
                word(&out),
                "--size",
                size,
            ],
            dir,
        );
        let bytes = std::fs::read(&out).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{fig}: PNG signature");
        let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
        let mut reader = decoder.read_info().expect("PNG header decodes");
        assert_eq!(
            (reader.info().width, reader.info().height),
            (w, h),
            "{fig}: size"
        );
        let mut buf = vec![0; reader.output_buffer_size()];
        let frame = reader.next_frame(&mut buf).expect("PNG data decodes");
        let px = &buf[..frame.buffer_size()];
        // drawn, not blank: a white background with a fair share of non-white pixels
        let step = frame.line_size / w as usize;
        let non_white = px
            .chunks(step)
            .filter(|c| c.iter().take(3).any(|&v| v < 200))
            .count();
        let share = non_white as f64 / (w * h) as f64;
        assert!(
            share > 0.01 && share < 0.5,
            "{fig}: {share} of the pixels are drawn"
        );
    }
}

#[test]
fn plot_refuses_missing_rows_bad_extensions_and_empty_selections() {
    let tmp = tempdir();
    let dir = tmp.path();
    write(dir, "rows.json", ROWS_FIG2);
    let plot = |fig: &str, rows: bool, out: &str| {
        let mut args = vec!["plot", fig, "--out", out];
        if rows {
            args.extend(["--rows", "rows.json"]);
        }
        refused(&args, dir)
    };
    let err = plot("fig2", false, "x.svg");
    assert!(err.contains("--rows"), "{err}");
    let err = plot("fig2", true, "x.pdf");
    assert!(err.contains(".svg or .png"), "{err}");
    // Fig. 5 needs bidisperse rows; these are all monodisperse
    let err = plot("fig5", true, "x.svg");
    assert!(err.contains("bidisperse"), "{err}");
    assert!(!dir.join("x.svg").exists());
    write(dir, "rows.json", "[{\"gamma1\": 1}]");
    plot("fig2", true, "x.svg");
}

fn povray() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("povray"))
        .find(|p| p.is_file())
}

/// A real packing, a small rods and spheres mixture (so both shapes and the periodic
/// images of particles that cross a face appear), packed and rendered in `dir` to `p.pov`
/// at 160 × 120 with the `extra` arguments of `render`; the scene, checked for what every
/// scene holds: a camera, a light, both shapes, and the boundary particles cut to the box.
fn render_mixture(dir: &Path, extra: &[&str]) -> String {
    let packing = dir.join("p.json");
    ok(
        &[
            "pack",
            "--n",
            "120",
            "--gamma",
            "1.0",
            "--gamma2",
            "0",
            "--n-tau",
            "300",
            "--out",
            word(&packing),
        ],
        dir,
    );
    let scene = dir.join("p.pov");
    let mut args = vec![
        "render",
        word(&packing),
        "--out",
        word(&scene),
        "--width",
        "160",
        "--height",
        "120",
    ];
    args.extend(extra);
    ok(&args, dir);
    let pov = std::fs::read_to_string(&scene).unwrap();
    assert!(pov.contains("camera {") && pov.contains("light_source {"));
    assert!(
        pov.contains("intersection {") && pov.contains("cutaway_textures"),
        "boundary particles are cut to the box"
    );
    let calls = |m: &str| {
        pov.lines()
            .filter(|line| line.trim_start().starts_with(m))
            .count()
    };
    let (rods, spheres) = (calls("SC("), calls("SP("));
    assert!(
        rods >= 60 && spheres >= 60 && rods + spheres > 120,
        "{rods} rods, {spheres} spheres: images of boundary particles expected"
    );
    pov
}

/// The scene alone (`--no-png`), without povray: see `render_mixture`.
#[test]
fn render_writes_a_scene_of_both_shapes_cut_to_the_box() {
    let tmp = tempdir();
    render_mixture(tmp.path(), &["--no-png"]);
}

/// The scene rendered by povray to a PNG of the requested size, and a broken scene refused
/// by povray. Needs povray, so it is ignored in the default suite; `.ci/run` runs it with
/// `--ignored` where povray is installed, and run so it fails without povray.
#[test]
#[ignore = "needs povray: run by .ci/run with --ignored"]
fn render_writes_a_scene_that_povray_parses_and_renders() {
    let povray = povray().expect("povray is not on PATH (apt-get install povray)");
    let tmp = tempdir();
    let dir = tmp.path();
    let png = dir.join("p.png");
    let pov = render_mixture(dir, &["--png", word(&png)]);
    let bytes = std::fs::read(&png).expect("povray wrote the PNG");
    let reader = png::Decoder::new(std::io::Cursor::new(&bytes))
        .read_info()
        .expect("PNG decodes");
    assert_eq!((reader.info().width, reader.info().height), (160, 120));
    // a scene with a syntax error must make `fbpack render` fail, not pass silently
    let broken = dir.join("broken.pov");
    std::fs::write(&broken, format!("{pov}\nsphere {{ <0,0,0> 1 \n")).unwrap();
    let out = Command::new(povray)
        .args([
            format!("+I{}", broken.display()),
            format!("+O{}", dir.join("b.png").display()),
        ])
        .args(["+W16", "+H16", "-D", "-P"])
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "povray accepted a broken scene: the check above would prove nothing"
    );
}

#[test]
fn render_fails_when_povray_fails() {
    let tmp = tempdir();
    let dir = tmp.path();
    let packing = dir.join("p.json");
    std::fs::write(&packing, r#"{"box": 5.0, "phi": 0.1, "particles": [{"center": [1, 1, 1], "axis": [0, 0, 1], "diameter": 1, "length": 1, "species": 0}]}"#).unwrap();
    let falsy = ["/bin/false", "/usr/bin/false"]
        .into_iter()
        .find(|p| Path::new(p).is_file())
        .expect("a `false` program");
    let out = fbpack()
        .args([
            "render",
            word(&packing),
            "--out",
            word(&dir.join("p.pov")),
            "--png",
            word(&dir.join("p.png")),
        ])
        .env("POVRAY", falsy)
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "a failing povray must fail the command"
    );
    assert!(
        text(&out.stderr).contains("povray failed"),
        "{}",
        text(&out.stderr)
    );
    assert!(
        dir.join("p.pov").is_file(),
        "the scene is written before povray runs"
    );
}

/// The per-job rows of `fbpack export --format csv`, as (column name → cell) maps.
fn export_rows(db: &Path) -> Vec<std::collections::HashMap<String, String>> {
    csv_records(&stdout(
        &["export", "--db", word(db), "--format", "csv"],
        db.parent().unwrap(),
    ))
}

/// Guards `plot --db`, which once answered "not connected yet", and `render JOB`.
#[test]
fn plot_and_render_read_a_study_from_the_database() {
    let (tmp, db) = study_dir(
        "name = \"tiny\"\nreplicas = 2\nn = 200\nn_tau = 300\neps = 0.1\neps_r = 0.02\n\n[grid]\ngamma1 = [0.0, 0.4]\n",
    );
    let dir = tmp.path();
    // no study `fig3` in the database: its only study is used, and said so
    let out = ok(
        &["plot", "fig3", "--db", "db.sqlite", "--out", "fig3.svg"],
        dir,
    );
    assert!(text(&out.stderr).contains("`tiny`"));
    assert!(text(&out.stdout).contains("(1 series, 2 points)"));
    let svg = std::fs::read_to_string(dir.join("fig3.svg")).unwrap();
    let texts = svg_texts(&svg);
    assert!(
        texts.iter().any(|t| t == "ε = 0.1, ε_r = 0.02"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t.contains("N = 200")), "{texts:?}");
    let markers = filled_circles(&svg);
    assert!(markers >= 2, "{markers} point markers");
    // a study that is not there: refused, naming the ones that are
    let err = refused(
        &[
            "plot",
            "fig3",
            "--db",
            "db.sqlite",
            "--study",
            "nope",
            "--out",
            "fig3.svg",
        ],
        dir,
    );
    assert!(err.contains("nope") && err.contains("tiny"), "{err}");

    // render a job's stored packing by a prefix of its id
    let rows = export_rows(&db);
    assert_eq!(rows.len(), 4);
    let id = &rows[0]["job"];
    let render = |what: &str, out: &str| {
        let mut args = vec!["render", what, "--out", out, "--no-png"];
        if what != "job.json" {
            args.extend(["--db", "db.sqlite"]);
        }
        run(&args, dir)
    };
    let out = succeeded(&["render", &id[..10]], render(&id[..10], "job.pov"));
    assert!(
        text(&out.stdout).contains("(200 particles)"),
        "{}",
        text(&out.stdout)
    );
    let scene = std::fs::read_to_string(dir.join("job.pov")).unwrap();
    // the same packing through `export --job` and the file path gives the same scene
    ok(
        &[
            "export",
            "--db",
            "db.sqlite",
            "--job",
            id,
            "--out",
            "job.json",
        ],
        dir,
    );
    succeeded(&["render", "job.json"], render("job.json", "file.pov"));
    assert_eq!(
        scene,
        std::fs::read_to_string(dir.join("file.pov")).unwrap()
    );
    // neither a file nor a job
    for bad in ["no-such-file.json", "ffffffffffff"] {
        let out = render(bad, "job.pov");
        assert!(!out.status.success(), "{bad} was accepted");
    }
}

/// `fbpack cost` against the same numbers recomputed here from the per-job export.
#[test]
fn cost_prints_bias_and_the_cheapest_setting_and_plot_cost_draws_them() {
    let (tmp, db) = study_dir(
        "name = \"acc\"\nreplicas = 3\neps = 0.1\neps_r = 0.02\ngamma1 = 0.0\n\n[grid]\nn = [200, 400]\nn_tau = [100, 1000]\n",
    );
    let dir = tmp.path();
    let printed = stdout(
        &[
            "cost",
            "--db",
            "db.sqlite",
            "--target-se",
            "0.002",
            "--target-bias",
            "1",
        ],
        dir,
    );
    assert!(
        printed.contains("reference N = 400, n_tau = 1000"),
        "{printed}"
    );
    // per setting: mean phi, sd, mean CPU from the jobs
    let rows = export_rows(&db);
    assert_eq!(rows.len(), 12);
    let setting = |n: &str, tau: &str| {
        let phis: Vec<f64> = rows
            .iter()
            .filter(|r| r["n"] == n && r["n_tau"] == tau)
            .map(|r| r["phi"].parse().unwrap())
            .collect();
        let cpu: Vec<f64> = rows
            .iter()
            .filter(|r| r["n"] == n && r["n_tau"] == tau)
            .map(|r| r["cpu_seconds"].parse().unwrap())
            .collect();
        let (m, sd, _) = mean_std_sem(&phis);
        (m, sd, mean_std_sem(&cpu).0)
    };
    let (ref_mean, _, _) = setting("400", "1000");
    let mut best: Option<(f64, &str, &str, u64)> = None;
    for (n, tau) in [
        ("200", "100"),
        ("200", "1000"),
        ("400", "100"),
        ("400", "1000"),
    ] {
        let (m, sd, cpu) = setting(n, tau);
        let line = printed
            .lines()
            .find(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                w.len() > 2 && w[0] == n && w[1] == tau
            })
            .unwrap_or_else(|| panic!("no line for N {n}, n_tau {tau}:\n{printed}"));
        if (n, tau) != ("400", "1000") {
            let bias = format!("{:+.5}", m - ref_mean);
            assert!(line.contains(&bias), "bias {bias} not in {line:?}");
        } else {
            assert!(line.contains("(reference)"), "{line}");
        }
        let r = ((sd / 0.002).powi(2) * (1.0 - 1e-12)).ceil().max(2.0) as u64;
        let total = r as f64 * cpu;
        if best.is_none_or(|b| total < b.0) {
            best = Some((total, n, tau, r));
        }
    }
    let (total, n, tau, r) = best.unwrap();
    let want = format!("N = {n}, n_tau = {tau}, {r} replicas, {total:.1} CPU s");
    assert!(printed.contains(&want), "want {want:?} in\n{printed}");

    let svg = dir.join("cost.svg");
    ok(
        &["plot", "cost", "--db", word(&db), "--out", word(&svg)],
        dir,
    );
    let texts = svg_texts(&std::fs::read_to_string(&svg).unwrap());
    for label in ["N = 200", "N = 400", "CPU seconds per packing"] {
        assert!(texts.iter().any(|t| t == label), "{label}: {texts:?}");
    }
    // plot cost needs the database
    let out = run(
        &["plot", "cost", "--rows", word(&svg), "--out", word(&svg)],
        dir,
    );
    assert!(!out.status.success());
}
