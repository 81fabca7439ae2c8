//! Placeholders (`{name}`) in the templates' texts: checked when a layout is loaded,
//! filled when a page is drawn; `{{` and `}}` are literal braces.

use std::collections::BTreeMap;

/// Placeholders allowed in every template text.
pub(crate) const DOCUMENT_PLACEHOLDERS: &[&str] = &[
    "title",
    "system",
    "tool_version",
    "seed",
    "cases",
    "data_hash",
    "limit",
    "max_percent",
    "chart_id",
    "kind",
    "template_hash",
];
/// Placeholders allowed only in the page header and footer.
pub(crate) const PAGE_PLACEHOLDERS: &[&str] = &["page", "pages", "page_range"];

/// A text whose placeholders cannot be filled.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub(crate) enum PlaceholderError {
    /// A `{name}` not among the known ones (`known`: each as `{name}`, space-separated).
    #[error("unknown placeholder {{{name}}}; known: {known}")]
    Unknown { name: String, known: String },
    /// A `{` with no `}` after it.
    #[error("a '{{' is not closed; write {{{{ for a literal brace")]
    Unclosed,
    /// A `}` that closes no `{`.
    #[error("a '}}' closes no '{{'; write }}}} for a literal brace")]
    LoneClose,
}

/// Checks that every `{name}` in `text` is in `allowed`; `{{` and `}}` are literal braces.
pub(crate) fn check_placeholders(text: &str, allowed: &[&str]) -> Result<(), PlaceholderError> {
    for name in placeholders(text)? {
        if !allowed.contains(&name.as_str()) {
            return Err(PlaceholderError::Unknown {
                name,
                known: allowed
                    .iter()
                    .map(|a| format!("{{{a}}}"))
                    .collect::<Vec<_>>()
                    .join(" "),
            });
        }
    }
    Ok(())
}

/// The placeholder names in `text`, in order.
fn placeholders(text: &str) -> Result<Vec<String>, PlaceholderError> {
    let mut names = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find(['{', '}']) {
        let tail = &rest[at..];
        if tail.starts_with("{{") || tail.starts_with("}}") {
            rest = &tail[2..];
            continue;
        }
        if tail.starts_with('}') {
            return Err(PlaceholderError::LoneClose);
        }
        let after = &tail[1..];
        let close = after.find('}').ok_or(PlaceholderError::Unclosed)?;
        names.push(after[..close].to_string());
        rest = &after[close + 1..];
    }
    Ok(names)
}

/// Replaces each `{name}` in `text` by `values[name]` (unknown names are left as they
/// are, since loading already rejected them); `{{`/`}}` become braces.
pub(crate) fn fill(text: &str, values: &BTreeMap<&str, String>) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(['{', '}']) {
        out.push_str(&rest[..i]);
        let tail = &rest[i..];
        if tail.starts_with("{{") || tail.starts_with("}}") {
            out.push_str(&tail[..1]);
            rest = &tail[2..];
        } else if let (true, Some(close)) = (tail.starts_with('{'), tail.find('}')) {
            let name = &tail[1..close];
            match values.get(name) {
                Some(v) => out.push_str(v),
                None => out.push_str(&tail[..=close]),
            }
            rest = &tail[close + 1..];
        } else {
            out.push_str(&tail[..1]);
            rest = &tail[1..];
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lone_brace_either_way_is_refused_and_doubled_ones_are_text() {
        assert_eq!(
            placeholders("Page {page} {{x}}"),
            Ok(vec!["page".to_string()])
        );
        assert_eq!(placeholders("a } b"), Err(PlaceholderError::LoneClose));
        assert_eq!(placeholders("a { b"), Err(PlaceholderError::Unclosed));
        assert_eq!(placeholders("}}{{"), Ok(Vec::new()));
    }

    #[test]
    fn fill_replaces_placeholders_and_braces() {
        let mut v = BTreeMap::new();
        v.insert("page", "2".to_string());
        assert_eq!(fill("Page {page} {{x}}", &v), "Page 2 {x}");
    }
}
