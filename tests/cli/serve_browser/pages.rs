//! The pages a new user meets, in Chromium (issue 29): the front, study and job pages of
//! the shipped dataset (`fbpack import results/` into a scratch database) and of a study
//! that runs while they are open. Each at 1400 and 390 px: no error in the browser's
//! console, no horizontal overflow (`scrollWidth <= innerWidth`). The shipped packings'
//! 3D views draw their particles; the job list sorts by a clicked column; a finished
//! study's open page sends at most a few KB a minute.

use std::time::Duration;

use serde_json::Value;

use crate::support::*;

/// The window widths a page must fit.
const WIDTHS: [u32; 2] = [1400, 390];

/// The most bytes a minute a finished study's open page may fetch.
const QUIET_BYTES_PER_MINUTE: f64 = 6000.0;

/// Loads `path`, waits for `ready` (a script), and checks the console and the width at
/// every width of [`WIDTHS`]; a screenshot `NAME-WIDTH.png` of each.
fn check_page(s: &Session<'_>, server: &Serve, name: &str, path: &str, ready: &str) {
    for width in WIDTHS {
        s.resize(width, 1000);
        s.goto(&server.url(path));
        s.wait(&format!("{path} at {width} px"), 60, ready);
        let (scroll, inner) = s.widths();
        s.shot(&format!("{name}-{width}"));
        assert!(
            scroll <= inner,
            "{path} at {width} px overflows: scrollWidth {scroll} > innerWidth {inner}"
        );
        let errors = s.console_errors();
        assert!(
            errors.is_empty(),
            "{path} at {width} px: console errors {errors:?}"
        );
    }
}

/// The page has filled its tables and loaded its figure, or said why it has none; and
/// `more` (a condition) holds.
fn study_ready(more: &str) -> String {
    format!(
        "const i = document.getElementById('figure');
         const e = document.getElementById('figure-error');
         return document.querySelectorAll('#summary tbody tr').length === 1
             && !!((i.complete && i.naturalWidth > 0 && i.dataset.version) || !e.hidden)
             && ({more});"
    )
}

/// The shipped packings: the job id prefixes of `results/packings/NAME-ID.json.gz`.
fn shipped_packings() -> Vec<String> {
    let mut ids: Vec<String> = std::fs::read_dir(repo().join("results/packings"))
        .unwrap()
        .flatten()
        .filter_map(|f| {
            let name = f.file_name().to_string_lossy().into_owned();
            let stem = name.strip_suffix(".json.gz")?;
            Some(stem.rsplit('-').next()?.to_string())
        })
        .collect();
    ids.sort();
    ids
}

/// The study names of the rows of the front page, in order, and which are marked stages.
fn front_rows(s: &Session<'_>) -> Vec<(String, bool)> {
    let v = s.js("return [...document.querySelectorAll('#studies tbody tr')]
        .map(r => [r.dataset.study, r.classList.contains('stage')]);");
    serde_json::from_value(v).unwrap()
}

/// The φ column of the job list, in the order shown.
fn phi_column(s: &Session<'_>) -> Vec<f64> {
    let v = s.js("const t = document.getElementById('jobs');
        const i = [...t.tHead.rows[0].cells].findIndex(c => c.textContent.startsWith('φ'));
        return [...t.tBodies[0].rows].map(r => Number(r.cells[i].textContent));");
    serde_json::from_value(v).unwrap()
}

/// Bytes and requests the page fetches over `secs` seconds (the Performance API's
/// resource entries: the bytes on the wire, headers included).
fn traffic(s: &Session<'_>, secs: u64) -> (f64, u64) {
    s.js("performance.setResourceTimingBufferSize(100000); window.fbpackT0 = performance.now(); return 1;");
    std::thread::sleep(Duration::from_secs(secs));
    let v = s.js(
        "const e = performance.getEntriesByType('resource').filter(e => e.startTime >= window.fbpackT0);
         return [e.reduce((a, x) => a + x.transferSize, 0), e.length];",
    );
    (v[0].as_f64().unwrap(), v[1].as_u64().unwrap())
}

#[test]
#[ignore = "needs chromium and chromedriver: run by .ci/run with --ignored"]
fn shipped_and_live_pages_show_no_error_fit_the_window_and_poll_quietly() {
    let (chromium, chromedriver) = programs();
    let shots = shots_dir();
    let dir = tempdir();
    let db = dir.path().join("shipped.sqlite");
    import_ok(&repo().join("results"), &db);
    let server = Serve::start(&db, &[]);
    let driver = Driver::start(&chromedriver);
    let s = Session::new(&driver, &chromium, &dir.path().join("profile"), shots);

    // --- the front page: every study, each stage under its figure's study -------------
    let studies = std::fs::read_to_string(repo().join("results/studies.jsonl"))
        .unwrap()
        .lines()
        .count();
    check_page(
        &s,
        &server,
        "shipped-studies",
        "/",
        &format!("return document.querySelectorAll('#studies tbody tr').length === {studies};"),
    );
    let rows = front_rows(&s);
    let stages: Vec<&(String, bool)> = rows.iter().filter(|r| r.1).collect();
    assert_eq!(stages.len(), 12, "{rows:?}");
    for (i, (name, stage)) in rows.iter().enumerate() {
        assert_eq!(*stage, name.starts_with("stage-"), "{name}");
        if *stage {
            // the rows above it up to its figure's study are stages of that study
            let parent = rows[..i]
                .iter()
                .rev()
                .find(|r| !r.1)
                .map(|r| r.0.clone())
                .unwrap();
            assert!(
                name.starts_with(&format!("stage-{parent}-")),
                "{name} is listed under {parent}"
            );
        }
    }

    // the console log is read: a page that is not there shows its 404 in it, and its
    // study names are links
    s.goto(&server.url("/study/no-such-study"));
    s.wait(
        "the 404 page",
        10,
        &format!("return document.querySelectorAll('#instead a').length === {studies};"),
    );
    let errors = s.console_errors();
    assert!(
        errors.iter().any(|e| e.contains("404")),
        "no 404 in the console log: {errors:?}"
    );

    // --- study pages --------------------------------------------------------------------
    for study in [
        "fig2",
        "fig3",
        "fig5",
        "accuracy",
        "fig3-slow",
        "stage-fig2-s0-1",
    ] {
        check_page(
            &s,
            &server,
            &format!("shipped-{study}"),
            &format!("/study/{study}"),
            &study_ready("true"),
        );
    }
    // a condition selects the listed jobs, and the page says so
    check_page(
        &s,
        &server,
        "shipped-fig2-where",
        "/study/fig2?where=gamma1%3E%3D1",
        &study_ready("!document.getElementById('where-note').hidden"),
    );
    let g: Vec<f64> = serde_json::from_value(s.js("const t = document.getElementById('jobs');
         const i = [...t.tHead.rows[0].cells].findIndex(c => c.textContent.startsWith('gamma1'));
         return [...t.tBodies[0].rows].map(r => Number(r.cells[i].textContent));"))
    .unwrap();
    assert_eq!(g.len(), 180);
    assert!(g.iter().all(|&g| g >= 1.0), "{g:?}");
    // the job list sorts by a clicked heading, and back the other way
    s.resize(1400, 1000);
    s.goto(&server.url("/study/fig3"));
    s.wait("the fig3 study page", 60, &study_ready("true"));
    // at 1400 px the figure is shown at 3/4 of its size or more (tick labels drawn at
    // 17 px a point, 13.7 px in the SVG, read at 10 px or more), with links to it whole
    let scale = s
        .js("const i = document.getElementById('figure'); return i.clientWidth / i.naturalWidth;")
        .as_f64()
        .unwrap();
    assert!(
        scale >= 0.75,
        "the figure is shown at {scale:.2} of its size"
    );
    let links: Vec<String> = serde_json::from_value(
        s.js("return [...document.querySelectorAll('#figure-links a')].map(a => a.textContent);"),
    )
    .unwrap();
    assert_eq!(links, ["SVG", "PNG"]);
    let href = s.js(
        "return new URL(document.querySelector('#figure-links a').href).pathname
        + new URL(document.querySelector('#figure-links a').href).search;",
    );
    let svg = server.get(href.as_str().unwrap());
    assert_eq!(svg.status, 200, "{href}");
    assert!(svg.text().starts_with("<svg"), "{href}");
    s.click("#jobs th[title='sort by φ']");
    let up = phi_column(&s);
    assert!(up.windows(2).all(|w| w[0] <= w[1]), "not sorted: {up:?}");
    s.click("#jobs th[title='sort by φ']");
    let down = phi_column(&s);
    assert!(
        down.windows(2).all(|w| w[0] >= w[1]),
        "not sorted: {down:?}"
    );
    assert_eq!(s.console_errors(), Vec::<String>::new());

    // --- a finished study's open page is quiet ------------------------------------------
    s.resize(1400, 1000);
    s.goto(&server.url("/study/accuracy"));
    s.wait("the accuracy study page", 60, &study_ready("true"));
    let (bytes, requests) = traffic(&s, 20);
    let per_minute = bytes * 3.0;
    assert!(
        per_minute <= QUIET_BYTES_PER_MINUTE,
        "a finished study's page fetched {bytes} bytes in {requests} requests in 20 s"
    );
    eprintln!("finished study page: {bytes} bytes in {requests} requests in 20 s");

    // --- job pages: one without its packing, and the shipped packings ------------------------
    let plain = server.get("/api/study/fig2").json()["jobs"][0]["id"]
        .as_str()
        .unwrap()
        .to_string();
    let packings = shipped_packings();
    assert!(packings.len() >= 5, "{packings:?}");
    let mut kinds = std::collections::BTreeSet::new();
    assert!(!packings.iter().any(|p| plain.starts_with(p.as_str())));
    check_page(
        &s,
        &server,
        "shipped-job",
        &format!("/job/{plain}"),
        "const n = document.getElementById('viewer-note');
         return !n.hidden && n.textContent.includes('not stored in this database')
             && document.querySelectorAll('#result tr').length > 3;",
    );
    for id in &packings {
        check_page(
            &s,
            &server,
            &format!("shipped-packing-{id}"),
            &format!("/job/{id}"),
            "const c = document.getElementById('viewer'); return c.dataset.drawn || c.dataset.error;",
        );
        let err = s.js("return document.getElementById('viewer').dataset.error || null;");
        assert_eq!(err, Value::Null, "job {id}: the 3D view failed");
        let shapes = s.js("return document.getElementById('viewer').dataset.shapes || '';");
        kinds.extend(shapes.as_str().unwrap_or("").split(',').map(str::to_string));
        let (w, h, rgb) = s.element_pixels("#viewer");
        let drawn = share_not(&rgb, BACKGROUND);
        assert!(
            w > 300 && h > 200 && drawn > 0.05,
            "job {id}: the 3D view ({w}x{h}) drew {:.1} % of its pixels",
            drawn * 100.0
        );
    }
    // the shipped packings hold spheres, rods and ellipsoids (issue 25), and each kind
    // was drawn as itself
    for kind in ["ellipsoid", "rod", "sphere"] {
        assert!(
            kinds.contains(kind),
            "no shipped packing's 3D view drew a {kind}: {kinds:?}"
        );
    }

    // --- a study that runs while its pages are open ---------------------------------------
    let live = dir.path().join("live.sqlite");
    // killed once the pages are checked
    let slow = write(dir.path(), "slow.toml", super::SLOW_STUDY);
    let mut runner = background(
        &[
            "run",
            word(&slow),
            "--db",
            word(&live),
            "--jobs",
            "1",
            "--quiet",
        ],
        dir.path(),
    )
    .spawn()
    .unwrap();
    wait_for(
        Duration::from_secs(60),
        "the live study in its database",
        || {
            let out = run(&["status", "--db", word(&live)], dir.path());
            (out.status.success() && text(&out.stdout).contains("slow")).then_some(())
        },
    );
    let live_server = Serve::start(&live, &[]);
    let running = wait_for(Duration::from_secs(60), "a running job", || {
        let v = live_server.get("/api/study/slow").json();
        v["running"][0]["id"].as_str().map(String::from)
    });
    check_page(
        &s,
        &live_server,
        "live-studies",
        "/",
        "const r = document.querySelector('#studies tr[data-study=\"slow\"]');
         return r && r.querySelector('td.running').textContent === '1';",
    );
    check_page(
        &s,
        &live_server,
        "live-study",
        "/study/slow",
        &study_ready("document.querySelectorAll('#running tbody tr').length === 1"),
    );
    check_page(
        &s,
        &live_server,
        "live-job",
        &format!("/job/{running}"),
        "return document.getElementById('status').textContent === 'running'
             && !document.getElementById('viewer-note').hidden;",
    );
    let _ = runner.kill();
    let _ = runner.wait();
}
