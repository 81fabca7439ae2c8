//! Every output the README and the docs show is what the program prints: each
//! fenced block that starts with `$ retrorig …` (or `$ cargo run --release -- …`) is
//! run, in order, in one scratch directory — so `lookup` answers from the chart the
//! README's `design` block wrote to `out/` there, as it does for a newcomer following
//! the README — and compared line by line. A line `...` in a block stands for any
//! number of lines the block leaves out; everything else must be equal (trailing spaces
//! aside). The closing line of `chart` and `design` goes to stderr and ends in the
//! machine's time: it is compared with stderr's last line up to that time.
//!
//! `RETRORIG_BLESS=1 cargo test --release --test readme` rewrites every block that
//! differs from what its command prints (a block with `...` keeps as many lines before
//! and after it as it showed); read the diff before committing it.
//!
//! Not run: `bench`, whose numbers are the machine's, and `design --suggest`, which
//! designs the failing loads again for each change and combination it tries (131
//! trials on the embedded data, most of an hour on a 2-core machine; tests/design.rs
//! runs suggestions on small catalogues).

use std::path::Path;

mod common;

/// Whether the block's command is not run here (see the module comment).
fn not_run(args: &[String]) -> bool {
    match args.first().map(String::as_str) {
        Some("bench") => true,
        Some("design") => args.iter().any(|a| a == "--suggest"),
        _ => false,
    }
}

/// The closing line of `chart` and `design` without its time: "rows 68, passed 1, …"
/// up to " — 3.4 s"; `None` for any other line.
fn closing_line(line: &str) -> Option<&str> {
    let (head, time) = line.rsplit_once(" — ")?;
    (line.starts_with("rows ") && time.ends_with(" s")).then_some(head)
}

/// A shown command and the output shown under it.
struct Block {
    file: &'static str,
    line: usize,
    /// Index in the file's lines of the first line after the command, and of the
    /// closing fence.
    body: (usize, usize),
    args: Vec<String>,
    expected: Vec<String>,
}

fn blocks(file: &'static str) -> Vec<Block> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).expect("readable");
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if !lines[i].starts_with("```") {
            i += 1;
            continue;
        }
        let start = i + 1;
        let end = (start..lines.len())
            .find(|&k| lines[k].starts_with("```"))
            .expect("closed block");
        let first = lines.get(start).copied().unwrap_or_default();
        let command = first
            .strip_prefix("$ retrorig ")
            .or_else(|| first.strip_prefix("$ cargo run --release -- "));
        if let Some(command) = command {
            out.push(Block {
                file,
                line: start + 1,
                body: (start + 1, end),
                args: command.split_whitespace().map(String::from).collect(),
                expected: lines[start + 1..end]
                    .iter()
                    .map(|l| l.trim_end().to_string())
                    .collect(),
            });
        }
        i = end + 1;
    }
    out
}

/// `actual` equals `expected`, where a `...` line of `expected` matches any run of
/// lines; the first difference otherwise.
fn first_difference(expected: &[String], actual: &[String]) -> Option<String> {
    let mut a = 0;
    let mut skipping = false;
    for e in expected {
        if e.trim() == "..." {
            skipping = true;
            continue;
        }
        if skipping {
            match actual[a..].iter().position(|l| l == e) {
                Some(k) => a += k,
                None => return Some(format!("shown line not printed: {e:?}")),
            }
            skipping = false;
        }
        match actual.get(a) {
            Some(l) if l == e => a += 1,
            Some(l) => return Some(format!("shown  {e:?}\nprinted {l:?}")),
            None => return Some(format!("shown line not printed: {e:?}")),
        }
    }
    if !skipping && a < actual.len() {
        return Some(format!("printed but not shown: {:?}", actual[a]));
    }
    None
}

fn check(files: &[&'static str]) {
    let dir = tempfile::tempdir().expect("temporary directory");
    // The example files a block names (`plan --loads docs/examples/…`), where a
    // newcomer in the repository finds them.
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/examples");
    let copy = dir.path().join("docs/examples");
    std::fs::create_dir_all(&copy).expect("scratch docs/examples");
    for e in std::fs::read_dir(&examples).expect("docs/examples") {
        let p = e.expect("an entry").path();
        std::fs::copy(&p, copy.join(p.file_name().expect("a name"))).expect("copied");
    }
    let mut checked = 0;
    let mut failures = Vec::new();
    let bless = std::env::var_os("RETRORIG_BLESS").is_some();
    let mut blessed: Vec<(&'static str, (usize, usize), Vec<String>)> = Vec::new();
    for b in files.iter().flat_map(|f| blocks(f)) {
        if not_run(&b.args) {
            continue;
        }
        // A figure the block writes goes to a scratch file, not over docs/img/.
        let mut args = b.args.clone();
        if let Some(k) = args.iter().position(|a| a == "--plot") {
            let name = Path::new(&args[k + 1]).file_name().expect("a file name");
            args[k + 1] = dir.path().join(name).display().to_string();
        }
        let out = common::retrorig()
            .current_dir(dir.path())
            .args(&args)
            .output()
            .expect("runs");
        if args == ["design"] && out.status.success() {
            pictures_show(&dir.path().join("out/validation.json"), &mut failures);
        }
        let printed: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| l.trim_end().to_string())
            .collect();
        // What a person reads first fits a terminal's page: design's and chart's
        // default summaries (their detail is behind --explain).
        let summary = matches!(args[0].as_str(), "design" | "chart")
            && !args.iter().any(|a| a == "--explain");
        if summary && printed.len() > TERMINAL_LINES {
            failures.push(format!(
                "{}:{} `{}` prints {} lines, more than a terminal's {TERMINAL_LINES}",
                b.file,
                b.line,
                b.args.join(" "),
                printed.len()
            ));
        }
        let stderr = String::from_utf8_lossy(&out.stderr);
        let mut expected = b.expected.clone();
        let closing = expected
            .last()
            .and_then(|l| closing_line(l))
            .map(str::to_string);
        if closing.is_some() {
            expected.pop();
        }
        checked += 1;
        if bless && first_difference(&expected, &printed).is_some() {
            blessed.push((
                b.file,
                b.body,
                blessed_lines(&b.expected, &printed, &stderr),
            ));
        }
        // lookup exits 1 on a row it says not to rig, plan on a load not GO or on such
        // a row, after their answers.
        let ok = out.status.success()
            || (matches!(b.args[0].as_str(), "lookup" | "plan") && out.status.code() == Some(1));
        if !ok {
            failures.push(format!(
                "{}:{} `{}` failed: {stderr}",
                b.file,
                b.line,
                b.args.join(" "),
            ));
        } else if let Some(d) = first_difference(&expected, &printed) {
            failures.push(format!(
                "{}:{} `{}`:\n{d}",
                b.file,
                b.line,
                b.args.join(" ")
            ));
        } else if let Some(shown) = closing {
            let last = stderr.trim_end().lines().last().unwrap_or("");
            if closing_line(last) != Some(shown.as_str()) {
                failures.push(format!(
                    "{}:{} `{}`: closing line shown {shown:?}, printed {last:?}",
                    b.file,
                    b.line,
                    b.args.join(" ")
                ));
            }
        }
    }
    assert!(checked > 0, "{files:?}: no block to check");
    if bless && !blessed.is_empty() {
        for &file in files {
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
            let text = std::fs::read_to_string(&path).expect("readable");
            let mut lines: Vec<String> = text.lines().map(String::from).collect();
            for (_, (from, to), new) in blessed.iter().rev().filter(|b| b.0 == file) {
                lines.splice(*from..*to, new.clone());
            }
            std::fs::write(&path, lines.join("\n") + "\n").expect("written");
        }
        return;
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

/// The lines of a terminal's page (the classic 80 × 24).
const TERMINAL_LINES: usize = 24;

/// The chart pictures in docs/img are of the chart the README's `design` makes:
/// docs/img/shown.txt (written by docs/img/regenerate.sh with them) names its id.
fn pictures_show(validation: &Path, failures: &mut Vec<String>) {
    let record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(validation).expect("design wrote its chart"))
            .expect("validation.json");
    let made = record["chart_id"].as_str().unwrap_or_default();
    let shown = read("docs/img/shown.txt");
    if shown.trim() != made {
        failures.push(format!(
            "docs/img shows chart {}, the README's design makes {made}: run docs/img/regenerate.sh",
            shown.trim()
        ));
    }
}

/// A block's lines rewritten from what its command printed: as many lines before and
/// after a `...` as the block showed, and its closing line from stderr's last.
fn blessed_lines(shown: &[String], printed: &[String], stderr: &str) -> Vec<String> {
    let closing = shown.last().and_then(|l| closing_line(l)).is_some();
    let body = &shown[..shown.len() - usize::from(closing)];
    let mut out: Vec<String> = match body.iter().position(|l| l.trim() == "...") {
        None => printed.to_vec(),
        Some(first) => {
            let last = body
                .iter()
                .rposition(|l| l.trim() == "...")
                .unwrap_or(first);
            let tail = body.len() - last - 1;
            let head = first.min(printed.len());
            let mut v = printed[..head].to_vec();
            v.push("...".to_string());
            v.extend(
                printed[printed.len().saturating_sub(tail).max(head)..]
                    .iter()
                    .cloned(),
            );
            v
        }
    };
    if closing {
        out.push(stderr.trim_end().lines().last().unwrap_or("").to_string());
    }
    out
}

/// The README and the pages it points to, in the order a reader follows them (their
/// blocks run in one directory: they read the chart the README's `design` wrote).
const README_AND_ITS_PAGES: [&str; 6] = [
    "README.md",
    "docs/design.md",
    "docs/lookup.md",
    "docs/plan.md",
    "docs/data.md",
    "docs/commands.md",
];

#[test]
fn the_readme_shows_what_the_commands_print() {
    // The README first, then the pages it points to, in one directory: their blocks
    // read the chart the README's `design` wrote, as a reader following them does.
    check(&README_AND_ITS_PAGES);
}

#[test]
fn docs_studies_shows_what_the_studies_print() {
    check(&["docs/studies.md"]);
}

#[test]
fn the_readme_shows_case_with_its_heading_and_inputs() {
    let b = blocks("docs/commands.md");
    let case = b
        .iter()
        .find(|b| b.args == ["case"])
        .expect("docs/commands.md shows `case`");
    assert_eq!(case.expected[0], "One landing at 288 K");
    assert!(case.expected.iter().any(|l| l == "inputs:"));
}

#[test]
fn the_wildcard_line_matches_any_run_of_lines() {
    let v = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let printed = v(&["a", "b", "c", "d"]);
    assert_eq!(first_difference(&v(&["a", "...", "d"]), &printed), None);
    assert_eq!(first_difference(&v(&["a", "b", "..."]), &printed), None);
    assert!(first_difference(&v(&["a", "b"]), &printed).is_some());
    assert!(first_difference(&v(&["a", "...", "x"]), &printed).is_some());
    assert!(first_difference(&v(&["b", "c", "d"]), &printed).is_some());
}

fn read(file: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).expect(file)
}

#[test]
fn data_readme_documents_every_field_of_variables_json() {
    let doc = read("data/README.md");
    let section = &doc[doc
        .find("## variables.json")
        .expect("a variables.json section")..];
    let v: serde_json::Value = serde_json::from_str(&read("data/variables.json")).unwrap();
    let mut keys: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    keys.extend(v["temperature_model"].as_object().unwrap().keys().cloned());
    for var in v["variables"].as_object().unwrap().values() {
        keys.extend(var.as_object().unwrap().keys().cloned());
    }
    keys.extend(v["variables"].as_object().unwrap().keys().cloned());
    for field in ["mean", "sd", "sd_rel", "min", "max"] {
        keys.push(field.into());
    }
    for k in keys {
        assert!(
            (section.contains(&format!("`{k}`")) || section.contains(&format!(".{k}`"))),
            "data/README.md: `{k}` not documented"
        );
    }
}

#[test]
fn templates_readme_documents_the_layout_and_every_page_size() {
    let doc = read("templates/README.md");
    let layout: serde_json::Value =
        serde_json::from_str(&read("templates/chart-layout.json")).unwrap();
    let mut keys: Vec<String> = layout.as_object().unwrap().keys().cloned().collect();
    for group in ["margins_mm", "font_pt"] {
        keys.extend(layout[group].as_object().unwrap().keys().cloned());
    }
    for c in layout["columns"].as_array().unwrap() {
        keys.push(c["key"].as_str().unwrap().to_string());
    }
    keys.extend(
        [
            "page_width_mm",
            "page_height_mm",
            "\"handbook\"",
            "\"a4\"",
            "\"letter\"",
            "\"custom\"",
            "worst_t",
        ]
        .map(String::from),
    );
    for k in keys {
        assert!(
            doc.contains(&format!("`{k}`")),
            "templates/README.md: `{k}` not documented"
        );
    }
    assert!(doc.contains("210 × 279 mm") && doc.contains("A4") && doc.contains("Letter"));
}

#[test]
fn no_document_cites_a_spec_outside_the_repository() {
    let mut files = vec![
        "README.md".to_string(),
        "data/README.md".into(),
        "templates/README.md".into(),
        "templates/notes.md".into(),
    ];
    for dir in ["docs", "src", "tests"] {
        let mut stack = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join(dir)];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "md" || x == "rs") {
                    let rel = p.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap();
                    files.push(rel.display().to_string());
                }
            }
        }
    }
    // Spelled in two pieces so that this file does not match itself.
    let needle = format!("{}{}", "SPEC", " §");
    for f in files {
        assert!(!read(&f).contains(&needle), "{f} cites {needle}…");
    }
}

/// What breaks the number style a person reads in `line` of a shown output: a hyphen
/// for a minus sign ("-0.232", where the chart prints "−0.232"), a count or quantity of
/// five digits or more without its thousands grouped ("100000 cases", "23755
/// candidates"; four digits in front of a mass or a count too: "1364 kg"), or a
/// float's artefact ("0.30000000000000004").
fn number_style_faults(line: &str) -> Vec<&'static str> {
    let chars: Vec<char> = line.chars().collect();
    let mut faults = Vec::new();
    let word_before =
        |i: usize| i > 0 && (chars[i - 1].is_alphanumeric() || "_.-=".contains(chars[i - 1]));
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '-' && !word_before(i) && chars.get(i + 1).is_some_and(char::is_ascii_digit) {
            faults.push("a hyphen for a minus sign");
        }
        if c.is_ascii_digit()
            && !(i > 0
                && (chars[i - 1].is_ascii_digit()
                    || ",._".contains(chars[i - 1])
                    || chars[i - 1].is_alphabetic()))
        {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            let whole = i - start;
            let mut decimals = false;
            if chars.get(i) == Some(&'.') {
                let frac = (i + 1..chars.len())
                    .take_while(|&k| chars[k].is_ascii_digit())
                    .count();
                if frac >= 7 {
                    faults.push("a float's artefact");
                }
                decimals = frac > 0;
                i += 1 + frac;
            }
            // A number with decimals is a quantity whatever follows it (a table's
            // cell has its unit in the header): 2974.9 is never an id or a year. A
            // value after `=` is the syntax a user types back.
            let typed = start > 0 && chars[start - 1] == '=';
            if decimals && whole >= 4 && !typed {
                faults.push("thousands not grouped");
                continue;
            }
            let rest: String = chars[i..].iter().collect();
            let unit = rest
                .trim_start()
                .split(|c: char| !c.is_alphabetic())
                .next()
                .unwrap_or("");
            let counted = [
                "kg",
                "lb",
                "ft",
                "cases",
                "rows",
                "runs",
                "judgements",
                "candidates",
                "resamples",
            ];
            let quantity = counted.contains(&unit) || ["m", "kN", "N"].contains(&unit);
            if (whole >= 5 && quantity) || (whole == 4 && counted.contains(&unit)) {
                faults.push("thousands not grouped");
            }
            continue;
        }
        i += 1;
    }
    faults
}

#[test]
fn every_shown_output_keeps_one_number_style() {
    let mut faults = Vec::new();
    let more = ["docs/studies.md", "docs/reliability.md"];
    for file in README_AND_ITS_PAGES.into_iter().chain(more) {
        for b in blocks(file) {
            for (k, line) in b.expected.iter().enumerate() {
                // The `--set` line is the syntax a user types back, not prose.
                if line.contains("As simulate --set:") {
                    continue;
                }
                for f in number_style_faults(line) {
                    faults.push(format!("{file}:{}: {f}: {line}", b.line + 1 + k));
                }
            }
        }
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

#[test]
fn the_number_style_check_sees_each_fault() {
    assert_eq!(number_style_faults("M  -0.232 [-0.238, −0.226]").len(), 2);
    assert_eq!(
        number_style_faults("100000 cases per temperature"),
        ["thousands not grouped"]
    );
    assert_eq!(
        number_style_faults("(min mass 1364 kg)"),
        ["thousands not grouped"]
    );
    assert_eq!(
        number_style_faults("M  kg  2974.9 ± 0.59  2650.0"),
        ["thousands not grouped", "thousands not grouped"]
    );
    assert_eq!(
        number_style_faults("x = 0.30000000000000004"),
        ["a float's artefact"]
    );
    for fine in [
        "100,000 cases, 1,364 kg, −40 °C, rows 2–4, 919–980 kg, 0.000 [0.000, 0.001]",
        "--set M.min=2857.631931",
        "seed 1, 2,048 cases",
        "row 32, 2,828–2,886 kg (6,235–6,363 lb), 3.30 m, 0.25 s",
        "C-9.8 and S-3.6, P-100",
    ] {
        assert!(
            number_style_faults(fine).is_empty(),
            "{fine}: {:?}",
            number_style_faults(fine)
        );
    }
}
