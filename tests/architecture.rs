//! The source tree's folders form a one-way graph: no folder of `src/` uses, through
//! `crate::` (or `retrorig::` from the binary), a folder that uses it back, directly or
//! round a longer loop. Inside every folder the same holds of its files and subfolders:
//! no file uses (through `crate::`, `super::` or `self::`, or a name the folder's
//! `mod.rs` imports from a file) a sibling that uses it back ([`file_graph`]; a
//! folder's `mod.rs` is the folder itself). And every folder and top-level file of
//! `src/` is in docs/architecture.md's Layout table.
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

/// Every `.rs` file of `src/` and its text, by its path under `src/`; and the files
/// that are `#[cfg(test)] mod name;` modules of their own.
fn sources() -> (BTreeMap<PathBuf, String>, BTreeSet<PathBuf>) {
    let src = Path::new(SRC);
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut texts: BTreeMap<PathBuf, String> = BTreeMap::new();
    for f in &files {
        let text = fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        texts.insert(f.strip_prefix(src).unwrap().to_path_buf(), text);
    }
    let test_files = test_files(&texts);
    (texts, test_files)
}

/// The files of `texts` (paths under `src/`) that are test modules of their own:
/// `mod x;` under `#[cfg(test)]` in `dir/mod.rs`, `lib.rs` or `main.rs` is `dir/x.rs` or
/// `dir/x/mod.rs`; in `dir/y.rs` it is `dir/y/x.rs`.
fn test_files(texts: &BTreeMap<PathBuf, String>) -> BTreeSet<PathBuf> {
    let mut out = BTreeSet::new();
    for (f, text) in texts {
        let (_, test_mods) = live_lines(text);
        let stem = f.file_stem().unwrap().to_str().unwrap();
        let dir = if matches!(stem, "mod" | "lib" | "main") {
            f.parent().unwrap().to_path_buf()
        } else {
            f.with_extension("")
        };
        for m in test_mods {
            out.insert(dir.join(format!("{m}.rs")));
            out.insert(dir.join(&m).join("mod.rs"));
        }
    }
    out
}

/// Whether `f` is one of the `test_files` or inside the folder of one.
fn is_test_file(f: &Path, test_files: &BTreeSet<PathBuf>) -> bool {
    test_files
        .iter()
        .any(|t| f.starts_with(t.with_extension("")) || f == t)
}

fn folder_graph() -> (Graph, BTreeSet<String>) {
    let (texts, test_files) = sources();
    let mut graph = Graph::new();
    let mut modules = BTreeSet::new();
    for (rel, text) in &texts {
        let Some(from) = folder_of(rel) else {
            continue;
        };
        modules.insert(from.clone());
        if is_test_file(rel, &test_files) {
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

/// Whether `c` can be part of an identifier.
fn ident_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The paths `text` names from one of `starts` (`crate`, `super`, `self` or a module
/// name): `start::a::b`, each item of a group `start::a::{b, c::{d, self}}` (groups may
/// span lines) a path of its own, a trailing `self` dropped. Each path comes with the
/// name it is imported as (`… as name`), where it has one.
fn paths(text: &str, starts: &[&str]) -> Vec<(Vec<String>, Option<String>)> {
    let mut out = Vec::new();
    let mut prev = ' ';
    for (at, c) in text.char_indices() {
        let begins = ident_char(c) && !ident_char(prev) && prev != ':';
        prev = c;
        if !begins {
            continue;
        }
        let word: String = text[at..].chars().take_while(|&c| ident_char(c)).collect();
        if !starts.contains(&word.as_str()) {
            continue;
        }
        let rest = text[at + word.len()..].trim_start();
        if let Some(rest) = rest.strip_prefix("::") {
            path_rest(rest, vec![word], &mut out);
        }
    }
    for (p, _) in &mut out {
        while p.len() > 1 && p.last().is_some_and(|s| s == "self") {
            p.pop();
        }
    }
    out
}

/// The rest of a path after `segs::`: more segments, a group or a glob.
fn path_rest(text: &str, mut segs: Vec<String>, out: &mut Vec<(Vec<String>, Option<String>)>) {
    let mut rest = text.trim_start();
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 1;
            let mut item = 0;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' | ',' if depth == 1 => {
                        path_rest(&group[item..i], segs.clone(), out);
                        item = i + 1;
                        if c == '}' {
                            return;
                        }
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            return;
        }
        if rest.starts_with('*') {
            segs.push("*".into());
            out.push((segs, None));
            return;
        }
        let word: String = rest.chars().take_while(|&c| ident_char(c)).collect();
        if word.is_empty() {
            // `a::B::<T>`: the path ends before the generics; an empty item of a
            // group (after its last comma) is no path.
            if !rest.trim().is_empty() {
                out.push((segs, None));
            }
            return;
        }
        rest = rest[word.len()..].trim_start();
        segs.push(word);
        match rest.strip_prefix("::") {
            Some(r) => rest = r.trim_start(),
            None => {
                let alias = rest
                    .strip_prefix("as")
                    .filter(|r| r.starts_with(char::is_whitespace))
                    .map(|r| {
                        r.trim_start()
                            .chars()
                            .take_while(|&c| ident_char(c))
                            .collect()
                    });
                out.push((segs, alias));
                return;
            }
        }
    }
}

/// The module path of a file under `src/`: `design/why/mod.rs` is `design::why`,
/// `design/run.rs` is `design::run`, `lib.rs` and `main.rs` the crate's root.
fn module_of(rel: &Path) -> Vec<String> {
    let mut m: Vec<String> = rel
        .with_extension("")
        .components()
        .map(|c| c.as_os_str().to_str().unwrap().to_string())
        .collect();
    if m.last()
        .is_some_and(|s| matches!(s.as_str(), "mod" | "lib" | "main"))
    {
        m.pop();
    }
    m
}

/// The graph of the files inside each folder of `texts` (paths under `src/`, their
/// text): a node is a file or subfolder of a folder, `design/run` or `design/why`, and
/// it refers to a sibling when one of its files names, through `crate::`, `super::` or
/// `self::`, an item of the sibling, or an item the folder's `mod.rs` imports from it
/// (`pub use run::Designed` makes `super::Designed` a use of `run`). A folder's
/// `mod.rs` is the folder itself, not one of its files: what it uses of its files, and
/// its own items they use, make no edge. References between top-level modules are
/// [`folder_graph`]'s. Comment lines and test items are left out, as there.
fn file_graph(texts: &BTreeMap<PathBuf, String>) -> Graph {
    let tests = test_files(texts);
    // The entries of each folder: its files' stems and its subfolders.
    let mut entries: BTreeMap<Vec<String>, BTreeSet<String>> = BTreeMap::new();
    for rel in texts.keys() {
        let parts: Vec<String> = rel
            .with_extension("")
            .components()
            .map(|c| c.as_os_str().to_str().unwrap().to_string())
            .collect();
        for i in 0..parts.len() {
            entries
                .entry(parts[..i].to_vec())
                .or_default()
                .insert(parts[i].clone());
        }
    }
    let live = |text: &str| live_lines(text).0.join("\n");
    // What each folder's `mod.rs` imports from its entries, by the name it imports.
    let mut imported: BTreeMap<Vec<String>, BTreeMap<String, String>> = BTreeMap::new();
    for (rel, text) in texts {
        if rel.file_name().is_some_and(|n| n == "mod.rs") && !is_test_file(rel, &tests) {
            let folder = module_of(rel);
            let names = &entries[&folder];
            let mut starts = vec!["crate", "self"];
            starts.extend(names.iter().map(String::as_str));
            let text = live(text);
            let mut uses = BTreeMap::new();
            for stmt in text.split(';') {
                // The statement's `use`, a word of its own.
                let Some(at) = stmt.match_indices("use").map(|(i, _)| i).find(|&i| {
                    !stmt[..i].ends_with(ident_char)
                        && stmt[i + 3..].starts_with(char::is_whitespace)
                }) else {
                    continue;
                };
                for (p, alias) in paths(&stmt[at + 3..], &starts) {
                    let full: Vec<String> = match p[0].as_str() {
                        "crate" => p[1..].to_vec(),
                        "self" => folder.iter().chain(&p[1..]).cloned().collect(),
                        _ => folder.iter().chain(&p).cloned().collect(),
                    };
                    let n = folder.len();
                    if full.len() > n + 1 && full[..n] == folder[..] && names.contains(&full[n]) {
                        let name = alias.unwrap_or_else(|| full.last().unwrap().clone());
                        uses.insert(name, full[n].clone());
                    }
                }
            }
            imported.insert(folder, uses);
        }
    }
    let mut graph = Graph::new();
    for (rel, text) in texts {
        if is_test_file(rel, &tests) {
            continue;
        }
        let here = module_of(rel);
        for (p, _) in paths(&live(text), &["crate", "super", "self"]) {
            let target: Vec<String> = match p[0].as_str() {
                "crate" => p[1..].to_vec(),
                "self" => here.iter().chain(&p[1..]).cloned().collect(),
                _ => {
                    let ups = p.iter().take_while(|s| *s == "super").count();
                    let base = &here[..here.len().saturating_sub(ups)];
                    base.iter().chain(&p[ups..]).cloned().collect()
                }
            };
            let i = here.iter().zip(&target).take_while(|(a, b)| a == b).count();
            // Top-level modules are the folder graph's; a file's own items and a
            // `mod.rs`'s use of its folder's files make no edge.
            if i == 0 || i >= here.len() || i >= target.len() {
                continue;
            }
            let folder = &here[..i];
            let to = if entries[folder].contains(&target[i]) {
                target[i].clone()
            } else {
                match imported.get(folder).and_then(|u| u.get(&target[i])) {
                    Some(to) => to.clone(),
                    None => continue,
                }
            };
            let node = |x: &str| format!("{}/{x}", folder.join("/"));
            if to != here[i] {
                graph
                    .entry(node(&here[i]))
                    .or_default()
                    .entry(node(&to))
                    .or_insert_with(|| format!("src/{}: {}", rel.display(), p.join("::")));
            }
        }
    }
    graph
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
fn the_files_of_each_folder_form_a_one_way_graph() {
    let (texts, _) = sources();
    let graph = file_graph(&texts);
    if let Some(cycle) = find_cycle(&graph) {
        let edges: Vec<String> = cycle
            .windows(2)
            .map(|w| format!("  {} → {}  ({})", w[0], w[1], graph[&w[0]][&w[1]]))
            .collect();
        panic!(
            "files of a folder of src/ use each other: {}\n{}",
            cycle.join(" → "),
            edges.join("\n")
        );
    }
}

#[test]
fn the_file_check_sees_a_circle_inside_a_folder() {
    // a → b (a path), b → c (a name the folder's mod.rs imports from c), c → a (a
    // group over two lines); what mod.rs uses, its own items, comments, tests and the
    // top-level folder `g` make no edge.
    let files = [
        ("f/mod.rs", "mod a;\nmod b;\nmod c;\npub use c::{Thing as Other, More};\nuse crate::g::x;\npub fn own() {}\n"),
        ("f/a.rs", "use super::b::B;\nfn h() { super::own(); }\n// use super::c::C;\n"),
        ("f/b.rs", "use super::Other;\n#[cfg(test)]\nmod tests {\n    use crate::f::a::A;\n}\n"),
        ("f/c.rs", "use crate::f::{\n    a::{self, A},\n    c::Local,\n};\nuse crate::g::x;\n"),
        ("g/x.rs", "use crate::f::a::A;\n"),
        ("lib.rs", "mod f;\nmod g;\n"),
    ];
    let mut texts: BTreeMap<PathBuf, String> = files
        .iter()
        .map(|(p, t)| (PathBuf::from(p), t.to_string()))
        .collect();
    let g = file_graph(&texts);
    let edges: Vec<(String, String)> = g
        .iter()
        .flat_map(|(a, m)| m.keys().map(move |b| (a.clone(), b.clone())))
        .collect();
    let pairs: Vec<(&str, &str)> = edges
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    assert_eq!(pairs, [("f/a", "f/b"), ("f/b", "f/c"), ("f/c", "f/a")]);
    assert_eq!(
        find_cycle(&g),
        Some(vec!["f/a".into(), "f/b".into(), "f/c".into(), "f/a".into()])
    );
    texts.insert("f/c.rs".into(), "use crate::g::x;\n".into());
    assert_eq!(find_cycle(&file_graph(&texts)), None);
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
fn every_top_level_module_is_in_the_layout_table() {
    let doc =
        fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/architecture.md")).unwrap();
    let layout = doc
        .split("\n## Layout")
        .nth(1)
        .expect("docs/architecture.md has a Layout section");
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
        "not in docs/architecture.md's Layout table: {}",
        missing.join(", ")
    );
}

/// Whether `line` declares a `Result` whose error is a bare `String`
/// (`Result<T, String>`, with any `T`).
fn string_error(line: &str) -> bool {
    let mut rest = line;
    while let Some(at) = rest.find("Result<") {
        let after = &rest[at + "Result<".len()..];
        // The matching `>` of this `Result<`, and the last top-level comma before it.
        let (mut depth, mut comma, mut end) = (0i32, None, None);
        for (i, c) in after.char_indices() {
            match c {
                '<' | '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                '>' if depth == 0 => {
                    end = Some(i);
                    break;
                }
                '>' => depth -= 1,
                ',' if depth == 0 => comma = Some(i),
                _ => {}
            }
        }
        if let (Some(c), Some(e)) = (comma, end) {
            if after[c + 1..e].trim() == "String" {
                return true;
            }
        }
        rest = after;
    }
    false
}

#[test]
fn the_library_returns_typed_errors_not_strings() {
    let (texts, test_files) = sources();
    let mut found = Vec::new();
    for (f, text) in &texts {
        if folder_of(f).as_deref() == Some("cli") || is_test_file(f, &test_files) {
            continue;
        }
        let (live, _) = live_lines(text);
        for line in live.iter().filter(|l| string_error(l)) {
            found.push(format!("{}: {}", f.display(), line.trim()));
        }
    }
    assert!(
        found.is_empty(),
        "library signatures with a String error (give them an error type):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_string_error_check_sees_one() {
    assert!(string_error("fn f(s: &str) -> Result<u64, String> {"));
    assert!(string_error("fn f() -> Result<Vec<(u8, u8)>, String>;"));
    assert!(string_error("let r: Result<(), String> = Ok(());"));
    assert!(!string_error("fn f() -> Result<String, Error> {"));
    assert!(!string_error("fn f() -> Result<(), (usize, String)> {"));
    assert!(!string_error("fn f() -> io::Result<String> {"));
}
