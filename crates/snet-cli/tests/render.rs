//! `snet render`: a run drawn offscreen (the software adapter where there is no GPU); `snet
//! view` without a display.

mod common;
use common::{output, scratch, snet, succeed};
use std::path::Path;

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/thesis-5.1-snet.toml"
);

fn render(out: &Path) -> String {
    let o = succeed(snet().args([
        "render",
        SCENARIO,
        "--every",
        "20",
        "--max-frames",
        "4",
        "--size",
        "160x120",
        "--out",
        out.to_str().unwrap_or_default(),
    ]));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn render_writes_numbered_frames_and_a_gif_the_same_twice() {
    let a = scratch("render-a");
    let b = scratch("render-b");
    let said = render(&a);
    render(&b);
    assert!(said.starts_with("4 frames of 160x120"), "{said}");
    assert!(said.contains("adapter: "), "{said}");
    for k in 0..4 {
        let name = format!("frame-{k:05}.png");
        let png = read(&a.join(&name));
        assert_eq!(&png[1..4], b"PNG", "{name}");
        let img = image_size(&png);
        assert_eq!(img, (160, 120), "{name}");
        assert_eq!(png, read(&b.join(&name)), "{name} differs between runs");
    }
    assert!(
        !a.join("frame-00004.png").exists(),
        "--max-frames 4 wrote a fifth frame"
    );
    let gif = read(&a.join("run.gif"));
    assert_eq!(&gif[..6], b"GIF89a");
    assert_eq!(gif, read(&b.join("run.gif")));
    // The run moves: the first and last frames differ.
    assert_ne!(
        read(&a.join("frame-00000.png")),
        read(&a.join("frame-00003.png"))
    );
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Width and height from a PNG's IHDR.
fn image_size(png: &[u8]) -> (u32, u32) {
    let be = |i: usize| u32::from_be_bytes([png[i], png[i + 1], png[i + 2], png[i + 3]]);
    (be(16), be(20))
}

#[test]
fn bad_render_arguments_are_input_errors() {
    for (args, says) in [
        (vec!["--size", "800"], "--size"),
        (vec!["--layer", "colour"], "--layer"),
        (vec!["--every", "0"], "--every"),
    ] {
        let out = scratch("render-bad");
        let o = output(
            snet()
                .args([
                    "render",
                    SCENARIO,
                    "--out",
                    out.to_str().unwrap_or_default(),
                ])
                .args(&args),
        );
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let o = output(snet().args(["render", "no-such.toml"]));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no-such.toml"));
}

/// Without a display `snet view` says so and points to `snet render`, whether or not the
/// viewer is built.
#[test]
#[cfg(all(unix, not(target_os = "macos")))]
fn view_without_a_display_points_to_render() {
    let o = output(
        snet()
            .args(["view", SCENARIO])
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("WAYLAND_SOCKET"),
    );
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no display") && err.contains("snet render"),
        "{err}"
    );
}
