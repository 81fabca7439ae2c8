//! The source tree's folders form a one-way graph: no folder of `src/` uses, through
//! `crate::` (or `retrorig::` from the binary), a folder that uses it back, directly or
//! round a longer loop. And every folder and top-level file of `src/` is in README.md's
//! Layout table.
//!
//! The graph is read from the source text: every `.rs` file under `src/`, comment lines
//! and `#[cfg(test)]` items (test modules, inline or in a file of their own, and test
//! helpers) left out; a reference is `crate::X` or `crate::X::…` in a library file,
//! `retrorig::X` in the binary's (`src/main.rs` and `src/cli/`, the folder `cli`).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

const SRC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src");

/// The top-level module a file of `src/` belongs to (`model` for
/// `src/model/descent/mod.rs`, `lookup` for `src/lookup.rs`, `cli` for `src/main.rs`);
/// `None` for the library's root.
fn folder_of(rel: &Path) -> Option<String> {
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    match first.as_str() {
        "lib.rs" => None,
        "main.rs" => Some("cli".into()),
        f => Some(f.strip_suffix(".rs").unwrap_or(f).to_string()),
    }
}

/// Every `.rs` file under `dir`, in a fixed order.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The lines of `text` outside comments and `#[cfg(test)]` items, and the names of
/// the modules declared `#[cfg(test)] mod name;` (files of their own).
fn live_lines(text: &str) -> (Vec<&str>, Vec<String>) {
    let mut live = Vec::new();
    let mut test_mods = Vec::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let t = line.trim_start();
        if t.starts_with("//") {
            continue;
        }
        if t.starts_with("#[cfg(test)]") {
            // Skip the item the attribute is on: up to its `;` or its closing brace.
            let mut depth = 0i64;
            let mut opened = false;
            for item in lines.by_ref() {
                let it = item.trim_start();
                if it.starts_with("//") || it.starts_with("#[") {
                    continue;
                }
                if let Some(name) = it
                    .strip_prefix("mod ")
                    .or_else(|| it.strip_prefix("pub mod "))
                    .and_then(|r| r.strip_suffix(';'))
                {
                    test_mods.push(name.trim().to_string());
                    break;
                }
                for c in it.chars() {
                    match c {
                        '{' => {
                            depth += 1;
                            opened = true;
                        }
                        '}' => depth -= 1,
                        _ => {}
                    }
                }
                if (opened && depth <= 0) || (!opened && it.ends_with(';')) {
                    break;
                }
            }
            continue;
        }
        live.push(line);
    }
    (live, test_mods)
}

/// The top-level modules `line` refers to through `prefix` (`crate::` or
/// `retrorig::`): `prefix X` followed by `::`, `;`, `,`, `}` or the end of a path.
fn references(line: &str, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().next_back();
        let after = &rest[at + prefix.len()..];
        rest = after;
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let name: String = after
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if !name.is_empty() {
            out.push(name);
        }
    }
    out
}

/// The graph of top-level modules: for each, the others it refers to, with one
/// file and line that does.
type Graph = BTreeMap<String, BTreeMap<String, String>>;

fn folder_graph() -> (Graph, BTreeSet<String>) {
    let src = Path::new(SRC);
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut texts: BTreeMap<PathBuf, String> = BTreeMap::new();
    let mut test_files: BTreeSet<PathBuf> = BTreeSet::new();
    for f in &files {
        let text = fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let (_, test_mods) = live_lines(&text);
        // `mod x;` in `dir/mod.rs`, `lib.rs` or `main.rs` is `dir/x.rs` or `dir/x/mod.rs`;
        // in `dir/y.rs` it is `dir/y/x.rs`.
        let stem = f.file_stem().unwrap().to_str().unwrap();
        let dir = if matches!(stem, "mod" | "lib" | "main") {
            f.parent().unwrap().to_path_buf()
        } else {
            f.with_extension("")
        };
        for m in test_mods {
            test_files.insert(dir.join(format!("{m}.rs")));
            test_files.insert(dir.join(&m).join("mod.rs"));
        }
        texts.insert(f.clone(), text);
    }
    let mut graph = Graph::new();
    let mut modules = BTreeSet::new();
    for (f, text) in &texts {
        let rel = f.strip_prefix(src).unwrap();
        let Some(from) = folder_of(rel) else {
            continue;
        };
        modules.insert(from.clone());
        if test_files
            .iter()
            .any(|t| f.starts_with(t.with_extension("")) || f == t)
        {
            continue;
        }
        let prefix = if from == "cli" {
            "retrorig::"
        } else {
            "crate::"
        };
        let (live, _) = live_lines(text);
        for line in &live {
            for to in references(line, prefix) {
                if to != from {
                    graph
                        .entry(from.clone())
                        .or_default()
                        .entry(to)
                        .or_insert_with(|| format!("{}: {}", rel.display(), line.trim()));
                }
            }
        }
    }
    (graph, modules)
}

/// A cycle of the graph, as the modules round it (the first repeated at the end).
fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &Graph,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for next in graph.get(n).into_iter().flat_map(|m| m.keys()) {
            match state.get(next.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == next).unwrap();
                    let mut cycle = stack[at..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in graph.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_folders_form_a_one_way_graph() {
    let (graph, _) = folder_graph();
    if let Some(cycle) = find_cycle(&graph) {
        let edges: Vec<String> = cycle
            .windows(2)
            .map(|w| format!("  {} → {}  ({})", w[0], w[1], graph[&w[0]][&w[1]]))
            .collect();
        panic!(
            "the folders of src/ form a cycle: {}\n{}",
            cycle.join(" → "),
            edges.join("\n")
        );
    }
}

#[test]
fn the_cycle_check_sees_a_cycle() {
    let mut g = Graph::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        g.entry(a.into())
            .or_default()
            .insert(b.into(), String::new());
    }
    assert_eq!(
        find_cycle(&g),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    g.get_mut("c").unwrap().remove("a");
    assert_eq!(find_cycle(&g), None);
}

#[test]
fn the_reader_skips_comments_and_test_items() {
    let text = "use crate::a::x;\n// use crate::b;\n/// [`crate::c`]\n#[cfg(test)]\nmod tests {\n    use crate::d;\n    fn f() { let s = \"{}\"; }\n}\n#[cfg(test)]\nmod more;\nfn g() { crate::e::h(); }\n";
    let (live, mods) = live_lines(text);
    let refs: Vec<String> = live.iter().flat_map(|l| references(l, "crate::")).collect();
    assert_eq!(refs, ["a", "e"]);
    assert_eq!(mods, ["more"]);
}

#[test]
fn every_top_level_module_is_in_the_readme_layout() {
    let readme = fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let layout = readme
        .split("\n## Layout")
        .nth(1)
        .expect("README.md has a Layout section");
    let layout = layout.split("\n## ").next().unwrap();
    let mut entries = fs::read_dir(SRC)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect::<Vec<_>>();
    entries.sort();
    let mut missing = Vec::new();
    for p in entries {
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        let listed = if p.is_dir() {
            format!("| `src/{name}/` |")
        } else if name.ends_with(".rs") && name != "lib.rs" && name != "main.rs" {
            format!("| `src/{name}` |")
        } else {
            continue;
        };
        if !layout.contains(&listed) {
            missing.push(listed);
        }
    }
    assert!(
        missing.is_empty(),
        "not in README.md's Layout table: {}",
        missing.join(", ")
    );
}
