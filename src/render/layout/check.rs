//! The checks of `chart-layout.json` beyond its shape: sizes, margins, fonts,
//! placeholders, columns and the raster budget, each error naming its field.

use std::collections::BTreeMap;

use super::placeholders::{check_placeholders, DOCUMENT_PLACEHOLDERS, PAGE_PLACEHOLDERS};
use super::{
    Column, ColumnKey, FontSizes, Layout, LayoutError, Margins, Notes, PageSize, PageSizeName,
    RawLayout, RowsPerPage, Running, MM_PER_PT,
};
use crate::output::{plot, wording};

/// Smallest font size accepted anywhere, pt: the chart must stay legible in print.
pub(crate) const MIN_FONT_PT: f64 = 8.0;
/// Smallest plot resolution accepted, dots per inch.
pub(crate) const MIN_PLOT_DPI: u32 = 200;

type Fail<'a> = &'a dyn Fn(&str, String) -> LayoutError;

pub(super) fn build(raw: RawLayout, fail: Fail) -> Result<Layout, LayoutError> {
    let page = page_size(&raw, fail)?;
    check_margins(&raw.margins_mm, page, fail)?;
    check_fonts(&raw.font_pt, fail)?;
    if raw.rows_per_page == RowsPerPage::AtMost(0) {
        return Err(fail(
            "rows_per_page",
            "must be at least 1 (or \"fill\" for as many as fit)".into(),
        ));
    }
    let needed_mm = raw.font_pt.table * 1.25 * MM_PER_PT;
    if raw.row_height_mm.is_nan() || raw.row_height_mm < needed_mm {
        return Err(fail(
            "row_height_mm",
            format!(
                "{} mm is too low for {} pt table text; use at least {:.1} mm",
                raw.row_height_mm, raw.font_pt.table, needed_mm
            ),
        ));
    }
    check_running("header", &raw.header, fail)?;
    check_running("footer", &raw.footer, fail)?;
    let m = &raw.margins_mm;
    let text_width = page.width_mm - m.left - m.right - m.gutter;
    check_columns(&raw.columns, text_width, fail)?;
    if raw.plot_dpi < MIN_PLOT_DPI || raw.plot_dpi > 1200 {
        return Err(fail(
            "plot_dpi",
            format!(
                "{} is out of range; use {MIN_PLOT_DPI} to 1200 (300 prints well)",
                raw.plot_dpi
            ),
        ));
    }
    check_raster(&raw, page, fail)?;
    Ok(Layout {
        page,
        margins: raw.margins_mm,
        fonts: raw.font_pt,
        rows_per_page: raw.rows_per_page,
        row_height_mm: raw.row_height_mm,
        header: raw.header,
        footer: raw.footer,
        columns: raw.columns,
        plot_dpi: raw.plot_dpi,
        sections: raw.sections,
        notes: Notes::default(),
        template_files: Vec::new(),
        template_texts: Vec::new(),
    })
}

fn page_size(raw: &RawLayout, fail: Fail) -> Result<PageSize, LayoutError> {
    let size = |width_mm, height_mm| PageSize {
        width_mm,
        height_mm,
    };
    if !matches!(raw.page_size, PageSizeName::Custom) {
        let given = [
            ("page_width_mm", raw.page_width_mm),
            ("page_height_mm", raw.page_height_mm),
        ];
        if let Some((field, _)) = given.iter().find(|(_, v)| v.is_some()) {
            return Err(fail(
                field,
                format!(
                    "given with page_size \"{}\", which has its own size; use \"custom\" for a size of your own, or remove {field}",
                    raw.page_size.name()
                ),
            ));
        }
    }
    let page = match raw.page_size {
        PageSizeName::A4 => size(210.0, 297.0),
        PageSizeName::Letter => size(215.9, 279.4),
        PageSizeName::Handbook => size(210.0, 279.0),
        PageSizeName::Custom => {
            let get = |field: &str, v: Option<f64>| match v {
                Some(v) if (100.0..=1000.0).contains(&v) => Ok(v),
                Some(v) => Err(fail(field, format!("{v} mm is out of range (100 to 1000)"))),
                None => Err(fail(
                    "page_size",
                    format!("\"custom\" needs {field}; or use \"a4\", \"letter\" or \"handbook\""),
                )),
            };
            size(
                get("page_width_mm", raw.page_width_mm)?,
                get("page_height_mm", raw.page_height_mm)?,
            )
        }
    };
    Ok(page)
}

/// The largest figure the chart can hold — the whole text block at `plot_dpi` — within
/// the raster memory budget ([`plot::RASTER_BUDGET_BYTES`]), checked before any Monte
/// Carlo runs.
fn check_raster(raw: &RawLayout, page: PageSize, fail: Fail) -> Result<(), LayoutError> {
    let m = &raw.margins_mm;
    let w_mm = page.width_mm - m.left - m.right - m.gutter;
    let h_mm = page.height_mm - m.top - m.bottom;
    let px = |mm: f64| (mm / 25.4 * f64::from(raw.plot_dpi)).ceil();
    let pixels = px(w_mm) * px(h_mm);
    if pixels <= plot::MAX_RASTER_PIXELS as f64 {
        return Ok(());
    }
    // The highest resolution whose text-block figure fits.
    let fits = (plot::MAX_RASTER_PIXELS as f64 / (w_mm / 25.4 * h_mm / 25.4))
        .sqrt()
        .floor();
    let (mb, budget) = (
        pixels * plot::RASTER_BYTES_PER_PIXEL as f64 / f64::from(1u32 << 20),
        plot::RASTER_BUDGET_BYTES >> 20,
    );
    Err(fail(
        "plot_dpi",
        format!(
            "{} dpi on a {w_mm:.0} × {h_mm:.0} mm text block makes figures of up to {} × {} pixels ({} MB), over the {} MB budget; use at most {fits:.0} dpi, or a smaller page",
            raw.plot_dpi,
            wording::count(px(w_mm) as u64),
            wording::count(px(h_mm) as u64),
            wording::count(mb.round() as u64),
            wording::count(budget),
        ),
    ))
}

fn check_margins(m: &Margins, page: PageSize, fail: Fail) -> Result<(), LayoutError> {
    for (name, v) in [
        ("top", m.top),
        ("bottom", m.bottom),
        ("left", m.left),
        ("right", m.right),
    ] {
        if v.is_nan() || v <= 0.0 {
            return Err(fail(
                &format!("margins_mm.{name}"),
                "must be positive".into(),
            ));
        }
    }
    if m.gutter.is_nan() || m.gutter < 0.0 {
        return Err(fail(
            "margins_mm.gutter",
            "must be 0 or more (mm added on the binding side)".into(),
        ));
    }
    if m.left + m.right + m.gutter > page.width_mm * 0.5 {
        let field = if m.gutter > 0.0 {
            "margins_mm.gutter"
        } else {
            "margins_mm"
        };
        return Err(fail(
            field,
            format!(
                "left {} + right {} + gutter {} mm take more than half the page width ({} mm); make them smaller",
                m.left, m.right, m.gutter, page.width_mm
            ),
        ));
    }
    if m.top + m.bottom > page.height_mm * 0.5 {
        return Err(fail(
            "margins_mm",
            "margins take more than half the page; make them smaller".into(),
        ));
    }
    Ok(())
}

fn check_fonts(f: &FontSizes, fail: Fail) -> Result<(), LayoutError> {
    for (name, v) in [
        ("title", f.title),
        ("heading", f.heading),
        ("body", f.body),
        ("table", f.table),
        ("header_footer", f.header_footer),
    ] {
        if !(MIN_FONT_PT..=48.0).contains(&v) {
            return Err(fail(
                &format!("font_pt.{name}"),
                format!(
                    "{v} pt is out of range; use {MIN_FONT_PT} to 48 pt so print stays legible"
                ),
            ));
        }
    }
    Ok(())
}

/// Longest side of a running header or footer, characters (placeholders as written):
/// one line of a page's width holds far fewer.
pub(crate) const MAX_RUNNING_CHARS: usize = 200;

fn check_running(name: &str, r: &Running, fail: Fail) -> Result<(), LayoutError> {
    let mut allowed: Vec<&str> = DOCUMENT_PLACEHOLDERS.to_vec();
    allowed.extend_from_slice(PAGE_PLACEHOLDERS);
    for (side, text) in [("left", &r.left), ("right", &r.right)] {
        let field = format!("{name}.{side}");
        let chars = text.chars().count();
        if chars > MAX_RUNNING_CHARS {
            return Err(fail(
                &field,
                format!("{chars} characters; a running {name} holds at most {MAX_RUNNING_CHARS} (one line)"),
            ));
        }
        if text.chars().any(char::is_control) {
            return Err(fail(
                &field,
                format!(
                    "holds a control character (a line break or tab); a running {name} is one line"
                ),
            ));
        }
        check_placeholders(text, &allowed)
            .map_err(|m| fail(&format!("{name}.{side}"), m.to_string()))?;
    }
    Ok(())
}

fn check_columns(cols: &[Column], text_width: f64, fail: Fail) -> Result<(), LayoutError> {
    if cols.is_empty() {
        return Err(fail("columns", "must list at least one column".into()));
    }
    let mut seen = BTreeMap::new();
    for (i, c) in cols.iter().enumerate() {
        if c.width_mm.is_nan() || c.width_mm <= 0.0 {
            return Err(fail(
                &format!("columns[{i}].width_mm"),
                "must be positive".into(),
            ));
        }
        if seen.insert(c.key, i).is_some() {
            return Err(fail(
                &format!("columns[{i}].key"),
                "appears twice; list each column once".into(),
            ));
        }
        if c.title.split('\n').count() > 2 {
            return Err(fail(
                &format!("columns[{i}].title"),
                "has more than two lines; use at most one \\n".into(),
            ));
        }
        check_placeholders(&c.title, DOCUMENT_PLACEHOLDERS)
            .map_err(|m| fail(&format!("columns[{i}].title"), m.to_string()))?;
    }
    for (key, name) in [
        (ColumnKey::MassLb, "mass_lb"),
        (ColumnKey::MassKg, "mass_kg"),
        (ColumnKey::Verdict, "verdict"),
    ] {
        if !seen.contains_key(&key) {
            return Err(fail(
                "columns",
                format!("must include \"{name}\": the chart shows both units and every verdict"),
            ));
        }
    }
    let total: f64 = cols.iter().map(|c| c.width_mm).sum();
    if total > text_width + 0.05 {
        return Err(fail(
            "columns",
            format!(
                "widths add up to {total:.1} mm but the page has {text_width:.1} mm between margins"
            ),
        ));
    }
    Ok(())
}
