//! The web viewer in headless Chromium, both bundles: WebGPU (Chromium's SwiftShader adapter,
//! exposed by `--enable-unsafe-webgpu`) and, without that flag, the WebGL2 fallback (through
//! SwiftShader too; the page says which in `#backend`). The bundles built by
//! `scripts/build-web.sh` (folder `target/web`, or `SNET_WEB_DIR`) are served on 127.0.0.1
//! under the subpath `/snet/` (as a project's GitHub Pages site) by a small server in this
//! test; the page runs the simulation itself; the test drives Chromium
//! through the DevTools protocol (real time, not `--virtual-time-budget`, under which
//! Chromium draws few animation frames). Checks: the golden trajectory digest computed in the
//! page equals the native one (`snet_sim::digest`), the simulated time advances between two
//! screenshots 3 s apart and the two differ, each shows the scene, and the console has no errors (SwiftShader's "GPU stall due to ReadPixels"
//! performance note is not one).
//!
//! Needs Chromium (Debian `chromium`) and the built bundle: `.ci/run` builds and installs
//! both and runs `cargo test -p snet-viewer -- --ignored`.

mod common;

use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

fn web_dir() -> PathBuf {
    std::env::var_os("SNET_WEB_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/web"),
        PathBuf::from,
    )
}

/// Serves `dir` under [`SITE`] on 127.0.0.1 (a free port) from a background thread; returns
/// the page's URL.
fn serve(dir: PathBuf) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap_or_else(|e| panic!("{e}"));
    let port = listener
        .local_addr()
        .unwrap_or_else(|e| panic!("{e}"))
        .port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let dir = dir.clone();
            std::thread::spawn(move || {
                let mut reader = BufReader::new(&stream);
                let mut line = String::new();
                if reader.read_line(&mut line).is_err() {
                    return;
                }
                let path = line.split_whitespace().nth(1).unwrap_or("/");
                let path = path.split('?').next().unwrap_or("/");
                // Only under the site's subpath: a page that names an absolute path fails.
                let rel = match path.strip_prefix(SITE) {
                    Some("") => "index.html",
                    Some(rest) => rest,
                    None => "..",
                };
                let file = dir.join(rel);
                let kind = match file.extension().and_then(|e| e.to_str()) {
                    Some("html") => "text/html; charset=utf-8",
                    Some("js") => "text/javascript",
                    Some("wasm") => "application/wasm",
                    _ => "application/octet-stream",
                };
                let mut out = &stream;
                let safe = !rel.contains("..");
                match std::fs::read(&file) {
                    Ok(body) if safe => {
                        let _ = write!(
                            out,
                            "HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                            body.len()
                        );
                        let _ = out.write_all(&body);
                    }
                    _ => {
                        let _ = write!(
                            out,
                            "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
                        );
                    }
                }
            });
        }
    });
    format!("http://127.0.0.1:{port}{SITE}")
}

/// The path the bundle is served under, as GitHub Pages serves a project's site
/// (`https://OWNER.github.io/REPO/`): the bundle is a static site that works under any path.
const SITE: &str = "/snet/";

fn chromium() -> String {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        if Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
        {
            return c.to_string();
        }
    }
    panic!("no Chromium (apt-get install chromium)")
}

/// Headless Chromium on `url` with the DevTools protocol on a free port; its stderr (console
/// lines included) is collected by a thread.
struct Browser {
    child: Child,
    log: Arc<Mutex<String>>,
    socket: WebSocket<MaybeTlsStream<TcpStream>>,
    next_id: u64,
    profile: PathBuf,
}

/// Browsers opened by this process (each its own profile: two tests run at once).
static PROFILES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

impl Browser {
    fn open(url: &str, flags: &[&str]) -> Self {
        let profile = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "chromium-profile-{}-{}",
            std::process::id(),
            PROFILES.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&profile);
        let mut child = Command::new(chromium())
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--enable-unsafe-swiftshader",
                "--window-size=1000,700",
                "--enable-logging=stderr",
                "--v=0",
                "--remote-debugging-port=0",
            ])
            .args(flags)
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg("about:blank")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("chromium: {e}"));
        let stderr = child.stderr.take().unwrap_or_else(|| panic!("no stderr"));
        let log = Arc::new(Mutex::new(String::new()));
        let (tx, rx) = std::sync::mpsc::channel();
        let sink = Arc::clone(&log);
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(ws) = line.strip_prefix("DevTools listening on ") {
                    let _ = tx.send(ws.trim().to_string());
                }
                if let Ok(mut l) = sink.lock() {
                    l.push_str(&line);
                    l.push('\n');
                }
            }
        });
        let browser_ws = rx
            .recv_timeout(Duration::from_secs(30))
            .unwrap_or_else(|e| panic!("no DevTools endpoint: {e}"));
        // ws://127.0.0.1:PORT/devtools/browser/… → the page's socket from /json/list.
        let host = browser_ws
            .trim_start_matches("ws://")
            .split('/')
            .next()
            .unwrap_or_default()
            .to_string();
        let page_ws = (0..100)
            .find_map(|_| {
                let ws = page_socket(&host);
                if ws.is_none() {
                    std::thread::sleep(Duration::from_millis(100));
                }
                ws
            })
            .unwrap_or_else(|| panic!("no page target at {host}"));
        let (socket, _) = tungstenite::connect(page_ws.as_str()).unwrap_or_else(|e| panic!("{e}"));
        let mut browser = Self {
            child,
            log,
            socket,
            next_id: 1,
            profile,
        };
        // SNET_BROWSER_KBPS=N: the page loads over a link of N kbit/s with 40 ms latency
        // (a measurement of the first frame over a real network; the test's server does not
        // compress).
        if let Some(kbps) = std::env::var("SNET_BROWSER_KBPS")
            .ok()
            .and_then(|v| v.parse::<f64>().ok())
        {
            browser.call("Network.enable", json!({}));
            browser.call(
                "Network.emulateNetworkConditions",
                json!({
                    "offline": false,
                    "latency": 40,
                    "downloadThroughput": kbps * 1000.0 / 8.0,
                    "uploadThroughput": kbps * 1000.0 / 8.0,
                }),
            );
        }
        browser.call("Page.navigate", json!({ "url": url }));
        browser
    }

    /// Sends a DevTools command and returns its result (events in between are skipped).
    fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let msg = json!({ "id": id, "method": method, "params": params }).to_string();
        self.socket
            .send(Message::text(msg))
            .unwrap_or_else(|e| panic!("{method}: {e}"));
        loop {
            let m = self
                .socket
                .read()
                .unwrap_or_else(|e| panic!("{method}: {e}"));
            let Ok(text) = m.into_text() else { continue };
            let v: Value = serde_json::from_str(text.as_str()).unwrap_or(Value::Null);
            if v["id"] == json!(id) {
                if !v["error"].is_null() {
                    panic!("{method}: {}", v["error"]);
                }
                return v["result"].clone();
            }
        }
    }

    /// The text of element `id` in the page.
    fn text(&mut self, id: &str) -> String {
        let expr = format!("(document.getElementById('{id}') || {{}}).textContent || ''");
        let r = self.call(
            "Runtime.evaluate",
            json!({ "expression": expr, "returnByValue": true }),
        );
        r["result"]["value"]
            .as_str()
            .unwrap_or_default()
            .to_string()
    }

    /// A PNG screenshot of the page, saved at `path`.
    fn screenshot(&mut self, path: &Path) {
        use base64::Engine;
        let r = self.call("Page.captureScreenshot", json!({ "format": "png" }));
        let data = r["data"].as_str().unwrap_or_default();
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }

    fn log(&self) -> String {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

/// The DevTools socket of the first page target listed at `host` (`GET /json/list`).
fn page_socket(host: &str) -> Option<String> {
    let mut stream = TcpStream::connect(host).ok()?;
    stream.set_read_timeout(Some(Duration::from_secs(2))).ok()?;
    write!(
        stream,
        "GET /json/list HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
    )
    .ok()?;
    let mut raw = Vec::new();
    // Chromium may reset the connection after the body; what was read is enough.
    let _ = stream.read_to_end(&mut raw);
    let body = String::from_utf8_lossy(&raw);
    let (head, json) = body.split_once("\r\n\r\n")?;
    let length = head
        .lines()
        .find_map(|l| {
            l.to_ascii_lowercase()
                .strip_prefix("content-length:")
                .map(|v| v.trim().parse::<usize>())
        })
        .and_then(Result::ok)
        .unwrap_or(json.len());
    let json = json.get(..length).unwrap_or(json);
    let targets: Value = serde_json::from_str(json).ok()?;
    targets
        .as_array()?
        .iter()
        .find(|t| t["type"] == "page")
        .and_then(|t| t["webSocketDebuggerUrl"].as_str())
        .map(str::to_string)
}

fn field(status: &str, name: &str) -> f64 {
    let mut words = status.split_whitespace();
    while let Some(w) = words.next() {
        if w == name {
            return words
                .next()
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN);
        }
    }
    f64::NAN
}

/// Console errors among Chromium's log lines: `CONSOLE` lines at error level and uncaught
/// exceptions, less SwiftShader's ReadPixels performance note.
fn console_errors(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| {
            (l.contains(":CONSOLE") && (l.contains("ERROR:CONSOLE") || l.contains("Error")))
                || l.contains("Uncaught")
        })
        .filter(|l| !l.contains("GPU stall due to ReadPixels"))
        .collect()
}

/// Chromium's flags for WebGPU without a GPU: `--enable-unsafe-webgpu` exposes its software
/// (SwiftShader) adapter — without it headless Chromium offers none and the page loads the
/// WebGL2 bundle — and Vulkan on SwiftShader with ANGLE on Vulkan gives the WebGPU canvas a
/// way to the screen (without them, or with `--disable-gpu`, the swap chain finds no
/// shared-image backing, "Could not find SharedImageBackingFactory", and the canvas stays
/// blank in screenshots).
const WEBGPU: [&str; 4] = [
    "--enable-unsafe-webgpu",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
    "--use-angle=vulkan",
];

#[test]
#[ignore = "needs Chromium and the web bundle (scripts/build-web.sh); .ci/run builds, installs and runs it"]
fn the_web_viewer_runs_the_native_simulation_in_the_page() {
    runs_the_native_simulation(&WEBGPU, "webgpu");
}

#[test]
#[ignore = "needs Chromium and the web bundle (scripts/build-web.sh); .ci/run builds, installs and runs it"]
fn without_webgpu_the_page_runs_the_webgl2_bundle() {
    runs_the_native_simulation(&["--disable-gpu"], "webgl2");
}

/// The page in Chromium started with `flags` draws with `backend` and runs the native run.
fn runs_the_native_simulation(flags: &[&str], backend: &str) {
    let dir = web_dir();
    for kind in ["pkg", "pkg-gl"] {
        assert!(
            dir.join(kind).join("snet_viewer_bg.wasm").is_file(),
            "no web bundle {kind} in {}: run bash scripts/build-web.sh",
            dir.display()
        );
    }
    // SNET_BROWSER_SCENARIO=NAME.toml: the page plays that shipped scenario (`?scenario=`)
    // instead of its default §5.1 S-Net run; the screenshots are then only checked to differ.
    let scenario = std::env::var("SNET_BROWSER_SCENARIO").ok();
    let url = match &scenario {
        Some(name) => format!("{}?scenario={name}", serve(dir)),
        None => serve(dir),
    };
    let mut browser = Browser::open(&url, flags);
    // Wait (real time) for the first frame.
    let start = Instant::now();
    while browser.text("status").is_empty() && browser.text("failure").is_empty() {
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "no frame in 90 s:\n{}",
            browser.log()
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let failure = browser.text("failure");
    assert!(
        failure.is_empty(),
        "the page failed: {failure}\n{}",
        browser.log()
    );

    eprintln!(
        "first frame {} ms after navigation start, backend {}",
        browser.text("first-frame"),
        browser.text("backend")
    );
    assert_eq!(browser.text("backend"), backend, "{}", browser.log());

    // The page's run is the native run.
    let text = snet_viewer::scenarios::shipped("thesis-5.1-onboard.toml").unwrap_or_default();
    let s = snet_sim::scenario::Scenario::from_toml("thesis-5.1-onboard.toml", text)
        .unwrap_or_else(|e| panic!("{e}"));
    let (size, digest) = snet_sim::digest::golden(&s).unwrap_or_else(|e| panic!("{e}"));
    // The page computes it after its first frame.
    while browser.text("digest").is_empty() {
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "no digest in 90 s:\n{}",
            browser.log()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(browser.text("digest"), format!("{size} {digest:#018x}"));

    // Two screenshots 3 s apart: the scene shows, the simulated time advances, the robot moves.
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let (a, b) = (
        tmp.join(format!("browser-{backend}-1.png")),
        tmp.join(format!("browser-{backend}-2.png")),
    );
    std::thread::sleep(Duration::from_secs(2));
    let s1 = browser.text("status");
    browser.screenshot(&a);
    std::thread::sleep(Duration::from_secs(3));
    let s2 = browser.text("status");
    browser.screenshot(&b);
    eprintln!("{backend}: status: {s1}\nthen:   {s2}");
    let (t1, t2) = (field(&s1, "time"), field(&s2, "time"));
    assert!(
        t1 > 0.0 && t2 > t1,
        "time {t1} then {t2}: {s1:?} then {s2:?}"
    );
    assert!(s2.contains("error none"), "{s2}");
    for shot in [&a, &b] {
        if scenario.is_some() {
            break;
        }
        match common::shows_the_scene(shot, 5) {
            Ok(found) => eprintln!("browser screenshot: {found}"),
            Err(e) => panic!("{e}; screenshot {}", shot.display()),
        }
    }
    let (pa, pb) = (
        image::open(&a).map(|i| i.to_rgba8()).ok(),
        image::open(&b).map(|i| i.to_rgba8()).ok(),
    );
    assert!(pa.is_some() && pa != pb, "the two screenshots are the same");
    let log = browser.log();
    let errors = console_errors(&log);
    assert!(errors.is_empty(), "console errors:\n{}", errors.join("\n"));
}
