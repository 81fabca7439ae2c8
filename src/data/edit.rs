//! Edits of the data files' text, as a user would make them: a JSON value written over
//! where it stands (every other byte as its author wrote it) or a missing member added,
//! the records of a CSV file edited, or a column scaled. What `design --suggest` tries
//! ([`crate::suggest`]) is made with these, and the edited files are then read again
//! by [`Dataset::from_files`](crate::data::Dataset::from_files), checked like any
//! data set.

use crate::data::{json, DataError, DataFiles, SYSTEM_FILE};

/// Why a data file could not be edited.
#[derive(Debug, thiserror::Error)]
pub enum EditError {
    /// The data set has no such file.
    #[error("{file} missing")]
    Missing {
        /// The file's name.
        file: &'static str,
    },
    /// The file does not read (or write) as CSV.
    #[error("{file}: {message}")]
    Csv {
        /// The file's name.
        file: &'static str,
        /// What the CSV reader said.
        message: String,
    },
    /// A column the change edits is missing.
    #[error("{file}: no {column} column")]
    NoColumn {
        /// The file's name.
        file: &'static str,
        /// The column.
        column: &'static str,
    },
    /// A cell the change scales does not read as a number.
    #[error("{file}: a value to scale that is not a number")]
    NotANumber {
        /// The file's name.
        file: &'static str,
    },
    /// The file is refused by the data layer's reader (not UTF-8).
    #[error(transparent)]
    Data(#[from] DataError),
}

/// `x` rounded to 9 decimals (1e-9): the float noise of a computed value taken out, so
/// that it is written short (0.26 × 1.05 as 0.273).
pub fn denoise_to_9_decimals(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The object at `key` of `v`, made (an empty object) where it is missing or not an
/// object.
fn entry<'v>(v: &'v mut serde_json::Value, key: &str) -> &'v mut serde_json::Value {
    if !v.is_object() {
        *v = serde_json::Value::Object(serde_json::Map::new());
    }
    let slot = &mut v[key];
    if !slot.is_object() {
        *slot = serde_json::Value::Object(serde_json::Map::new());
    }
    slot
}

/// `files` whose `system.json` has a `design` section: as they are, or with the
/// embedded data's section added (the one the data layer applies where it is missing).
pub fn with_design_section(files: &DataFiles) -> Result<DataFiles, EditError> {
    let file = SYSTEM_FILE;
    if json::value_span(json_of(files, file)?, "design").is_some() {
        return Ok(files.clone());
    }
    let embedded: serde_json::Value = serde_json::from_slice(
        DataFiles::embedded().get(file).unwrap_or_default(),
    )
    .map_err(|e| EditError::Csv {
        file,
        message: e.to_string(),
    })?;
    set_json(files, file, &[("design", embedded["design"].clone())])
}

/// `text` with the member `path` (missing from it) added as the last member of its
/// parent object, which the text has: on a line of its own, indented two spaces a
/// level; `false` (nothing changed) where the parent is not an object of the text.
fn added_member(text: &mut String, path: &str, value: &serde_json::Value) -> bool {
    let (parent, key) = match path.rfind('.') {
        Some(cut) => (Some(&path[..cut]), &path[cut + 1..]),
        None => (None, path),
    };
    let span = match parent {
        Some(p) => json::value_span(text, p),
        None => {
            let start = text.len() - text.trim_start().len();
            let end = text.trim_end().len();
            (end > start).then_some(start..end)
        }
    };
    let Some(span) = span.filter(|s| text[s.clone()].starts_with('{')) else {
        return false;
    };
    let body = text[span.start + 1..span.end - 1].trim_end();
    let at = span.start + 1 + body.len();
    let depth = path.matches('.').count() + 1;
    let member = format!(
        "{}\n{}{}: {value}",
        if body.trim().is_empty() { "" } else { "," },
        "  ".repeat(depth),
        serde_json::Value::from(key)
    );
    text.insert_str(at, &member);
    true
}

/// The text of the JSON file `file` of `files`, as the data layer reads it (UTF-8, a
/// byte-order mark dropped).
pub fn json_of<'f>(files: &'f DataFiles, file: &'static str) -> Result<&'f str, EditError> {
    let bytes = files.get(file).ok_or(EditError::Missing { file })?;
    Ok(super::json_text(file, bytes)?)
}

/// `files` with the values at `edits` (key paths, `design.min_row_kg`) of the JSON file
/// `file` set. A value the file has is written over where it stands
/// ([`json::value_span`]), every other byte left as its author wrote it, so the changed
/// file differs from the original in that value alone; a path the file does not have
/// is made (objects on the way) and the file written back pretty.
pub fn set_json(
    files: &DataFiles,
    file: &'static str,
    edits: &[(&str, serde_json::Value)],
) -> Result<DataFiles, EditError> {
    let json = |e: serde_json::Error| EditError::Csv {
        file,
        message: e.to_string(),
    };
    let mut text = json_of(files, file)?.to_string();
    for (path, value) in edits {
        match json::value_span(&text, path) {
            Some(span) => text.replace_range(span, &value.to_string()),
            None if added_member(&mut text, path, value) => {}
            None => {
                let mut root: serde_json::Value = serde_json::from_str(&text).map_err(json)?;
                let mut keys: Vec<&str> = path.split('.').collect();
                let last = keys.pop().unwrap_or_default();
                let mut at = &mut root;
                for k in keys {
                    at = entry(at, k);
                }
                if !at.is_object() {
                    *at = serde_json::Value::Object(serde_json::Map::new());
                }
                at[last] = value.clone();
                text = serde_json::to_string_pretty(&root).map_err(json)?;
                text.push('\n');
            }
        }
    }
    let mut changed = files.clone();
    changed.set(file, text.into_bytes());
    Ok(changed)
}

/// `files` with the CSV file `file` read as its header and records, the records
/// edited by `edit` (given the header), and the file written back.
///
/// # Errors
/// The file is missing or does not read as CSV, or what `edit` returns.
pub fn edit_csv<E: From<EditError>>(
    files: &DataFiles,
    file: &'static str,
    edit: impl FnOnce(&csv::StringRecord, &mut Vec<csv::StringRecord>) -> Result<(), E>,
) -> Result<DataFiles, E> {
    let bytes = files.get(file).ok_or(EditError::Missing { file })?;
    let csv = |message: String| EditError::Csv { file, message };
    let mut reader = csv::Reader::from_reader(bytes);
    let headers = reader.headers().map_err(|e| csv(e.to_string()))?.clone();
    let mut records = reader
        .records()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| csv(e.to_string()))?;
    edit(&headers, &mut records)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in std::iter::once(&headers).chain(&records) {
        w.write_record(r).map_err(|e| csv(e.to_string()))?;
    }
    let out = w.into_inner().map_err(|e| csv(e.to_string()))?;
    let mut changed = files.clone();
    changed.set(file, out);
    Ok(changed)
}

/// The position of `column` in `headers`.
pub fn column_of(
    headers: &csv::StringRecord,
    file: &'static str,
    column: &'static str,
) -> Result<usize, EditError> {
    headers
        .iter()
        .position(|h| h.trim() == column)
        .ok_or(EditError::NoColumn { file, column })
}

/// `files` with every cell of `column` of the CSV file `file` times `factor`.
pub fn scale_column(
    files: &DataFiles,
    file: &'static str,
    column: &'static str,
    factor: f64,
) -> Result<DataFiles, EditError> {
    edit_csv(files, file, |headers, records| {
        let at = column_of(headers, file, column)?;
        for r in records.iter_mut() {
            let x: f64 = r
                .get(at)
                .and_then(|c| c.trim().parse().ok())
                .ok_or(EditError::NotANumber { file })?;
            let scaled = denoise_to_9_decimals(x * factor).to_string();
            *r = r
                .iter()
                .enumerate()
                .map(|(i, c)| if i == at { scaled.as_str() } else { c })
                .collect();
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::VARIABLES_FILE;

    #[test]
    fn a_json_edit_writes_over_the_value_alone_or_makes_a_missing_key() {
        let mut files = DataFiles::embedded();
        let text = "\u{feff}{\n  \"temperature_model\": { \"thrust_per_k\": 0.00198, \"burn_time_per_k\": -0.0013 },\n  \"variables\": {}\n}\n";
        files.set(VARIABLES_FILE, text.as_bytes().to_vec());
        let once = set_json(
            &files,
            VARIABLES_FILE,
            &[("temperature_model.thrust_per_k", 0.003.into())],
        )
        .expect("edits");
        // The byte-order mark dropped (as the data layer reads it), one number replaced.
        assert_eq!(
            once.get(VARIABLES_FILE)
                .map(|b| String::from_utf8_lossy(b).into_owned()),
            Some(
                text.trim_start_matches('\u{feff}')
                    .replace("0.00198", "0.003")
            )
        );
        // A key the file does not have is made, and the file written back whole.
        let made = set_json(
            &files,
            VARIABLES_FILE,
            &[("design.min_row_kg", 20.0.into())],
        )
        .expect("edits");
        let v: serde_json::Value =
            serde_json::from_slice(made.get(VARIABLES_FILE).unwrap_or_default()).expect("json");
        assert_eq!(v["design"]["min_row_kg"], 20.0);
        assert_eq!(v["temperature_model"]["burn_time_per_k"], -0.0013);
    }
}
