//! `snet render` (a run drawn offscreen into PNG frames and a GIF, on whatever adapter wgpu
//! finds: the software one on a node without a GPU) and `snet view` (starts the desktop viewer).

use anyhow::{Context, Result, bail};
use snet_viewer::movie::{Recording, record};
use snet_viewer::palette::Layer;
use snet_viewer::player::Player;
use snet_viewer::scene::build::Options;
use std::path::{Path, PathBuf};

/// What `snet render` was asked.
#[derive(clap::Args)]
pub(crate) struct RenderArgs {
    /// The scenario (TOML, schema version 1).
    pub scenario: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "snet-render")]
    pub out: PathBuf,
    /// Steps between frames.
    #[arg(long, default_value_t = 10)]
    pub every: usize,
    /// Seed (default: the scenario's seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Frame size in px, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600")]
    pub size: String,
    /// S-element layer: clique, reading, pattern, arrival or air (the shared medium's channel-busy share per s-clique).
    #[arg(long, default_value = "clique")]
    pub layer: String,
    /// At most this many frames.
    #[arg(long, default_value_t = 10_000)]
    pub max_frames: usize,
    /// PNG frames only, no run.gif.
    #[arg(long)]
    pub no_gif: bool,
    /// Draw the messages of each radio period.
    #[arg(long)]
    pub messages: bool,
}

/// `WxH` as two positive pixel counts of at most 8192.
pub(crate) fn parse_size(text: &str) -> Result<[u32; 2]> {
    let bad = || crate::io::InputError(format!("--size {text:?}: not WIDTHxHEIGHT (e.g. 800x600)"));
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        bail!(crate::io::InputError(format!(
            "--size {text:?}: each side must be 16 to 8192 px"
        )));
    }
    Ok([w, h])
}

fn parse_layer(text: &str) -> Result<Layer> {
    Layer::from_name(text).ok_or_else(|| {
        let names: Vec<_> = Layer::ALL.iter().map(|l| l.name()).collect();
        crate::io::InputError(format!(
            "--layer {text:?}: not a layer (one of {})",
            names.join(", ")
        ))
        .into()
    })
}

/// `snet render`: frames `DIR/frame-NNNNN.png` every `every` steps and `DIR/run.gif`.
pub(crate) fn render(args: &RenderArgs) -> Result<()> {
    let size = parse_size(&args.size)?;
    let layer = parse_layer(&args.layer)?;
    if args.every == 0 {
        bail!(crate::io::InputError("--every: must be at least 1".into()));
    }
    let mut scenario = crate::io::load(&args.scenario)?;
    if let Some(s) = args.seed {
        scenario.seed = s;
    }
    let scenario_limit = scenario.time_limit;
    let name = args.scenario.display().to_string();
    let mut player = Player::new(&name, scenario)?;
    let rec = Recording {
        size,
        every: args.every,
        max_frames: args.max_frames,
        gif: !args.no_gif,
        options: Options {
            layer,
            messages: args.messages,
            ..Options::default()
        },
    };
    // Frames expected when the run lasts its time limit (it may end sooner).
    let steps = (scenario_limit / player.time_step()).ceil() as usize;
    let expected = (steps / args.every + 1).min(args.max_frames);
    let progress = crate::io::Progress::new(expected as u64);
    let report = record(&mut player, &args.out, &rec, |frames, t| {
        if frames == 1 || frames % 25 == 0 {
            progress.start(frames as u64, &format!("frame {frames}, t = {t:.1} s"));
        }
        progress.advance();
    })
    .with_context(|| format!("rendering {name} into {}", args.out.display()))?;
    progress.finish();
    crate::io::say(&format!(
        "{frames} frames of {w}x{h} in {dir} (t = 0 … {t:.1} s{gif}); adapter: {adapter}\n\
         drawing {fps:.1} frames/s ({draw:.2} s: scene, render, readback), writing {write:.2} s, \
         simulating {step:.2} s\n",
        frames = report.frames,
        w = size[0],
        h = size[1],
        dir = args.out.display(),
        t = report.sim_time,
        gif = if args.no_gif { "" } else { ", run.gif" },
        adapter = report.adapter,
        fps = report.draw_fps(),
        draw = report.draw_seconds,
        write = report.write_seconds,
        step = report.step_seconds,
    ))
}

/// The `snet-viewer` binary: beside this executable (a cargo build puts both in one folder),
/// else on `PATH`.
fn viewer_binary() -> Option<PathBuf> {
    let name = format!("snet-viewer{}", std::env::consts::EXE_SUFFIX);
    let beside = std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(|d| d.join(&name)));
    beside.filter(|p| p.is_file()).or_else(|| {
        std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|d| d.join(&name))
                .find(|p| p.is_file())
        })
    })
}

/// `snet view`: runs `snet-viewer` with the same arguments and returns when its window closes.
pub(crate) fn view(scenario: Option<&Path>, rest: &[String]) -> Result<()> {
    if cfg!(all(unix, not(target_os = "macos")))
        && ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"]
            .iter()
            .all(|v| std::env::var_os(v).is_none())
    {
        bail!(
            "no display (DISPLAY and WAYLAND_DISPLAY are unset); \
             `snet render SCENARIO --out DIR` draws the run offscreen instead"
        );
    }
    let Some(binary) = viewer_binary() else {
        bail!(
            "the desktop viewer `snet-viewer` is neither beside {} nor on PATH; \
             build it with `cargo build --release -p snet-viewer` (or run \
             `cargo run --release -p snet-viewer -- SCENARIO`)",
            std::env::current_exe().map_or_else(|_| "snet".into(), |p| p.display().to_string())
        );
    };
    if let Some(s) = scenario {
        // Read it here too, so a missing file is an input error with its name.
        crate::io::load(s)?;
    }
    let status = std::process::Command::new(&binary)
        .args(scenario)
        .args(rest)
        .status()
        .with_context(|| format!("cannot start {}", binary.display()))?;
    if !status.success() {
        bail!("{} exited with {status}", binary.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_are_input_errors() {
        assert_eq!(parse_size("800x600").ok(), Some([800, 600]));
        assert_eq!(parse_size("64X48").ok(), Some([64, 48]));
        for bad in ["800", "x600", "800x", "0x10", "9000x10", "axb"] {
            let Err(e) = parse_size(bad) else {
                panic!("{bad} parsed")
            };
            assert!(e.is::<crate::io::InputError>(), "{bad}: {e}");
            assert!(e.to_string().contains("--size"), "{e}");
        }
        assert!(parse_layer("arrival").is_ok());
        let Err(e) = parse_layer("nope") else {
            panic!("nope parsed")
        };
        assert!(e.to_string().contains("clique"), "{e}");
    }
}
