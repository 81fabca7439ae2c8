//! Drawing a spec with plotters: ranges, the legend, series, whiskers, markers and
//! swatches.

use super::*;

/// The spec as drawn: on a log axis every value along it is replaced by its base-10
/// logarithm (−∞ for zero or less, which the clipping leaves out), and the axis is
/// drawn in those units with [`TickFormat::format_log`] (or, with
/// [`LogLabels::OneTwoFive`], [`TickFormat::format_log_value`]) labels. Bars keep their
/// width in the drawn units.
pub(super) fn drawn_heights(spec: &PlotSpec) -> std::borrow::Cow<'_, PlotSpec> {
    if !spec.y_log && !spec.x_log {
        return std::borrow::Cow::Borrowed(spec);
    }
    let log = |v: f64| {
        if v > 0.0 {
            v.log10()
        } else {
            f64::NEG_INFINITY
        }
    };
    let ly = |y: f64| if spec.y_log { log(y) } else { y };
    let lx = |x: f64| if spec.x_log { log(x) } else { x };
    let mut out = spec.clone();
    for s in &mut out.series {
        match &mut s.shape {
            Shape::Line { points, .. } | Shape::Points { points, .. } => {
                points.iter_mut().for_each(|p| *p = (lx(p.0), ly(p.1)));
            }
            Shape::Band { points, .. } => points.iter_mut().for_each(|p| {
                *p = (lx(p.0), ly(p.1), ly(p.2));
            }),
            Shape::Bars { bars } => bars.iter_mut().for_each(|b| {
                b.0 = lx(b.0);
                b.2 = ly(b.2);
            }),
            Shape::ErrorBars { points, .. } => points.iter_mut().for_each(|p| {
                p.x = lx(p.x);
                p.y = ly(p.y);
                p.low = ly(p.low);
                p.high = ly(p.high);
            }),
            Shape::Labels {
                labels, keep_clear, ..
            } => {
                labels.iter_mut().for_each(|l| {
                    l.x = lx(l.x);
                    l.y = ly(l.y);
                });
                keep_clear.iter_mut().for_each(|p| *p = (lx(p.0), ly(p.1)));
            }
        }
    }
    out.reference_lines.iter_mut().for_each(|r| r.y = ly(r.y));
    out.y_range = spec.y_range.map(|(lo, hi)| (ly(lo), ly(hi)));
    out.x_range = spec.x_range.map(|(lo, hi)| (lx(lo), lx(hi)));
    std::borrow::Cow::Owned(out)
}

/// A linear axis over `range` whose labelled ticks and light grid lines are given
/// (plotters' own `WithKeyPoints` does not take a label formatter).
pub(super) struct Ticked {
    inner: plotters::coord::types::RangedCoordf64,
    labelled: Vec<f64>,
    light: Vec<f64>,
}

impl Ticked {
    /// `range` ticked at 1, 2 and 5 of each decade of its log units ([`one_two_five`]).
    fn one_two_five(range: Range) -> Self {
        let (labelled, light) = one_two_five(range);
        Self {
            inner: (range.0..range.1).into(),
            labelled,
            light,
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.labelled.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Ticks of a log axis over `range` (in log units) at 1, 2 and 5 of each decade, and
/// light grid lines at every whole multiple: (labelled, light).
pub(super) fn one_two_five(range: Range) -> (Vec<f64>, Vec<f64>) {
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    let inside = |v: f64| v >= range.0 - 1e-9 && v <= range.1 + 1e-9;
    for decade in (range.0.floor() as i32)..=(range.1.ceil() as i32) {
        for m in 1..=9 {
            let v = f64::from(m).log10() + f64::from(decade);
            if inside(v) {
                light.push(v);
                if matches!(m, 1 | 2 | 5) {
                    bold.push(v);
                }
            }
        }
    }
    (bold, light)
}

/// Registers DejaVu Sans (regular and bold) with plotters once per process.
pub(super) fn register_fonts() -> Result<(), PlotError> {
    // Whether both faces registered, decided by the first call.
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let registered = *REGISTERED.get_or_init(|| {
        let regular = dejavu::sans::regular();
        let bold = dejavu::sans::bold();
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, regular)
            .and_then(|()| plotters::style::register_font(FONT_FAMILY, FontStyle::Bold, bold))
            .is_ok()
    });
    if registered {
        Ok(())
    } else {
        Err(PlotError::Raster(
            "DejaVu Sans could not be registered with plotters".into(),
        ))
    }
}

pub(super) fn text_style(size: f64, bold: bool) -> TextStyle<'static> {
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

pub(super) type Range = (f64, f64);

/// The x and y ranges: given, or fitted to the data with 4 % padding.
pub(super) fn ranges(spec: &PlotSpec) -> Result<(Range, Range), PlotError> {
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

pub(super) fn collect_extent(shape: &Shape, xs: &mut Vec<f64>, ys: &mut Vec<f64>) {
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
        Shape::Labels { labels, .. } => {
            xs.extend(labels.iter().map(|l| l.x));
            ys.extend(labels.iter().map(|l| l.y));
        }
    }
}

/// Where legend items start, in font sizes from the canvas's left edge.
const LEGEND_INDENT: f64 = 5.2;

/// The legend's rows for `spec` with `width` canvas units for its items: (series index,
/// offset) of each item.
pub(super) fn legend_rows(spec: &PlotSpec, width: f64) -> Vec<Vec<(usize, f64)>> {
    let char_w = spec.font_size * 0.6;
    let swatch = spec.font_size * 2.6;
    // The space after an item, before the next one on its row.
    let gap = spec.font_size * 1.5;
    let mut rows: Vec<Vec<(usize, f64)>> = Vec::new();
    let mut used = 0.0;
    for (i, s) in spec.series.iter().enumerate() {
        let Some(label) = &s.label else { continue };
        let item_w = swatch + label.chars().count() as f64 * char_w + gap;
        if rows.is_empty() || used + item_w - gap > width {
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

pub(super) fn draw<DB: DrawingBackend>(
    spec: &PlotSpec,
    root: &DrawingArea<DB, Shift>,
    x_range: Range,
    y_range: Range,
) -> Result<(), PlotError> {
    let (w, h) = root.dim_in_pixel();
    let fs = spec.font_size;
    let with_lines = spec_with_reference_series(spec, x_range);
    let spec = &with_lines;
    // Legend items start 5.2 font sizes in (under the plot, past the y labels) and
    // keep one clear of the right edge.
    let legend = legend_rows(spec, f64::from(w) - (LEGEND_INDENT + 1.0) * fs);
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
    // A log axis labelled at 1, 2 and 5 of each decade gets its own key points; any
    // other axis keeps plotters' own.
    let ticked = |log: bool| log && spec.log_labels == LogLabels::OneTwoFive;
    let (xs, ys) = (x_range.0..x_range.1, y_range.0..y_range.1);
    let err = |e| spec.draw_error(e);
    match (ticked(spec.x_log), ticked(spec.y_log)) {
        (false, false) => plot(
            spec,
            builder.build_cartesian_2d(xs, ys).map_err(err)?,
            x_range,
            y_range,
        )?,
        (true, false) => plot(
            spec,
            builder
                .build_cartesian_2d(Ticked::one_two_five(x_range), ys)
                .map_err(err)?,
            x_range,
            y_range,
        )?,
        (false, true) => plot(
            spec,
            builder
                .build_cartesian_2d(xs, Ticked::one_two_five(y_range))
                .map_err(err)?,
            x_range,
            y_range,
        )?,
        (true, true) => plot(
            spec,
            builder
                .build_cartesian_2d(Ticked::one_two_five(x_range), Ticked::one_two_five(y_range))
                .map_err(err)?,
            x_range,
            y_range,
        )?,
    }
    draw_legend(spec, &legend_area, &legend)
}

/// The mesh and the series on a chart whose axes are `X` and `Y`.
fn plot<DB, X, Y>(
    spec: &PlotSpec,
    mut chart: Chart<'_, DB, X, Y>,
    x_range: Range,
    y_range: Range,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let fs = spec.font_size;
    let x_fmt = |v: &f64| spec.x_tick(*v);
    let y_fmt = |v: &f64| spec.y_tick(*v);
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
    Ok(())
}

pub(super) type Chart<'a, DB, X, Y> =
    plotters::chart::ChartContext<'a, DB, plotters::coord::cartesian::Cartesian2d<X, Y>>;

/// The visible data window; shapes are clipped to it before drawing.
pub(super) struct Clip {
    pub(super) x: Range,
    pub(super) y: Range,
}

impl Clip {
    pub(super) fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x.0 && x <= self.x.1 && y >= self.y.0 && y <= self.y.1
    }

    pub(super) fn clamp_y(&self, y: f64) -> f64 {
        y.clamp(self.y.0, self.y.1)
    }
}

pub(super) fn style(color: Rgb, width: f64) -> ShapeStyle {
    ShapeStyle {
        color: color.plotters().into(),
        filled: false,
        stroke_width: width.round().max(1.0) as u32,
    }
}

pub(super) fn draw_series<DB, X, Y>(
    spec: &PlotSpec,
    chart: &mut Chart<'_, DB, X, Y>,
    s: &Series,
    clip: &Clip,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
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
        Shape::Labels {
            labels,
            keep_clear,
            clearance,
        } => {
            draw_labels(spec, chart, s.color, labels, keep_clear, *clearance, clip).map_err(err)?
        }
    }
    Ok(())
}

/// A box in backend pixels: left, top, right, bottom.
type PixelBox = (i32, i32, i32, i32);

fn overlaps(a: PixelBox, b: PixelBox) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Places and draws `labels` (see [`Shape::Labels`]).
fn draw_labels<DB, X, Y>(
    spec: &PlotSpec,
    chart: &mut Chart<'_, DB, X, Y>,
    color: Rgb,
    labels: &[PointLabel],
    keep_clear: &[(f64, f64)],
    clearance: f64,
    clip: &Clip,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let fs = spec.font_size;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let r = clearance.round().max(1.0) as i32;
    let around = |(x, y): (i32, i32)| (x - r, y - r, x + r, y + r);
    let visible = |l: &PointLabel| clip.contains(l.x, l.y);
    let anchors: Vec<(i32, i32)> = labels
        .iter()
        .filter(|l| visible(l))
        .map(|l| chart.backend_coord(&(l.x, l.y)))
        .collect();
    let markers: Vec<PixelBox> = keep_clear
        .iter()
        .filter(|p| clip.contains(p.0, p.1))
        .map(|p| around(chart.backend_coord(p)))
        .collect();
    // Labelled points are kept clear always; other markers where a place allows.
    let must: Vec<PixelBox> = anchors.iter().map(|&a| around(a)).collect();
    let mut placed: Vec<PixelBox> = Vec::new();
    let rgb = color.plotters();
    let style = text_style(fs, true)
        .color(&rgb)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Top,
        ));
    for (label, &(ax, ay)) in labels.iter().filter(|l| visible(l)).zip(&anchors) {
        let w = (label.text.chars().count() as f64 * fs * 0.66).ceil() as i32;
        let h = (fs * 1.05).ceil() as i32;
        let fits = |b: PixelBox, strict: bool| {
            b.0 >= xr.start
                && b.2 <= xr.end
                && b.1 >= yr.start
                && b.3 <= yr.end
                && !placed.iter().any(|&p| overlaps(b, p))
                && !must.iter().any(|&m| overlaps(b, m))
                && (!strict || !markers.iter().any(|&m| overlaps(b, m)))
        };
        let mut chosen = None;
        'search: for strict in [true, false] {
            for reach in [1.0, 2.2] {
                let d = ((f64::from(r) + fs * 0.3) * reach).round() as i32;
                // Top-left corners: right, left, above, below, then the diagonals.
                for (dx, dy) in [
                    (d, -h / 2),
                    (-d - w, -h / 2),
                    (-w / 2, -d - h),
                    (-w / 2, d),
                    (d, -d - h),
                    (d, d),
                    (-d - w, -d - h),
                    (-d - w, d),
                ] {
                    let b = (ax + dx, ay + dy, ax + dx + w, ay + dy + h);
                    if fits(b, strict) {
                        chosen = Some((dx, dy, b));
                        break 'search;
                    }
                }
            }
        }
        let Some((dx, dy, b)) = chosen else { continue };
        placed.push(b);
        let element = EmptyElement::at((label.x, label.y))
            + Text::new(label.text.clone(), (dx, dy), style.clone());
        chart.draw_series(std::iter::once(element))?;
    }
    Ok(())
}

pub(super) type DrawResult<DB> =
    Result<(), plotters::drawing::DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

pub(super) fn draw_whisker<DB, X, Y>(
    chart: &mut Chart<'_, DB, X, Y>,
    p: &ErrorPoint,
    color: Rgb,
    size: f64,
    clip: &Clip,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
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

pub(super) fn draw_marker<DB, X, Y>(
    chart: &mut Chart<'_, DB, X, Y>,
    at: (f64, f64),
    marker: Marker,
    size: f64,
    color: Rgb,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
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
pub(super) fn spec_with_reference_series(spec: &PlotSpec, x_range: Range) -> PlotSpec {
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

pub(super) fn draw_legend<DB: DrawingBackend>(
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
            let x0 = (fs * LEGEND_INDENT + x) as i32;
            draw_swatch(area, s, x0, cy, fs).map_err(err)?;
            let label = s.label.clone().unwrap_or_default();
            let text_x = x0 + (fs * 2.6) as i32;
            area.draw(&Text::new(label, (text_x, cy), label_style.clone()))
                .map_err(err)?;
        }
    }
    Ok(())
}

pub(super) fn draw_swatch<DB: DrawingBackend>(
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
        // Labels name points; they have no legend entry of their own.
        Shape::Labels { .. } => Ok(()),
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
