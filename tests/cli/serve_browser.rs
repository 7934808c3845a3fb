//! `fbpack serve` in a real browser (issue 18): headless Chromium, driven over WebDriver
//! by chromedriver, loads each view of a study database this test makes with `fbpack
//! run`, and checks what a person would see there: the studies' counts, the grid-point
//! table against `fbpack query --format json`, the figure against `fbpack plot`'s, a
//! job's parameters and result against `fbpack export`, a 3D view that has drawn
//! particles, turns when dragged, zooms on the wheel and recolours by orientation; and
//! the live update: jobs that start and finish while a page is open show up without a
//! reload. A screenshot of each view is kept under `target/serve-screenshots/`.
//!
//! It needs Chromium and chromedriver, so it is ignored in the default suite (`cargo test`
//! lists it as ignored) and run on its own where they are installed, as `.ci/run` does:
//! `cargo test -p fbpack-cli --test cli serve_browser -- --ignored`; run so, it fails when
//! either is missing. `FBPACK_CHROMIUM` and `FBPACK_CHROMEDRIVER` name other binaries.
//! [`pages`] checks the shipped dataset's pages and a live study's the same way (issue
//! 29): no console error, no horizontal overflow, the shipped packings drawn, a quiet
//! finished study.

mod pages;

use std::path::Path;
use std::process::Child;

use serde_json::{json, Value};

use crate::support::*;

/// A study of one job that runs while pages are open. The job must outlast the front
/// page's idle poll (10 s: nothing runs before it starts), then the study page's load and
/// two of its 1.5 s polls, and in the page test stay running while three live pages are
/// checked at two widths: at n_tau 10^6 it takes about 40 s of one core on a machine like
/// CI's. At n_tau 2·10^5 it took 8.6 s in CI's run of bae7217, shorter than that poll,
/// and the front page missed it.
const SLOW_STUDY: &str = "name = \"slow\"\ndescription = \"one slower job\"\nn = 2000\ngamma1 = 1.0\nn_tau = 1000000\nseed = 0\n";

fn fmt_pm(st: &Value, digits: usize) -> String {
    if st.is_null() {
        return "–".into();
    }
    let mean = st["mean"].as_f64().unwrap();
    match st["sem"].as_f64() {
        Some(se) => format!("{mean:.digits$} ± {se:.digits$}"),
        None => format!("{mean:.digits$}"),
    }
}

/// The visible grid-point table equals `fbpack query --format json` for the study: key
/// cells as numbers, the count, φ and S as mean ± se at the shown digits.
fn check_table(s: &Session<'_>, db: &Path, study: &str) {
    let want = json_of(
        &[
            "query",
            "--db",
            word(db),
            "--study",
            study,
            "--format",
            "json",
        ],
        db.parent().unwrap(),
    );
    let want = want.as_array().unwrap();
    let got = s.js("const t = document.getElementById('table');
         return {head: [...t.tHead.rows[0].cells].map(c => c.textContent),
                 rows: [...t.tBodies[0].rows].map(r => [...r.cells].map(c => c.textContent))};");
    let head: Vec<String> = serde_json::from_value(got["head"].clone()).unwrap();
    let rows: Vec<Vec<String>> = serde_json::from_value(got["rows"].clone()).unwrap();
    assert_eq!(rows.len(), want.len(), "table rows: {rows:?} vs {want:?}");
    let col = |name: &str| {
        head.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {head:?}"))
    };
    let keys: Vec<&String> = head.iter().take(col("count")).collect();
    for (r, w) in rows.iter().zip(want) {
        for (i, k) in keys.iter().enumerate() {
            let shown: f64 = r[i]
                .parse()
                .unwrap_or_else(|_| panic!("{k} cell {:?}", r[i]));
            assert_eq!(Some(shown), w[k.as_str()].as_f64(), "{k} in {r:?} vs {w}");
        }
        assert_eq!(r[col("count")], w["count"].to_string(), "{r:?} vs {w}");
        assert_eq!(
            r[col("φ (mean ± se)")],
            fmt_pm(&w["phi"], 5),
            "{r:?} vs {w}"
        );
        assert_eq!(r[col("S (mean ± se)")], fmt_pm(&w["s"], 4), "{r:?} vs {w}");
    }
}

/// What `fbpack plot KIND --db DB --study STUDY --out F.svg` writes.
fn plot_svg(dir: &Path, db: &Path, study: &str, kind: &str) -> String {
    let out = dir.join(format!("{study}-{kind}.svg"));
    ok(
        &[
            "plot",
            kind,
            "--db",
            word(db),
            "--study",
            study,
            "--out",
            word(&out),
        ],
        dir,
    );
    std::fs::read_to_string(out).unwrap()
}

fn run_in_background(sweep: &Path, db: &Path) -> Child {
    background(
        &[
            "run",
            word(sweep),
            "--db",
            word(db),
            "--jobs",
            "1",
            "--quiet",
        ],
        db.parent().unwrap(),
    )
    .spawn()
    .unwrap()
}

fn finish(mut c: Child, what: &str) {
    let out = c.wait().unwrap();
    assert!(out.success(), "{what} failed");
}

#[test]
#[ignore = "needs chromium and chromedriver: run by .ci/run with --ignored"]
fn each_view_shows_what_the_cli_says_and_stays_live_in_chromium() {
    let (chromium, chromedriver) = programs();
    let shots = shots_dir();
    let dir = tempdir();
    let db = study_db(dir.path());
    let dbs = db.to_str().unwrap();
    let server = Serve::start(&db, &[]);
    let driver = Driver::start(&chromedriver);
    let profile = dir.path().join("chromium-profile");
    let s = Session::new(&driver, &chromium, &profile, shots.clone());

    // --- the studies ---------------------------------------------------------------
    let export = json_of(
        &[
            "export", "--db", dbs, "--study", "watch", "--format", "json",
        ],
        dir.path(),
    );
    let jobs = export.as_array().unwrap();
    assert_eq!(jobs.len(), 4);
    let cpu: f64 = jobs
        .iter()
        .map(|j| j["cpu_seconds"].as_f64().unwrap())
        .sum();
    s.goto(&server.url("/"));
    let row = s.wait(
        "the studies table",
        30,
        "const r = document.querySelector('#studies tr[data-study=\"watch\"]');
         return r && [...r.cells].map(c => c.textContent);",
    );
    let cells: Vec<String> = serde_json::from_value(row).unwrap();
    // study, description, progress, done, running, pending, failed, total, CPU s, ETA
    assert_eq!(cells[0], "watch");
    assert_eq!(cells[1], "serve test study");
    assert_eq!(&cells[3..8], ["4", "0", "0", "0", "4"], "{cells:?}");
    assert_eq!(cells[8], format!("{cpu:.1}"), "{cells:?}");
    assert_eq!(cells[9], "finished");
    s.shot("studies");

    // --- a study, reached by its link ----------------------------------------------------
    s.click("#studies tr[data-study=\"watch\"] a");
    s.wait(
        "the study page",
        30,
        "return location.pathname === '/study/watch' && document.querySelectorAll('#table tbody tr').length === 2
                && document.querySelectorAll('#jobs tbody tr').length === 4;",
    );
    check_table(&s, &db, "watch");
    let fig = s.wait(
        "the figure",
        30,
        "const i = document.getElementById('figure');
         return i.complete && i.naturalWidth > 0 && i.dataset.version === '4' && [i.naturalWidth, i.naturalHeight];",
    );
    assert_eq!(fig, json!([900, 650]));
    let (_, _, rgb) = s.element_pixels("#figure");
    let drawn = share_not(&rgb, [255, 255, 255]);
    assert!(drawn > 0.02, "the figure is blank ({drawn})");
    // the same SVG as `fbpack plot fig3` draws
    let served = server.get("/study/watch/figure.svg?figure=fig3");
    assert_eq!(served.status, 200);
    assert!(
        served.text() == plot_svg(dir.path(), &db, "watch", "fig3"),
        "the served figure differs from fbpack plot's"
    );
    s.shot("study");
    // another figure by its tab: S against gamma, as `fbpack plot fig4` draws it
    s.click("#figures a.tab[title*='nematic']");
    s.wait(
        "the fig4 page",
        30,
        "const i = document.getElementById('figure');
         return location.search.includes('figure=fig4') && i.complete && i.naturalWidth > 0 && i.dataset.version === '4';",
    );
    assert!(
        server.get("/study/watch/figure.svg?figure=fig4").text()
            == plot_svg(dir.path(), &db, "watch", "fig4")
    );

    // --- a job, reached from the study's job list -------------------------------------------
    let rod = jobs
        .iter()
        .find(|j| j["params"]["gamma1"].as_f64() == Some(0.5))
        .unwrap();
    let id = rod["job"].as_str().unwrap();
    s.goto(&server.url("/study/watch"));
    s.wait(
        "the job list",
        30,
        "return document.querySelectorAll('#jobs tbody tr').length === 4;",
    );
    s.click(&format!("#jobs tr[data-job=\"{id}\"] a"));
    s.wait(
        "the 3D view",
        60,
        "const c = document.getElementById('viewer');
         return location.pathname.startsWith('/job/') && (c.dataset.drawn || c.dataset.error);",
    );
    let err = s.js("return document.getElementById('viewer').dataset.error || null;");
    assert!(err.is_null(), "the 3D view failed: {err}");
    assert_eq!(
        s.js("return document.getElementById('viewer').dataset.drawn;"),
        json!("150")
    );
    let kv = s.js(
        "return Object.fromEntries([...document.querySelectorAll('#params tr, #result tr')]
                 .map(r => [r.dataset.key, r.cells[1].textContent]));",
    );
    assert_eq!(kv["n"], json!("150"));
    assert_eq!(kv["gamma1"], json!("0.5"));
    assert_eq!(kv["seed"], json!(rod["params"]["seed"].to_string()));
    assert_eq!(kv["n_tau"], json!("2000"));
    assert_eq!(
        kv["phi"],
        json!(format!("{:.6}", rod["phi"].as_f64().unwrap()))
    );
    assert_eq!(
        kv["S"],
        json!(format!("{:.5}", rod["nematic_s"].as_f64().unwrap()))
    );
    assert_eq!(kv["iterations"], json!(rod["iterations"].to_string()));
    s.wait(
        "the history plot",
        30,
        "const i = document.getElementById('history'); return i.dataset.loaded === '1' && i.naturalWidth > 0;",
    );
    let (w, h, species) = s.element_pixels("#viewer");
    let size = s
        .js("const c = document.getElementById('viewer'); return [c.offsetWidth, c.offsetHeight];");
    assert_eq!(json!([w, h]), size, "the screenshot is not the canvas");
    let drawn = share_not(&species, BACKGROUND);
    assert!(
        drawn > 0.10,
        "the 3D view drew {:.1} % of its pixels",
        drawn * 100.0
    );
    assert!(share_not_blue(&species) < 0.01, "species 0 is drawn blue");
    let shot = s.shot("job");
    assert!(!shot.is_empty());

    // rotate: drag across the canvas
    let canvas = s.element("#viewer");
    let frames = |s: &Session<'_>| {
        s.js("return Number(document.getElementById('viewer').dataset.frames);")
            .as_u64()
            .unwrap()
    };
    let f0 = frames(&s);
    s.actions(json!([{
        "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
        "actions": [
            {"type": "pointerMove", "duration": 0, "origin": {ELEMENT: canvas}, "x": -100, "y": 0},
            {"type": "pointerDown", "button": 0},
            {"type": "pointerMove", "duration": 400, "origin": "pointer", "x": 200, "y": 60},
            {"type": "pointerUp", "button": 0}
        ]
    }]));
    assert!(frames(&s) > f0, "dragging drew no frame");
    let (_, _, turned) = s.element_pixels("#viewer");
    let changed = turned
        .chunks(3)
        .zip(species.chunks(3))
        .filter(|(a, b)| a != b)
        .count() as f64
        / (w * h) as f64;
    assert!(
        changed > 0.05,
        "a drag changed {:.1} % of the view",
        changed * 100.0
    );
    // zoom: the wheel brings the packing closer, so it covers more of the view
    let f1 = frames(&s);
    s.actions(json!([{
        "type": "wheel", "id": "wheel",
        "actions": [{"type": "scroll", "x": 0, "y": 0, "deltaX": 0, "deltaY": -600, "duration": 200, "origin": {ELEMENT: canvas}}]
    }]));
    s.wait(
        "the zoom",
        10,
        &format!("return Number(document.getElementById('viewer').dataset.frames) > {f1};"),
    );
    let (_, _, zoomed) = s.element_pixels("#viewer");
    let closer = share_not(&zoomed, BACKGROUND);
    let before = share_not(&turned, BACKGROUND);
    assert!(
        closer > before + 0.02,
        "zooming in: {before:.3} -> {closer:.3} of the view covered"
    );
    // recolour by orientation: rods now take colours other than the species' blue
    s.click("#colour option[value='orientation']");
    s.wait(
        "the orientation colours",
        10,
        "return document.getElementById('viewer').dataset.colour === 'orientation';",
    );
    let (_, _, oriented) = s.element_pixels("#viewer");
    assert!(
        share_not_blue(&oriented) > 0.05,
        "orientation colours: {:.3}",
        share_not_blue(&oriented)
    );
    s.click("#reset");
    s.shot("job-orientation");

    // an unknown study: a page that names it
    s.goto(&server.url("/study/no-such-study"));
    let e = s.wait(
        "the 404 page",
        10,
        "return document.getElementById('error')?.textContent;",
    );
    assert!(
        e.as_str()
            .unwrap()
            .contains("no study named `no-such-study`"),
        "{e}"
    );
    s.shot("not-found");

    // --- live: jobs finish while the study's page is open --------------------------------
    s.goto(&server.url("/study/watch"));
    s.wait(
        "the study page",
        30,
        "return document.querySelectorAll('#jobs tbody tr').length === 4;",
    );
    s.js("window.fbpackNoReload = 1; return 1;");
    let widened = write(dir.path(), "watch3.toml", &watch_sweep(3));
    finish(run_in_background(&widened, &db), "fbpack run watch3.toml");
    s.wait(
        "the new jobs in the table",
        30,
        "return window.fbpackNoReload === 1
            && document.querySelectorAll('#jobs tbody tr.done').length === 6
            && [...document.querySelectorAll('#table tbody td.count')].every(c => c.textContent === '3')
            && document.getElementById('figure').dataset.version === '6';",
    );
    check_table(&s, &db, "watch");
    assert!(
        server.get("/study/watch/figure.svg?v=6").text()
            == plot_svg(dir.path(), &db, "watch", "fig3")
    );

    // --- live: a new study starts, runs and finishes while the pages are open ------------
    s.goto(&server.url("/"));
    s.wait(
        "the studies table",
        30,
        "return document.querySelector('#studies tr[data-study=\"watch\"]');",
    );
    s.js("window.fbpackNoReload = 1; return 1;");
    let slow = write(dir.path(), "slow.toml", SLOW_STUDY);
    let runner = run_in_background(&slow, &db);
    let row = s.wait(
        "the new study, running",
        60,
        "const r = document.querySelector('#studies tr[data-study=\"slow\"]');
         return window.fbpackNoReload === 1 && r && r.querySelector('td.running').textContent === '1'
                && [...r.cells].map(c => c.textContent);",
    );
    let cells: Vec<String> = serde_json::from_value(row).unwrap();
    assert!(
        cells[9].ends_with(" s") || cells[9].contains("min"),
        "ETA {cells:?}"
    );
    s.shot("studies-running");
    s.click("#studies tr[data-study=\"slow\"] a");
    s.wait(
        "the study page",
        30,
        "return location.pathname === '/study/slow';",
    );
    s.js("window.fbpackNoReload = 1; return 1;");
    let first = s.wait(
        "the running job's progress",
        60,
        "const r = document.querySelector('#running tbody tr');
         const it = r && Number(r.querySelector('.iteration').textContent);
         const eta = r && Number(r.querySelector('.eta-act').textContent);
         return it > 0 && eta > 0.05 && eta < 1 && [it, eta];",
    );
    s.shot("study-running");
    let it0 = first[0].as_u64().unwrap();
    s.wait(
        "the iteration to advance",
        60,
        &format!(
            "const r = document.querySelector('#running tbody tr');
             return window.fbpackNoReload === 1 && r && Number(r.querySelector('.iteration').textContent) > {it0};"
        ),
    );
    finish(runner, "fbpack run slow.toml");
    s.wait(
        "the finished job in the table",
        30,
        "return window.fbpackNoReload === 1 && document.querySelectorAll('#running tbody tr').length === 0
            && document.querySelector('#table tbody td.count')?.textContent === '1'
            && document.getElementById('figure').dataset.version === '1';",
    );
    check_table(&s, &db, "slow");
}
