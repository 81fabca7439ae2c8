//! Rasterising with resvg, and the checks that every text run found its glyphs.

use super::*;

/// The font database used for rasterising: DejaVu Sans and Sans Bold only.
pub(super) fn font_db() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family(FONT_FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Rasterises an SVG document `scale` times its own size on a white background.
///
/// # Errors
/// [`PlotError::Raster`] if the SVG does not parse, or if any text element renders
/// no glyphs (a missing font would otherwise drop labels silently).
pub fn rasterize(svg: &str, scale: f32) -> Result<tiny_skia::Pixmap, PlotError> {
    let options = usvg::Options {
        fontdb: font_db(),
        font_family: FONT_FAMILY.to_string(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| PlotError::Raster(e.to_string()))?;
    let labels = count_text_elements(svg)?;
    let drawn = check_text_rendered(tree.root())?;
    if drawn < labels {
        return Err(PlotError::Raster(format!(
            "{} of {labels} text labels found no font and were dropped",
            labels - drawn
        )));
    }
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| PlotError::Raster(format!("cannot scale the plot by {scale}")))?;
    let pixels = u64::from(size.width()) * u64::from(size.height());
    if pixels > MAX_RASTER_PIXELS {
        return Err(PlotError::Raster(format!(
            "a figure of {} × {} pixels would take {} MB, over the {} MB budget; lower the resolution or the figure's size",
            size.width(),
            size.height(),
            (pixels * RASTER_BYTES_PER_PIXEL) >> 20,
            RASTER_BUDGET_BYTES >> 20
        )));
    }
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| PlotError::Raster("plot has zero size".into()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

/// Non-blank `<text>` elements of the SVG source.
pub(super) fn count_text_elements(svg: &str) -> Result<usize, PlotError> {
    let xml =
        usvg::roxmltree::Document::parse(svg).map_err(|e| PlotError::Raster(e.to_string()))?;
    Ok(xml
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter(|n| {
            n.descendants()
                .filter_map(|d| d.text())
                .any(|t| !t.trim().is_empty())
        })
        .count())
}

/// Counts the non-blank text nodes usvg kept, failing if any character of one was
/// dropped or drawn as the missing-glyph box (glyph 0), e.g. because no font has it.
/// usvg drops a whole text element whose font is not found, so the caller compares
/// the count with the SVG source.
pub(super) fn check_text_rendered(group: &usvg::Group) -> Result<usize, PlotError> {
    let mut count = 0;
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => count += check_text_rendered(g)?,
            usvg::Node::Text(text) => count += check_text_node(text)?,
            _ => {}
        }
    }
    Ok(count)
}

pub(super) fn check_text_node(text: &usvg::Text) -> Result<usize, PlotError> {
    let content: String = text.chunks().iter().map(|c| c.text()).collect();
    if content.trim().is_empty() {
        return Ok(0);
    }
    let glyphs: Vec<_> = text
        .layouted()
        .iter()
        .flat_map(|span| span.positioned_glyphs.iter())
        .collect();
    if glyphs.is_empty() {
        return Err(PlotError::Raster(format!(
            "text \"{content}\" rendered no glyphs (font missing?)"
        )));
    }
    let drawn: String = glyphs
        .iter()
        .filter(|g| g.id.0 != 0)
        .map(|g| g.text.as_str())
        .collect();
    match content
        .chars()
        .find(|c| !c.is_whitespace() && !drawn.contains(*c))
    {
        Some(c) => Err(PlotError::Raster(format!(
            "character {c:?} in \"{content}\" is not in {FONT_FAMILY}"
        ))),
        None => Ok(1),
    }
}
