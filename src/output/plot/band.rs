//! The percentile band that the chart's figures and the studies share.

use super::*;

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
