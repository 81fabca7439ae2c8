//! Plots that the chart and the studies share: a small, reusable description of a 2-D
//! chart ([`PlotSpec`]) drawn with plotters to SVG, and rasterised with resvg to PNG or
//! RGB pixels.
//!
//! Any command can build a [`PlotSpec`] (lines, points, shaded bands, bars, error
//! bars, horizontal reference lines) and call [`render_svg`] or [`render_png`];
//! [`percentile_band_plot`] is the percentile band that the chart's figures
//! (`chart::figures`) and the studies both draw. This module knows no chart or study
//! type: they build specs, it draws them.
//!
//! Text is drawn in DejaVu Sans, registered with plotters under the family name
//! [`FONT_FAMILY`] and loaded into resvg's font database, so no system font is ever
//! needed and no label is silently dropped: rasterising fails if any text run finds no
//! glyphs. Sizes are in canvas units (pixels of the SVG); plotters' own text-size
//! convention (it writes `size / 1.24`) is compensated here, so `font_size: 10.0`
//! means 10-unit text in the SVG.

use std::sync::{Arc, OnceLock};

use plotters::coord::Shift;
use plotters::prelude::{
    ChartBuilder, Circle, Cross, DashedLineSeries, DrawingArea, DrawingBackend, EmptyElement,
    IntoDrawingArea, LineSeries, PathElement, Polygon, Rectangle, SVGBackend, ShapeStyle, Text,
    TriangleMarker, WHITE,
};
use plotters::style::{Color as _, FontFamily, FontStyle, IntoFont, RGBColor, TextStyle};
use resvg::tiny_skia;
use resvg::usvg;

use crate::output::wording::thousands;

/// Font family name used in every plot (registered with plotters and resvg).
pub const FONT_FAMILY: &str = "DejaVu Sans";

/// The name of every temperature axis: the model's temperature is the ambient air's
/// (the propellant is taken at it), so plots say "Ambient temperature", as the
/// commands' `--temperature` does.
pub const TEMPERATURE_AXIS: &str = "Ambient temperature, K";

/// plotters writes `font-size = size / 1.24` into SVG; we multiply back.
const PLOTTERS_TEXT_SCALE: f64 = 1.24;

/// Errors while drawing or rasterising a plot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The spec cannot be drawn (no data, empty range, bad size).
    #[error("plot \"{title}\": {message}")]
    Spec {
        /// Title of the plot.
        title: String,
        /// What is wrong.
        message: String,
    },
    /// plotters failed while drawing.
    #[error("plot \"{title}\": drawing failed: {message}")]
    Draw {
        /// Title of the plot.
        title: String,
        /// The backend's message.
        message: String,
    },
    /// The SVG could not be rasterised, or some text found no font.
    #[error("rasterising plot: {0}")]
    Raster(String),
}

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    fn plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// A colour-blind-safe palette (Okabe–Ito, without yellow, which prints badly).
pub const PALETTE: [Rgb; 7] = [
    Rgb(0, 114, 178),
    Rgb(213, 94, 0),
    Rgb(0, 158, 115),
    Rgb(204, 121, 167),
    Rgb(86, 180, 233),
    Rgb(230, 159, 0),
    Rgb(0, 0, 0),
];

/// A marker drawn at data points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle.
    Triangle,
    /// Diagonal cross.
    Cross,
    /// Open circle.
    Ring,
}

/// Markers in the order series use them, so series differ in shape as well as colour.
pub const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Cross,
    Marker::Ring,
];

/// A vertical error bar: value `y` at `x`, interval `low`–`high`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorPoint {
    /// Position.
    pub x: f64,
    /// Point estimate.
    pub y: f64,
    /// Lower end of the interval.
    pub low: f64,
    /// Upper end of the interval.
    pub high: f64,
}

/// What a series draws.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A polyline through `points`.
    Line {
        /// (x, y) in data units.
        points: Vec<(f64, f64)>,
        /// Stroke width, canvas units.
        width: f64,
        /// Dashed instead of solid.
        dashed: bool,
    },
    /// Markers at `points`.
    Points {
        /// (x, y) in data units.
        points: Vec<(f64, f64)>,
        /// Marker shape.
        marker: Marker,
        /// Marker radius, canvas units.
        size: f64,
    },
    /// A shaded band between `low` and `high`: points are (x, low, high).
    Band {
        /// (x, low, high) in data units.
        points: Vec<(f64, f64, f64)>,
        /// Fill opacity, 0–1.
        opacity: f64,
    },
    /// Bars from y = 0: (x centre, width, height) in data units.
    Bars {
        /// (x centre, width, height).
        bars: Vec<(f64, f64, f64)>,
    },
    /// Markers with vertical interval whiskers.
    ErrorBars {
        /// The points.
        points: Vec<ErrorPoint>,
        /// Marker shape.
        marker: Marker,
        /// Marker radius, canvas units.
        size: f64,
    },
}

/// One series: what to draw, its colour and its legend label.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; `None` leaves the series out of the legend.
    pub label: Option<String>,
    /// Colour.
    pub color: Rgb,
    /// Geometry.
    pub shape: Shape,
}

/// A horizontal line across the plot at `y`, drawn over the series and named in the
/// legend (a label on the line would sit over the data).
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceLine {
    /// Height in data units.
    pub y: f64,
    /// Legend entry.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// Dashed instead of solid.
    pub dashed: bool,
}

impl ReferenceLine {
    /// The red line of a limit or criterion at `y`, solid or dashed.
    pub fn limit(y: f64, label: impl Into<String>, dashed: bool) -> ReferenceLine {
        ReferenceLine {
            y,
            label: label.into(),
            color: Rgb(200, 0, 0),
            dashed,
        }
    }
}

/// How tick labels of an axis are printed.
#[derive(Debug, Clone, PartialEq)]
pub struct TickFormat {
    /// Digits after the decimal point.
    pub decimals: usize,
    /// Group thousands with commas (1,234).
    pub thousands: bool,
    /// Appended to every tick label, e.g. " %".
    pub suffix: String,
}

impl Default for TickFormat {
    fn default() -> Self {
        Self {
            decimals: 1,
            thousands: false,
            suffix: String::new(),
        }
    }
}

impl TickFormat {
    fn format(&self, v: f64) -> String {
        let text = if self.thousands {
            thousands(v, self.decimals)
        } else {
            format!("{v:.*}", self.decimals)
        };
        // A tick a rounding error below zero ("-0.00") is zero.
        let text = match text.strip_prefix('-') {
            Some(rest) if rest.bytes().all(|b| matches!(b, b'0' | b'.' | b',')) => rest,
            _ => &text,
        };
        format!("{}{}", text.replace('-', "−"), self.suffix)
    }

    /// The label of a tick at `log10(value)` = `v` on a log axis: the value at whole
    /// decades (0.1, 1, 10), nothing between them.
    fn format_log(&self, v: f64) -> String {
        let k = v.round();
        if (v - k).abs() > 1e-6 {
            return String::new();
        }
        let decimals = if k < 0.0 { (-k) as usize } else { 0 };
        format!("{:.*}{}", decimals, 10f64.powf(k), self.suffix)
    }
}

/// A complete 2-D chart description.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    /// Title printed above the plot (empty for none).
    pub title: String,
    /// X-axis label.
    pub x_label: String,
    /// Y-axis label.
    pub y_label: String,
    /// X range; `None` fits the data with a small margin.
    pub x_range: Option<(f64, f64)>,
    /// Y range; `None` fits the data (and reference lines) with a small margin. On a
    /// log axis ([`PlotSpec::y_log`]) in data units too, both ends above zero.
    pub y_range: Option<(f64, f64)>,
    /// A logarithmic y axis, labelled at whole decades: values from a fraction of a
    /// percent to most of the cases on one axis. Values at or below zero are not drawn
    /// (whiskers from them start at the bottom edge).
    pub y_log: bool,
    /// X tick labels.
    pub x_ticks: TickFormat,
    /// Y tick labels.
    pub y_ticks: TickFormat,
    /// Base text size, canvas units (tick labels; titles are larger).
    pub font_size: f64,
    /// Series, drawn in order (bands first is usually right).
    pub series: Vec<Series>,
    /// Horizontal reference lines.
    pub reference_lines: Vec<ReferenceLine>,
    /// Category names for a categorical x axis: name `i` labels x = `i` and other
    /// ticks are blank. Empty for a numeric axis.
    pub x_categories: Vec<String>,
}

impl PlotSpec {
    /// An empty spec with the given titles and 10-unit text.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            x_range: None,
            y_range: None,
            y_log: false,
            x_ticks: TickFormat::default(),
            y_ticks: TickFormat::default(),
            font_size: 10.0,
            series: Vec::new(),
            reference_lines: Vec::new(),
            x_categories: Vec::new(),
        }
    }

    /// The label of x tick `v`: a category name at a whole index, or the number.
    fn x_tick(&self, v: f64) -> String {
        if self.x_categories.is_empty() {
            return self.x_ticks.format(v);
        }
        let i = v.round();
        if (v - i).abs() > 1e-6 || i < 0.0 {
            return String::new();
        }
        self.x_categories
            .get(i as usize)
            .cloned()
            .unwrap_or_default()
    }

    fn spec_error(&self, message: impl Into<String>) -> PlotError {
        PlotError::Spec {
            title: self.title.clone(),
            message: message.into(),
        }
    }

    fn draw_error(&self, e: impl std::fmt::Display) -> PlotError {
        PlotError::Draw {
            title: self.title.clone(),
            message: e.to_string(),
        }
    }
}

/// The spec as drawn: on a log axis every height is replaced by its base-10 logarithm
/// (−∞ for zero or less, which the clipping leaves out), and the axis is drawn in
/// those units with [`TickFormat::format_log`] labels.
fn drawn_heights(spec: &PlotSpec) -> std::borrow::Cow<'_, PlotSpec> {
    if !spec.y_log {
        return std::borrow::Cow::Borrowed(spec);
    }
    let log = |y: f64| {
        if y > 0.0 {
            y.log10()
        } else {
            f64::NEG_INFINITY
        }
    };
    let mut out = spec.clone();
    for s in &mut out.series {
        match &mut s.shape {
            Shape::Line { points, .. } | Shape::Points { points, .. } => {
                points.iter_mut().for_each(|p| p.1 = log(p.1));
            }
            Shape::Band { points, .. } => points.iter_mut().for_each(|p| {
                p.1 = log(p.1);
                p.2 = log(p.2);
            }),
            Shape::Bars { bars } => bars.iter_mut().for_each(|b| b.2 = log(b.2)),
            Shape::ErrorBars { points, .. } => points.iter_mut().for_each(|p| {
                p.y = log(p.y);
                p.low = log(p.low);
                p.high = log(p.high);
            }),
        }
    }
    out.reference_lines.iter_mut().for_each(|r| r.y = log(r.y));
    out.y_range = spec.y_range.map(|(lo, hi)| (log(lo), log(hi)));
    std::borrow::Cow::Owned(out)
}

/// Registers DejaVu Sans (regular and bold) with plotters once per process.
fn register_fonts() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let regular = dejavu::sans::regular();
            let bold = dejavu::sans::bold();
            plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, regular)
                .and_then(|()| plotters::style::register_font(FONT_FAMILY, FontStyle::Bold, bold))
                .map_err(|_| "DejaVu Sans could not be registered with plotters".to_string())
        })
        .clone()
        .map_err(PlotError::Raster)
}

fn text_style(size: f64, bold: bool) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else {
        FontStyle::Normal
    };
    FontFamily::Name(FONT_FAMILY)
        .into_font()
        .resize(size * PLOTTERS_TEXT_SCALE)
        .style(style)
        .into()
}

/// Draws `spec` as an SVG document of `width` × `height` canvas units.
///
/// # Errors
/// [`PlotError::Spec`] for an empty or degenerate plot, [`PlotError::Draw`] if
/// plotters fails.
pub fn render_svg(spec: &PlotSpec, width: u32, height: u32) -> Result<String, PlotError> {
    register_fonts()?;
    if width < 50 || height < 50 {
        return Err(spec.spec_error(format!("canvas {width} × {height} is too small")));
    }
    let drawn = drawn_heights(spec);
    let spec = &*drawn;
    let (x_range, y_range) = ranges(spec)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| spec.draw_error(e))?;
        draw(spec, &root, x_range, y_range)?;
        root.present().map_err(|e| spec.draw_error(e))?;
    }
    Ok(svg)
}

/// Draws `spec` and rasterises it to PNG bytes of `width` × `height` pixels.
///
/// # Errors
/// As [`render_svg`] and [`rasterize`].
pub fn render_png(spec: &PlotSpec, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let svg = render_svg(spec, width, height)?;
    let pixmap = rasterize(&svg, 1.0)?;
    pixmap
        .encode_png()
        .map_err(|e| PlotError::Raster(format!("PNG encoding failed: {e}")))
}

/// Draws several specs as one SVG: a grid of `cols` columns of `panel_w` × `panel_h`
/// panels, filled row by row (a multi-panel figure such as the report's Figure 8).
///
/// # Errors
/// As [`render_svg`], for the first panel that fails.
pub fn render_panels_svg(
    specs: &[PlotSpec],
    cols: u32,
    panel_w: u32,
    panel_h: u32,
) -> Result<String, PlotError> {
    register_fonts()?;
    let first = specs
        .first()
        .ok_or_else(|| PlotError::Raster("no panels to draw".into()))?;
    if panel_w < 50 || panel_h < 50 || cols == 0 {
        return Err(first.spec_error(format!("panel {panel_w} × {panel_h} is too small")));
    }
    let cols = cols.min(specs.len() as u32);
    let rows = (specs.len() as u32).div_ceil(cols);
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (cols * panel_w, rows * panel_h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| first.draw_error(e))?;
        let areas = root.split_evenly((rows as usize, cols as usize));
        for (spec, area) in specs.iter().zip(&areas) {
            let drawn = drawn_heights(spec);
            let spec = &*drawn;
            let (x_range, y_range) = ranges(spec)?;
            draw(spec, area, x_range, y_range)?;
        }
        root.present().map_err(|e| first.draw_error(e))?;
    }
    Ok(svg)
}

/// [`render_panels_svg`] rasterised to PNG bytes.
///
/// # Errors
/// As [`render_panels_svg`] and [`rasterize`].
pub fn render_panels_png(
    specs: &[PlotSpec],
    cols: u32,
    panel_w: u32,
    panel_h: u32,
) -> Result<Vec<u8>, PlotError> {
    let svg = render_panels_svg(specs, cols, panel_w, panel_h)?;
    rasterize(&svg, 1.0)?
        .encode_png()
        .map_err(|e| PlotError::Raster(format!("PNG encoding failed: {e}")))
}

/// An opaque RGB image, 8 bits a channel, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width × height × 3` bytes.
    pub pixels: Vec<u8>,
}

/// Draws `spec` on a `width` × `height` canvas and rasterises it `scale` times larger,
/// as opaque RGB (for embedding in a PDF).
///
/// # Errors
/// As [`render_svg`] and [`rasterize`].
pub fn render_rgb(
    spec: &PlotSpec,
    width: u32,
    height: u32,
    scale: f32,
) -> Result<RgbImage, PlotError> {
    let svg = render_svg(spec, width, height)?;
    let pixmap = rasterize(&svg, scale)?;
    let pixels = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    Ok(RgbImage {
        width: pixmap.width(),
        height: pixmap.height(),
        pixels,
    })
}

/// The font database used for rasterising: DejaVu Sans and Sans Bold only.
fn font_db() -> Arc<usvg::fontdb::Database> {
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
fn count_text_elements(svg: &str) -> Result<usize, PlotError> {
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
fn check_text_rendered(group: &usvg::Group) -> Result<usize, PlotError> {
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

fn check_text_node(text: &usvg::Text) -> Result<usize, PlotError> {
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

type Range = (f64, f64);

/// The x and y ranges: given, or fitted to the data with 4 % padding.
fn ranges(spec: &PlotSpec) -> Result<(Range, Range), PlotError> {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for s in &spec.series {
        collect_extent(&s.shape, &mut xs, &mut ys);
    }
    ys.extend(spec.reference_lines.iter().map(|r| r.y));
    let fit = |values: &[f64], axis: &str| -> Result<Range, PlotError> {
        let finite = values.iter().copied().filter(|v| v.is_finite());
        let lo = finite.clone().fold(f64::INFINITY, f64::min);
        let hi = finite.fold(f64::NEG_INFINITY, f64::max);
        if !lo.is_finite() {
            return Err(spec.spec_error(format!("no data to set the {axis} range")));
        }
        let pad = if hi > lo {
            (hi - lo) * 0.04
        } else {
            lo.abs().max(1.0) * 0.1
        };
        Ok((lo - pad, hi + pad))
    };
    let x = match spec.x_range {
        Some(r) => r,
        None => fit(&xs, "x")?,
    };
    let y = match spec.y_range {
        Some(r) => r,
        None => fit(&ys, "y")?,
    };
    for (name, (lo, hi)) in [("x", x), ("y", y)] {
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(spec.spec_error(format!("{name} range {lo}..{hi} is empty")));
        }
    }
    Ok((x, y))
}

fn collect_extent(shape: &Shape, xs: &mut Vec<f64>, ys: &mut Vec<f64>) {
    match shape {
        Shape::Line { points, .. } | Shape::Points { points, .. } => {
            xs.extend(points.iter().map(|p| p.0));
            ys.extend(points.iter().map(|p| p.1));
        }
        Shape::Band { points, .. } => {
            xs.extend(points.iter().map(|p| p.0));
            ys.extend(points.iter().flat_map(|p| [p.1, p.2]));
        }
        Shape::Bars { bars } => {
            xs.extend(bars.iter().flat_map(|b| [b.0 - b.1 / 2.0, b.0 + b.1 / 2.0]));
            ys.extend(bars.iter().flat_map(|b| [0.0, b.2]));
        }
        Shape::ErrorBars { points, .. } => {
            xs.extend(points.iter().map(|p| p.x));
            ys.extend(points.iter().flat_map(|p| [p.low, p.high]));
        }
    }
}

/// Height of the legend strip for `spec` on a canvas `width` wide.
fn legend_rows(spec: &PlotSpec, width: f64) -> Vec<Vec<(usize, f64)>> {
    let char_w = spec.font_size * 0.6;
    let swatch = spec.font_size * 2.6;
    let mut rows: Vec<Vec<(usize, f64)>> = Vec::new();
    let mut used = 0.0;
    for (i, s) in spec.series.iter().enumerate() {
        let Some(label) = &s.label else { continue };
        let item_w = swatch + label.chars().count() as f64 * char_w + spec.font_size * 1.5;
        if rows.is_empty() || used + item_w > width {
            rows.push(Vec::new());
            used = 0.0;
        }
        if let Some(row) = rows.last_mut() {
            row.push((i, used));
        }
        used += item_w;
    }
    rows
}

fn draw<DB: DrawingBackend>(
    spec: &PlotSpec,
    root: &DrawingArea<DB, Shift>,
    x_range: Range,
    y_range: Range,
) -> Result<(), PlotError> {
    let (w, h) = root.dim_in_pixel();
    let fs = spec.font_size;
    let with_lines = spec_with_reference_series(spec, x_range);
    let spec = &with_lines;
    let legend = legend_rows(spec, f64::from(w) - 2.0 * fs);
    let legend_h = if legend.is_empty() {
        0.0
    } else {
        legend.len() as f64 * fs * 1.6 + fs * 0.6
    };
    let (plot_area, legend_area) = root.split_vertically(f64::from(h) - legend_h);
    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .margin_top(fs * 0.8)
        .margin_right(fs * 1.5)
        .margin_left(fs * 0.5)
        .x_label_area_size(fs * 3.2)
        .y_label_area_size(fs * 5.2);
    if !spec.title.is_empty() {
        builder.caption(&spec.title, text_style(fs * 1.2, true));
    }
    let mut chart = builder
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(|e| spec.draw_error(e))?;
    let x_fmt = |v: &f64| spec.x_tick(*v);
    let y_fmt = |v: &f64| {
        if spec.y_log {
            spec.y_ticks.format_log(*v)
        } else {
            spec.y_ticks.format(*v)
        }
    };
    chart
        .configure_mesh()
        .x_desc(spec.x_label.as_str())
        .y_desc(spec.y_label.as_str())
        .label_style(text_style(fs, false))
        .axis_desc_style(text_style(fs * 1.05, false))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(if spec.x_categories.is_empty() {
            8
        } else {
            spec.x_categories.len() + 1
        })
        .y_labels(if spec.y_log {
            // One label a decade: plotters then puts its key points on whole decades.
            (y_range.1 - y_range.0).ceil() as usize + 1
        } else {
            8
        })
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
        .draw()
        .map_err(|e| spec.draw_error(e))?;
    let clip = Clip {
        x: x_range,
        y: y_range,
    };
    for s in &spec.series {
        draw_series(spec, &mut chart, s, &clip)?;
    }
    draw_legend(spec, &legend_area, &legend)
}

type Chart<'a, DB> = plotters::chart::ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// The visible data window; shapes are clipped to it before drawing.
struct Clip {
    x: Range,
    y: Range,
}

impl Clip {
    fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x.0 && x <= self.x.1 && y >= self.y.0 && y <= self.y.1
    }

    fn clamp_y(&self, y: f64) -> f64 {
        y.clamp(self.y.0, self.y.1)
    }
}

fn style(color: Rgb, width: f64) -> ShapeStyle {
    ShapeStyle {
        color: color.plotters().into(),
        filled: false,
        stroke_width: width.round().max(1.0) as u32,
    }
}

fn draw_series<DB: DrawingBackend>(
    spec: &PlotSpec,
    chart: &mut Chart<'_, DB>,
    s: &Series,
    clip: &Clip,
) -> Result<(), PlotError> {
    let err = |e: plotters::drawing::DrawingAreaErrorKind<DB::ErrorType>| spec.draw_error(e);
    let fs = spec.font_size;
    match &s.shape {
        Shape::Line {
            points,
            width,
            dashed,
        } => {
            let st = style(s.color, *width);
            let pts: Vec<(f64, f64)> = points.iter().map(|p| (p.0, clip.clamp_y(p.1))).collect();
            if *dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts, fs * 0.8, fs * 0.5, st))
                    .map_err(err)?;
            } else {
                chart.draw_series(LineSeries::new(pts, st)).map_err(err)?;
            }
        }
        Shape::Points {
            points,
            marker,
            size,
        } => {
            let visible = points.iter().filter(|p| clip.contains(p.0, p.1));
            for p in visible {
                draw_marker(chart, *p, *marker, *size, s.color).map_err(err)?;
            }
        }
        Shape::Band { points, opacity } => {
            let mut outline: Vec<(f64, f64)> =
                points.iter().map(|p| (p.0, clip.clamp_y(p.1))).collect();
            outline.extend(points.iter().rev().map(|p| (p.0, clip.clamp_y(p.2))));
            let fill = s.color.plotters().mix(opacity.clamp(0.0, 1.0)).filled();
            chart
                .draw_series(std::iter::once(Polygon::new(outline, fill)))
                .map_err(err)?;
        }
        Shape::Bars { bars } => {
            let fill = s.color.plotters().filled();
            let rects = bars.iter().map(|b| {
                Rectangle::new(
                    [
                        (b.0 - b.1 / 2.0, clip.clamp_y(0.0)),
                        (b.0 + b.1 / 2.0, clip.clamp_y(b.2)),
                    ],
                    fill,
                )
            });
            chart.draw_series(rects).map_err(err)?;
        }
        Shape::ErrorBars {
            points,
            marker,
            size,
        } => {
            for p in points {
                draw_whisker(chart, p, s.color, *size, clip).map_err(err)?;
                if clip.contains(p.x, p.y) {
                    draw_marker(chart, (p.x, p.y), *marker, *size, s.color).map_err(err)?;
                }
            }
        }
    }
    Ok(())
}

type DrawResult<DB> =
    Result<(), plotters::drawing::DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_whisker<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &ErrorPoint,
    color: Rgb,
    size: f64,
    clip: &Clip,
) -> DrawResult<DB> {
    if p.x < clip.x.0 || p.x > clip.x.1 || p.high < clip.y.0 || p.low > clip.y.1 {
        return Ok(());
    }
    let (lo, hi) = (clip.clamp_y(p.low), clip.clamp_y(p.high));
    let st = style(color, (size * 0.35).max(1.0));
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(p.x, lo), (p.x, hi)],
        st,
    )))?;
    let cap = size.round().max(1.0) as i32;
    for (y, inside) in [(p.low, p.low >= clip.y.0), (p.high, p.high <= clip.y.1)] {
        if inside {
            let element =
                EmptyElement::at((p.x, y)) + PathElement::new(vec![(-cap, 0), (cap, 0)], st);
            chart.draw_series(std::iter::once(element))?;
        }
    }
    Ok(())
}

fn draw_marker<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    at: (f64, f64),
    marker: Marker,
    size: f64,
    color: Rgb,
) -> DrawResult<DB> {
    let r = size.round().max(1.0) as i32;
    let c = color.plotters();
    let stroke = style(color, (size * 0.4).max(1.0));
    let base = EmptyElement::at(at);
    match marker {
        Marker::Circle => {
            chart.draw_series(std::iter::once(base + Circle::new((0, 0), r, c.filled())))?
        }
        Marker::Ring => {
            chart.draw_series(std::iter::once(base + Circle::new((0, 0), r, stroke)))?
        }
        Marker::Square => chart.draw_series(std::iter::once(
            base + Rectangle::new([(-r, -r), (r, r)], c.filled()),
        ))?,
        Marker::Triangle => chart.draw_series(std::iter::once(
            base + TriangleMarker::new((0, 0), r + 1, c.filled()),
        ))?,
        Marker::Cross => {
            chart.draw_series(std::iter::once(base + Cross::new((0, 0), r, stroke)))?
        }
    };
    Ok(())
}

/// `spec` with each reference line turned into a last series across `x_range`: drawn
/// over the data and listed in the legend like any series.
fn spec_with_reference_series(spec: &PlotSpec, x_range: Range) -> PlotSpec {
    let mut out = spec.clone();
    for r in out.reference_lines.drain(..) {
        out.series.push(Series {
            label: Some(r.label),
            color: r.color,
            shape: Shape::Line {
                points: vec![(x_range.0, r.y), (x_range.1, r.y)],
                width: spec.font_size * 0.18,
                dashed: r.dashed,
            },
        });
    }
    out
}

fn draw_legend<DB: DrawingBackend>(
    spec: &PlotSpec,
    area: &DrawingArea<DB, Shift>,
    rows: &[Vec<(usize, f64)>],
) -> Result<(), PlotError> {
    let err = |e: plotters::drawing::DrawingAreaErrorKind<DB::ErrorType>| spec.draw_error(e);
    let fs = spec.font_size;
    let label_style = text_style(fs, false).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Left,
        plotters::style::text_anchor::VPos::Center,
    ));
    for (row_i, row) in rows.iter().enumerate() {
        let cy = (fs * 0.6 + fs * 1.6 * (row_i as f64 + 0.5)) as i32;
        for &(series_i, x) in row {
            let Some(s) = spec.series.get(series_i) else {
                continue;
            };
            let x0 = (fs * 5.2 + x) as i32;
            draw_swatch(area, s, x0, cy, fs).map_err(err)?;
            let label = s.label.clone().unwrap_or_default();
            let text_x = x0 + (fs * 2.6) as i32;
            area.draw(&Text::new(label, (text_x, cy), label_style.clone()))
                .map_err(err)?;
        }
    }
    Ok(())
}

fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Series,
    x0: i32,
    cy: i32,
    fs: f64,
) -> Result<(), plotters::drawing::DrawingAreaErrorKind<DB::ErrorType>> {
    let w = (fs * 2.0) as i32;
    let half = (fs * 0.45) as i32;
    let c = s.color.plotters();
    match &s.shape {
        Shape::Band { opacity, .. } => area.draw(&Rectangle::new(
            [(x0, cy - half), (x0 + w, cy + half)],
            c.mix(opacity.clamp(0.0, 1.0)).filled(),
        )),
        Shape::Bars { .. } => area.draw(&Rectangle::new(
            [(x0, cy - half), (x0 + w, cy + half)],
            c.filled(),
        )),
        Shape::Line { width, dashed, .. } => {
            let st = style(s.color, *width);
            if *dashed {
                let third = w / 3;
                area.draw(&PathElement::new(vec![(x0, cy), (x0 + third, cy)], st))?;
                area.draw(&PathElement::new(
                    vec![(x0 + 2 * third, cy), (x0 + w, cy)],
                    st,
                ))
            } else {
                area.draw(&PathElement::new(vec![(x0, cy), (x0 + w, cy)], st))
            }
        }
        Shape::Points { marker, size, .. } | Shape::ErrorBars { marker, size, .. } => {
            let r = size.round().max(1.0) as i32;
            let mid = (x0 + w / 2, cy);
            let stroke = style(s.color, (size * 0.4).max(1.0));
            if matches!(s.shape, Shape::ErrorBars { .. }) {
                area.draw(&PathElement::new(
                    vec![(mid.0, cy - half - 1), (mid.0, cy + half + 1)],
                    style(s.color, (size * 0.35).max(1.0)),
                ))?;
            }
            match marker {
                Marker::Circle => area.draw(&Circle::new(mid, r, c.filled())),
                Marker::Ring => area.draw(&Circle::new(mid, r, stroke)),
                Marker::Square => area.draw(&Rectangle::new(
                    [(mid.0 - r, cy - r), (mid.0 + r, cy + r)],
                    c.filled(),
                )),
                Marker::Triangle => area.draw(&TriangleMarker::new(mid, r + 1, c.filled())),
                Marker::Cross => area.draw(&Cross::new(mid, r, stroke)),
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// Shared builders
// ---------------------------------------------------------------------------------

/// Percentiles of one quantity at one abscissa (temperature, mass, scale factor…).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PercentilePoint {
    /// Abscissa.
    pub x: f64,
    /// Percentiles of the quantity.
    pub spread: crate::montecarlo::stats::Spread,
}

/// The band chart of percentiles against x: the 2.5–97.5 % band, the interquartile
/// band, the median and the extremes (dashed). Add reference lines and ranges after.
pub fn percentile_band_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    pts: &[PercentilePoint],
    font_size: f64,
) -> PlotSpec {
    let mut spec = PlotSpec::new(title, x_label, y_label);
    spec.font_size = font_size;
    let blue = PALETTE[0];
    let line = |f: fn(&PercentilePoint) -> f64, width: f64, dashed: bool| Shape::Line {
        points: pts.iter().map(|p| (p.x, f(p))).collect(),
        width,
        dashed,
    };
    let band =
        |lo: fn(&PercentilePoint) -> f64, hi: fn(&PercentilePoint) -> f64, opacity| Shape::Band {
            points: pts.iter().map(|p| (p.x, lo(p), hi(p))).collect(),
            opacity,
        };
    let grey = Rgb(90, 90, 90);
    spec.series = vec![
        Series {
            label: Some("2.5–97.5 %".into()),
            color: blue,
            shape: band(|p| p.spread.p2_5, |p| p.spread.p97_5, 0.18),
        },
        Series {
            label: Some("25–75 %".into()),
            color: blue,
            shape: band(|p| p.spread.p25, |p| p.spread.p75, 0.40),
        },
        Series {
            label: Some("median".into()),
            color: blue,
            shape: line(|p| p.spread.p50, font_size * 0.22, false),
        },
        Series {
            label: Some("min / max".into()),
            color: grey,
            shape: line(|p| p.spread.p100, font_size * 0.12, true),
        },
        Series {
            label: None,
            color: grey,
            shape: line(|p| p.spread.p0, font_size * 0.12, true),
        },
    ];
    spec
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_spec() -> PlotSpec {
        let mut spec = PlotSpec::new("Test ± ° ×", "x, K", "y, m/s");
        spec.series.push(Series {
            label: Some("band".into()),
            color: PALETTE[0],
            shape: Shape::Band {
                points: vec![(0.0, 1.0, 2.0), (1.0, 1.5, 3.0)],
                opacity: 0.3,
            },
        });
        spec.series.push(Series {
            label: Some("line".into()),
            color: PALETTE[1],
            shape: Shape::Line {
                points: vec![(0.0, 1.5), (1.0, 2.0)],
                width: 2.0,
                dashed: true,
            },
        });
        spec.series.push(Series {
            label: Some("bars".into()),
            color: PALETTE[2],
            shape: Shape::Bars {
                bars: vec![(0.5, 0.2, 1.0)],
            },
        });
        spec.series.push(Series {
            label: Some("errors".into()),
            color: PALETTE[3],
            shape: Shape::ErrorBars {
                points: vec![ErrorPoint {
                    x: 0.3,
                    y: 2.0,
                    low: 1.5,
                    high: 9.0,
                }],
                marker: Marker::Triangle,
                size: 3.0,
            },
        });
        spec.reference_lines
            .push(ReferenceLine::limit(2.5, "limit", false));
        spec.y_range = Some((0.0, 4.0));
        spec
    }

    #[test]
    fn svg_names_the_embedded_font_only() {
        let svg = render_svg(&sample_spec(), 400, 300).expect("svg");
        assert!(svg.contains("font-family=\"DejaVu Sans\""), "{svg}");
        assert!(
            !svg.contains("sans-serif"),
            "generic family would drop labels"
        );
        assert!(svg.contains("Test ± ° ×"));
    }

    #[test]
    fn reference_lines_are_named_in_the_legend_below_the_axis() {
        // The label of a reference line must not sit over the data: it is a legend
        // entry, below the x-axis description, like the series' names.
        let svg = render_svg(&sample_spec(), 400, 300).expect("svg");
        let y_of = |text: &str| -> f64 {
            // plotters writes `<text x=.. y=.. …>`, the text on its own line, `</text>`.
            let end = svg
                .find(&format!(">\n{text}\n</text>"))
                .unwrap_or_else(|| panic!("no text {text}"));
            let start = svg[..end].rfind("<text").expect("text element");
            let attrs = &svg[start..end];
            let y = attrs.split(" y=\"").nth(1).expect("y attribute");
            y[..y.find('"').expect("quote")].parse().expect("number")
        };
        let axis = y_of("x, K");
        assert!(y_of("limit") > axis, "{svg}");
        assert_eq!(y_of("limit"), y_of("band"), "same legend row as the series");
    }

    #[test]
    fn png_renders_with_all_text() {
        let png = render_png(&sample_spec(), 400, 300).expect("png");
        assert!(png.starts_with(b"\x89PNG"));
    }

    #[test]
    fn text_with_unknown_font_is_an_error() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="50" height="20"><text x="1" y="15" font-family="Nowhere">A&#x6F22;</text></svg>"#;
        let result = rasterize(svg, 1.0).map(|_| ());
        assert!(matches!(result, Err(PlotError::Raster(_))), "{result:?}");
    }

    #[test]
    fn character_missing_from_the_font_is_an_error() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="50" height="20"><text x="1" y="15" font-family="DejaVu Sans">A&#x6F22;</text></svg>"#;
        let result = rasterize(svg, 1.0).map(|_| ());
        assert!(matches!(result, Err(PlotError::Raster(_))), "{result:?}");
    }

    #[test]
    fn a_tick_a_rounding_error_below_zero_is_zero() {
        let two = TickFormat {
            decimals: 2,
            ..TickFormat::default()
        };
        assert_eq!(two.format(-1.3e-17), "0.00");
        assert_eq!(two.format(-0.0), "0.00");
        assert_eq!(two.format(-0.004), "0.00");
        assert_eq!(two.format(-0.02), "−0.02");
        let grouped = TickFormat {
            decimals: 0,
            thousands: true,
            suffix: String::new(),
        };
        assert_eq!(grouped.format(-0.2), "0");
        assert_eq!(grouped.format(-1200.0), "−1,200");
    }

    #[test]
    fn no_drawn_tick_reads_minus_zero() {
        // The sensitivity panels' axes run from a little below zero: plotters' tick at
        // zero comes out as -1e-17 or so.
        let mut spec = sample_spec();
        spec.y_range = Some((-0.0213, 0.4587));
        spec.y_ticks.decimals = 2;
        let svg = render_svg(&spec, 400, 300).expect("svg");
        assert!(!svg.contains("−0.00") && !svg.contains("-0.00"), "{svg}");
    }

    #[test]
    fn a_log_axis_is_labelled_at_whole_decades() {
        let mut spec = sample_spec();
        spec.y_log = true;
        spec.y_range = Some((0.1, 100.0));
        let svg = render_svg(&spec, 400, 300).expect("svg");
        for label in ["0.1", "1", "10", "100"] {
            assert!(
                svg.contains(&format!(">\n{label}\n</text>")),
                "{label}: {svg}"
            );
        }
        assert_eq!(TickFormat::default().format_log(0.5), "");
        assert_eq!(TickFormat::default().format_log(-2.0), "0.01");
    }

    #[test]
    fn empty_spec_is_an_error() {
        let spec = PlotSpec::new("empty", "x", "y");
        assert!(matches!(
            render_svg(&spec, 400, 300),
            Err(PlotError::Spec { .. })
        ));
    }
}
