//! Compiles the shipped scenario files (`../../scenarios/*.toml`) into the crate, so the web
//! viewer can offer them without a file system: `$OUT_DIR/scenarios.rs` holds
//! `&[(file name, text)]`, sorted by name.

use std::io::Write;
use std::path::Path;

fn main() -> std::io::Result<()> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<_> = std::fs::read_dir(&dir)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let out =
        Path::new(&std::env::var("OUT_DIR").map_err(std::io::Error::other)?).join("scenarios.rs");
    let mut f = std::fs::File::create(out)?;
    writeln!(f, "&[")?;
    for p in &files {
        println!("cargo:rerun-if-changed={}", p.display());
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        writeln!(
            f,
            "    ({name:?}, include_str!({:?})),",
            p.display().to_string()
        )?;
    }
    writeln!(f, "]")?;
    Ok(())
}
