//! The page layout and standard notes of the PDF chart, read from `templates/`
//! (`chart-layout.json`, `notes.md`): embedded as defaults ([`Layout::embedded`]) or an
//! edited copy ([`Layout::load_dir`]). The keys, the placeholders and the errors: see
//! templates/README.md.
//!
//! This file holds the layout's keys and their reading; `layout/check.rs` the checks
//! beyond the file's shape, `layout/notes.rs` the reading of `notes.md` and
//! `layout/placeholders.rs` the placeholders' checks and filling.

mod check;
mod notes;
mod placeholders;

use std::path::Path;

use serde::Deserialize;

use crate::chart::model::FileHash;
use crate::data::json;
use check::build;
use notes::parse_notes;
pub(crate) use placeholders::fill;

/// File name of the layout template.
pub(crate) const LAYOUT_FILE: &str = "chart-layout.json";
/// File name of the notes template.
pub(crate) const NOTES_FILE: &str = "notes.md";

const EMBEDDED_LAYOUT: &str = include_str!("../../templates/chart-layout.json");
const EMBEDDED_NOTES: &str = include_str!("../../templates/notes.md");

/// A template could not be read or is invalid. The message is one line naming the
/// file, line (when known) and field.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}{}: {}{message}", line.map(|l| format!(":{l}")).unwrap_or_default(), field.as_ref().map(|f| format!("{f}: ")).unwrap_or_default())]
pub struct LayoutError {
    /// File as named to the user.
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// Field path, e.g. `columns[3].width_mm`, when known.
    pub field: Option<String>,
    /// What is wrong and, where possible, how to fix it.
    pub message: String,
}

/// Page dimensions, mm (portrait).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageSize {
    /// Width, mm.
    pub width_mm: f64,
    /// Height, mm.
    pub height_mm: f64,
}

/// Page margins, mm.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Margins {
    /// Top margin (above the running header), mm.
    pub top: f64,
    /// Bottom margin (below the running footer), mm.
    pub bottom: f64,
    /// Left margin, mm (the outer margin of an even page; an odd page adds the gutter).
    pub left: f64,
    /// Right margin, mm (the outer margin of an odd page; an even page adds the gutter).
    pub right: f64,
    /// Binding margin, mm, added on the bound side: to the left margin of odd (recto)
    /// pages and to the right margin of even (verso) pages, so the text block of every
    /// page is the same width and clears the binding. 0 when left out.
    #[serde(default)]
    pub gutter: f64,
}

impl Margins {
    /// The left margin of page `page` (1-based) with the gutter where it binds.
    pub fn left_of_page(&self, page: usize) -> f64 {
        if page % 2 == 1 {
            self.left + self.gutter
        } else {
            self.left
        }
    }
}

/// How many chart rows a chart page holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowsPerPage {
    /// As many as fit between the column header and the chart notes (`"fill"`).
    Fill,
    /// At most this many (fewer where wrapped rows would overrun the page); at least 1.
    AtMost(usize),
}

impl<'de> Deserialize<'de> for RowsPerPage {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Rows;
        impl serde::de::Visitor<'_> for Rows {
            type Value = RowsPerPage;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a whole number of rows or \"fill\"")
            }
            fn visit_u64<E: serde::de::Error>(self, n: u64) -> Result<RowsPerPage, E> {
                usize::try_from(n)
                    .map(RowsPerPage::AtMost)
                    .map_err(|_| E::custom(format!("{n} rows is too many")))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<RowsPerPage, E> {
                if s == "fill" {
                    Ok(RowsPerPage::Fill)
                } else {
                    Err(E::custom(format!(
                        "\"{s}\" is not a number of rows; give one, or \"fill\" for as many as fit"
                    )))
                }
            }
        }
        d.deserialize_any(Rows)
    }
}

/// Which sections of the chart document are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sections {
    /// Every section: title page, chart, reasons, plots, design, changes.
    #[default]
    All,
    /// The rigger's pages alone: the title page, the chart pages and the reasons of
    /// the rows that do not pass, numbered as printed.
    Rigger,
}

/// Font sizes, pt.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FontSizes {
    /// Title on the title page.
    pub title: f64,
    /// Section headings.
    pub heading: f64,
    /// Running text and notes.
    pub body: f64,
    /// The chart table.
    pub table: f64,
    /// Running header and footer.
    pub header_footer: f64,
}

/// Left and right text of a running header or footer (placeholders allowed).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Running {
    /// Text aligned to the left margin.
    #[serde(default)]
    pub left: String,
    /// Text aligned to the right margin.
    #[serde(default)]
    pub right: String,
}

/// What a chart column shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ColumnKey {
    /// Row number, 1-based (referenced by the failure reasons).
    Row,
    /// Mass range, lb.
    MassLb,
    /// Mass range, kg.
    MassKg,
    /// Parachute cluster.
    Parachutes,
    /// Primary rocket pack.
    Primary,
    /// Sustainer rocket pack.
    Sustainer,
    /// Probe length, m.
    ProbeM,
    /// Ignition delay, s.
    DelayS,
    /// Worst temperature, K.
    WorstT,
    /// Mean impact velocity at the worst temperature (and that temperature).
    MeanVi,
    /// Fraction above the limit at the worst temperature, with the upper 95 % bound.
    PExceed,
    /// PASS / FAIL / UNDECIDED.
    Verdict,
}

/// Horizontal alignment of a column's cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Align {
    /// Flush left.
    Left,
    /// Centred.
    Center,
    /// Flush right (numbers).
    Right,
}

/// A name from a fixed list (a column key, an alignment, a page size): read as a string
/// first, so that a number or `null` in its place is refused under its own field
/// (`columns[0].key: invalid type: …, expected a string`), not as a syntax error of
/// the file.
fn named<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    let name = String::deserialize(d)?;
    T::deserialize(serde::de::value::StrDeserializer::<serde::de::value::Error>::new(&name))
        .map_err(serde::de::Error::custom)
}

/// One column of the chart table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Column {
    /// What the column shows.
    #[serde(deserialize_with = "named")]
    pub key: ColumnKey,
    /// Header text; `\n` splits it into two lines (placeholders allowed).
    pub title: String,
    /// Width, mm.
    pub width_mm: f64,
    /// Cell alignment.
    #[serde(deserialize_with = "named")]
    pub align: Align,
}

/// The standard notes from `notes.md`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Notes {
    /// Notes printed on the title page.
    pub title_page: Vec<String>,
    /// Notes printed under the table on every chart page.
    pub chart_pages: Vec<String>,
}

/// The complete, checked layout of a chart document.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Page size.
    pub page: PageSize,
    /// Margins.
    pub margins: Margins,
    /// Font sizes.
    pub fonts: FontSizes,
    /// Chart rows on one chart page.
    pub rows_per_page: RowsPerPage,
    /// Height of one chart row, mm.
    pub row_height_mm: f64,
    /// Running header.
    pub header: Running,
    /// Running footer.
    pub footer: Running,
    /// Chart columns, in print order.
    pub columns: Vec<Column>,
    /// Resolution plots are rasterised at, dpi.
    pub plot_dpi: u32,
    /// The sections printed.
    pub sections: Sections,
    /// Standard notes.
    pub notes: Notes,
    /// The template files this layout was read from, with their hashes (for provenance).
    pub template_files: Vec<FileHash>,
    /// The templates' texts, each with its file as named to the user: what the glyph
    /// check reads line by line ([`crate::render::pdf::check_layout`]).
    pub template_texts: Vec<TemplateText>,
}

/// One template file's text, kept for checks that name a line.
#[derive(Debug, Clone, PartialEq)]
pub struct TemplateText {
    /// File as named to the user.
    pub file: String,
    /// Its whole text.
    pub text: String,
}

/// The raw shape of `chart-layout.json`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLayout {
    #[serde(deserialize_with = "named")]
    page_size: PageSizeName,
    #[serde(default)]
    page_width_mm: Option<f64>,
    #[serde(default)]
    page_height_mm: Option<f64>,
    margins_mm: Margins,
    font_pt: FontSizes,
    rows_per_page: RowsPerPage,
    row_height_mm: f64,
    header: Running,
    footer: Running,
    columns: Vec<Column>,
    plot_dpi: u32,
    #[serde(default, deserialize_with = "named")]
    sections: Sections,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum PageSizeName {
    /// ISO A4, 210 × 297 mm.
    A4,
    /// US Letter, 215.9 × 279.4 mm.
    Letter,
    /// 210 × 279 mm: fits on both A4 and US Letter without scaling.
    Handbook,
    /// `page_width_mm` × `page_height_mm`.
    Custom,
}

impl PageSizeName {
    /// The name as the layout file spells it.
    fn name(self) -> &'static str {
        match self {
            PageSizeName::A4 => "a4",
            PageSizeName::Letter => "letter",
            PageSizeName::Handbook => "handbook",
            PageSizeName::Custom => "custom",
        }
    }
}

impl Layout {
    /// The layout and notes embedded in the binary (the repository's `templates/`).
    ///
    /// # Errors
    /// Only if the embedded templates are invalid, which a unit test rules out.
    pub fn embedded() -> Result<Self, LayoutError> {
        Self::from_sources(LAYOUT_FILE, EMBEDDED_LAYOUT, NOTES_FILE, EMBEDDED_NOTES)
    }

    /// Reads `chart-layout.json` and `notes.md` from `dir`.
    ///
    /// # Errors
    /// A file that cannot be read, or any [`Layout::from_sources`] error; the file is
    /// named as `dir/chart-layout.json`.
    pub fn load_dir(dir: &Path) -> Result<Self, LayoutError> {
        let read = |name: &str| {
            let path = dir.join(name);
            let shown = path.display().to_string();
            crate::io::read_regular_text(&path)
                .map(|text| (shown.clone(), text))
                .map_err(|e| LayoutError {
                    file: shown,
                    line: None,
                    field: None,
                    message: format!("could not read: {e}"),
                })
        };
        let (layout_name, layout_text) = read(LAYOUT_FILE)?;
        let (notes_name, notes_text) = read(NOTES_FILE)?;
        Self::from_sources(&layout_name, &layout_text, &notes_name, &notes_text)
    }

    /// Parses and checks a layout from the texts of the two templates; `*_name` is how
    /// each file is named in errors. Pure: no I/O.
    ///
    /// # Errors
    /// Invalid JSON, an unknown or missing field, a value out of range, an unknown
    /// placeholder, columns wider than the page, or a malformed notes file.
    pub fn from_sources(
        layout_name: &str,
        layout_text: &str,
        notes_name: &str,
        notes_text: &str,
    ) -> Result<Self, LayoutError> {
        let raw: RawLayout = json::parse(layout_text).map_err(|f| LayoutError {
            file: layout_name.to_string(),
            line: Some(f.line),
            field: Some(f.field),
            message: f.message,
        })?;
        let fail = |field: &str, message: String| LayoutError {
            file: layout_name.to_string(),
            line: Some(json::line_of(layout_text, field)),
            field: Some(field.to_string()),
            message,
        };
        let layout = build(raw, &fail)?;
        let notes = parse_notes(notes_name, notes_text)?;
        let template_files = vec![
            FileHash::of_bytes(&base_name(layout_name), layout_text.as_bytes()),
            FileHash::of_bytes(&base_name(notes_name), notes_text.as_bytes()),
        ];
        let template_texts = vec![
            TemplateText {
                file: layout_name.to_string(),
                text: layout_text.to_string(),
            },
            TemplateText {
                file: notes_name.to_string(),
                text: notes_text.to_string(),
            },
        ];
        Ok(Layout {
            notes,
            template_files,
            template_texts,
            ..layout
        })
    }

    /// Width of the text block, mm: the page less both margins and the gutter.
    pub fn text_width_mm(&self) -> f64 {
        self.page.width_mm - self.margins.left - self.margins.right - self.margins.gutter
    }
}

fn base_name(shown: &str) -> String {
    Path::new(shown)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| shown.to_string())
}

/// Millimetres per PostScript point.
pub const MM_PER_PT: f64 = 25.4 / 72.0;

#[cfg(test)]
mod tests {
    use super::*;

    fn load(layout: &str) -> Result<Layout, LayoutError> {
        Layout::from_sources(LAYOUT_FILE, layout, NOTES_FILE, EMBEDDED_NOTES)
    }

    fn error_of(layout: &str) -> String {
        match load(layout) {
            Ok(_) => "loaded without error".to_string(),
            Err(e) => e.to_string(),
        }
    }

    /// The embedded layout with `key` set to the JSON `value`.
    fn with(key: &str, value: &str) -> String {
        let mut v: serde_json::Value = serde_json::from_str(EMBEDDED_LAYOUT).expect("json");
        v[key] = serde_json::from_str(value).expect("value");
        serde_json::to_string_pretty(&v).expect("json")
    }

    #[test]
    fn a_running_header_with_a_lone_brace_too_long_or_broken_is_refused() {
        let e = error_of(&with("header", r#"{"left": "Page } of", "right": ""}"#));
        assert!(e.contains("header.left") && e.contains("closes no"), "{e}");
        let long = format!(r#"{{"left": "{}", "right": ""}}"#, "x".repeat(2000));
        let e = error_of(&with("footer", &long));
        assert!(
            e.contains("footer.left") && e.contains("2000 characters"),
            "{e}"
        );
        let e = error_of(&with("header", r#"{"left": "a\nb", "right": ""}"#));
        assert!(e.contains("header.left") && e.contains("one line"), "{e}");
        let fits = format!(r#"{{"left": "{}", "right": ""}}"#, "x".repeat(200));
        assert!(load(&with("header", &fits)).is_ok());
    }

    #[test]
    fn a_named_page_size_with_a_width_of_its_own_is_refused() {
        let e = error_of(&with("page_width_mm", "200"));
        assert!(
            e.contains("page_width_mm: given with page_size \"handbook\""),
            "{e}"
        );
        let mut v: serde_json::Value =
            serde_json::from_str(&with("page_size", "\"a4\"")).expect("json");
        v["page_height_mm"] = 250.into();
        let e = error_of(&v.to_string());
        assert!(
            e.contains("page_height_mm: given with page_size \"a4\""),
            "{e}"
        );
    }

    #[test]
    fn a_figure_over_the_raster_budget_is_refused_with_the_resolution_that_fits() {
        let mut v: serde_json::Value =
            serde_json::from_str(&with("page_size", "\"custom\"")).expect("json");
        v["page_width_mm"] = 1000.into();
        v["page_height_mm"] = 1000.into();
        v["plot_dpi"] = 1200.into();
        let e = error_of(&v.to_string());
        assert!(e.contains("plot_dpi: 1200 dpi"), "{e}");
        assert!(e.contains("over the 1,024 MB budget"), "{e}");
        // The resolution it names fits: the same page at that dpi loads.
        let fits: u32 = e
            .split("use at most ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .and_then(|n| n.parse().ok())
            .expect("a resolution named");
        v["plot_dpi"] = fits.into();
        assert!(load(&v.to_string()).is_ok(), "{fits} dpi");
        v["plot_dpi"] = (fits + 1).into();
        assert!(load(&v.to_string()).is_err(), "{} dpi", fits + 1);
        // The handbook page at the highest resolution allowed is within the budget.
        assert!(load(&with("plot_dpi", "1200")).is_ok());
    }

    #[test]
    fn embedded_templates_load() {
        let layout = Layout::embedded().expect("embedded templates must be valid");
        assert_eq!(layout.page.width_mm, 210.0);
        assert!(!layout.notes.title_page.is_empty());
        assert!(!layout.notes.chart_pages.is_empty());
        assert_eq!(layout.template_files.len(), 2);
        assert_eq!(layout.template_files[0].name, LAYOUT_FILE);
    }

    #[test]
    fn non_positive_margin_names_line_and_field() {
        let text = EMBEDDED_LAYOUT.replace("\"top\": 12", "\"top\": 0");
        let line = text
            .lines()
            .position(|l| l.contains("\"top\": 0"))
            .map(|i| i + 1);
        let expected = format!(
            "chart-layout.json:{}: margins_mm.top: must be positive",
            line.unwrap_or(0)
        );
        assert_eq!(error_of(&text), expected);
    }

    #[test]
    fn column_width_error_names_the_column() {
        let text = EMBEDDED_LAYOUT.replace("\"width_mm\": 16,", "\"width_mm\": -1,");
        let line = text.lines().position(|l| l.contains("-1")).map(|i| i + 1);
        let msg = error_of(&text);
        assert_eq!(
            msg,
            format!(
                "chart-layout.json:{}: columns[3].width_mm: must be positive",
                line.unwrap_or(0)
            )
        );
    }

    #[test]
    fn wrong_type_names_line_and_field() {
        let text =
            EMBEDDED_LAYOUT.replace("\"rows_per_page\": \"fill\"", "\"rows_per_page\": true");
        let msg = error_of(&text);
        assert!(
            msg.starts_with("chart-layout.json:11: rows_per_page: invalid type"),
            "{msg}"
        );
        assert!(!msg.contains('\n'), "one line: {msg}");
        let text =
            EMBEDDED_LAYOUT.replace("\"rows_per_page\": \"fill\"", "\"rows_per_page\": \"many\"");
        let msg = error_of(&text);
        assert!(
            msg.starts_with(
                "chart-layout.json:11: rows_per_page: \"many\" is not a number of rows"
            ),
            "{msg}"
        );
    }

    #[test]
    fn rows_per_page_is_a_number_or_fill() {
        let layout = Layout::embedded().expect("embedded layout");
        assert_eq!(layout.rows_per_page, RowsPerPage::Fill);
        let text = EMBEDDED_LAYOUT.replace("\"rows_per_page\": \"fill\"", "\"rows_per_page\": 20");
        assert_eq!(
            load(&text).map(|l| l.rows_per_page),
            Ok(RowsPerPage::AtMost(20))
        );
        let text = EMBEDDED_LAYOUT.replace("\"rows_per_page\": \"fill\"", "\"rows_per_page\": 0");
        assert!(
            error_of(&text).starts_with("chart-layout.json:11: rows_per_page: must be at least 1"),
            "{}",
            error_of(&text)
        );
    }

    #[test]
    fn unknown_field_is_rejected() {
        let text = EMBEDDED_LAYOUT.replace("\"rows_per_page\"", "\"rows_per_pag\"");
        let msg = error_of(&text);
        assert!(msg.starts_with("chart-layout.json:11: "), "{msg}");
        assert!(msg.contains("unknown field `rows_per_pag`"), "{msg}");
    }

    #[test]
    fn syntax_error_names_line() {
        let text = EMBEDDED_LAYOUT.replacen(
            "\"page_size\": \"handbook\",",
            "\"page_size\": \"handbook\"",
            1,
        );
        let msg = error_of(&text);
        assert!(msg.starts_with("chart-layout.json:3: "), "{msg}");
    }

    #[test]
    fn small_font_is_rejected() {
        let text = EMBEDDED_LAYOUT.replace("\"table\": 8.5", "\"table\": 6");
        let msg = error_of(&text);
        assert!(msg.contains("font_pt.table: 6 pt is out of range"), "{msg}");
    }

    #[test]
    fn too_wide_columns_are_rejected() {
        // The text block is the page less both margins and the gutter: 210 − 13 − 13 − 6.
        let text = EMBEDDED_LAYOUT.replace("\"width_mm\": 35,", "\"width_mm\": 60,");
        let msg = error_of(&text);
        assert!(
            msg.contains("columns: widths add up to 203.0 mm but the page has 178.0 mm"),
            "{msg}"
        );
    }

    #[test]
    fn the_gutter_is_checked_like_the_other_margins() {
        let line = EMBEDDED_LAYOUT
            .lines()
            .position(|l| l.contains("\"gutter\""))
            .map_or(0, |i| i + 1);
        let negative = EMBEDDED_LAYOUT.replace("\"gutter\": 6", "\"gutter\": -2");
        assert_eq!(
            error_of(&negative),
            format!(
                "chart-layout.json:{line}: margins_mm.gutter: must be 0 or more (mm added on the binding side)"
            )
        );
        let wide = EMBEDDED_LAYOUT.replace("\"gutter\": 6", "\"gutter\": 90");
        let msg = error_of(&wide);
        assert!(
            msg.starts_with(&format!("chart-layout.json:{line}: margins_mm.gutter: left 13 + right 13 + gutter 90 mm take more than half the page width")),
            "{msg}"
        );
        assert!(!msg.contains('\n'), "one line: {msg}");
        // Left out, there is none: a layout from before the gutter reads as it did.
        let none = EMBEDDED_LAYOUT.replace(", \"gutter\": 6", "");
        let layout = load(&none).expect("layout without a gutter");
        assert_eq!(layout.margins.gutter, 0.0);
        assert_eq!(layout.text_width_mm(), 184.0);
    }

    #[test]
    fn the_gutter_is_on_the_binding_side() {
        // Odd pages are rectos, bound on the left; even pages are versos, bound on the right.
        let layout = Layout::embedded().expect("embedded layout");
        let m = layout.margins;
        assert_eq!(m.left_of_page(1), m.left + m.gutter);
        assert_eq!(m.left_of_page(2), m.left);
        let right_of =
            |page: usize| layout.page.width_mm - m.left_of_page(page) - layout.text_width_mm();
        assert!((right_of(1) - m.right).abs() < 1e-9);
        assert!((right_of(2) - (m.right + m.gutter)).abs() < 1e-9);
    }

    #[test]
    fn sections_are_all_or_the_riggers() {
        assert_eq!(Layout::embedded().map(|l| l.sections), Ok(Sections::All));
        let rigger = EMBEDDED_LAYOUT.replace("\"sections\": \"all\"", "\"sections\": \"rigger\"");
        assert_eq!(load(&rigger).map(|l| l.sections), Ok(Sections::Rigger));
        let bad = EMBEDDED_LAYOUT.replace("\"sections\": \"all\"", "\"sections\": \"engineer\"");
        let msg = error_of(&bad);
        assert!(
            msg.contains(": sections: unknown variant `engineer`"),
            "{msg}"
        );
    }

    #[test]
    fn unknown_placeholder_is_rejected() {
        let text = EMBEDDED_LAYOUT.replace("Page {page} of {pages}", "Page {page} of {total}");
        let msg = error_of(&text);
        assert!(
            msg.contains("footer.right: unknown placeholder {total}"),
            "{msg}"
        );
    }

    #[test]
    fn verdict_column_is_required() {
        let text: String = EMBEDDED_LAYOUT
            .lines()
            .filter(|l| !l.contains("\"verdict\""))
            .collect::<Vec<_>>()
            .join("\n");
        // Removing the last column leaves a trailing comma: fix it.
        let text = text.replace(
            "\"align\": \"right\" },\n  ]",
            "\"align\": \"right\" }\n  ]",
        );
        let msg = error_of(&text);
        assert!(msg.contains("columns: must include \"verdict\""), "{msg}");
    }

    #[test]
    fn load_dir_reports_missing_file() {
        let dir = std::env::temp_dir().join("retrorig-layout-missing-test");
        let _ = std::fs::create_dir_all(&dir);
        let e = Layout::load_dir(&dir)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("chart-layout.json: could not read"), "{e}");
    }
}
