//! The shape three studies share: impact-velocity percentiles and exceedance along
//! one abscissa (temperature, system minimum mass, or a swept parameter), one curve
//! per system or temperature. One report type draws them all: per curve, a band chart
//! of the percentiles and a chart of P(Vi > 3.0) and P(Vi > 3.5) with 95 % whiskers.

use serde::Serialize;

use super::{pct_ci, Budget, Limits, Report, Table, ViPoint};
use crate::data::Criterion;
use crate::plot::{
    percentile_band_plot, ErrorPoint, PercentilePoint, PlotSpec, ReferenceLine, Series, Shape,
    TickFormat, MARKERS, PALETTE,
};
use crate::table::Column;
use crate::wording::{self, decimal};

/// One point of a curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Abscissa (see [`CurveStudy::x_name`]).
    pub x: f64,
    /// Ambient temperature of the run, K.
    pub temperature_k: f64,
    /// Impact velocity statistics.
    #[serde(flatten)]
    pub vi: ViPoint,
}

/// One curve: a system, or one temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// Legend and panel title, e.g. "system I" or "233 K".
    pub label: String,
    /// Points in abscissa order.
    pub points: Vec<CurvePoint>,
}

/// Percentiles and exceedance along one abscissa.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveStudy {
    /// Study name (`temperature`, `min-mass`, `vary`).
    pub study: &'static str,
    /// What was run, in words.
    pub description: String,
    /// Name of the abscissa, with unit.
    pub x_name: String,
    /// Decimals to print the abscissa with.
    #[serde(skip)]
    pub x_decimals: usize,
    /// Master seed.
    pub seed: u64,
    /// Precision target on the 95 % interval of P(Vi > tail limit), percentage points.
    pub precision_pp: Option<f64>,
    /// Exceedance limits counted and the tail limit, m/s.
    pub limits: Limits,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Extra notes printed after the table.
    pub notes: Vec<String>,
    /// Acceptance criteria drawn on the exceedance panels (from the data; empty for none).
    pub criteria: Vec<Criterion>,
}

impl CurveStudy {
    /// A study of `curves` against the abscissa `x_name`, with the seed and precision
    /// of `budget`, no notes and no criteria.
    pub fn new(
        study: &'static str,
        description: String,
        x_name: String,
        x_decimals: usize,
        curves: Vec<Curve>,
        budget: &Budget,
    ) -> CurveStudy {
        CurveStudy {
            study,
            description,
            x_name,
            x_decimals,
            seed: budget.plan.seed,
            precision_pp: budget.precision_pp,
            limits: budget.limits.clone(),
            curves,
            notes: Vec::new(),
            criteria: Vec::new(),
        }
    }

    /// The same study with the acceptance `criteria` drawn on its exceedance panels.
    pub fn with_criteria(mut self, criteria: &[Criterion]) -> CurveStudy {
        self.criteria = criteria.to_vec();
        self
    }

    fn points(&self) -> impl Iterator<Item = (&Curve, &CurvePoint)> {
        self.curves
            .iter()
            .flat_map(|c| c.points.iter().map(move |p| (c, p)))
    }

    fn band_panel(&self, c: &Curve, y_max: f64) -> PlotSpec {
        let pts: Vec<PercentilePoint> = c
            .points
            .iter()
            .map(|p| PercentilePoint {
                x: p.x,
                spread: p.vi.spread,
            })
            .collect();
        let mut spec = percentile_band_plot(
            &format!("Impact velocity — {}", c.label),
            &self.x_name,
            "Impact velocity Vi, m/s",
            &pts,
            13.0,
        );
        spec.x_ticks = ticks(self.x_decimals);
        let y_min = pts.iter().map(|p| p.spread.p0).fold(0.0, f64::min);
        spec.y_range = Some((y_min, y_max));
        let tail = self.limits.tail();
        spec.reference_lines = vec![ReferenceLine::limit(
            tail,
            format!("limit {tail} m/s"),
            false,
        )];
        spec
    }

    fn exceedance_panel(&self, c: &Curve) -> PlotSpec {
        let mut spec = PlotSpec::new(
            &format!("Landings above the limits — {}", c.label),
            &self.x_name,
            "P(Vi > limit), % (95 % interval)",
        );
        spec.font_size = 13.0;
        spec.x_ticks = ticks(self.x_decimals);
        spec.y_ticks = TickFormat {
            decimals: 1,
            ..TickFormat::default()
        };
        for (k, &limit) in self.limits.all.iter().enumerate() {
            let points: Vec<ErrorPoint> = c
                .points
                .iter()
                .filter_map(|p| p.vi.above(limit).map(|e| (p.x, e)))
                .map(|(x, e)| ErrorPoint {
                    x,
                    y: 100.0 * e.fraction,
                    low: 100.0 * e.ci95[0],
                    high: 100.0 * e.ci95[1],
                })
                .collect();
            let color = PALETTE[(k + 1) % PALETTE.len()];
            spec.series.push(Series {
                label: None,
                color,
                shape: Shape::Line {
                    points: points.iter().map(|p| (p.x, p.y)).collect(),
                    width: 1.5,
                    dashed: false,
                },
            });
            spec.series.push(Series {
                label: Some(format!("Vi > {limit:.1} m/s")),
                color,
                shape: Shape::ErrorBars {
                    points,
                    marker: MARKERS[k % MARKERS.len()],
                    size: 4.0,
                },
            });
        }
        let top = self
            .points()
            .filter_map(|(_, p)| p.vi.exceedance.first().map(|e| 100.0 * e.ci95[1]))
            .fold(1.0, f64::max);
        let top = self
            .criteria
            .iter()
            .map(|c| 100.0 * c.max_fraction)
            .fold(top, f64::max);
        spec.y_range = Some((0.0, top * 1.1));
        for k in &self.criteria {
            spec.reference_lines.push(ReferenceLine::limit(
                100.0 * k.max_fraction,
                format!(
                    "criterion: {}",
                    wording::criterion(k.limit_mps, k.max_fraction)
                ),
                true,
            ));
        }
        spec
    }
}

fn ticks(decimals: usize) -> TickFormat {
    TickFormat {
        decimals,
        ..TickFormat::default()
    }
}

impl Report for CurveStudy {
    fn heading(&self) -> Vec<String> {
        let cases: Vec<u64> = self.points().map(|(_, p)| p.vi.cases).collect();
        let (lo, hi) = (
            cases.iter().min().copied().unwrap_or(0),
            cases.iter().max().copied().unwrap_or(0),
        );
        let per_run = if lo == hi {
            format!("{lo} cases per run")
        } else {
            format!("{lo}–{hi} cases per run")
        };
        let precision = self.precision_pp.map_or(String::new(), |p| {
            format!(
                ", doubled until the 95 % interval of P(Vi > {}) is under {p} pp",
                self.limits.tail()
            )
        });
        vec![
            format!("study {}: {}", self.study, self.description),
            format!("{per_run} (seed {}){precision}.", self.seed),
            "Vi in m/s; ± is the standard error of the mean; P(Vi > limit) in % with its 95 % Wilson interval.".into(),
        ]
    }

    fn table(&self) -> Table {
        // When the abscissa is the temperature, the "T K" column would repeat it.
        let x_is_t = self.points().all(|(_, p)| p.x == p.temperature_k);
        let mut t = Table::new(&[
            "curve",
            &self.x_name,
            "T K",
            "cases",
            "mean ± se",
            "min",
            "p2.5",
            "p25",
            "p50",
            "p75",
            "p97.5",
            "max",
        ]);
        t.columns.extend(
            self.limits
                .all
                .iter()
                .map(|l| Column::right(format!("P(Vi>{l:.1}) %"))),
        );
        if x_is_t {
            t.columns.remove(2);
        }
        for (c, p) in self.points() {
            let v = &p.vi;
            let mut row = vec![
                c.label.clone(),
                decimal(p.x, self.x_decimals),
                decimal(p.temperature_k, 0),
                v.cases.to_string(),
                format!("{:.3} ± {:.4}", v.mean, v.mean_se),
            ];
            if x_is_t {
                row.remove(2);
            }
            row.extend(v.spread.values().iter().map(|&x| decimal(x, 3)));
            row.extend(
                self.limits
                    .all
                    .iter()
                    .map(|&l| v.above(l).map_or("—".to_string(), pct_ci)),
            );
            t.rows.push(row);
        }
        t
    }

    fn notes(&self) -> Vec<String> {
        let mut notes = self.notes.clone();
        if let Some(p) = self.precision_pp {
            notes.extend(
                self.points()
                    .filter(|(_, pt)| pt.vi.tail_width_pp(self.limits.tail()) > p)
                    .map(|(c, pt)| {
                        format!(
                            "{} at {}: precision {p} pp not reached at the case cap ({} cases, interval {:.3} pp wide)",
                            c.label,
                            decimal(pt.x, self.x_decimals),
                            pt.vi.cases,
                            pt.vi.tail_width_pp(self.limits.tail())
                        )
                    }),
            );
        }
        notes
    }

    fn plots(&self) -> Vec<PlotSpec> {
        let y_max = self
            .points()
            .map(|(_, p)| p.vi.spread.p100)
            .fold(self.limits.tail(), f64::max)
            * 1.08;
        self.curves
            .iter()
            .flat_map(|c| [self.band_panel(c, y_max), self.exceedance_panel(c)])
            .collect()
    }

    fn plot_columns(&self) -> u32 {
        2
    }
}
