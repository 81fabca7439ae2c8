//! The chart's figures: the render model's percentile bands and exceedance points as
//! plot specs for the PDF, drawn by the shared [`crate::output::plot`] module.

use std::collections::BTreeMap;

use crate::chart::model::{Chart, ExceedancePoint, TemperatureBand};
use crate::output::plot::{
    percentile_band_plot, ErrorPoint, PercentilePoint, PlotSpec, ReferenceLine, Series, Shape,
    TickFormat, MARKERS, PALETTE,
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

/// Exceedance against mid-row mass, one series per temperature (colour and marker),
/// with the judgements' bounds as whiskers and the criterion as a reference line. `y_max_percent` caps the
/// y axis (points above are clipped, whiskers run to the top edge); `None` fits all.
pub(crate) fn exceedance_plot(
    doc: &Chart,
    title: &str,
    y_max_percent: Option<f64>,
    font_size: f64,
) -> PlotSpec {
    let criterion = doc.exceedance_criterion;
    let mut spec = PlotSpec::new(
        title,
        "Mid-row mass, kg",
        &format!("Landings with Vi > {} m/s, %", criterion.limit_mps),
    );
    spec.font_size = font_size;
    spec.x_ticks = TickFormat {
        decimals: 0,
        thousands: true,
        suffix: String::new(),
    };
    spec.y_ticks = TickFormat {
        decimals: if y_max_percent.is_some_and(|m| m <= 10.0) {
            1
        } else {
            0
        },
        ..TickFormat::default()
    };
    let by_t = group_by_temperature(&doc.exceedance);
    let masses: Vec<f64> = doc.exceedance.iter().map(|p| p.mid_mass_kg).collect();
    let m_lo = masses.iter().copied().fold(f64::INFINITY, f64::min);
    let m_hi = masses.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Spread the temperatures a little sideways so whiskers do not hide each other.
    let dodge = if m_hi > m_lo {
        (m_hi - m_lo) * 0.0025
    } else {
        0.0
    };
    let n = by_t.len() as f64;
    for (i, (t_key, points)) in by_t.iter().enumerate() {
        let offset = (i as f64 - (n - 1.0) / 2.0) * dodge;
        let t = *t_key as f64 / 10.0;
        spec.series.push(Series {
            label: Some(format!("{t:.0} K ({:+.0} °C)", t - 273.15).replace('-', "−")),
            color: PALETTE[i % PALETTE.len()],
            shape: Shape::ErrorBars {
                points: points
                    .iter()
                    .map(|p| ErrorPoint {
                        x: p.mid_mass_kg + offset,
                        y: p.fraction * 100.0,
                        low: p.ci_low * 100.0,
                        high: p.ci_high * 100.0,
                    })
                    .collect(),
                marker: MARKERS[i % MARKERS.len()],
                size: font_size * 0.28,
            },
        });
    }
    let max_pct = criterion.max_fraction * 100.0;
    spec.reference_lines.push(ReferenceLine::limit(
        max_pct,
        format!(
            "criterion: {}",
            wording::criterion(criterion.limit_mps, criterion.max_fraction)
        ),
        true,
    ));
    if let Some(top) = y_max_percent {
        spec.y_range = Some((0.0, top));
    } else {
        let top = doc
            .exceedance
            .iter()
            .map(|p| p.ci_high * 100.0)
            .fold(max_pct * 1.5, f64::max);
        spec.y_range = Some((0.0, top * 1.05));
    }
    if m_lo.is_finite() {
        let pad = ((m_hi - m_lo) * 0.03).max(10.0);
        spec.x_range = Some((m_lo - pad, m_hi + pad));
    }
    spec
}

/// Exceedance points grouped by temperature (keyed in tenths of a kelvin), coldest first.
fn group_by_temperature(points: &[ExceedancePoint]) -> BTreeMap<i64, Vec<ExceedancePoint>> {
    let mut map: BTreeMap<i64, Vec<ExceedancePoint>> = BTreeMap::new();
    for p in points {
        let key = (p.temperature_k * 10.0).round() as i64;
        map.entry(key).or_default().push(*p);
    }
    map
}
