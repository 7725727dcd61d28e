//! Tidy rules, checked on the source tree (after rust-analyzer's `xtask/src/tidy.rs`):
//! every source file opens with a `//!` doc, `ARCHITECTURE.md` names only paths that exist,
//! snet-core stays pure (no rapier or parry, no IO, no clocks, no OS randomness, no `mul_add`),
//! no `#[should_panic]` tests and no trailing whitespace.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn walk(dir: &Path, ext: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if p.is_dir() {
            if !name.starts_with('.') && name != "target" {
                walk(&p, ext, out);
            }
        } else if ext.iter().any(|e| name.ends_with(e)) {
            out.push(p);
        }
    }
}

fn read(p: &Path) -> String {
    fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn rust_sources() -> Vec<PathBuf> {
    let r = root();
    let mut files = Vec::new();
    for dir in ["crates", "benches", "tests", "fuzz/fuzz_targets"] {
        walk(&r.join(dir), &[".rs"], &mut files);
    }
    files
}

#[test]
fn every_source_file_has_a_module_doc() {
    let files = rust_sources();
    assert!(files.len() > 20, "found only {} files", files.len());
    let missing: Vec<_> = files
        .iter()
        .filter(|p| !read(p).starts_with("//!"))
        .map(|p| p.display().to_string())
        .collect();
    assert!(
        missing.is_empty(),
        "files without a leading //! doc: {missing:#?}"
    );
}

#[test]
fn no_should_panic_and_no_trailing_whitespace() {
    let r = root();
    let mut files = rust_sources();
    for f in [
        "README.md",
        "ARCHITECTURE.md",
        "BENCHMARKS.md",
        "Cargo.toml",
        ".ci/run",
    ] {
        files.push(r.join(f));
    }
    walk(&r.join("crates"), &["Cargo.toml"], &mut files);
    let mut bad = Vec::new();
    for p in &files {
        let text = read(p);
        for (i, line) in text.lines().enumerate() {
            if line.ends_with(' ') || line.ends_with('\t') {
                bad.push(format!("{}:{}: trailing whitespace", p.display(), i + 1));
            }
            let should_panic = ["#[should", "_panic"].concat();
            if line.trim_start().starts_with(&should_panic) {
                bad.push(format!("{}:{}: should_panic test", p.display(), i + 1));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Backticked tokens of ARCHITECTURE.md that look like repository paths.
fn architecture_paths(text: &str) -> Vec<String> {
    let mut paths = Vec::new();
    for (i, chunk) in text.split('`').enumerate() {
        if i % 2 == 0 {
            continue;
        }
        let path_chars = chunk
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._-/".contains(c));
        let looks_like_path = path_chars
            && !chunk.starts_with("../")
            && (chunk.contains('/') || [".rs", ".md", ".toml"].iter().any(|e| chunk.ends_with(e)))
            && chunk.chars().any(|c| c.is_ascii_alphabetic());
        if looks_like_path {
            paths.push(chunk.trim_end_matches('/').to_string());
        }
    }
    paths
}

#[test]
fn architecture_names_only_existing_paths() {
    let r = root();
    let text = read(&r.join("ARCHITECTURE.md"));
    let paths = architecture_paths(&text);
    assert!(
        paths.len() >= 10,
        "ARCHITECTURE.md names only {} paths",
        paths.len()
    );
    let missing: Vec<_> = paths.iter().filter(|p| !r.join(p).exists()).collect();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names missing paths: {missing:?}"
    );
}

#[test]
fn path_extraction_sees_paths_and_skips_code() {
    let text = "see `crates/snet-core/src/lib.rs`, `World::step`, `a b/c`, `tests/`, `1/F²`, `1/2`";
    let got = architecture_paths(text);
    assert_eq!(got, vec!["crates/snet-core/src/lib.rs", "tests"]);
}

/// Names of snet-core's normal (non-dev) dependency closure, for every target, from
/// `cargo tree` (Cargo.lock lists optional dependencies too, so it over-approximates).
fn core_dependency_closure() -> BTreeSet<String> {
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "tree",
            "-p",
            "snet-core",
            "-e",
            "normal",
            "--prefix",
            "none",
            "--target",
            "all",
        ])
        .current_dir(root())
        .output()
        .unwrap_or_else(|e| panic!("cargo tree: {e}"));
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn snet_core_has_no_physics_io_or_os_randomness_dependency() {
    let deps = core_dependency_closure();
    assert!(
        deps.contains("snet-core") && deps.contains("nalgebra"),
        "{deps:?}"
    );
    let forbidden = [
        "rapier2d",
        "parry2d",
        "getrandom",
        "tokio",
        "wgpu",
        "serde_json",
        "anyhow",
    ];
    let bad: Vec<_> = forbidden.iter().filter(|f| deps.contains(**f)).collect();
    assert!(bad.is_empty(), "snet-core depends on {bad:?}");
    // rand must not be built with OS or thread-local generators for anyone in the workspace.
    let manifest = read(&root().join("Cargo.toml"));
    let rand_line = manifest
        .lines()
        .find(|l| l.starts_with("rand = "))
        .unwrap_or_default();
    for feature in ["os_rng", "thread_rng", "sys_rng", "\"default\""] {
        assert!(
            !rand_line.contains(feature),
            "rand feature {feature}: {rand_line}"
        );
    }
    assert!(
        rand_line.contains("default-features = false"),
        "{rand_line}"
    );
}

/// Removes each `#[cfg(test)]` item: up to its `;` or through its matching closing brace.
fn strip_test_modules(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        let open = after.find('{');
        let semi = after.find(';');
        let end = match (open, semi) {
            (Some(o), s) if s.is_none_or(|s| o < s) => {
                let mut depth = 0usize;
                let mut end = after.len();
                for (i, c) in after[o..].char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = o + i + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                end
            }
            (_, Some(s)) => s + 1,
            _ => after.len(),
        };
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn test_modules_are_stripped_but_code_after_them_is_kept() {
    let src = "a\n#[cfg(test)]\nmod tests {\n fn f() { g(); }\n}\nb\n#[cfg(test)]\nmod t;\nc";
    assert_eq!(strip_test_modules(src), "a\n\nb\n\nc");
}

/// Library code of snet-core, without its `#[cfg(test)]` modules; test files skipped.
fn core_library_code() -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    walk(&root().join("crates/snet-core/src"), &[".rs"], &mut files);
    files
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n != "tests.rs"))
        .map(|p| {
            let lib = strip_test_modules(&read(&p));
            (p, lib)
        })
        .collect()
}

#[test]
fn snet_core_library_code_is_pure() {
    let forbidden = [
        "std::fs",
        "std::io",
        "std::net",
        "std::time",
        "std::env",
        "std::thread",
        "std::process",
        "thread_rng",
        "OsRng",
        "rand::rng(",
        "SystemTime",
        "Instant",
        "println!",
        "eprintln!",
        "print!(",
        "mul_add",
        "static mut",
        "HashMap",
        "HashSet",
        ".unwrap()",
    ];
    let files = core_library_code();
    assert!(files.len() >= 15, "{}", files.len());
    let mut bad = Vec::new();
    for (p, text) in &files {
        for f in forbidden {
            if text.contains(f) {
                bad.push(format!("{}: {f}", p.display()));
            }
        }
    }
    assert!(bad.is_empty(), "snet-core library code uses {bad:#?}");
}

/// Code lines (comments dropped) of the library sources under `dir`, test modules stripped.
pub(crate) fn library_code_under(dir: &str) -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    walk(&root().join(dir), &[".rs"], &mut files);
    files
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n != "tests.rs"))
        .map(|p| {
            let code: Vec<String> = strip_test_modules(&read(&p))
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .map(str::to_string)
                .collect();
            (p, code.join("\n"))
        })
        .collect()
}

#[test]
fn no_source_file_passes_600_lines() {
    let mut files = Vec::new();
    for dir in ["crates", "benches", "tests"] {
        walk(&root().join(dir), &[".rs"], &mut files);
    }
    assert!(files.len() > 100, "{}", files.len());
    let long: Vec<String> = files
        .iter()
        .filter_map(|p| {
            let n = read(p).lines().count();
            (n > 600).then(|| format!("{}: {n} lines", p.display()))
        })
        .collect();
    assert!(long.is_empty(), "split by concept: {long:#?}");
}

/// rapier (and parry) types appear only in snet-sim's world module; the benches' bare-rapier
/// baseline (`benches/src/world.rs`, the peer of `peers world`) is the one exception.
#[test]
fn rapier_is_used_only_in_the_world_module() {
    let world = root().join("crates/snet-sim/src/world");
    // This file names them as the strings it looks for.
    let this = root().join("tests/tidy.rs");
    let mut bad = Vec::new();
    for dir in ["crates", "tests"] {
        let mut files = Vec::new();
        walk(&root().join(dir), &[".rs"], &mut files);
        for p in files
            .iter()
            .filter(|p| !p.starts_with(&world) && **p != this)
        {
            for (k, line) in read(p).lines().enumerate() {
                let code = line.trim_start();
                if !code.starts_with("//")
                    && (code.contains("rapier2d") || code.contains("parry2d"))
                {
                    bad.push(format!("{}:{}", p.display(), k + 1));
                }
            }
        }
    }
    assert!(bad.is_empty(), "rapier outside the world module: {bad:#?}");
    for manifest in [
        "crates/snet-core",
        "crates/snet-cli",
        "crates/snet-viewer",
        "tests",
    ] {
        let text = read(&root().join(manifest).join("Cargo.toml"));
        assert!(
            !text.contains("rapier2d") && !text.contains("parry2d"),
            "{manifest}/Cargo.toml depends on rapier or parry"
        );
    }
}

/// The viewer draws snapshots: of snet-sim it names only the snapshot, scenario and digest
/// modules, and `sim` (the `Simulation` it steps) in `player.rs` alone.
#[test]
fn the_viewer_reads_only_snapshots() {
    let src = root().join("crates/snet-viewer/src");
    let mut files = Vec::new();
    walk(&src, &[".rs"], &mut files);
    assert!(files.len() > 10, "{}", files.len());
    let mut bad = Vec::new();
    let mut uses = 0;
    for p in &files {
        let player = p.ends_with("player.rs");
        for (k, line) in read(p).lines().enumerate() {
            if line.trim_start().starts_with("//") {
                continue;
            }
            for (at, _) in line.match_indices("snet_sim::") {
                uses += 1;
                let module: String = line[at + "snet_sim::".len()..]
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                let ok = matches!(module.as_str(), "snapshot" | "scenario" | "digest")
                    || (module == "sim" && player);
                if !ok {
                    bad.push(format!("{}:{}: snet_sim::{module}", p.display(), k + 1));
                }
            }
        }
    }
    assert!(uses >= 5, "found only {uses} uses of snet_sim");
    assert!(bad.is_empty(), "the viewer reads snapshots only: {bad:#?}");
}

/// Browser and window glue lives in the desktop's `platform.rs` and the page's `web/` (and
/// `lib.rs`, gating modules).
#[test]
fn viewer_platform_code_is_in_platform_rs() {
    let src = root().join("crates/snet-viewer/src");
    let mut files = Vec::new();
    walk(&src, &[".rs"], &mut files);
    let mut seen = 0;
    let mut bad = Vec::new();
    for p in &files {
        let allowed = p.ends_with("platform.rs")
            || p.ends_with("src/lib.rs")
            || p.components().any(|c| c.as_os_str() == "web");
        for (k, line) in read(p).lines().enumerate() {
            if ["target_arch = \"wasm32\"", "wasm_bindgen", "web_sys"]
                .iter()
                .any(|w| line.contains(w))
            {
                seen += 1;
                if !allowed {
                    bad.push(format!("{}:{}", p.display(), k + 1));
                }
            }
        }
    }
    assert!(seen >= 3, "found the platform words only {seen} times");
    assert!(
        bad.is_empty(),
        "platform code outside platform.rs and web/: {bad:#?}"
    );
}

/// Every element the page's code looks up by id (`element("…")`, `set_text("…")`, …) is in
/// `web/index.html`: a renamed control fails here, not silently in a browser.
#[test]
fn the_page_has_every_element_its_code_names() {
    let dir = root().join("crates/snet-viewer/src/web");
    let page = read(&root().join("crates/snet-viewer/web/index.html"));
    let mut files = Vec::new();
    walk(&dir, &[".rs"], &mut files);
    let mut named = Vec::new();
    for p in &files {
        let text = read(p);
        for call in [
            "element(\"",
            "set_text(\"",
            "fill(\"",
            "rows(\"",
            "set_value(\"",
            "on_element(page, \"",
        ] {
            for (i, _) in text.match_indices(call) {
                // A call of its own (not `create_element("div")`).
                let before = text[..i].chars().next_back().unwrap_or(' ');
                if before.is_alphanumeric() || before == '_' {
                    continue;
                }
                let rest = &text[i + call.len()..];
                if let Some(end) = rest.find('"') {
                    named.push(rest[..end].to_string());
                }
            }
        }
    }
    named.sort();
    named.dedup();
    assert!(named.len() >= 12, "found only {named:?}");
    let missing: Vec<_> = named
        .iter()
        .filter(|id| !page.contains(&format!("id=\"{id}\"")))
        .collect();
    assert!(missing.is_empty(), "index.html lacks ids {missing:?}");
}

/// snet-sim takes a parsed scenario and returns data: it opens no file and prints nothing.
#[test]
fn snet_sim_opens_no_file_and_prints_nothing() {
    let forbidden = [
        "std::fs",
        "File::",
        "OpenOptions",
        "println!",
        "eprintln!",
        "print!(",
        "eprint!(",
        "dbg!",
        "stdout(",
        "stderr(",
        "std::env",
        "std::process",
    ];
    let files = library_code_under("crates/snet-sim/src");
    assert!(files.len() > 20, "{}", files.len());
    let mut bad = Vec::new();
    for (p, code) in &files {
        for f in forbidden {
            if code.contains(f) {
                bad.push(format!("{}: {f}", p.display()));
            }
        }
    }
    assert!(bad.is_empty(), "snet-sim library code uses {bad:#?}");
}

/// Every random draw of snet-sim comes from a per-agent stream of `crates/snet-sim/src/rng.rs`:
/// no other file seeds a generator or asks the OS or a thread for randomness.
#[test]
fn snet_sim_draws_only_from_its_agent_streams() {
    let mut bad = Vec::new();
    for (p, code) in library_code_under("crates/snet-sim/src") {
        let is_rng = p.ends_with("crates/snet-sim/src/rng.rs");
        for f in [
            "thread_rng",
            "rand::rng(",
            "OsRng",
            "from_os_rng",
            "from_entropy",
            "getrandom",
        ] {
            if code.contains(f) {
                bad.push(format!("{}: {f}", p.display()));
            }
        }
        for f in ["seed_from_u64", "from_seed"] {
            if !is_rng && code.contains(f) {
                bad.push(format!("{}: {f}", p.display()));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "randomness outside the agent streams: {bad:#?}"
    );
}

/// Library crates return typed errors (`thiserror`); only the CLI uses `anyhow`.
#[test]
fn only_the_cli_uses_anyhow() {
    let mut bad = Vec::new();
    for krate in ["crates/snet-core", "crates/snet-sim", "crates/snet-viewer"] {
        if read(&root().join(krate).join("Cargo.toml")).contains("anyhow") {
            bad.push(format!("{krate}/Cargo.toml"));
        }
        for (p, code) in library_code_under(&format!("{krate}/src")) {
            if code.contains("anyhow") {
                bad.push(p.display().to_string());
            }
        }
    }
    assert!(bad.is_empty(), "anyhow outside the CLI: {bad:#?}");
    assert!(read(&root().join("crates/snet-cli/Cargo.toml")).contains("anyhow"));
}

/// The behaviour section of `scenarios/README.md` is the registry's help text, so the schema
/// docs cannot drift from the declarations.
#[test]
fn the_scenario_docs_list_the_registry() {
    let text = read(&root().join("scenarios/README.md"));
    let (begin, end) = ("<!-- behaviours:begin -->\n", "<!-- behaviours:end -->");
    let a = text.find(begin).map(|i| i + begin.len());
    let b = text.find(end);
    let (Some(a), Some(b)) = (a, b) else {
        panic!("scenarios/README.md lacks the behaviours markers");
    };
    let want = snet_sim::registry::Registry::builtin().help_markdown();
    assert!(
        text[a..b] == want,
        "scenarios/README.md: regenerate the behaviours section with `snet behaviours`:\n{want}"
    );
}
