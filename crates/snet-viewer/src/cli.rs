//! The desktop viewer's command line (`snet-viewer`, and `snet view` which starts it).

use crate::palette::Layer;
use crate::session::{Launch, SPEEDS};
use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// Watch an snet simulation live.
#[derive(Debug, Parser)]
#[command(name = "snet-viewer", version)]
struct Args {
    /// Scenario file (TOML); without it the viewer opens with the scenario menu.
    scenario: Option<PathBuf>,
    /// Seed (the scenario's own when not given).
    #[arg(long)]
    seed: Option<u64>,
    /// S-element layer: clique, reading, pattern, arrival or air (the shared medium's channel-busy share per s-clique).
    #[arg(long, default_value = "clique")]
    layer: String,
    /// Simulated seconds per real second: 0.25, 0.5, 1, 2, 4, 8, 16, 32 or 64.
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Start paused.
    #[arg(long)]
    paused: bool,
    /// Close the window after this many seconds (scripted screenshots, tests).
    #[arg(long)]
    quit_after: Option<f64>,
}

/// Parses the arguments, reads the scenario and runs the window. Exit status: 0 closed, 1 the
/// window failed, 2 bad arguments or an unreadable file.
pub fn main() -> ExitCode {
    let args = Args::parse();
    let Some(layer) = Layer::from_name(&args.layer) else {
        let names: Vec<_> = Layer::ALL.iter().map(|l| l.name()).collect();
        eprintln!(
            "--layer {}: not a layer (one of {})",
            args.layer,
            names.join(", ")
        );
        return ExitCode::from(2);
    };
    let Some(speed) = SPEEDS.iter().position(|s| (s - args.speed).abs() < 1e-9) else {
        eprintln!("--speed {}: one of {SPEEDS:?}", args.speed);
        return ExitCode::from(2);
    };
    let scenario = match &args.scenario {
        None => None,
        Some(p) => match std::fs::read_to_string(p) {
            Ok(t) => Some((
                p.file_name().map_or_else(
                    || p.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                ),
                t,
            )),
            Err(e) => {
                eprintln!("{}: {e}", p.display());
                return ExitCode::from(2);
            }
        },
    };
    let launch = Launch {
        scenario,
        seed: args.seed,
        layer,
        speed,
        play: !args.paused,
        quit_after: args.quit_after,
    };
    match crate::platform::run(launch) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("snet-viewer: {e}");
            ExitCode::from(1)
        }
    }
}
