//! `snet-viewer [SCENARIO] [--seed N] [--layer L] [--speed X] [--paused] [--quit-after S]`:
//! the desktop viewer (also started by `snet view SCENARIO`).

fn main() -> std::process::ExitCode {
    snet_viewer::cli::main()
}
