//! `study histogram`: histograms of M, Rp/M, V2, H2, Vi and ti with mean, σ, skewness
//! and excess kurtosis — the report's Figure 8 — one panel per quantity.
//!
//! Each quantity goes into a fine fixed-width [`Histogram`] (merged exactly across
//! workers) and [`PowerSums`] per chunk folded in chunk order, as the engine does for
//! Vi; the displayed bins are the fine bins regrouped over the observed range.

use serde::Serialize;

use super::{csv_number, Budget, Report, Table};
use crate::model::descent::Landing;
use crate::model::units::G;
use crate::montecarlo::engine::{for_each_case, run_chunks};
use crate::montecarlo::sampling::{LhsBuffer, Sample, Scenario};
use crate::montecarlo::stats::{Histogram, Moments, PowerSums};
use crate::output::plot::{PlotSpec, Series, Shape, TickFormat, PALETTE};
use crate::output::wording::decimal;

/// One quantity of the study: name, unit, how to read it, and its fine histogram.
struct Quantity {
    name: &'static str,
    unit: &'static str,
    read: fn(&Scenario, &Sample, &Landing) -> f64,
    lo: f64,
    width: f64,
    bins: usize,
}

/// The report's Figure 8 quantities. Rp/M is the case's primary thrust/mass at 288 K
/// in G: drawn in aggregate mode, pack thrust × factor / M for a chart row.
const QUANTITIES: [Quantity; 6] = [
    Quantity {
        name: "M",
        unit: "kg",
        read: |s, x, _| s.case(x).mass_kg,
        lo: 0.0,
        width: 0.1,
        bins: 300_000,
    },
    Quantity {
        name: "Rp/M",
        unit: "G",
        read: |s, x, _| s.case(x).primary_accel_mps2 / G,
        lo: -5.0,
        width: 1e-4,
        bins: 350_000,
    },
    Quantity {
        name: "V2",
        unit: "m/s",
        read: |_, _, l| l.v2,
        lo: -30.0,
        width: 1e-4,
        bins: 600_000,
    },
    Quantity {
        name: "H2",
        unit: "m",
        read: |_, _, l| l.h2,
        lo: -10.0,
        width: 1e-4,
        bins: 200_000,
    },
    Quantity {
        name: "Vi",
        unit: "m/s",
        read: |_, _, l| l.vi,
        lo: -10.0,
        width: 1e-4,
        bins: 400_000,
    },
    Quantity {
        name: "ti",
        unit: "s",
        read: |_, _, l| l.ti,
        lo: 0.0,
        width: 1e-4,
        bins: 200_000,
    },
];

/// Histogram and moments of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityHistogram {
    /// The report's symbol.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Mean.
    pub mean: f64,
    /// Standard error of the mean (σ/√n).
    pub mean_se: f64,
    /// Standard deviation.
    pub std: f64,
    /// Skewness g1.
    pub skewness: f64,
    /// Excess kurtosis g2 (0 for a normal).
    pub excess_kurtosis: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Display bins: lower edge, upper edge, count.
    pub bins: Vec<(f64, f64, u64)>,
    /// Cases outside the fine histogram's range (not in `bins`).
    pub outside: u64,
}

/// Histograms of M, Rp/M, V2, H2, Vi and ti at one temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistogramStudy {
    /// Ambient temperature, K.
    pub temperature_k: f64,
    /// Cases run.
    pub cases: u64,
    /// Master seed.
    pub seed: u64,
    /// One entry per quantity.
    pub quantities: Vec<QuantityHistogram>,
}

/// Per-worker state: one fine histogram per quantity.
struct Worker {
    hist: Vec<Histogram>,
    lhs: LhsBuffer,
}

fn fine_histograms() -> Vec<Histogram> {
    QUANTITIES
        .iter()
        .map(|q| Histogram::new(q.lo, q.width, q.bins))
        .collect()
}

/// Run `budget.plan` cases of `scenario` at `temperature_k` and histogram each
/// quantity into `display_bins` bins over its observed range.
pub fn histogram_study(
    scenario: &Scenario,
    temperature_k: f64,
    budget: &Budget,
    display_bins: usize,
) -> HistogramStudy {
    let cond = budget.conditions(scenario, temperature_k);
    let plan = &budget.plan;
    let mut moments = vec![Moments::default(); QUANTITIES.len()];
    let workers = run_chunks(
        plan,
        || Worker {
            hist: fine_histograms(),
            lhs: LhsBuffer::default(),
        },
        |w, k, len| {
            let mut sums = [PowerSums::default(); QUANTITIES.len()];
            let Worker { hist, lhs } = w;
            for_each_case(scenario, &cond, plan, k, len, lhs, |s, l| {
                for ((q, h), p) in QUANTITIES.iter().zip(hist.iter_mut()).zip(&mut sums) {
                    let x = (q.read)(scenario, s, l);
                    h.add(x);
                    p.add(x);
                }
            });
            sums.map(|p| p.moments())
        },
        |m| {
            for (acc, mk) in moments.iter_mut().zip(&m) {
                acc.merge(mk);
            }
        },
    );
    let mut hist = fine_histograms();
    for w in &workers {
        for (a, b) in hist.iter_mut().zip(&w.hist) {
            a.merge(b);
        }
    }
    let quantities = QUANTITIES
        .iter()
        .zip(&hist)
        .zip(&moments)
        .map(|((q, h), m)| summarise(q, h, m, display_bins))
        .collect();
    HistogramStudy {
        temperature_k,
        cases: plan.cases,
        seed: plan.seed,
        quantities,
    }
}

fn summarise(q: &Quantity, h: &Histogram, m: &Moments, display_bins: usize) -> QuantityHistogram {
    // Snap the observed range out to fine-bin edges, so every fine bin that holds a
    // value has its centre inside.
    let edge = |x: f64, up: bool| {
        let k = ((x - q.lo) / q.width).floor();
        q.lo + q.width * if up { k + 1.0 } else { k }
    };
    let (lo, hi) = (
        edge(h.min().max(q.lo), false),
        edge(h.max().min(h.upper()), true),
    );
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let step = (hi - lo) / display_bins as f64;
    let bins = h
        .rebin(lo, hi, display_bins)
        .into_iter()
        .enumerate()
        .map(|(i, c)| (lo + step * i as f64, lo + step * (i + 1) as f64, c))
        .collect();
    QuantityHistogram {
        name: q.name,
        unit: q.unit,
        mean: m.mean(),
        mean_se: m.std() / (m.count().max(1) as f64).sqrt(),
        std: m.std(),
        skewness: m.skewness(),
        excess_kurtosis: m.excess_kurtosis(),
        min: h.min(),
        max: h.max(),
        bins,
        outside: h.outside(),
    }
}

impl Report for HistogramStudy {
    fn heading(&self) -> Vec<String> {
        vec![
            format!(
                "study histogram: M, Rp/M, V2, H2, Vi, ti at {:.0} K (report Figure 8)",
                self.temperature_k
            ),
            format!(
                "{} cases (seed {}); ± is the standard error of the mean; skewness g1, excess kurtosis g2 (0 for a normal).",
                crate::output::wording::count(self.cases),
                self.seed
            ),
        ]
    }

    fn table(&self) -> Table {
        let mut t = Table::new(&[
            "quantity",
            "unit",
            "mean ± se",
            "std",
            "skewness",
            "excess kurtosis",
            "min",
            "max",
        ]);
        for q in &self.quantities {
            let d = decimals(q);
            t.rows.push(vec![
                q.name.to_string(),
                q.unit.to_string(),
                format!("{} ± {}", decimal(q.mean, d), decimal(q.mean_se, d + 1)),
                decimal(q.std, d),
                decimal(q.skewness, 3),
                decimal(q.excess_kurtosis, 3),
                decimal(q.min, d),
                decimal(q.max, d),
            ]);
        }
        t
    }

    fn csv_table(&self) -> Table {
        // Each row has its own unit, so the unit is a column: the statistics are in it.
        let mut t = Table::new(&[
            "quantity",
            "unit",
            "mean",
            "mean_se",
            "std",
            "skewness",
            "excess_kurtosis",
            "min",
            "max",
            "cases_outside_bins",
        ]);
        for q in &self.quantities {
            let mut row = vec![q.name.to_string(), q.unit.to_string()];
            row.extend(
                [
                    q.mean,
                    q.mean_se,
                    q.std,
                    q.skewness,
                    q.excess_kurtosis,
                    q.min,
                    q.max,
                ]
                .map(|x| csv_number(x, 6)),
            );
            row.push(q.outside.to_string());
            t.rows.push(row);
        }
        t
    }

    fn notes(&self) -> Vec<String> {
        self.quantities
            .iter()
            .filter(|q| q.outside > 0)
            .map(|q| {
                format!(
                    "{}: {} cases fell outside the histogram range and are not drawn (moments include them)",
                    q.name, q.outside
                )
            })
            .collect()
    }

    fn plots(&self) -> Vec<PlotSpec> {
        self.quantities
            .iter()
            .enumerate()
            .map(|(i, q)| histogram_panel(q, self.cases, i))
            .collect()
    }

    fn plot_columns(&self) -> u32 {
        3
    }

    fn panel_size(&self) -> (u32, u32) {
        (520, 360)
    }
}

/// Decimals for a quantity's statistics: 1 for spreads of ten units or more, else 4.
fn decimals(q: &QuantityHistogram) -> usize {
    if q.std.abs() >= 10.0 {
        1
    } else {
        4
    }
}

fn histogram_panel(q: &QuantityHistogram, cases: u64, i: usize) -> PlotSpec {
    let d = decimals(q);
    let mut spec = PlotSpec::new(
        &format!(
            "{}: mean {}, σ {}, g1 {}, g2 {}",
            q.name,
            decimal(q.mean, d),
            decimal(q.std, d),
            decimal(q.skewness, 2),
            decimal(q.excess_kurtosis, 2)
        ),
        &format!("{}, {}", q.name, q.unit),
        "Cases, %",
    );
    spec.font_size = 12.0;
    let width = q.bins.first().map_or(1.0, |b| b.1 - b.0);
    spec.x_ticks = TickFormat {
        decimals: if q.max - q.min >= 100.0 { 0 } else { 2 },
        ..TickFormat::default()
    };
    let n = cases.max(1) as f64;
    spec.series.push(Series {
        label: None,
        color: PALETTE[i % PALETTE.len()],
        shape: Shape::Bars {
            bars: q
                .bins
                .iter()
                .map(|&(lo, hi, c)| (0.5 * (lo + hi), width * 0.92, 100.0 * c as f64 / n))
                .collect(),
        },
    });
    spec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::engine::RunPlan;
    use crate::montecarlo::sampling::{SamplingDesign, Var};

    #[test]
    fn histograms_count_every_case_and_mass_moments_match_the_uniform() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let n = 40_000;
        let study = histogram_study(
            &s,
            288.0,
            &Budget::fixed(RunPlan::new(n, 3, SamplingDesign::Random)),
            40,
        );
        for q in &study.quantities {
            let drawn: u64 = q.bins.iter().map(|b| b.2).sum();
            assert_eq!(drawn + q.outside, n, "{}", q.name);
        }
        let m = &study.quantities[0];
        let d = s.dist(Var::Mass);
        // Mean of a uniform within 4 standard errors; excess kurtosis of a uniform is −1.2.
        assert!((m.mean - d.mean()).abs() < 4.0 * d.sd() / (n as f64).sqrt());
        assert!(
            (m.excess_kurtosis + 1.2).abs() < 0.05,
            "{}",
            m.excess_kurtosis
        );
    }
}
