//! The chart's figures: the render model's percentile bands, and every row's deciding
//! figure against its mass, as plot specs for the PDF, drawn by the shared
//! [`crate::output::plot`] module.

use crate::chart::model::{Chart, ChartRow, TemperatureBand, Verdict};
use crate::output::plot::{
    percentile_band_plot, ErrorPoint, LogLabels, Marker, PercentilePoint, PlotSpec, PointLabel,
    ReferenceLine, Rgb, Series, Shape, TickFormat, PALETTE,
};
use crate::output::wording;

/// One plot per [`TemperatureBand`] series: the 2.5–97.5 % band, the interquartile
/// band, the median, the extremes (dashed), and the exceedance limit as a reference
/// line. `font_size` is in canvas units. All plots share one y range so panels compare.
pub(crate) fn temperature_band_plots(doc: &Chart, font_size: f64) -> Vec<PlotSpec> {
    let limit = doc.exceedance_criterion.limit_mps;
    let y_max = doc
        .temperature_bands
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.spread.p100))
        .fold(limit, f64::max);
    let t: Vec<f64> = doc
        .temperature_bands
        .iter()
        .flat_map(|b| b.points.iter().map(|p| p.temperature_k))
        .collect();
    let t_lo = t.iter().copied().fold(f64::INFINITY, f64::min);
    let t_hi = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let pad = ((t_hi - t_lo) * 0.03).max(1.0);
    doc.temperature_bands
        .iter()
        .map(|band| {
            let mut spec = band_plot(band, limit, font_size);
            spec.y_range = Some((0.0, (y_max * 1.08).max(limit * 1.2)));
            if t_lo.is_finite() {
                spec.x_range = Some((t_lo - pad, t_hi + pad));
            }
            spec
        })
        .collect()
}

fn band_plot(band: &TemperatureBand, limit: f64, font_size: f64) -> PlotSpec {
    let points: Vec<PercentilePoint> = band
        .points
        .iter()
        .map(|p| PercentilePoint {
            x: p.temperature_k,
            spread: p.spread,
        })
        .collect();
    let mut spec = percentile_band_plot(
        &band.label,
        crate::output::plot::TEMPERATURE_AXIS,
        "Impact velocity, m/s",
        &points,
        font_size,
    );
    spec.x_ticks = TickFormat {
        decimals: 0,
        ..TickFormat::default()
    };
    spec.reference_lines = vec![ReferenceLine::limit(
        limit,
        format!("limit {limit} m/s"),
        false,
    )];
    spec
}

/// How one verdict's rows are drawn on the exceedance plot: the shape tells them
/// apart in grey scale, the colour on screen.
struct Look {
    verdict: Verdict,
    marker: Marker,
    color: Rgb,
    /// Marker radius, × the font size.
    size: f64,
}

/// PASS small blue circles, UNDECIDED black squares, FAIL large vermilion triangles.
const LOOKS: [Look; 3] = [
    Look {
        verdict: Verdict::Pass,
        marker: Marker::Circle,
        color: PALETTE[0],
        size: 0.22,
    },
    Look {
        verdict: Verdict::Undecided,
        marker: Marker::Square,
        color: PALETTE[6],
        size: 0.34,
    },
    Look {
        verdict: Verdict::Fail,
        marker: Marker::Triangle,
        color: PALETTE[1],
        size: 0.40,
    },
];

/// The shares drawn for one row: its deciding estimate and bounds in %, at the middle
/// of its mass range on a log axis (the geometric mean of its ends).
fn row_point(row: &ChartRow) -> Option<ErrorPoint> {
    let d = row.deciding?;
    Some(ErrorPoint {
        x: (row.range.from_kg * row.range.to_kg).sqrt(),
        y: d.fraction * 100.0,
        low: d.lower * 100.0,
        high: d.upper * 100.0,
    })
}

/// The 1-2-5 value at or below `v` (`up` false) or at or above it (`up` true).
fn one_two_five(v: f64, up: bool) -> f64 {
    let decade = 10f64.powf(v.log10().floor());
    let steps = [1.0, 2.0, 5.0, 10.0];
    if up {
        steps
            .iter()
            .map(|m| m * decade)
            .find(|&x| x >= v * (1.0 - 1e-9))
            .unwrap_or(10.0 * decade)
    } else {
        steps
            .iter()
            .rev()
            .map(|m| m * decade)
            .find(|&x| x <= v * (1.0 + 1e-9))
            .unwrap_or(decade)
    }
}

/// Every row against its mass, on log axes: one marker per row at the estimate of the
/// judgement that decided its verdict (at that judgement's temperature), the whisker
/// its sequential test's bounds, the criterion as a dashed line. Rows that do not pass
/// are drawn in their own shape (FAIL triangles, UNDECIDED squares) and labelled with
/// their row number. An estimate of zero sits on the bottom edge. `font_size` is in
/// canvas units.
pub(crate) fn exceedance_plot(doc: &Chart, font_size: f64) -> PlotSpec {
    let criterion = doc.exceedance_criterion;
    let max_pct = criterion.max_fraction * 100.0;
    let mut spec = PlotSpec::new(
        "",
        "Mass at the middle of the row, kg (log scale)",
        &format!(
            "Landings with Vi > {} m/s, % (log scale)",
            wording::quantity(criterion.limit_mps, 3)
        ),
    );
    spec.font_size = font_size;
    spec.x_log = true;
    spec.y_log = true;
    spec.log_labels = LogLabels::OneTwoFive;
    spec.x_ticks = TickFormat {
        decimals: 0,
        thousands: true,
        suffix: String::new(),
    };
    let rows: Vec<(&ChartRow, ErrorPoint)> = doc
        .rows
        .iter()
        .filter_map(|r| row_point(r).map(|p| (r, p)))
        .collect();
    // The axis starts below the lowest estimate (lower bounds far below it run to the
    // bottom edge) and ends above the highest upper bound.
    let positive = rows
        .iter()
        .map(|(_, p)| p.y)
        .filter(|v| *v > 0.0)
        .fold(max_pct / 10.0, f64::min);
    let bottom = one_two_five(positive.max(1e-4) * 0.8, false);
    let top = one_two_five(
        rows.iter()
            .map(|(_, p)| p.high)
            .fold(max_pct * 3.0, f64::max)
            * 1.15,
        true,
    )
    .min(100.0);
    spec.y_range = Some((bottom, top));
    let (lo, hi) = (doc.validation.min_mass_kg, doc.validation.max_mass_kg);
    if lo > 0.0 && hi > lo {
        spec.x_range = Some((lo / 1.05, hi * 1.05));
    }
    let mut markers = Vec::new();
    for look in &LOOKS {
        let points: Vec<ErrorPoint> = rows
            .iter()
            .filter(|(r, _)| r.verdict == look.verdict)
            .map(|(_, p)| ErrorPoint {
                y: p.y.max(bottom),
                ..*p
            })
            .collect();
        markers.extend(points.iter().map(|p| (p.x, p.y)));
        let label = match (look.verdict, points.len()) {
            (_, 0) => None,
            (Verdict::Pass, n) => Some(format!("PASS ({n})")),
            (v, n) => Some(format!("{} ({n}), labelled with the row number", v.label())),
        };
        spec.series.push(Series {
            label,
            color: look.color,
            shape: Shape::ErrorBars {
                points,
                marker: look.marker,
                size: font_size * look.size,
            },
        });
    }
    // The labels: FAIL rows first (they are the most), then UNDECIDED, each lightest first.
    let labels: Vec<PointLabel> = [Verdict::Fail, Verdict::Undecided]
        .iter()
        .flat_map(|v| rows.iter().filter(move |(r, _)| r.verdict == *v))
        .map(|(r, p)| PointLabel {
            x: p.x,
            y: p.y.max(bottom),
            text: r.row.to_string(),
        })
        .collect();
    spec.series.push(Series {
        label: None,
        color: Rgb(0, 0, 0),
        shape: Shape::Labels {
            labels,
            keep_clear: markers,
            clearance: font_size * 0.45,
        },
    });
    spec.reference_lines.push(ReferenceLine::limit(
        max_pct,
        format!(
            "criterion: {}",
            wording::criterion(criterion.limit_mps, criterion.max_fraction)
        ),
        true,
    ));
    spec
}
