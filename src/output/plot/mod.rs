//! Plots that the chart and the studies share: a small, reusable description of a 2-D
//! chart ([`PlotSpec`]) drawn with plotters to SVG, and rasterised with resvg to PNG or
//! RGB pixels.
//!
//! Any command can build a [`PlotSpec`] (lines, points, shaded bands, bars, error
//! bars, horizontal reference lines) and call [`render_svg`] or [`render_png`];
//! [`percentile_band_plot`] is the percentile band that the chart's figures
//! (`render::figures`) and the studies both draw. This module knows no chart or study
//! type: they build specs, it draws them.
//!
//! Text is drawn in DejaVu Sans, registered with plotters under the family name
//! [`FONT_FAMILY`] and loaded into resvg's font database, so no system font is ever
//! needed and no label is silently dropped: rasterising fails if any text run finds no
//! glyphs. Sizes are in canvas units (pixels of the SVG); plotters' own text-size
//! convention (it writes `size / 1.24`) is compensated here, so `font_size: 10.0`
//! means 10-unit text in the SVG.

use std::sync::{Arc, OnceLock};

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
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

/// The most memory one raster figure may take: 1 GiB. A figure of `w × h` pixels
/// takes [`RASTER_BYTES_PER_PIXEL`] bytes per pixel while it is rasterised (the RGBA
/// pixmap and its RGB copy), so at most [`MAX_RASTER_PIXELS`] pixels (about
/// 12,000 × 12,800). The chart's layout is checked against it before any Monte Carlo
/// runs; [`rasterize`] refuses a larger figure rather than allocate it.
pub const RASTER_BUDGET_BYTES: u64 = 1 << 30;

/// Bytes per pixel while a figure is rasterised: 4 of RGBA, 3 of the RGB copy.
pub const RASTER_BYTES_PER_PIXEL: u64 = 7;

/// The largest figure, in pixels, within [`RASTER_BUDGET_BYTES`].
pub const MAX_RASTER_PIXELS: u64 = RASTER_BUDGET_BYTES / RASTER_BYTES_PER_PIXEL;

/// plotters writes `font-size = size / 1.24` into SVG; we multiply back.
const PLOTTERS_TEXT_SCALE: f64 = 1.24;

mod band;
mod draw;
mod raster;
mod spec;

pub use band::{percentile_band_plot, PercentilePoint};
use draw::{draw, drawn_heights, ranges, register_fonts};
pub use raster::rasterize;
pub use spec::{
    ErrorPoint, LogLabels, Marker, PlotError, PlotSpec, PointLabel, ReferenceLine, Rgb, Series,
    Shape, TickFormat, MARKERS, PALETTE,
};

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
        assert_eq!(TickFormat::default().format_log(4.0), "10,000");
        assert_eq!(TickFormat::default().format(2700.0), "2,700.0");
    }

    /// The `(x, y)` of each text element of an SVG whose text is `text`.
    fn texts_at(svg: &str, text: &str) -> Vec<(f64, f64)> {
        let needle = format!(">\n{text}\n</text>");
        svg.match_indices(&needle)
            .map(|(end, _)| {
                let start = svg[..end].rfind("<text").expect("text element");
                let attrs = &svg[start..end];
                let num = |key: &str| -> f64 {
                    let v = attrs.split(key).nth(1).expect("attribute");
                    v[..v.find('"').expect("quote")].parse().expect("number")
                };
                (num(" x=\""), num(" y=\""))
            })
            .collect()
    }

    #[test]
    fn a_log_axis_labelled_one_two_five_names_masses_readers_use() {
        // A mass axis from 900 to 25,000 kg: a label at 1, 2 and 5 of each decade, so
        // a reader finds 2,000 kg without counting grid lines.
        let mut spec = PlotSpec::new("", "mass, kg", "share, %");
        spec.x_log = true;
        spec.y_log = true;
        spec.log_labels = LogLabels::OneTwoFive;
        spec.x_ticks = TickFormat {
            decimals: 0,
            thousands: true,
            suffix: String::new(),
        };
        spec.x_range = Some((850.0, 26_000.0));
        spec.y_range = Some((0.05, 20.0));
        spec.series.push(Series {
            label: None,
            color: PALETTE[0],
            shape: Shape::Points {
                points: vec![(1000.0, 0.5), (20_000.0, 5.0)],
                marker: Marker::Circle,
                size: 3.0,
            },
        });
        let svg = render_svg(&spec, 600, 400).expect("svg");
        for label in [
            "1,000", "2,000", "5,000", "10,000", "20,000", "0.05", "0.1", "0.2", "0.5", "1", "2",
            "5", "10", "20",
        ] {
            assert_eq!(texts_at(&svg, label).len(), 1, "{label}: {svg}");
        }
        // Nothing between: no 3,000 or 0.3 label.
        assert!(texts_at(&svg, "3,000").is_empty() && texts_at(&svg, "0.3").is_empty());
    }

    #[test]
    fn labels_name_their_points_without_covering_each_other() {
        // Three labelled points close together and one far away: every label is
        // printed once, none on another, each near its point.
        let mut spec = PlotSpec::new("", "x", "y");
        spec.x_range = Some((0.0, 10.0));
        spec.y_range = Some((0.0, 10.0));
        let at = [(5.0, 5.0), (5.1, 5.0), (5.0, 5.15), (9.0, 1.0)];
        let labels: Vec<PointLabel> = at
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| PointLabel {
                x,
                y,
                text: format!("{}", 11 + i),
            })
            .collect();
        spec.series.push(Series {
            label: None,
            color: Rgb(0, 0, 0),
            shape: Shape::Labels {
                labels,
                keep_clear: at.to_vec(),
                clearance: 4.0,
            },
        });
        let svg = render_svg(&spec, 400, 300).expect("svg");
        let placed: Vec<(f64, f64)> = (11..15)
            .map(|n| {
                let found = texts_at(&svg, &n.to_string());
                assert_eq!(found.len(), 1, "label {n}: {svg}");
                found[0]
            })
            .collect();
        // Labels two characters wide at 10 units: boxes of about 13 × 10 must not meet.
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[i + 1..] {
                let apart = (a.0 - b.0).abs() >= 13.0 || (a.1 - b.1).abs() >= 10.0;
                assert!(apart, "labels at {a:?} and {b:?} overlap: {svg}");
            }
        }
    }

    #[test]
    fn a_label_with_no_room_is_left_out_not_drawn_over_another() {
        // Labels for one point, far more than fit around it: those printed never meet.
        let mut spec = PlotSpec::new("", "x", "y");
        spec.x_range = Some((0.0, 1.0));
        spec.y_range = Some((0.0, 1.0));
        let labels: Vec<PointLabel> = (0..40)
            .map(|i| PointLabel {
                x: 0.5,
                y: 0.5,
                text: format!("{}", 100 + i),
            })
            .collect();
        spec.series.push(Series {
            label: None,
            color: Rgb(0, 0, 0),
            shape: Shape::Labels {
                labels,
                keep_clear: Vec::new(),
                clearance: 3.0,
            },
        });
        let svg = render_svg(&spec, 300, 200).expect("svg");
        let placed: Vec<(f64, f64)> = (100..140)
            .flat_map(|n| texts_at(&svg, &n.to_string()))
            .collect();
        assert!(
            !placed.is_empty() && placed.len() < 40,
            "{} placed",
            placed.len()
        );
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[i + 1..] {
                assert!(
                    (a.0 - b.0).abs() >= 19.0 || (a.1 - b.1).abs() >= 10.0,
                    "{a:?} {b:?}"
                );
            }
        }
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
