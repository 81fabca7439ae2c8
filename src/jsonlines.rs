//! Line numbers of the keys of a JSON text, so that a value serde accepts but a check
//! refuses can still be reported as `file:line: field: …`. One scanner for every JSON
//! data file and template.

use std::collections::HashMap;

/// Maps each key path of a (valid) JSON text to the 1-based line of its key;
/// array elements are recorded as `path[i]` at the line where the element starts.
/// Paths look like `primary.pack.max_motors` or `aggregate_presets[2].name`.
pub fn key_lines(text: &str) -> HashMap<String, usize> {
    let mut scanner = KeyScanner {
        bytes: text.as_bytes(),
        pos: 0,
        line: 1,
        out: HashMap::new(),
    };
    scanner.value("", 0);
    scanner.out
}

struct KeyScanner<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    out: HashMap<String, usize>,
}

impl KeyScanner<'_> {
    const MAX_DEPTH: usize = 128;

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn bump(&mut self) {
        if self.peek() == Some(b'\n') {
            self.line += 1;
        }
        self.pos += 1;
    }

    fn skip_ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\r' | b'\n')) {
            self.bump();
        }
    }

    fn string(&mut self) -> String {
        self.bump(); // opening quote
        let start = self.pos;
        while let Some(b) = self.peek() {
            match b {
                b'"' => break,
                b'\\' => {
                    self.bump();
                    self.bump();
                }
                _ => self.bump(),
            }
        }
        let s = String::from_utf8_lossy(self.bytes.get(start..self.pos).unwrap_or_default())
            .into_owned();
        self.bump(); // closing quote
        s
    }

    fn value(&mut self, path: &str, depth: usize) {
        self.skip_ws();
        if depth > Self::MAX_DEPTH {
            return;
        }
        match self.peek() {
            Some(b'{') => self.object(path, depth),
            Some(b'[') => self.array(path, depth),
            Some(b'"') => {
                self.string();
            }
            Some(_) => {
                while matches!(self.peek(), Some(b) if !b",]} \t\r\n".contains(&b)) {
                    self.bump();
                }
            }
            None => {}
        }
    }

    fn object(&mut self, path: &str, depth: usize) {
        self.bump();
        loop {
            self.skip_ws();
            match self.peek() {
                Some(b'"') => {
                    let line = self.line;
                    let key = self.string();
                    let child = if path.is_empty() {
                        key
                    } else {
                        format!("{path}.{key}")
                    };
                    self.out.entry(child.clone()).or_insert(line);
                    self.skip_ws();
                    if self.peek() == Some(b':') {
                        self.bump();
                    }
                    self.value(&child, depth + 1);
                }
                Some(b',') => self.bump(),
                Some(b'}') => {
                    self.bump();
                    return;
                }
                _ => return,
            }
        }
    }

    fn array(&mut self, path: &str, depth: usize) {
        self.bump();
        let mut index = 0;
        loop {
            self.skip_ws();
            match self.peek() {
                Some(b',') => self.bump(),
                Some(b']') => {
                    self.bump();
                    return;
                }
                None => return,
                Some(_) => {
                    let child = format!("{path}[{index}]");
                    self.out.entry(child.clone()).or_insert(self.line);
                    let before = self.pos;
                    self.value(&child, depth + 1);
                    if self.pos == before {
                        return;
                    }
                    index += 1;
                }
            }
        }
    }
}

/// The line of `path` in `lines`, or of its nearest enclosing key or element.
pub fn line_of(lines: &HashMap<String, usize>, path: &str) -> Option<usize> {
    let mut p = path;
    loop {
        if let Some(&l) = lines.get(p) {
            return Some(l);
        }
        let cut = p.rfind(['.', '['])?;
        p = &p[..cut];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_of_objects_and_arrays_map_to_their_lines() {
        let text = "{\n  \"a\": {\n    \"b\": [\n      1,\n      {\"c\": 2}\n    ]\n  }\n}";
        let lines = key_lines(text);
        assert_eq!(lines["a"], 2);
        assert_eq!(lines["a.b"], 3);
        assert_eq!(lines["a.b[0]"], 4);
        assert_eq!(lines["a.b[1].c"], 5);
        assert_eq!(line_of(&lines, "a.b[1].missing"), Some(5));
        assert_eq!(line_of(&lines, "nothing"), None);
    }

    #[test]
    fn malformed_text_gives_a_partial_map_without_panicking() {
        for t in ["", "{", "{\"a\":", "[[[[", "{\"a\" 1}", "\"\\"] {
            let _ = key_lines(t);
        }
    }
}
