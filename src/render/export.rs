//! The chart's files, one exporter each behind one small trait, rendered first and
//! then published as one set ([`publish_set`](crate::io::publish_set): the set is
//! replaced as a whole or not at all, its manifest `chart-set.json` written last). Every exporter reads the one chart model,
//! [`Chart`], and nothing else.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::io::{foreign_set, publish_set_with, Stage, WriteError};

use crate::chart::model::{Chart, Deciding};
use crate::chart::record;
use crate::output::cells::{safe_cell, write_record};
use crate::render::layout::Layout;

/// Error producing or writing a chart file.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("could not render {file}: {message}")]
    Render { file: String, message: String },
    /// The output directory holds another kind of set; nothing was written.
    #[error("{0}")]
    Refused(String),
    #[error("could not write {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl From<WriteError> for ExportError {
    fn from(WriteError { path, source }: WriteError) -> ExportError {
        ExportError::Io { path, source }
    }
}

/// One output file of the chart.
pub trait Exporter {
    /// File name inside the output directory.
    fn file_name(&self) -> &'static str;
    /// The file's bytes: a pure function of the chart.
    ///
    /// # Errors
    /// [`ExportError::Render`] when the content cannot be produced.
    fn render(&self, chart: &Chart) -> Result<Vec<u8>, ExportError>;
}

fn render_err(file: &str, e: impl std::fmt::Display) -> ExportError {
    ExportError::Render {
        file: file.to_string(),
        message: e.to_string(),
    }
}

/// `rigging-chart.csv`: one line per row, units in the header, provenance in leading
/// `#` comment lines.
pub struct CsvChart;

/// Column names of `rigging-chart.csv`. `deciding_p_exceed` is written with the
/// criterion's limit in its name (`deciding_p_vi_gt_3.5_mps`, `…_lower`, `…_upper`).
pub const CSV_HEADER: [&str; 29] = [
    "row",
    "from_lb",
    "to_lb",
    "from_kg",
    "to_kg",
    "instruction",
    "verdict",
    "parachute_count",
    "parachute_diameter_m",
    "parachutes",
    "primary_thrust_kn",
    "primary_pack",
    "sustainer_thrust_kn",
    "sustainer_pack",
    "probe_length_m",
    "delay_s",
    "deciding_figure",
    "deciding_temperature_k",
    "deciding_load_kg",
    "deciding_mean_vi_mps",
    "deciding_p_exceed",
    "deciding_p_exceed_lower",
    "deciding_p_exceed_upper",
    "deciding_max_fraction",
    "deciding_judged_on",
    "deciding_cases",
    "instead",
    "reasons",
    "notes",
];

/// The `#` lines every CSV of a chart starts with: the tool, the chart's kind and id,
/// the seed and cases, then the SHA-256 of every data and template file.
fn provenance_lines(chart: &Chart) -> String {
    let p = &chart.provenance;
    let mut s = format!(
        "# {}; {} chart {}; seed {}; {} cases per row and temperature\n",
        p.tool_version,
        chart.kind().label(),
        chart.id(),
        p.seed,
        p.cases_per_row_temperature
    );
    if let Some(why) = &chart.not_for_rigging {
        s += &format!("# {}: {why}\n", crate::chart::model::NOT_FOR_RIGGING);
    }
    for f in p.data_files.iter().chain(&p.template_files) {
        s += &format!("# sha256 {} {}\n", f.sha256, f.name);
    }
    s
}

impl Exporter for CsvChart {
    fn file_name(&self) -> &'static str {
        "rigging-chart.csv"
    }

    fn render(&self, chart: &Chart) -> Result<Vec<u8>, ExportError> {
        let mut out = provenance_lines(chart).into_bytes();
        let limit = chart.exceedance_criterion.limit_mps;
        let e = |x| render_err(self.file_name(), x);
        {
            let mut w = csv::Writer::from_writer(&mut out);
            let mut header: Vec<String> = CSV_HEADER.iter().map(|s| s.to_string()).collect();
            for h in header
                .iter_mut()
                .filter(|h| h.starts_with("deciding_p_exceed"))
            {
                *h = h.replacen(
                    "deciding_p_exceed",
                    &format!("deciding_p_vi_gt_{limit}_mps"),
                    1,
                );
            }
            write_record(&mut w, &header).map_err(e)?;
            for c in &chart.rows {
                let num = |x: f64| format!("{x}");
                let d = c.deciding;
                let figure = |f: fn(&Deciding) -> String| d.as_ref().map_or_else(String::new, f);
                write_record(
                    &mut w,
                    [
                        c.row.to_string(),
                        num(c.range.from_lb),
                        num(c.range.to_lb),
                        num(c.range.from_kg),
                        num(c.range.to_kg),
                        c.instruction.clone(),
                        c.verdict.label().to_lowercase(),
                        c.parachute_count.to_string(),
                        num(c.parachute_diameter_m),
                        c.parachutes.clone(),
                        num(c.primary_thrust_kn),
                        c.primary.clone(),
                        num(c.sustainer_thrust_kn),
                        c.sustainer.clone(),
                        num(c.probe_length_m),
                        num(c.delay_s),
                        c.deciding_words.clone(),
                        figure(|d| format!("{}", d.temperature_k)),
                        figure(|d| d.load_kg.map_or_else(String::new, |kg| format!("{kg}"))),
                        figure(|d| format!("{:.4}", d.mean_vi_mps)),
                        figure(|d| format!("{:.6}", d.fraction)),
                        figure(|d| format!("{:.6}", d.lower)),
                        figure(|d| format!("{:.6}", d.upper)),
                        figure(|d| format!("{}", d.max_fraction)),
                        figure(|d| d.judged_on.key().to_string()),
                        figure(|d| d.cases.to_string()),
                        c.instead.clone().unwrap_or_default(),
                        c.reasons.join("; "),
                        c.notes.join("; "),
                    ],
                )
                .map_err(e)?;
            }
            w.flush().map_err(|x| render_err(self.file_name(), x))?;
        }
        Ok(out)
    }
}

/// `validation.json`: criteria, provenance and every row with its statistics per
/// temperature (the shape of `simulate --json`).
pub struct JsonValidation;

impl Exporter for JsonValidation {
    fn file_name(&self) -> &'static str {
        record::FILE_NAME
    }

    fn render(&self, chart: &Chart) -> Result<Vec<u8>, ExportError> {
        record::render(chart).map_err(|e| render_err(self.file_name(), e))
    }
}

/// `rigging-chart.pdf`: the field-handbook pages.
pub struct PdfChart<'a> {
    /// Layout and standard notes from `templates/`.
    pub layout: &'a Layout,
}

impl Exporter for PdfChart<'_> {
    fn file_name(&self) -> &'static str {
        "rigging-chart.pdf"
    }

    fn render(&self, chart: &Chart) -> Result<Vec<u8>, ExportError> {
        crate::render::pdf::render(chart, self.layout).map_err(|e| render_err(self.file_name(), e))
    }
}

/// `changes.csv`: what changed against a previous chart ([`Chart::changes`]), one
/// header line and one line per row change, most important first; the data and run
/// differences in leading `#` comment lines.
pub struct ChangesCsv;

impl Exporter for ChangesCsv {
    fn file_name(&self) -> &'static str {
        "changes.csv"
    }

    fn render(&self, chart: &Chart) -> Result<Vec<u8>, ExportError> {
        let mut out = provenance_lines(chart).into_bytes();
        if let Some(c) = &chart.changes {
            out.extend(format!("# compared with {}\n", c.against).into_bytes());
            for d in &c.data {
                out.extend(format!("# data: {d}\n").into_bytes());
            }
            for r in &c.runs {
                out.extend(format!("# runs: {r}\n").into_bytes());
            }
        }
        let e = |x| render_err(self.file_name(), x);
        {
            // `serialize` writes the header from the record's fields, once.
            let mut w = csv::Writer::from_writer(&mut out);
            let lines = chart.changes.iter().flat_map(|c| &c.lines);
            let mut any = false;
            for c in lines {
                any = true;
                w.serialize(ChangeRecord {
                    kind: c.kind.label(),
                    row: c.row,
                    from_kg: c.range.from_kg,
                    to_kg: c.range.to_kg,
                    from_lb: c.range.from_lb,
                    to_lb: c.range.to_lb,
                    detail: &safe_cell(&c.detail),
                    reason: &safe_cell(c.reason.as_deref().unwrap_or("")),
                })
                .map_err(e)?;
            }
            if !any {
                write_record(&mut w, CHANGES_HEADER).map_err(e)?;
            }
            w.flush().map_err(|x| render_err(self.file_name(), x))?;
        }
        Ok(out)
    }
}

/// Column names of `changes.csv` (the fields of `ChangeRecord`).
pub const CHANGES_HEADER: [&str; 8] = [
    "kind", "row", "from_kg", "to_kg", "from_lb", "to_lb", "detail", "reason",
];

#[derive(Serialize)]
struct ChangeRecord<'a> {
    kind: &'static str,
    row: usize,
    from_kg: f64,
    to_kg: f64,
    from_lb: f64,
    to_lb: f64,
    detail: &'a str,
    /// For a weight that no longer passes: why (empty otherwise).
    reason: &'a str,
}

/// Every file the chart writers can put in an output directory (with `--compare`,
/// and `design`'s design.json): a run removes those of an earlier run that it does
/// not write itself, so the directory holds one chart's set and nothing stale.
pub const KNOWN_FILES: [&str; 6] = [
    "rigging-chart.pdf",
    "rigging-chart.csv",
    "validation.json",
    "changes.csv",
    "design.json",
    "suggestions.json",
];

/// Render every exporter first, then replace the chart's set in `dir` as a whole
/// ([`publish_set`](crate::io::publish_set)): a rendering failure writes nothing, a write failure leaves the
/// previous set as it was.
///
/// # Errors
/// The first render or write failure.
pub fn export_all(
    dir: &Path,
    chart: &Chart,
    exporters: &[&dyn Exporter],
) -> Result<Vec<PathBuf>, ExportError> {
    export_all_with(dir, chart, exporters, &mut |_| Ok(()))
}

/// [`export_all`] with a hook called before each step of the write
/// ([`publish_set_with`]; tests inject faults through it).
///
/// # Errors
/// The first render or write failure, or the hook's.
pub fn export_all_with(
    dir: &Path,
    chart: &Chart,
    exporters: &[&dyn Exporter],
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<Vec<PathBuf>, ExportError> {
    let rendered: Vec<(&'static str, Vec<u8>)> = exporters
        .iter()
        .map(|x| x.render(chart).map(|b| (x.file_name(), b)))
        .collect::<Result<_, _>>()?;
    let files: Vec<(&str, &[u8])> = rendered.iter().map(|(n, b)| (*n, b.as_slice())).collect();
    // A chart never lands on another kind of set (a load card's, a mission's): its
    // files would be removed with the old manifest.
    if let Some(why) = foreign_set(dir, &KNOWN_FILES) {
        return Err(ExportError::Refused(format!("{}: {why}", dir.display())));
    }
    Ok(publish_set_with(dir, &files, &KNOWN_FILES, hook)?)
}
