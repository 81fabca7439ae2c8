//! Which chart a written `validation.json` holds, and its name in words without the
//! machine's directories: its kind — the solver's rigs judged as they are (`retrorig
//! chart`) or rigs designed to pass (`retrorig design`) — its id, and its file name
//! ("the designed chart 1a2b3c4d5e6f (validation.json)"). A chart from before kinds and
//! ids were recorded is told apart by the design record its set holds beside it, and
//! named by the short hash of its data files, as its pages print it. Pure but for
//! [`holds_designed_set`], which reads a set's manifest: the caller reads the file and
//! looks beside it.

use std::path::Path;

use crate::chart::held::HeldChart;
pub use crate::chart::model::ChartKind;
use crate::chart::model::Provenance;
use crate::chart::record::Record;
use crate::io::read_manifest;

/// A chart named without the machine's directories.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChartName {
    /// Its kind.
    pub kind: ChartKind,
    /// Its id, where the file records one.
    pub id: Option<String>,
    /// The short hash of its data files ([`Provenance::short_data_hash`]), where it
    /// names them.
    pub data_hash: Option<String>,
    /// The file's name, without its directory.
    pub file_name: String,
}

impl ChartName {
    /// The name of the chart whose validation.json was read as `record` (`file` names
    /// it in messages; only its file name is kept). Its kind is the one the file
    /// records; for a file from before kinds were recorded, designed when its set holds
    /// a design record (`design_record_beside`: `design.json` beside it), else the
    /// solver's.
    pub fn of_record(record: &Record, file: &str, design_record_beside: bool) -> ChartName {
        let kind = record.kind.unwrap_or(if design_record_beside {
            ChartKind::Designed
        } else {
            ChartKind::Solver
        });
        let files = record.data_files();
        let data_hash = (!files.is_empty()).then(|| {
            Provenance {
                tool_version: String::new(),
                seed: 0,
                cases_per_row_temperature: 0,
                data_files: files.to_vec(),
                template_files: Vec::new(),
            }
            .short_data_hash()
        });
        ChartName {
            kind,
            id: record.chart_id.clone(),
            data_hash,
            file_name: file_name(file),
        }
    }

    /// The name of a chart read back for a rigger ([`HeldChart`]: its kind and id are
    /// recorded).
    pub fn of_held(held: &HeldChart) -> ChartName {
        ChartName {
            kind: held.kind,
            id: Some(held.id.clone()),
            data_hash: None,
            file_name: file_name(&held.file),
        }
    }
}

/// The last part of `file`, without its directories.
fn file_name(file: &str) -> String {
    std::path::Path::new(file)
        .file_name()
        .map_or_else(|| file.to_string(), |n| n.to_string_lossy().into_owned())
}

/// "the designed chart 1a2b3c4d5e6f (validation.json)" by its id, or "the solver's
/// chart of data 1a2b3c4d5e6f (validation.json)" by its data's hash.
impl std::fmt::Display for ChartName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = format!("{} chart", self.kind.label());
        let file = &self.file_name;
        match (&self.id, &self.data_hash) {
            (Some(id), _) => write!(f, "the {kind} {id} ({file})"),
            (None, Some(hash)) => write!(f, "the {kind} of data {hash} ({file})"),
            (None, None) => write!(f, "the {kind} ({file})"),
        }
    }
}

/// Whether the set published in `dir` is a designed chart's (its manifest names
/// `design.json`); `false` where there is no set or its manifest cannot be read.
pub fn holds_designed_set(dir: &Path) -> bool {
    matches!(read_manifest(dir), Ok(Some(m)) if m.entry("design.json").is_some())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::model::FileHash;

    fn name(text: &str, file: &str, beside: bool) -> Result<ChartName, serde_json::Error> {
        serde_json::from_str::<Record>(text).map(|r| ChartName::of_record(&r, file, beside))
    }

    #[test]
    fn the_name_keeps_the_file_name_and_drops_the_directories() {
        let text = r#"{"kind": "designed", "chart_id": "0123456789ab", "rows": []}"#;
        let n = name(text, "/home/someone/old/validation.json", false);
        assert_eq!(
            n.map(|n| n.to_string()).ok().as_deref(),
            Some("the designed chart 0123456789ab (validation.json)")
        );
    }

    #[test]
    fn a_chart_without_a_recorded_kind_is_designed_when_a_design_record_is_beside_it() {
        let text = r#"{"provenance": {"seed": 1, "cases_per_row_temperature": 64, "data_files": [{"name": "a.csv", "sha256": "00"}]}, "rows": []}"#;
        for (beside, kind) in [(true, ChartKind::Designed), (false, ChartKind::Solver)] {
            let n = name(text, "old/validation.json", beside);
            assert_eq!(n.as_ref().map(|n| n.kind).ok(), Some(kind));
            // Named by its data's hash, as its pages print it.
            let p = Provenance {
                tool_version: String::new(),
                seed: 0,
                cases_per_row_temperature: 0,
                data_files: vec![FileHash {
                    name: "a.csv".into(),
                    sha256: "00".into(),
                }],
                template_files: Vec::new(),
            };
            let expected = format!(
                "the {} chart of data {} (validation.json)",
                kind.label(),
                p.short_data_hash()
            );
            assert_eq!(n.map(|n| n.to_string()).ok(), Some(expected));
        }
    }

    #[test]
    fn a_recorded_kind_wins_over_what_is_beside_the_file() {
        let text = r#"{"kind": "solver", "rows": []}"#;
        let n = name(text, "validation.json", true);
        assert_eq!(n.map(|n| n.kind).ok(), Some(ChartKind::Solver));
    }
}
