//! JSON files read by serde alone: serde_json parses and counts lines,
//! serde_path_to_error names the field, and the values are checked while they are
//! deserialised (the newtypes of [`super::checked`]). Used for `system.json`,
//! `variables.json` and the chart's `chart-layout.json`.
//!
//! A refusal names the line of the key (or array element) the field path leads to,
//! found by walking the text again with serde_json ([`line_of`]); a fault with no field
//! — bad syntax, a key missing at the top level — keeps serde_json's own line.
//! Checks that compare two values run after deserialising and use [`line_of`] too.

use std::fmt;

use serde::de::{
    self, DeserializeOwned, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor,
};
use serde_json::error::Category;

/// Field named for a fault of the text itself (bad syntax, an empty file).
pub const SYNTAX_FIELD: &str = "json";
/// Field named for the document as a whole (a key missing at the top level).
pub const TOP_LEVEL: &str = "(top level)";

/// A JSON text refused: the line and field of the fault and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonFault {
    /// 1-based line.
    pub line: usize,
    /// Field path such as `primary.pack.max_motors` or `columns[3].width_mm`,
    /// [`SYNTAX_FIELD`] or [`TOP_LEVEL`].
    pub field: String,
    /// What is wrong, without serde_json's position suffix.
    pub message: String,
}

/// Deserialise `text` into `T`, checking every value on the way.
///
/// # Errors
/// The first fault: invalid JSON, a wrong type, an unknown or missing key, or a value
/// one of the checked newtypes refuses.
pub fn parse<T: DeserializeOwned>(text: &str) -> Result<T, JsonFault> {
    if text.trim().is_empty() {
        return Err(JsonFault {
            line: 1,
            field: SYNTAX_FIELD.to_string(),
            message: "file is empty".to_string(),
        });
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = path_text(e.path());
        fault(text, &path, e.inner())
    })?;
    de.end().map_err(|e| fault(text, "", &e))?;
    Ok(value)
}

fn fault(text: &str, path: &str, e: &serde_json::Error) -> JsonFault {
    let message = message_of(e);
    let own_line = e.line().max(1);
    // A key given twice: serde stops at the second one, which is the line to name (the
    // path is that of the object holding it).
    if let Some(key) = message
        .strip_prefix("duplicate field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        return JsonFault {
            line: own_line,
            field: if path.is_empty() {
                key.to_string()
            } else {
                format!("{path}.{key}")
            },
            message: "given twice".to_string(),
        };
    }
    match e.classify() {
        Category::Data if !path.is_empty() => JsonFault {
            line: line_at(text, path).unwrap_or(own_line),
            field: path.to_string(),
            message,
        },
        Category::Data => JsonFault {
            line: own_line,
            field: TOP_LEVEL.to_string(),
            message,
        },
        Category::Io | Category::Syntax | Category::Eof => JsonFault {
            line: own_line,
            field: SYNTAX_FIELD.to_string(),
            message,
        },
    }
}

/// serde_json's message without the ` at line L column C` it appends.
fn message_of(e: &serde_json::Error) -> String {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    match full.strip_suffix(&suffix) {
        Some(message) => message.to_string(),
        None => full,
    }
}

/// A serde_path_to_error path as `a.b[1].c`; empty for the document itself.
fn path_text(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path {
        match segment {
            Segment::Seq { index } => out += &format!("[{index}]"),
            Segment::Map { key } => push_key(&mut out, key),
            Segment::Enum { variant } => push_key(&mut out, variant),
            Segment::Unknown => push_key(&mut out, "?"),
        }
    }
    out
}

fn push_key(out: &mut String, key: &str) {
    if !out.is_empty() {
        out.push('.');
    }
    out.push_str(key);
}

/// The line of `path` in the (valid) JSON `text`, else of its nearest enclosing key
/// or element, else 1.
pub fn line_of(text: &str, path: &str) -> usize {
    let mut p = path;
    loop {
        if let Some(line) = line_at(text, p) {
            return line;
        }
        match p.rfind(['.', '[']) {
            Some(cut) => p = &p[..cut],
            None => return 1,
        }
    }
}

/// The line where the key or array element at `path` is written, if the text has it.
fn line_at(text: &str, path: &str) -> Option<usize> {
    let steps = steps(path)?;
    if steps.is_empty() {
        return None;
    }
    let mut de = serde_json::Deserializer::from_str(text);
    // The walk ends in an error exactly where it finds the target: serde_json gives
    // that error the position it has reached.
    match Seek(&steps).deserialize(&mut de) {
        Ok(()) => None,
        Err(e) => (e.line() > 0).then_some(e.line()),
    }
}

/// One step of a field path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// `a.b[1].c` as steps; `None` if the brackets are malformed.
fn steps(path: &str) -> Option<Vec<Step<'_>>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !key.is_empty() {
            out.push(Step::Key(key));
        }
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']')?;
            out.push(Step::Index(r[..end].parse().ok()?));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(out)
}

/// Walks a JSON value along `steps`; fails (with serde_json's position) at the target.
struct Seek<'s, 'p>(&'s [Step<'p>]);

impl<'de> DeserializeSeed<'de> for Seek<'_, '_> {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        if self.0.is_empty() {
            // The target is this array element: refusing it gives its position.
            d.deserialize_any(Target)
        } else {
            d.deserialize_any(self)
        }
    }
}

impl<'de> Visitor<'de> for Seek<'_, '_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any JSON value")
    }

    // A scalar where the path goes on: the text does not have the path.
    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        if let Some((Step::Key(want), rest)) = self.0.split_first() {
            while let Some(key) = map.next_key::<String>()? {
                if key == *want {
                    if rest.is_empty() {
                        return Err(de::Error::custom("found"));
                    }
                    map.next_value_seed(Seek(rest))?;
                    break;
                }
                map.next_value::<IgnoredAny>()?;
            }
        }
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        if let Some((&Step::Index(index), rest)) = self.0.split_first() {
            let mut present = true;
            for _ in 0..index {
                if seq.next_element::<IgnoredAny>()?.is_none() {
                    present = false;
                    break;
                }
            }
            if present {
                seq.next_element_seed(Seek(rest))?;
            }
        }
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(())
    }
}

/// Refuses whatever it is given (every `visit_*` keeps serde's default error).
struct Target;

impl<'de> Visitor<'de> for Target {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("nothing: this is the value being located")
    }
}

/// The byte range of the value at `path` (as [`line_of`] takes it: `a.b[1].c`) in the
/// valid JSON `text`, if the text has it: what an edit that changes that value alone,
/// leaving every other byte of the file as its author wrote it, replaces.
pub fn value_span(text: &str, path: &str) -> Option<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let mut i = skip_ws(b, 0);
    for step in steps(path)? {
        match step {
            Step::Key(want) => {
                if b.get(i) != Some(&b'{') {
                    return None;
                }
                i = skip_ws(b, i + 1);
                loop {
                    if b.get(i) != Some(&b'"') {
                        return None;
                    }
                    let end = skip_value(b, i)?;
                    let key: String = serde_json::from_str(&text[i..end]).ok()?;
                    i = skip_ws(b, end);
                    if b.get(i) != Some(&b':') {
                        return None;
                    }
                    i = skip_ws(b, i + 1);
                    if key == want {
                        break;
                    }
                    i = skip_ws(b, skip_value(b, i)?);
                    match b.get(i) {
                        Some(b',') => i = skip_ws(b, i + 1),
                        _ => return None,
                    }
                }
            }
            Step::Index(n) => {
                if b.get(i) != Some(&b'[') {
                    return None;
                }
                i = skip_ws(b, i + 1);
                for _ in 0..n {
                    if b.get(i) == Some(&b']') {
                        return None;
                    }
                    i = skip_ws(b, skip_value(b, i)?);
                    match b.get(i) {
                        Some(b',') => i = skip_ws(b, i + 1),
                        _ => return None,
                    }
                }
                if b.get(i) == Some(&b']') {
                    return None;
                }
            }
        }
    }
    Some(i..skip_value(b, i)?)
}

/// The first byte at or after `i` that is not JSON whitespace.
fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while matches!(b.get(i), Some(b' ' | b'\t' | b'\n' | b'\r')) {
        i += 1;
    }
    i
}

/// The byte just past the JSON value starting at `i` (a string with its escapes, an
/// object or array with everything inside it, a number or literal).
fn skip_value(b: &[u8], i: usize) -> Option<usize> {
    match b.get(i)? {
        b'"' => {
            let mut j = i + 1;
            loop {
                match b.get(j)? {
                    b'\\' => j += 2,
                    b'"' => return Some(j + 1),
                    _ => j += 1,
                }
            }
        }
        b'{' | b'[' => {
            let mut depth = 0usize;
            let mut j = i;
            loop {
                match b.get(j)? {
                    b'"' => {
                        j = skip_value(b, j)?;
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return Some(j + 1);
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
        }
        _ => {
            let mut j = i;
            while b
                .get(j)
                .is_some_and(|c| !matches!(c, b',' | b'}' | b']' | b' ' | b'\t' | b'\n' | b'\r'))
            {
                j += 1;
            }
            (j > i).then_some(j)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_of_keys_and_elements_map_to_their_lines() {
        let text = "{\n  \"a\": {\n    \"b\": [\n      1,\n      {\"c\": 2}\n    ]\n  }\n}";
        assert_eq!(line_at(text, "a"), Some(2));
        assert_eq!(line_at(text, "a.b"), Some(3));
        assert_eq!(line_at(text, "a.b[0]"), Some(4));
        assert_eq!(line_at(text, "a.b[1].c"), Some(5));
        assert_eq!(line_at(text, "a.b[2]"), None);
        assert_eq!(line_of(text, "a.b[1].missing"), 5);
        assert_eq!(line_of(text, "nothing"), 1);
    }

    #[test]
    fn malformed_paths_and_texts_give_no_line_without_panicking() {
        assert_eq!(steps("a[x]"), None);
        assert_eq!(steps("a[1"), None);
        for t in ["", "{", "{\"a\":", "[[[[", "{\"a\" 1}", "\"\\"] {
            let _ = line_of(t, "a.b[0]");
        }
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Doc {
        inner: Inner,
        list: Vec<u32>,
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        x: f64,
        y: f64,
    }

    #[test]
    fn faults_name_the_line_and_path_of_the_key() {
        let good = "{\n  \"inner\": {\n    \"x\": 1,\n    \"y\": 2\n  },\n  \"list\": [1, 2]\n}";
        assert!(parse::<Doc>(good).is_ok());
        // A wrong type on the last key of an object is still named at its key's line.
        let e = parse::<Doc>(&good.replace("\"y\": 2", "\"y\": \"two\"")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (4, "inner.y"));
        assert!(e.message.starts_with("invalid type: string"), "{e:?}");
        assert!(!e.message.contains(" at line "), "{e:?}");
        let e = parse::<Doc>(&good.replace("\"x\"", "\"z\"")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "inner.z"));
        assert!(e.message.starts_with("unknown field `z`"), "{e:?}");
        let e = parse::<Doc>(&good.replace("[1, 2]", "[1, -2]")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (6, "list[1]"));
        // Missing at the top level: serde_json's line, the end of the document.
        let e = parse::<Doc>(&good.replace(",\n  \"list\": [1, 2]", "")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (6, TOP_LEVEL));
        assert_eq!(e.message, "missing field `list`");
        let e = parse::<Doc>(&good.replace("\"x\": 1,", "\"x\": 1")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (4, SYNTAX_FIELD));
        let e = parse::<Doc>(&format!("{good} x")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (7, SYNTAX_FIELD));
        let e = parse::<Doc>("  \n").unwrap_err();
        assert_eq!((e.line, e.message.as_str()), (1, "file is empty"));
    }

    #[test]
    fn a_value_span_is_the_value_alone_wherever_it_is_written() {
        let text = "{\n  \"a\": { \"b\": [1, {\"c\": \"x,}\\\"\"}, 2.5e3], \"d\": true },\n  \"e\": -0.25\n}\n";
        let at = |p: &str| value_span(text, p).map(|r| &text[r]);
        assert_eq!(at("a.b[0]"), Some("1"));
        assert_eq!(at("a.b[1].c"), Some("\"x,}\\\"\""));
        assert_eq!(at("a.b[2]"), Some("2.5e3"));
        assert_eq!(at("a.d"), Some("true"));
        assert_eq!(at("e"), Some("-0.25"));
        assert_eq!(at("a.b"), Some("[1, {\"c\": \"x,}\\\"\"}, 2.5e3]"));
        // Paths the text does not have.
        assert_eq!(at("a.b[3]"), None);
        assert_eq!(at("a.z"), None);
        assert_eq!(at("e.f"), None);
        assert_eq!(at("a.b.c"), None);
    }
}
