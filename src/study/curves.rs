//! The shape three studies share: impact-velocity percentiles and exceedance along
//! one abscissa (temperature, system minimum mass, or a swept parameter), one curve
//! per system or temperature. One report type draws them all: per curve, a band chart
//! of the percentiles and a chart of P(Vi > 3.0) and P(Vi > 3.5) with 95 % whiskers.

use serde::Serialize;

use super::{
    csv_exact, csv_number, csv_percent_ci, pct_ci, Budget, Limits, Report, Table, ViPoint,
};
use crate::data::Criterion;
use crate::output::plot::{
    percentile_band_plot, ErrorPoint, PercentilePoint, PlotSpec, ReferenceLine, Series, Shape,
    TickFormat, MARKERS, PALETTE,
};
use crate::output::table::Column;
use crate::output::wording::{self, decimal};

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
    /// Header of the abscissa in the CSV (`temperature_k`, `min_mass_kg`, `M.sd_scale`).
    #[serde(skip)]
    pub x_key: String,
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
    /// A study of `curves` against the abscissa `x_name` (`x_key` in the CSV), with the
    /// seed and precision of `budget`, no notes and no criteria.
    pub fn new(
        study: &'static str,
        description: String,
        (x_name, x_key): (String, String),
        x_decimals: usize,
        curves: Vec<Curve>,
        budget: &Budget,
    ) -> CurveStudy {
        CurveStudy {
            study,
            description,
            x_name,
            x_key,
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

    /// Whether the abscissa is the run's temperature (then a temperature column would
    /// repeat it).
    fn x_is_temperature(&self) -> bool {
        self.points().all(|(_, p)| p.x == p.temperature_k)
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

    /// The y range of every exceedance panel, percent, for a log axis: whole decades
    /// from below the smallest value drawn (estimate, interval end or criterion) to
    /// above the largest, at most 100 %. The criterion's allowance (1 % in the report)
    /// and the rare exceedances near it get as much height as the common ones, which a
    /// linear axis to the 3.0 m/s curve's 80 % would press into its bottom edge.
    fn exceedance_range(&self) -> (f64, f64) {
        let mut values: Vec<f64> = self
            .points()
            .flat_map(|(_, p)| {
                p.vi.exceedance
                    .iter()
                    .flat_map(|e| [e.fraction, e.ci95[0], e.ci95[1]])
            })
            .chain(self.criteria.iter().map(|k| k.max_fraction))
            .map(|f| 100.0 * f)
            .filter(|v| v.is_finite() && *v > 0.0)
            .collect();
        values.sort_by(f64::total_cmp);
        let (lo, hi) = match (values.first(), values.last()) {
            (Some(&lo), Some(&hi)) => (lo, hi),
            _ => (1.0, 100.0),
        };
        let bottom = (lo * 0.8).log10().floor().max(-3.0);
        let top = (hi * 1.25).log10().ceil().min(2.0).max(bottom + 1.0);
        (10f64.powf(bottom), 10f64.powf(top))
    }

    fn exceedance_panel(&self, c: &Curve) -> PlotSpec {
        let mut spec = PlotSpec::new(
            &format!("Landings above the limits — {}", c.label),
            &self.x_name,
            "P(Vi > limit), % (95 % interval, log scale)",
        );
        spec.font_size = 13.0;
        spec.x_ticks = ticks(self.x_decimals);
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
        spec.y_log = true;
        spec.y_range = Some(self.exceedance_range());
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

/// A limit as it appears in a CSV header: `3.0`, `3.5`, `3.25`.
fn limit_key(l: f64) -> String {
    if (l * 10.0).fract() == 0.0 {
        format!("{l:.1}")
    } else {
        l.to_string()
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
        let count = crate::output::wording::count;
        let per_run = if lo == hi {
            format!("{} cases per run", count(lo))
        } else {
            format!("{}–{} cases per run", count(lo), count(hi))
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
        let x_is_t = self.x_is_temperature();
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
                crate::output::wording::count(v.cases),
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

    fn csv_table(&self) -> Table {
        let x_is_t = self.x_is_temperature();
        let mut header = vec![
            "curve".to_string(),
            self.x_key.clone(),
            "temperature_k".into(),
            "cases".into(),
            "mean_mps".into(),
            "mean_se_mps".into(),
            "std_mps".into(),
        ];
        if x_is_t {
            header.remove(2);
        }
        header.extend(
            ["min", "p2_5", "p25", "p50", "p75", "p97_5", "max"].map(|p| format!("{p}_mps")),
        );
        for &l in &self.limits.all {
            let key = limit_key(l);
            header.extend([
                format!("p_vi_gt_{key}_pct"),
                format!("p_vi_gt_{key}_lo_pct"),
                format!("p_vi_gt_{key}_hi_pct"),
            ]);
        }
        let mut t = Table::with_columns(header.into_iter().map(Column::right).collect());
        for (c, p) in self.points() {
            let v = &p.vi;
            let mut row = vec![
                c.label.clone(),
                csv_exact(p.x),
                csv_exact(p.temperature_k),
                v.cases.to_string(),
                csv_number(v.mean, 5),
                csv_number(v.mean_se, 6),
                csv_number(v.std, 5),
            ];
            if x_is_t {
                row.remove(2);
            }
            row.extend(v.spread.values().iter().map(|&x| csv_number(x, 5)));
            for &l in &self.limits.all {
                match v.above(l) {
                    Some(e) => row.extend(csv_percent_ci(e)),
                    None => row.extend([String::new(), String::new(), String::new()]),
                }
            }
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
                            crate::output::wording::count(pt.vi.cases),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::engine::RunPlan;
    use crate::montecarlo::sampling::SamplingDesign;
    use crate::study::temperature::temperature_study;

    fn study() -> CurveStudy {
        let data = crate::data::Dataset::embedded().expect("embedded data");
        let budget = Budget::fixed(RunPlan::new(4_000, 1, SamplingDesign::Random));
        temperature_study(
            &[("system I".into(), data.scenario.clone())],
            &[233.0, 311.0],
            &budget,
        )
        .with_criteria(&data.catalogue.system().acceptance.criteria)
    }

    #[test]
    fn exceedance_panels_show_the_criterion_well_above_the_bottom_edge() {
        let s = study();
        let panel = s.exceedance_panel(&s.curves[0]);
        assert!(
            panel.y_log,
            "a linear axis to the 3.0 m/s curve hides the 1 % line"
        );
        let (lo, hi) = panel.y_range.expect("a set range");
        let criterion = panel
            .reference_lines
            .iter()
            .find(|r| r.label.starts_with("criterion"))
            .expect("the criterion is drawn");
        let height = (criterion.y.log10() - lo.log10()) / (hi.log10() - lo.log10());
        assert!(
            (0.2..=0.9).contains(&height),
            "criterion {} % at {height:.2} of the axis {lo}–{hi} %",
            criterion.y
        );
        // Every point of the panel is inside the axis.
        for p in s.points().flat_map(|(_, p)| &p.vi.exceedance) {
            let v = 100.0 * p.fraction;
            assert!(v == 0.0 || (lo..=hi).contains(&v), "{v} outside {lo}–{hi}");
        }
        crate::output::plot::render_svg(&panel, 640, 420).expect("draws");
    }

    #[test]
    fn the_csv_has_one_number_a_column_under_unit_headers() {
        let t = study().csv_table();
        let header: Vec<&str> = t.header().collect();
        assert_eq!(
            &header[..6],
            [
                "curve",
                "temperature_k",
                "cases",
                "mean_mps",
                "mean_se_mps",
                "std_mps"
            ]
        );
        for want in [
            "p2_5_mps",
            "p_vi_gt_3.5_pct",
            "p_vi_gt_3.5_lo_pct",
            "p_vi_gt_3.5_hi_pct",
        ] {
            assert!(header.contains(&want), "{want} in {header:?}");
        }
        assert_eq!(t.rows.len(), 2);
        for row in &t.rows {
            assert_eq!(row.len(), header.len());
            for (h, cell) in header.iter().zip(row).skip(1) {
                assert!(
                    cell.parse::<f64>().is_ok(),
                    "{h}: {cell:?} is not one number"
                );
            }
        }
    }
}
