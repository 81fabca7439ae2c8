//! What a plot is: the spec any command builds (series, shapes, reference lines, tick
//! formats, colours and markers) and its errors.

use super::*;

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
    pub(super) fn plotters(self) -> RGBColor {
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

/// A text label for the data point at (`x`, `y`), such as a row number.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLabel {
    /// Position of the point it names, data units.
    pub x: f64,
    /// Height of the point it names, data units.
    pub y: f64,
    /// The label.
    pub text: String,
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
    /// Bold labels beside the points they name, each placed where it covers no other
    /// label, no point it is asked to keep clear of and nothing outside the plot: to
    /// the right of its point, else left, above, below or on a diagonal, a little
    /// farther out when all those are taken. A label that finds no such place is left
    /// out (name the points in a caption too). Drawn in the series' colour; not in the
    /// legend.
    Labels {
        /// The labels, placed in this order (the most important first).
        labels: Vec<PointLabel>,
        /// Points a label must not cover (the markers of the plot), data units.
        keep_clear: Vec<(f64, f64)>,
        /// Radius kept clear around each point and each labelled point, canvas units.
        clearance: f64,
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
    /// Group thousands with commas (1,234): on by default, as every number a person
    /// reads is.
    pub thousands: bool,
    /// Appended to every tick label, e.g. " %".
    pub suffix: String,
}

impl Default for TickFormat {
    fn default() -> Self {
        Self {
            decimals: 1,
            thousands: true,
            suffix: String::new(),
        }
    }
}

/// Where a logarithmic axis is labelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LogLabels {
    /// At whole decades (0.1, 1, 10), with plotters' grid between.
    #[default]
    Decades,
    /// At 1, 2 and 5 of every decade (1,000, 2,000, 5,000, 10,000), with light grid
    /// lines at every whole multiple between: for an axis of under three decades, such
    /// as a mass range.
    OneTwoFive,
}

impl TickFormat {
    /// The label of a tick at `log10(value)` = `v` on an axis labelled at 1, 2 and 5
    /// of each decade: the value with as many decimals as it needs, thousands grouped
    /// when the format says (`0.2`, `0.05`, `2,000`).
    pub(super) fn format_log_value(&self, v: f64) -> String {
        let x = 10f64.powf(v);
        let decimals = (-(x.log10() + 1e-9).floor()).max(0.0) as usize;
        format!("{}{}", self.number(x, decimals), self.suffix)
    }

    /// `v` with `decimals` digits, thousands grouped when the format says.
    fn number(&self, v: f64, decimals: usize) -> String {
        if self.thousands {
            thousands(v, decimals)
        } else {
            format!("{v:.decimals$}")
        }
    }

    pub(super) fn format(&self, v: f64) -> String {
        let text = self.number(v, self.decimals);
        // A tick a rounding error below zero ("-0.00") is zero.
        let text = match text.strip_prefix('-') {
            Some(rest) if rest.bytes().all(|b| matches!(b, b'0' | b'.' | b',')) => rest,
            _ => &text,
        };
        format!("{}{}", text.replace('-', "−"), self.suffix)
    }

    /// The label of a tick at `log10(value)` = `v` on a log axis: the value at whole
    /// decades (0.1, 1, 10), nothing between them.
    pub(super) fn format_log(&self, v: f64) -> String {
        let k = v.round();
        if (v - k).abs() > 1e-6 {
            return String::new();
        }
        let decimals = if k < 0.0 { (-k) as usize } else { 0 };
        format!("{}{}", self.number(10f64.powf(k), decimals), self.suffix)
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
    /// A logarithmic x axis (a range of masses from 900 to 25,000 kg); [`PlotSpec::x_range`]
    /// in data units, both ends above zero.
    pub x_log: bool,
    /// Where a logarithmic axis is labelled.
    pub log_labels: LogLabels,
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
            x_log: false,
            log_labels: LogLabels::Decades,
            x_ticks: TickFormat::default(),
            y_ticks: TickFormat::default(),
            font_size: 10.0,
            series: Vec::new(),
            reference_lines: Vec::new(),
            x_categories: Vec::new(),
        }
    }

    /// The label of x tick `v`: a category name at a whole index, or the number.
    pub(super) fn x_tick(&self, v: f64) -> String {
        if self.x_log {
            return match self.log_labels {
                LogLabels::Decades => self.x_ticks.format_log(v),
                LogLabels::OneTwoFive => self.x_ticks.format_log_value(v),
            };
        }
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

    /// The label of y tick `v`.
    pub(super) fn y_tick(&self, v: f64) -> String {
        match (self.y_log, self.log_labels) {
            (false, _) => self.y_ticks.format(v),
            (true, LogLabels::Decades) => self.y_ticks.format_log(v),
            (true, LogLabels::OneTwoFive) => self.y_ticks.format_log_value(v),
        }
    }

    pub(super) fn spec_error(&self, message: impl Into<String>) -> PlotError {
        PlotError::Spec {
            title: self.title.clone(),
            message: message.into(),
        }
    }

    pub(super) fn draw_error(&self, e: impl std::fmt::Display) -> PlotError {
        PlotError::Draw {
            title: self.title.clone(),
            message: e.to_string(),
        }
    }
}
