//! `snet`, the command line of the S-Net toolkit.
//!
//! No command is implemented yet: running a scenario, sweeps and `snet reproduce` arrive with
//! the CLI issue. Until then the binary says so and exits with status 2.

use std::process::ExitCode;

fn main() -> ExitCode {
    eprintln!(
        "snet {}: no commands yet (the simulator and CLI are not built); see README.md",
        env!("CARGO_PKG_VERSION")
    );
    ExitCode::from(2)
}
