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
    let mut in_comment = false;
    for (i, raw_line) in text.lines().enumerate() {
        let n = i + 1;
        let line = raw_line.trim_end();
        if in_comment || line.trim_start().starts_with("<!--") {
            in_comment = !line.contains("-->");
            continue;
        }
        if line.trim().is_empty() || (line.starts_with("# ") && section == Section::None) {
            continue;
        }
        if let Some(name) = line.strip_prefix("## ") {
            section = match name.trim().to_lowercase().as_str() {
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
    Ok(notes)
}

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
    fn notes_continuation_lines_join() {
        let text = "## Title page\n- first\n  continued\n- second\n## Chart pages\n- third\n";
        let notes = parse_notes("notes.md", text).unwrap_or_default();
        assert_eq!(notes.title_page, vec!["first continued", "second"]);
        assert_eq!(notes.chart_pages, vec!["third"]);
    }
}
