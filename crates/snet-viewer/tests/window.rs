//! The desktop viewer in a real window: `snet-viewer scenarios/thesis-5.1-snet.toml` under
//! Xvfb for a few seconds; a screenshot of the screen (ImageMagick's `import`) shows the
//! scene's colours, and the process exits with status 0 when its window closes.
//!
//! Needs Xvfb, ImageMagick and a wgpu adapter (lavapipe): `.ci/run` installs them and runs
//! `cargo test -p snet-viewer -- --ignored`.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Kills the child (by its PID) when dropped, so a failed assertion leaves no Xvfb behind.
struct Reaped(Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn wait(child: &mut Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let start = Instant::now();
    while start.elapsed() < limit {
        if let Ok(Some(s)) = child.try_wait() {
            return Some(s);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    None
}

#[test]
#[ignore = "needs Xvfb, ImageMagick and lavapipe; .ci/run installs them and runs it"]
fn the_desktop_viewer_shows_the_scene_and_exits_cleanly() {
    let display = ":97";
    let xvfb = Command::new("Xvfb")
        .args([display, "-screen", "0", "1100x720x24", "-nolisten", "tcp"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("Xvfb: {e} (apt-get install xvfb)"));
    let _xvfb = Reaped(xvfb);
    std::thread::sleep(Duration::from_secs(1));
    let scenario =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.1-snet.toml");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let mut viewer = Command::new(env!("CARGO_BIN_EXE_snet-viewer"))
        .arg(&scenario)
        .args(["--quit-after", "10"])
        .env("DISPLAY", display)
        .env(
            "WGPU_BACKEND",
            std::env::var("WGPU_BACKEND").unwrap_or_else(|_| "vulkan".into()),
        )
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .current_dir(out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("snet-viewer: {e}"));
    std::thread::sleep(Duration::from_secs(6));
    let shot = out.join("window.png");
    let import = Command::new("import")
        .args(["-display", display, "-window", "root"])
        .arg(&shot)
        .status()
        .unwrap_or_else(|e| panic!("import: {e} (apt-get install imagemagick)"));
    assert!(import.success(), "import failed");
    let status = wait(&mut viewer, Duration::from_secs(60));
    let output = {
        let _ = viewer.kill();
        viewer.wait_with_output().unwrap_or_else(|e| panic!("{e}"))
    };
    let log = String::from_utf8_lossy(&output.stderr);
    let status = status.unwrap_or_else(|| panic!("the viewer did not exit; stderr:\n{log}"));
    assert!(status.success(), "exit {status}; stderr:\n{log}");
    // §5.1's 200 s-elements form 9 s-cliques; at least 5 of their colours must show.
    match common::shows_the_scene(&shot, 5) {
        Ok(found) => eprintln!("window screenshot: {found}"),
        Err(e) => panic!("{e}; screenshot {}", shot.display()),
    }
}
