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

use std::net::{SocketAddr, TcpListener};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use base64::Engine as _;
use serde_json::{json, Value};

use crate::support::*;

/// The background of the 3D view (viewer.js `BACKGROUND`).
const BACKGROUND: [u8; 3] = [0x1b, 0x20, 0x30];
const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

fn find_binary(env: &str, names: &[&str]) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(env) {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| names.iter().map(move |n| d.join(n)))
        .find(|p| p.is_file())
}

/// chromedriver, started by this test and killed when dropped.
struct Driver {
    child: Child,
    addr: SocketAddr,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

impl Driver {
    fn start(chromedriver: &Path) -> Driver {
        let port = free_port();
        let child = Command::new(chromedriver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("starting {}: {e}", chromedriver.display()));
        let addr: SocketAddr = format!("127.0.0.1:{port}").parse().unwrap();
        let d = Driver { child, addr };
        wait_for(Duration::from_secs(30), "chromedriver to be ready", || {
            std::net::TcpStream::connect(addr).ok()?;
            let r = request(addr, "GET", "/status", &addr.to_string(), None);
            (r.status == 200 && r.json()["value"]["ready"] == json!(true)).then_some(())
        });
        d
    }
}

/// One browser session.
struct Session<'a> {
    driver: &'a Driver,
    id: String,
    shots: PathBuf,
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        let addr = self.driver.addr;
        let _ = std::panic::catch_unwind(|| {
            request(
                addr,
                "DELETE",
                &format!("/session/{}", self.id),
                &addr.to_string(),
                None,
            )
        });
    }
}

impl<'a> Session<'a> {
    fn new(driver: &'a Driver, chromium: &Path, profile: &Path, shots: PathBuf) -> Session<'a> {
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium,
                "args": [
                    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                    "--no-first-run", "--disable-background-networking",
                    "--disable-component-update", "--disable-sync",
                    "--enable-unsafe-swiftshader", "--force-device-scale-factor=1",
                    "--window-size=1280,1100",
                    format!("--user-data-dir={}", profile.display()),
                ]
            }
        }}});
        let body = serde_json::to_vec(&caps).unwrap();
        let addr = driver.addr;
        let r = request(addr, "POST", "/session", &addr.to_string(), Some(&body));
        let v = r.json();
        let id = v["value"]["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no session: {v}"))
            .to_string();
        Session { driver, id, shots }
    }

    fn cmd(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let addr = self.driver.addr;
        let bytes = body.map(|b| serde_json::to_vec(&b).unwrap());
        let r = request(
            addr,
            method,
            &format!("/session/{}{path}", self.id),
            &addr.to_string(),
            bytes
                .as_deref()
                .or(if method == "POST" { Some(b"{}") } else { None }),
        );
        let v = r.json();
        assert_eq!(r.status, 200, "WebDriver {method} {path}: {v}");
        v["value"].clone()
    }

    fn goto(&self, url: &str) {
        self.cmd("POST", "/url", Some(json!({ "url": url })));
    }

    /// Runs `script` (a function body; `return` gives the value) in the page.
    fn js(&self, script: &str) -> Value {
        self.cmd(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": []})),
        )
    }

    /// Waits until `script` returns something truthy and returns it; on a timeout keeps
    /// a screenshot `timeout-NAME.png` and fails with the last value.
    fn wait(&self, name: &str, secs: u64, script: &str) -> Value {
        let start = std::time::Instant::now();
        loop {
            let last = self.js(script);
            let truthy = !matches!(&last, Value::Null | Value::Bool(false))
                && last != json!(0)
                && last != json!("");
            if truthy {
                return last;
            }
            if start.elapsed() > Duration::from_secs(secs) {
                self.shot(&format!("timeout-{name}"));
                panic!(
                    "timed out after {secs} s waiting for {name}: last {last}; page: {}",
                    self.js("return document.body.innerText.slice(0, 3000)")
                );
            }
            std::thread::sleep(Duration::from_millis(150));
        }
    }

    fn element(&self, css: &str) -> String {
        let v = self.cmd(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": css})),
        );
        v[ELEMENT].as_str().unwrap().to_string()
    }

    fn click(&self, css: &str) {
        let e = self.element(css);
        self.cmd("POST", &format!("/element/{e}/click"), None);
    }

    fn png(v: &Value) -> Vec<u8> {
        base64::engine::general_purpose::STANDARD
            .decode(v.as_str().unwrap())
            .unwrap()
    }

    /// A screenshot of the whole window, kept as NAME.png.
    fn shot(&self, name: &str) -> Vec<u8> {
        let png = Self::png(&self.cmd("GET", "/screenshot", None));
        std::fs::write(self.shots.join(format!("{name}.png")), &png).unwrap();
        png
    }

    /// A screenshot of one element, decoded: (width, height, RGB bytes).
    fn element_pixels(&self, css: &str) -> (usize, usize, Vec<u8>) {
        let e = self.element(css);
        decode(&Self::png(&self.cmd(
            "GET",
            &format!("/element/{e}/screenshot"),
            None,
        )))
    }

    fn actions(&self, actions: Value) {
        self.cmd("POST", "/actions", Some(json!({ "actions": actions })));
        self.cmd("DELETE", "/actions", None);
    }
}

fn decode(png_bytes: &[u8]) -> (usize, usize, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png_bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let rgb: Vec<u8> = buf[..info.buffer_size()]
        .chunks(ch)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width as usize, info.height as usize, rgb)
}

/// The share of pixels that differ from `bg` by more than a little.
fn share_not(rgb: &[u8], bg: [u8; 3]) -> f64 {
    let px = rgb.chunks(3);
    let n = px.len();
    let off = px
        .filter(|p| (0..3).any(|i| (p[i] as i32 - bg[i] as i32).abs() > 12))
        .count();
    off as f64 / n as f64
}

/// The share of pixels that are clearly red or green rather than blue (the species
/// colour of one species is a blue; orientation colours are any).
fn share_not_blue(rgb: &[u8]) -> f64 {
    let px = rgb.chunks(3);
    let n = px.len();
    let warm = px
        .filter(|p| p[0] as i32 > p[2] as i32 + 40 || p[1] as i32 > p[2] as i32 + 40)
        .count();
    warm as f64 / n as f64
}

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
    let chromium = find_binary(
        "FBPACK_CHROMIUM",
        &["chromium", "chromium-browser", "google-chrome"],
    );
    let chromedriver = find_binary("FBPACK_CHROMEDRIVER", &["chromedriver"]);
    let (Some(chromium), Some(chromedriver)) = (chromium, chromedriver) else {
        panic!(
            "Chromium or chromedriver not found (apt-get install chromium chromium-driver, \
             or set FBPACK_CHROMIUM / FBPACK_CHROMEDRIVER)"
        );
    };
    let shots = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .unwrap()
        .join("serve-screenshots");
    std::fs::create_dir_all(&shots).unwrap();
    for f in std::fs::read_dir(&shots).unwrap().flatten() {
        if f.file_name().to_string_lossy().starts_with("timeout-") {
            let _ = std::fs::remove_file(f.path());
        }
    }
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
    let slow = write(
        dir.path(),
        "slow.toml",
        "name = \"slow\"\ndescription = \"one slower job\"\nn = 2000\ngamma1 = 1.0\nn_tau = 200000\nseed = 0\n",
    );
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
