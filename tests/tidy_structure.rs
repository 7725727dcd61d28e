//! The module import graph of the library crates, read from their sources: a module is a
//! top-level module of the crate (`src/radio/` and `src/radio.rs` are `radio`), and it imports
//! another when its code (comments and test modules dropped) names `crate::other`, in a path or
//! in a `use crate::{…}` group, or calls an associated function of an inherent `impl` that the
//! other module writes for a type defined elsewhere (`Registry::builtin` lives in `builtin`).
//! snet-core, snet-sim and snet-cli have no import cycle (issues 21, 24), and snet-sim's modules follow the
//! layers of its crate doc. Also structural rules that ARCHITECTURE.md states: one driver of
//! node programs, no global state in the library crates, and every Rust item ARCHITECTURE.md
//! names exists.

use super::tidy::library_code_under;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module name → its code (all its files, concatenated).
type Sources = BTreeMap<String, String>;

/// The top-level modules of the crate at `dir` (relative to the repository) and their code.
fn modules_of(dir: &str) -> Sources {
    let src = Path::new(dir);
    let mut out = Sources::new();
    for (path, code) in library_code_under(dir) {
        let Some(rel) = path
            .strip_prefix(super::tidy::root().join(src))
            .ok()
            .and_then(|r| r.to_str().map(str::to_string))
        else {
            continue;
        };
        let first = rel.split('/').next().unwrap_or_default();
        let name = first.strip_suffix(".rs").unwrap_or(first).to_string();
        if name == "lib" || name == "main" {
            continue;
        }
        let entry = out.entry(name).or_default();
        entry.push_str(&code);
        entry.push('\n');
    }
    out
}

fn ident_at(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The modules `code` names through `crate::`.
fn crate_paths(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        // `snet_crate::x` is not `crate::x`.
        if code[..i]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            continue;
        }
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // The first segment of every path at depth 1 of the group.
            let mut depth = 1;
            let mut start = true;
            for (j, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => start = true,
                    c if start && depth == 1 && !c.is_whitespace() => {
                        start = false;
                        let id = ident_at(&group[j..]);
                        if !id.is_empty() {
                            out.insert(id.to_string());
                        }
                    }
                    _ => {}
                }
            }
        } else {
            let id = ident_at(rest);
            if !id.is_empty() {
                out.insert(id.to_string());
            }
        }
    }
    out
}

/// The body of the brace block that opens at or after `from` in `code`.
fn block_after(code: &str, from: usize) -> &str {
    let Some(open) = code[from..].find('{').map(|o| from + o) else {
        return "";
    };
    let mut depth = 0;
    for (j, c) in code[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return &code[open + 1..open + j];
                }
            }
            _ => {}
        }
    }
    &code[open + 1..]
}

/// `Type::function` of every inherent `impl Type { … }` that `code` writes for a type it does
/// not define.
fn foreign_impls(code: &str) -> BTreeSet<String> {
    let defines = |name: &str| {
        ["struct ", "enum ", "type ", "trait "]
            .iter()
            .any(|k| code.contains(&format!("{k}{name} ")) || code.contains(&format!("{k}{name}<")))
    };
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("impl ") {
        let line_start = code[..i].rfind('\n').map_or(0, |n| n + 1);
        if !code[line_start..i].trim().is_empty() {
            continue;
        }
        let head = &code[i + "impl ".len()..];
        let head = head.split('{').next().unwrap_or_default();
        if head.contains(" for ") || head.contains('<') {
            continue;
        }
        let ty = head.trim();
        if ty.is_empty() || !ty.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        if defines(ty) {
            continue;
        }
        let body = block_after(code, i);
        for (k, _) in body.match_indices("fn ") {
            let f = ident_at(&body[k + 3..]);
            if !f.is_empty() {
                out.insert(format!("{ty}::{f}("));
            }
        }
    }
    out
}

/// Module → the modules it imports (itself and names that are not modules left out).
fn import_graph(sources: &Sources) -> BTreeMap<String, BTreeSet<String>> {
    let foreign: Vec<(String, BTreeSet<String>)> = sources
        .iter()
        .map(|(m, code)| (m.clone(), foreign_impls(code)))
        .collect();
    sources
        .iter()
        .map(|(m, code)| {
            let mut deps: BTreeSet<String> = crate_paths(code)
                .into_iter()
                .filter(|d| d != m && sources.contains_key(d))
                .collect();
            for (other, calls) in &foreign {
                if other != m && calls.iter().any(|c| code.contains(c.as_str())) {
                    deps.insert(other.clone());
                }
            }
            (m.clone(), deps)
        })
        .collect()
}

/// A cycle of `graph` as the path `a → b → … → a`, if there is one.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(m.to_string(), 1);
        path.push(m.to_string());
        for d in graph.get(m).into_iter().flatten() {
            match state.get(d.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = path.iter().position(|p| p == d).unwrap_or(0);
                    let mut cycle = path[at..].to_vec();
                    cycle.push(d.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(d, graph, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        if state.get(m.as_str()).copied().unwrap_or(0) == 0 {
            let mut path = Vec::new();
            if let Some(c) = visit(m, graph, &mut state, &mut path) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn crates_have_no_module_import_cycle() {
    for dir in [
        "crates/snet-core/src",
        "crates/snet-sim/src",
        "crates/snet-cli/src",
    ] {
        let sources = modules_of(dir);
        assert!(sources.len() > 10, "{dir}: only {} modules", sources.len());
        let graph = import_graph(&sources);
        let edges: usize = graph.values().map(BTreeSet::len).sum();
        assert!(edges > 10, "{dir}: only {edges} imports found");
        if let Some(cycle) = find_cycle(&graph) {
            panic!("{dir}: module import cycle {}", cycle.join(" → "));
        }
    }
}

/// snet-cli's modules name only modules of the crate (its leaf `io` holds `say`, `InputError`
/// and loading), never an item of `main.rs` (issue 24: children called main's `say`).
#[test]
fn cli_modules_do_not_reach_into_main() {
    let sources = modules_of("crates/snet-cli/src");
    assert!(sources.contains_key("io"), "snet-cli has no io module");
    for (m, code) in &sources {
        for p in crate_paths(code) {
            assert!(
                sources.contains_key(&p),
                "crates/snet-cli/src/{m}: names crate::{p}, which is not a module (an item of main.rs?)"
            );
        }
    }
}

/// The graph sees paths, groups and foreign inherent impls, and finds a planted cycle.
#[test]
fn the_import_graph_finds_paths_groups_and_planted_cycles() {
    let src = |pairs: &[(&str, &str)]| -> Sources {
        pairs
            .iter()
            .map(|(m, c)| ((*m).to_string(), (*c).to_string()))
            .collect()
    };
    let acyclic = src(&[
        ("radio", "use crate::rng::Stream;\nfn f() {}"),
        ("rng", "pub struct Stream;"),
        (
            "sim",
            "use crate::{radio::{Radio, X}, rng};\nlet r = Registry::builtin();",
        ),
        ("registry", "use snet_crate::sim::X;\npub struct Registry;"),
        (
            "builtin",
            "use crate::registry::Registry;\nimpl Registry {\n    pub fn builtin() -> Self { Self }\n}",
        ),
    ]);
    let g = import_graph(&acyclic);
    let names = |m: &str| g[m].iter().cloned().collect::<Vec<_>>();
    assert_eq!(names("sim"), ["builtin", "radio", "rng"]);
    assert_eq!(names("radio"), ["rng"]);
    assert!(
        names("registry").is_empty(),
        "`snet_crate::` is not `crate::`"
    );
    assert_eq!(find_cycle(&g), None);
    let mut planted = acyclic.clone();
    planted.insert(
        "rng".into(),
        "use crate::sim::Clock;\npub struct Stream;".into(),
    );
    let cycle = find_cycle(&import_graph(&planted)).unwrap_or_default();
    assert_eq!(cycle.first(), cycle.last());
    assert!(
        cycle.contains(&"sim".to_string()) && cycle.contains(&"rng".to_string()),
        "{cycle:?}"
    );
}

/// The layers of snet-sim as its crate doc lists them: each `//! - layer:` bullet, with the
/// modules it links (`` [`name`] ``, a single identifier).
fn documented_layers(lib: &str, modules: &Sources) -> Vec<Vec<String>> {
    let mut layers: Vec<Vec<String>> = Vec::new();
    for line in lib.lines() {
        let Some(doc) = line.strip_prefix("//!") else {
            continue;
        };
        if doc.starts_with(" - ") {
            layers.push(Vec::new());
        } else if !doc.starts_with("   ") {
            continue;
        }
        let Some(layer) = layers.last_mut() else {
            continue;
        };
        for (i, _) in doc.match_indices("[`") {
            let id = ident_at(&doc[i + 2..]);
            if modules.contains_key(id) && doc[i + 2 + id.len()..].starts_with("`]") {
                layer.push(id.to_string());
            }
        }
    }
    layers
}

/// snet-sim's crate doc lists every module once, in layers, and no module imports one of a
/// later layer.
#[test]
fn snet_sim_modules_import_only_their_layer_and_the_ones_before() {
    let sources = modules_of("crates/snet-sim/src");
    let lib = std::fs::read_to_string(super::tidy::root().join("crates/snet-sim/src/lib.rs"))
        .unwrap_or_default();
    let layers = documented_layers(&lib, &sources);
    assert!(layers.len() >= 5, "{layers:?}");
    let mut layer_of = BTreeMap::new();
    for (k, layer) in layers.iter().enumerate() {
        for m in layer {
            assert!(
                layer_of.insert(m.clone(), k).is_none(),
                "{m} is listed in two layers"
            );
        }
    }
    let unlisted: Vec<&String> = sources
        .keys()
        .filter(|m| !layer_of.contains_key(*m))
        .collect();
    assert!(
        unlisted.is_empty(),
        "lib.rs lists no layer for {unlisted:?}"
    );
    let mut upward = Vec::new();
    for (m, deps) in import_graph(&sources) {
        for d in deps {
            if layer_of[&d] > layer_of[&m] {
                upward.push(format!(
                    "{m} (layer {}) imports {d} (layer {})",
                    layer_of[&m], layer_of[&d]
                ));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports against the layering: {upward:#?}"
    );
}

/// Backticked Rust names of ARCHITECTURE.md: types (`CamelCase`), `Type::function` and
/// constants (`UPPER_CASE`), each with the declaration it needs somewhere in the sources.
fn architecture_items(text: &str) -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    for (i, part) in text.split('`').enumerate() {
        if i % 2 == 0 {
            continue;
        }
        let is_ident =
            |w: &str| !w.is_empty() && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        let upper = |w: &str| w.chars().next().is_some_and(|c| c.is_ascii_uppercase());
        let (ty, f) = part.split_once("::").unwrap_or((part, ""));
        if !is_ident(ty) || !upper(ty) || (!f.is_empty() && !is_ident(f)) {
            continue;
        }
        let constant = ty.len() > 1 && ty.chars().all(|c| !c.is_ascii_lowercase());
        let mut needs = Vec::new();
        if constant {
            needs.push(format!("const {ty}:"));
        } else if ty.chars().any(|c| c.is_ascii_lowercase()) {
            needs.push(format!(" {ty}"));
        } else {
            continue;
        }
        if !f.is_empty() {
            if f.chars().all(|c| !c.is_ascii_lowercase()) {
                needs.push(format!("const {f}:"));
            } else if upper(f) {
                needs.push(f.to_string());
            } else {
                needs.push(format!("fn {f}("));
            }
        }
        out.push((part.to_string(), needs));
    }
    out
}

/// Every type, `Type::function` and constant that ARCHITECTURE.md names is declared in the
/// workspace's sources (a type as `struct`/`enum`/`trait`/`type`, a function as `fn`).
#[test]
fn architecture_names_only_existing_items() {
    let root = super::tidy::root();
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap_or_default();
    let mut code = String::new();
    for dir in ["crates", "benches", "tests", "fuzz"] {
        for (_, c) in library_code_under(dir) {
            code.push_str(&c);
            code.push('\n');
        }
    }
    // Names of other crates' items and of the environment that ARCHITECTURE.md mentions.
    const EXTERNAL: &[&str] = &["BTreeMap", "HashMap", "Rgba8UnormSrgb", "PATH", "V3"];
    let lines: BTreeSet<&str> = code.lines().map(str::trim).collect();
    let declared = |ty: &str| {
        let ty = ty.trim();
        let item = ["struct ", "enum ", "trait ", "type ", "fn ", "mod "]
            .iter()
            .any(|k| {
                [" ", "<", "(", ";", " =", "{", ":"]
                    .iter()
                    .any(|e| code.contains(&format!("{k}{ty}{e}")))
            });
        // An enum variant.
        let variant = [",", " {", "("]
            .iter()
            .any(|e| lines.iter().any(|l| l.starts_with(&format!("{ty}{e}"))));
        EXTERNAL.contains(&ty) || item || variant
    };
    let items = architecture_items(&text);
    assert!(items.len() > 40, "only {} items found", items.len());
    let mut missing = Vec::new();
    for (name, needs) in &items {
        if EXTERNAL.contains(&name.as_str()) {
            continue;
        }
        let ok = needs.iter().enumerate().all(|(k, n)| {
            if k == 0 && n.starts_with(' ') {
                declared(n)
            } else if let Some(f) = n.strip_prefix("fn ").and_then(|f| f.strip_suffix('(')) {
                // A method, generic or not.
                code.contains(n.as_str()) || code.contains(&format!("fn {f}<"))
            } else {
                code.contains(n.as_str())
            }
        });
        if !ok {
            missing.push(name.clone());
        }
    }
    missing.sort();
    missing.dedup();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names items the sources do not declare: {missing:?}"
    );
}

/// No global state in the library crates: no `static mut`, no `static` of a type with interior
/// mutability (cells, locks, atomics, once-cells) and no `thread_local!`, outside tests.
/// (The CLI registers plotters' font once per process, `crates/snet-cli/src/plots/mod.rs`.)
#[test]
fn library_crates_hold_no_global_state() {
    let interior = [
        "Cell<",
        "RefCell<",
        "Mutex<",
        "RwLock<",
        "Atomic",
        "OnceLock<",
        "LazyLock<",
        "OnceCell<",
        "LazyCell<",
    ];
    let mut bad = Vec::new();
    for dir in [
        "crates/snet-core/src",
        "crates/snet-sim/src",
        "crates/snet-viewer/src",
        "crates/snet-py/src",
    ] {
        for (p, code) in library_code_under(dir) {
            for line in code.lines() {
                let t = line.trim_start();
                let t = t.strip_prefix("pub ").unwrap_or(t);
                let t = t.strip_prefix("pub(crate) ").unwrap_or(t);
                let global = t.starts_with("static mut ")
                    || t.contains("thread_local!")
                    || (t.starts_with("static ") && interior.iter().any(|i| t.contains(i)));
                if global {
                    bad.push(format!("{}: {}", p.display(), line.trim()));
                }
            }
        }
    }
    assert!(bad.is_empty(), "global state: {bad:#?}");
}

/// One node-program driver: only `crates/snet-sim/src/node_net.rs` runs programs on the
/// s-elements over a radio (`Radio::period_indexed_with`, or `Radio::period_grouped` on
/// threads); the other radio users are the robot
/// channels: `crew`, which calls `Radio::period`, and the service channel `link`, which
/// calls `Radio::period_grouped` (its robots' links and s-elements' services, not node
/// programs, on the channel's threads).
#[test]
fn one_driver_runs_the_node_programs() {
    let mut drivers = Vec::new();
    let mut periods = Vec::new();
    for (p, code) in library_code_under("crates/snet-sim/src") {
        let rel = p
            .strip_prefix(super::tidy::root())
            .map(|r| r.display().to_string())
            .unwrap_or_default();
        if rel.starts_with("crates/snet-sim/src/radio/") {
            continue;
        }
        if code.contains(".period_indexed") || code.contains(".period_grouped") {
            drivers.push(rel.clone());
        }
        if code.contains("radio.period(") {
            periods.push(rel);
        }
    }
    assert_eq!(
        drivers,
        [
            "crates/snet-sim/src/link/mod.rs",
            "crates/snet-sim/src/node_net.rs"
        ]
    );
    assert_eq!(periods, ["crates/snet-sim/src/crew.rs"]);
}
