//! `notes.md`, the standard notes: `## Title page` and `## Chart pages`, each `- `
//! line a note and indented lines continuing it.

use super::placeholders::{check_placeholders, DOCUMENT_PLACEHOLDERS};
use super::{LayoutError, Notes};

/// Which section of `notes.md` a line belongs to.
#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    TitlePage,
    ChartPages,
}

/// Parses `notes.md`.
pub(super) fn parse_notes(file: &str, text: &str) -> Result<Notes, LayoutError> {
    let err = |line: usize, message: String| LayoutError {
        file: file.to_string(),
        line: Some(line),
        field: None,
        message,
    };
    let mut notes = Notes::default();
    let mut section = Section::None;
    // The line a comment still open was opened on.
    let mut open_comment: Option<usize> = None;
    let mut seen: Vec<(Section, usize)> = Vec::new();
    for (i, raw_line) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw_line.trim_end();
        // A comment is whole lines: from one starting with `<!--` to one ending with
        // `-->`. Text after its end, or a comment inside a note, would be dropped or
        // printed as markup: refused, not misread.
        let opens = open_comment.is_none() && line.trim_start().starts_with("<!--");
        if opens || open_comment.is_some() {
            if opens {
                open_comment = Some(n);
            }
            let body = if opens { &line.trim_start()[4..] } else { line };
            let end = body.find("-->");
            if body[..end.unwrap_or(body.len())].contains("<!--") {
                return Err(err(n, "a comment opened inside a comment".into()));
            }
            if let Some(end) = end {
                if !body[end + 3..].trim().is_empty() {
                    return Err(err(
                        n,
                        "text after a comment's `-->` on its line; put it on a line of its own"
                            .into(),
                    ));
                }
                open_comment = None;
            }
            continue;
        }
        if line.contains("<!--") || line.contains("-->") {
            return Err(err(
                n,
                "a comment must start its own line with `<!--` and end a line with `-->`".into(),
            ));
        }
        if line.trim().is_empty() || (line.starts_with("# ") && section == Section::None) {
            continue;
        }
        if let Some(name) = line.strip_prefix("## ") {
            let named = name.trim();
            if named.chars().count() > MAX_HEADING_CHARS {
                return Err(err(
                    n,
                    format!("a section heading of {} characters; the sections are \"## Title page\" and \"## Chart pages\"", named.chars().count()),
                ));
            }
            section = match named.to_lowercase().as_str() {
                "title page" => Section::TitlePage,
                "chart pages" => Section::ChartPages,
                other => {
                    return Err(err(
                        n,
                        format!(
                        "unknown section \"{other}\"; use \"## Title page\" or \"## Chart pages\""
                    ),
                    ))
                }
            };
            if let Some((_, first)) = seen.iter().find(|(s, _)| *s == section) {
                return Err(err(
                    n,
                    format!("section \"{named}\" given twice (first at line {first}); give each section once"),
                ));
            }
            seen.push((section, n));
            continue;
        }
        let list = match section {
            Section::TitlePage => &mut notes.title_page,
            Section::ChartPages => &mut notes.chart_pages,
            Section::None => return Err(err(
                n,
                "text before the first section; start with \"## Title page\" or \"## Chart pages\""
                    .into(),
            )),
        };
        if let Some(item) = line.strip_prefix("- ").or_else(|| line.strip_prefix("* ")) {
            list.push(item.trim().to_string());
        } else if line.starts_with(' ') || line.starts_with('\t') {
            match list.last_mut() {
                Some(last) => {
                    last.push(' ');
                    last.push_str(line.trim());
                }
                None => {
                    return Err(err(
                        n,
                        "indented line continues no note; start notes with \"- \"".into(),
                    ))
                }
            }
        } else {
            return Err(err(
                n,
                "a note must start with \"- \" (continuation lines are indented)".into(),
            ));
        }
        if let Some(last) = list.last() {
            check_placeholders(last, DOCUMENT_PLACEHOLDERS).map_err(|m| err(n, m.to_string()))?;
        }
    }
    if let Some(open) = open_comment {
        return Err(err(
            open,
            "a comment opened with `<!--` is never closed with `-->`: every line after it would be dropped".into(),
        ));
    }
    Ok(notes)
}

/// Longest section heading read, characters (the two headings are short).
const MAX_HEADING_CHARS: usize = 200;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_errors_name_line() {
        let bad = "# Notes\n\nstray text\n";
        let e = parse_notes("notes.md", bad).err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("notes.md:3: text before the first section; start with \"## Title page\" or \"## Chart pages\"")
        );
        let unknown = "## Cover\n- x\n";
        let e = parse_notes("notes.md", unknown)
            .err()
            .map(|e| e.to_string());
        assert!(e
            .unwrap_or_default()
            .starts_with("notes.md:1: unknown section \"cover\""));
        let placeholder = "## Chart pages\n- limit {speed}\n";
        let e = parse_notes("notes.md", placeholder)
            .err()
            .map(|e| e.to_string());
        assert!(e
            .unwrap_or_default()
            .starts_with("notes.md:2: unknown placeholder {speed}"));
    }

    #[test]
    fn a_construct_that_would_lose_text_is_refused_at_its_line() {
        for (text, line, needle) in [
            ("## Title page\n<!-- open\n- lost\n", 2, "never closed"),
            ("## Title page\n<!-- c --> - lost\n", 2, "text after"),
            ("## Title page\n<!-- c\n--> - lost\n", 3, "text after"),
            ("## Title page\n- a <!-- hidden -->\n", 2, "own line"),
            ("## Title page\n- a\n## Title page\n- b\n", 3, "twice"),
            ("## Chart pages\n- a\n## chart pages\n", 3, "twice"),
            ("## Title page\n<!-- a\n<!-- b -->\n", 3, "inside a comment"),
            ("## Title page\n<!-- a <!-- b -->\n", 2, "inside a comment"),
        ] {
            let e = parse_notes("notes.md", text).map_err(|e| e.to_string());
            let e = e.err().unwrap_or_else(|| format!("{text:?} was accepted"));
            assert!(
                e.starts_with(&format!("notes.md:{line}: ")) && e.contains(needle),
                "{text:?}: {e}"
            );
        }
        let long = format!("## {}\n", "x".repeat(2000));
        let e = parse_notes("notes.md", &long).err().map(|e| e.to_string());
        assert!(e.is_some_and(|e| e.contains("2000 characters")));
    }

    /// The lines of `text` a reader sees as notes' text: outside comments (a comment
    /// runs from a line starting `<!--` to the line holding `-->`).
    fn visible_words(text: &str) -> Vec<String> {
        let mut open = false;
        let mut words = Vec::new();
        for line in text.lines() {
            if open || line.trim_start().starts_with("<!--") {
                open = !line.contains("-->");
                continue;
            }
            words.extend(
                line.split(|c: char| !c.is_ascii_alphanumeric())
                    .filter(|w| WORDS.contains(w))
                    .map(String::from),
            );
        }
        words
    }

    /// The words that carry a note's text in the generated files; headings and
    /// comments use none of them.
    const WORDS: [&str; 12] = [
        "alpha", "bravo", "charlie", "delta", "echo", "foxtrot", "golf", "hotel", "india",
        "juliet", "kilo", "lima",
    ];

    /// Generated notes files, well and badly formed: each one is either refused at a
    /// line of it, or every word of its notes' text is in the notes read.
    #[test]
    fn every_generated_notes_file_renders_all_its_text_or_is_refused() {
        let fragments = [
            "## Title page",
            "## Chart pages",
            "## Cover",
            "# Standard notes",
            "#Heading",
            "### alpha",
            "",
            "   ",
            "- alpha note",
            "* bravo note",
            "-charlie",
            "  delta continued",
            "\techo continued",
            "<!-- hidden -->",
            "<!-- opened",
            "still hidden",
            "closed -->",
            "closed --> foxtrot",
            "<!-- c --> golf",
            "- hotel <!-- c -->",
            "- india {title}",
            "- juliet {",
            "- kilo }",
            "1. lima",
            "- {{braces}} alpha",
            "<!-- a <!-- b -->",
            "- bravo -->",
        ];
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let (mut accepted, mut refused) = (0, 0);
        for _ in 0..5000 {
            let count = 1 + (next() % 9) as usize;
            let lines: Vec<&str> = (0..count)
                .map(|_| fragments[(next() % fragments.len() as u64) as usize])
                .collect();
            let text = lines.join("\n") + "\n";
            match parse_notes("notes.md", &text) {
                Ok(notes) => {
                    accepted += 1;
                    let read = notes
                        .title_page
                        .iter()
                        .chain(&notes.chart_pages)
                        .cloned()
                        .collect::<Vec<_>>()
                        .join("\n");
                    for w in visible_words(&text) {
                        assert!(read.contains(&w), "{w:?} lost from {text:?}: {notes:?}");
                    }
                }
                Err(e) => {
                    refused += 1;
                    let line = e.line.unwrap_or(0);
                    assert!(
                        (1..=count).contains(&line),
                        "{text:?} refused at no line of it: {e}"
                    );
                }
            }
        }
        assert!(
            accepted > 100 && refused > 100,
            "{accepted} accepted, {refused} refused"
        );
    }

    #[test]
    fn notes_continuation_lines_join() {
        let text = "## Title page\n- first\n  continued\n- second\n## Chart pages\n- third\n";
        let notes = parse_notes("notes.md", text).unwrap_or_default();
        assert_eq!(notes.title_page, vec!["first continued", "second"]);
        assert_eq!(notes.chart_pages, vec!["third"]);
    }
}
