//! A headless Chromium driven over WebDriver by chromedriver, for the browser tests of
//! `fbpack serve`: finding the two programs, a session, its commands (go to a URL, run
//! a script, wait for a condition, click, screenshots, input actions, the browser's
//! console log, the window's size), and reading the pixels of a screenshot.

use std::net::{SocketAddr, TcpListener};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use base64::Engine as _;
use serde_json::{json, Value};

use super::http::{request, wait_for};

/// The background of the 3D view (viewer.js `BACKGROUND`).
pub const BACKGROUND: [u8; 3] = [0x1b, 0x20, 0x30];
/// The key of a WebDriver element reference.
pub const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

/// The program named by the variable `env`, else the first of `names` on the PATH.
pub fn find_binary(env: &str, names: &[&str]) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(env) {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| names.iter().map(move |n| d.join(n)))
        .find(|p| p.is_file())
}

/// Chromium and chromedriver (`FBPACK_CHROMIUM`, `FBPACK_CHROMEDRIVER`, else on the
/// PATH); fails the test where either is missing.
pub fn programs() -> (PathBuf, PathBuf) {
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
    (chromium, chromedriver)
}

/// `target/serve-screenshots/`, made, without the screenshots of earlier timeouts.
pub fn shots_dir() -> PathBuf {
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
    shots
}

/// chromedriver, started by this test and killed when dropped.
pub struct Driver {
    child: Child,
    /// Where it listens.
    pub addr: SocketAddr,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A port that was free a moment ago.
pub fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

impl Driver {
    /// Starts `chromedriver` and waits until it is ready.
    pub fn start(chromedriver: &Path) -> Driver {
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
pub struct Session<'a> {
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
    pub fn new(driver: &'a Driver, chromium: &Path, profile: &Path, shots: PathBuf) -> Session<'a> {
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": {"browser": "ALL"},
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

    pub fn cmd(&self, method: &str, path: &str, body: Option<Value>) -> Value {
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

    /// The browser console's errors since the last call (failed loads, uncaught
    /// exceptions, `console.error`).
    pub fn console_errors(&self) -> Vec<String> {
        let v = self.cmd("POST", "/se/log", Some(json!({"type": "browser"})));
        v.as_array()
            .unwrap_or_else(|| panic!("no log: {v}"))
            .iter()
            .filter(|e| e["level"] == "SEVERE")
            .map(|e| e["message"].as_str().unwrap_or_default().to_string())
            .collect()
    }

    /// Sets the window's size.
    pub fn resize(&self, width: u32, height: u32) {
        self.cmd(
            "POST",
            "/window/rect",
            Some(json!({"width": width, "height": height})),
        );
    }

    /// How wide the page is against its window: `(scrollWidth, innerWidth)`.
    pub fn widths(&self) -> (u64, u64) {
        let v = self.js("return [document.documentElement.scrollWidth, window.innerWidth];");
        (v[0].as_u64().unwrap(), v[1].as_u64().unwrap())
    }

    pub fn goto(&self, url: &str) {
        self.cmd("POST", "/url", Some(json!({ "url": url })));
    }

    /// Runs `script` (a function body; `return` gives the value) in the page.
    pub fn js(&self, script: &str) -> Value {
        self.cmd(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": []})),
        )
    }

    /// Waits until `script` returns something truthy and returns it; on a timeout keeps
    /// a screenshot `timeout-NAME.png` and fails with the last value.
    pub fn wait(&self, name: &str, secs: u64, script: &str) -> Value {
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
                // a file name: the wait's name may hold a path (`/study/x at 390 px`)
                let file: String = name
                    .chars()
                    .map(|c| {
                        if c.is_ascii_alphanumeric() || c == '-' {
                            c
                        } else {
                            '_'
                        }
                    })
                    .collect();
                self.shot(&format!("timeout-{file}"));
                panic!(
                    "timed out after {secs} s waiting for {name}: last {last}; page: {}",
                    self.js("return document.body.innerText.slice(0, 3000)")
                );
            }
            std::thread::sleep(Duration::from_millis(150));
        }
    }

    pub fn element(&self, css: &str) -> String {
        let v = self.cmd(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": css})),
        );
        v[ELEMENT].as_str().unwrap().to_string()
    }

    pub fn click(&self, css: &str) {
        let e = self.element(css);
        self.cmd("POST", &format!("/element/{e}/click"), None);
    }

    pub fn png(v: &Value) -> Vec<u8> {
        base64::engine::general_purpose::STANDARD
            .decode(v.as_str().unwrap())
            .unwrap()
    }

    /// A screenshot of the whole window, kept as NAME.png.
    pub fn shot(&self, name: &str) -> Vec<u8> {
        let png = Self::png(&self.cmd("GET", "/screenshot", None));
        std::fs::write(self.shots.join(format!("{name}.png")), &png).unwrap();
        png
    }

    /// A screenshot of one element, decoded: (width, height, RGB bytes).
    pub fn element_pixels(&self, css: &str) -> (usize, usize, Vec<u8>) {
        let e = self.element(css);
        decode(&Self::png(&self.cmd(
            "GET",
            &format!("/element/{e}/screenshot"),
            None,
        )))
    }

    pub fn actions(&self, actions: Value) {
        self.cmd("POST", "/actions", Some(json!({ "actions": actions })));
        self.cmd("DELETE", "/actions", None);
    }
}

/// A PNG decoded: (width, height, RGB bytes).
pub fn decode(png_bytes: &[u8]) -> (usize, usize, Vec<u8>) {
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
pub fn share_not(rgb: &[u8], bg: [u8; 3]) -> f64 {
    let px = rgb.chunks(3);
    let n = px.len();
    let off = px
        .filter(|p| (0..3).any(|i| (p[i] as i32 - bg[i] as i32).abs() > 12))
        .count();
    off as f64 / n as f64
}

/// The share of pixels that are clearly red or green rather than blue (the species
/// colour of one species is a blue; orientation colours are any).
pub fn share_not_blue(rgb: &[u8]) -> f64 {
    let px = rgb.chunks(3);
    let n = px.len();
    let warm = px
        .filter(|p| p[0] as i32 > p[2] as i32 + 40 || p[1] as i32 > p[2] as i32 + 40)
        .count();
    warm as f64 / n as f64
}
