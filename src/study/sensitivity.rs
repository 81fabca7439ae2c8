//! `study sensitivity`: which of the 15 independent variables drive impact velocity,
//! and which drive the tail P(Vi > 3.5).
//!
//! Methods:
//! - **Spearman rank correlation** of each variable with Vi over the `A` sample, with
//!   a 95 % interval from Fisher's z (standard error 1.03/√(n−3), Fieller et al. 1957).
//! - **Sobol indices** on Saltelli's design: two independent samples `A`, `B` of `n`
//!   rows drawn from the scenario's own distributions, and `AB_i` = `A` with column `i`
//!   from `B`; (d + 2)·n model runs. First-order `S_i = mean(f(B)·(f(AB_i) − f(A)))/V`
//!   (Saltelli 2010), total `ST_i = mean((f(A) − f(AB_i))²)/(2V)` (Jansen 1999), `V`
//!   the variance of f over `A` and `B` together. 95 % intervals by bootstrap over
//!   rows (seeded), and a standard error from the spread of the per-row terms.
//! - **Tail**: the same indices of the indicator 1{Vi > 3.5} (its variance is
//!   p(1 − p)), from the same model runs; and the conditional exceedance
//!   P(Vi > 3.5 | variable in quintile q) over the `A` sample with Wilson intervals.
//!
//! The estimator ([`saltelli_design`], [`sobol_indices`], [`bootstrap_indices`]) is
//! generic over a sampler and a model closure, so it is tested on a linear toy whose
//! indices are known in closed form. Rows are drawn chunk by chunk from seeded chunk
//! generators through the engine's [`run_chunks`], so results do not depend on the
//! thread count.

use rand::RngExt;
use serde::Serialize;

use super::{csv_number, Budget, Report, Table};
use crate::model::descent::land;
use crate::montecarlo::engine::{run_chunks, RunPlan};
use crate::montecarlo::rng::Streams;
use crate::montecarlo::sampling::{chunk_rng, Sample, Scenario, Var, N_VARS};
use crate::montecarlo::stats::wilson95;
use crate::output::plot::{ErrorPoint, Marker, PlotSpec, Series, Shape, TickFormat, PALETTE};
use crate::output::wording::{decimal, percent_number};

/// Model runs on Saltelli's design.
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliDesign {
    /// Number of inputs d.
    pub dim: usize,
    /// Rows n of each of `A` and `B`.
    pub rows: usize,
    /// The `A` sample, row-major n × d (for rank correlations and conditional statistics).
    pub a: Vec<f64>,
    /// Model outputs, row-major n × (d + 2): f(A), f(B), f(AB_1) … f(AB_d).
    pub y: Vec<f64>,
}

impl SaltelliDesign {
    fn outputs(&self, row: usize) -> &[f64] {
        let w = self.dim + 2;
        &self.y[row * w..(row + 1) * w]
    }
}

/// Draw `plan.cases` rows of `A` and `B` with `draw` (one row of d values per call,
/// from the chunk's seeded generator) and evaluate `model` on A, B and every AB_i.
pub fn saltelli_design(
    dim: usize,
    plan: &RunPlan,
    draw: impl Fn(&mut Streams, &mut [f64]) + Sync,
    model: impl Fn(&[f64]) -> f64 + Sync,
) -> SaltelliDesign {
    let rows = plan.cases as usize;
    let mut a_all = Vec::with_capacity(rows * dim);
    let mut y_all = Vec::with_capacity(rows * (dim + 2));
    run_chunks(
        plan,
        || (),
        |_, k, len| {
            let mut rng = chunk_rng(plan.seed, k);
            let (mut a, mut b, mut ab) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
            let mut out_a = Vec::with_capacity(len * dim);
            let mut out_y = Vec::with_capacity(len * (dim + 2));
            for _ in 0..len {
                draw(&mut rng, &mut a);
                draw(&mut rng, &mut b);
                out_a.extend_from_slice(&a);
                out_y.push(model(&a));
                out_y.push(model(&b));
                for i in 0..dim {
                    ab.copy_from_slice(&a);
                    ab[i] = b[i];
                    out_y.push(model(&ab));
                }
            }
            (out_a, out_y)
        },
        |(a, y)| {
            a_all.extend(a);
            y_all.extend(y);
        },
    );
    SaltelliDesign {
        dim,
        rows,
        a: a_all,
        y: y_all,
    }
}

/// First-order and total indices of one output transform, with per-row standard errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Indices {
    /// First-order index per input (Saltelli 2010).
    pub first: Vec<f64>,
    /// Total index per input (Jansen).
    pub total: Vec<f64>,
    /// Standard error of each first-order index (σ of the per-row term / √n / V).
    pub first_se: Vec<f64>,
    /// Standard error of each total index.
    pub total_se: Vec<f64>,
    /// Variance V of the output.
    pub variance: f64,
}

/// Sobol indices of `g(f)` over the rows `rows` of `design` (every row once for the
/// estimate; a bootstrap passes a resample). Indices are NaN when V = 0.
pub fn sobol_indices(design: &SaltelliDesign, rows: &[usize], g: impl Fn(f64) -> f64) -> Indices {
    let d = design.dim;
    let n = rows.len().max(1) as f64;
    // Centre on the pooled mean: the estimators are shift-invariant in expectation,
    // and centring removes the noise a large mean would add to the first-order term.
    let mean = rows
        .iter()
        .map(|&r| {
            let o = design.outputs(r);
            g(o[0]) + g(o[1])
        })
        .sum::<f64>()
        / (2.0 * n);
    let mut var = 0.0;
    let (mut s1, mut s1sq) = (vec![0.0; d], vec![0.0; d]);
    let (mut st, mut stsq) = (vec![0.0; d], vec![0.0; d]);
    for &r in rows {
        let o = design.outputs(r);
        let (ya, yb) = (g(o[0]) - mean, g(o[1]) - mean);
        var += ya * ya + yb * yb;
        for i in 0..d {
            let yab = g(o[2 + i]) - mean;
            let f = yb * (yab - ya);
            let t = 0.5 * (ya - yab) * (ya - yab);
            s1[i] += f;
            s1sq[i] += f * f;
            st[i] += t;
            stsq[i] += t * t;
        }
    }
    let variance = var / (2.0 * n - 1.0).max(1.0);
    let index = |sum: f64| sum / n / variance;
    let se = |sum: f64, sq: f64| {
        let m = sum / n;
        ((sq / n - m * m).max(0.0) / n).sqrt() / variance
    };
    let ok = variance > 0.0;
    let pick = |v: f64| if ok { v } else { f64::NAN };
    Indices {
        first: s1.iter().map(|&s| pick(index(s))).collect(),
        total: st.iter().map(|&s| pick(index(s))).collect(),
        first_se: s1
            .iter()
            .zip(&s1sq)
            .map(|(&s, &q)| pick(se(s, q)))
            .collect(),
        total_se: st
            .iter()
            .zip(&stsq)
            .map(|(&s, &q)| pick(se(s, q)))
            .collect(),
        variance,
    }
}

/// Bootstrap 95 % intervals of the first-order and total indices of `g(f)`:
/// `reps` resamples of the rows with replacement, resample `b` drawn from
/// `chunk_rng(seed, b)`. Returns (first, total) intervals per input.
pub fn bootstrap_indices(
    design: &SaltelliDesign,
    g: impl Fn(f64) -> f64 + Sync,
    reps: usize,
    seed: u64,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    use rayon::prelude::*;
    let n = design.rows;
    // Resample b has its own generator, and rayon keeps the order: the intervals do
    // not depend on the thread count.
    let resamples: Vec<Indices> = (0..reps)
        .into_par_iter()
        .map(|b| {
            let mut rng = chunk_rng(seed ^ 0xB007_57A9, b as u64);
            let rng = rng.spare();
            let rows: Vec<usize> = (0..n).map(|_| rng.random_range(0..n)).collect();
            sobol_indices(design, &rows, &g)
        })
        .collect();
    let column = |f: fn(&Indices) -> &Vec<f64>, i: usize| -> [f64; 2] {
        interval(resamples.iter().map(|ix| f(ix)[i]).collect())
    };
    (
        (0..design.dim).map(|i| column(|ix| &ix.first, i)).collect(),
        (0..design.dim).map(|i| column(|ix| &ix.total, i)).collect(),
    )
}

/// The 2.5 % and 97.5 % order statistics of `xs` (NaN if any is NaN).
fn interval(mut xs: Vec<f64>) -> [f64; 2] {
    if xs.is_empty() || xs.iter().any(|x| x.is_nan()) {
        return [f64::NAN, f64::NAN];
    }
    xs.sort_by(f64::total_cmp);
    let at = |q: f64| xs[((q * (xs.len() - 1) as f64).round() as usize).min(xs.len() - 1)];
    [at(0.025), at(0.975)]
}

/// Ranks 1…n with ties given their average rank.
fn ranks(xs: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by(|&i, &j| xs[i].total_cmp(&xs[j]));
    let mut r = vec![0.0; xs.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && xs[order[j + 1]] == xs[order[i]] {
            j += 1;
        }
        let avg = 0.5 * (i + j) as f64 + 1.0;
        for &k in &order[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `x` and `y` with a 95 % Fisher-z interval; NaN
/// for a constant input.
pub(crate) fn spearman(x: &[f64], y: &[f64]) -> (f64, [f64; 2]) {
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let m = (n + 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - m) * (b - m);
        sxx += (a - m) * (a - m);
        syy += (b - m) * (b - m);
    }
    if sxx == 0.0 || syy == 0.0 || n < 4.0 {
        return (f64::NAN, [f64::NAN, f64::NAN]);
    }
    let rho = sxy / (sxx * syy).sqrt();
    let z = rho.clamp(-0.999_999, 0.999_999).atanh();
    let half = 1.959_964 * 1.03 / (n - 3.0).sqrt();
    (rho, [(z - half).tanh(), (z + half).tanh()])
}

/// Number of quantile bins of the conditional exceedance.
pub(crate) const BINS: usize = 5;

/// P(y > limit | x in quantile bin q), q = 1…[`BINS`], with Wilson intervals; bins are
/// equal counts of the rows sorted by x (ties split by row order).
pub(crate) fn conditional_exceedance(x: &[f64], y: &[f64], limit: f64) -> Vec<(f64, [f64; 2])> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&i, &j| x[i].total_cmp(&x[j]));
    let n = order.len();
    (0..BINS)
        .map(|q| {
            let bin = &order[q * n / BINS..(q + 1) * n / BINS];
            let hits = bin.iter().filter(|&&i| y[i] > limit).count() as u64;
            let (lo, hi) = wilson95(hits, bin.len() as u64);
            (hits as f64 / bin.len().max(1) as f64, [lo, hi])
        })
        .collect()
}

/// One variable's row of the sensitivity study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableSensitivity {
    /// Key in `variables.json`.
    pub variable: &'static str,
    /// The report's symbol.
    pub symbol: &'static str,
    /// Spearman rank correlation with Vi and its 95 % interval.
    pub spearman: f64,
    /// 95 % Fisher-z interval of `spearman`.
    pub spearman_ci95: [f64; 2],
    /// First-order Sobol index of Vi and its bootstrap 95 % interval.
    pub first: f64,
    /// Bootstrap 95 % interval of `first`.
    pub first_ci95: [f64; 2],
    /// Total Sobol index of Vi and its bootstrap 95 % interval.
    pub total: f64,
    /// Bootstrap 95 % interval of `total`.
    pub total_ci95: [f64; 2],
    /// First-order index of 1{Vi > 3.5} and its bootstrap interval.
    pub tail_first: f64,
    /// Bootstrap 95 % interval of `tail_first`.
    pub tail_first_ci95: [f64; 2],
    /// Total index of 1{Vi > 3.5} and its bootstrap interval.
    pub tail_total: f64,
    /// Bootstrap 95 % interval of `tail_total`.
    pub tail_total_ci95: [f64; 2],
    /// P(Vi > 3.5) in each quintile of the variable, lowest first, with intervals.
    pub exceedance_by_quintile: Vec<(f64, [f64; 2])>,
}

/// The sensitivity study's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityStudy {
    /// What was run: `system I`, `row 32 (6,195–6,356 kg)`.
    pub scenario: String,
    /// Ambient temperature, K.
    pub temperature_k: f64,
    /// Rows n of each of A and B.
    pub rows: u64,
    /// Model runs, (d + 2)·n.
    pub model_runs: u64,
    /// Master seed (samples); the bootstrap is seeded from it too.
    pub seed: u64,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// Variance of Vi over A and B, m²/s².
    pub vi_variance: f64,
    /// The tail limit, m/s (the data's criterion limit, 3.5 m/s in the report).
    pub tail_limit_mps: f64,
    /// P(Vi > tail limit) over A with its Wilson interval.
    pub tail_fraction: f64,
    /// 95 % Wilson interval of `tail_fraction`.
    pub tail_ci95: [f64; 2],
    /// Methods, in words.
    pub method: Vec<String>,
    /// One entry per variable, in the report's order.
    pub variables: Vec<VariableSensitivity>,
}

/// Run the sensitivity study of `scenario` (called `label` in the heading and the plot
/// titles) at `temperature_k`: `budget.plan.cases` rows of A and B, `bootstrap`
/// resamples.
pub fn sensitivity_study(
    label: &str,
    scenario: &Scenario,
    temperature_k: f64,
    budget: &Budget,
    bootstrap: usize,
) -> SensitivityStudy {
    let cond = budget.conditions(scenario, temperature_k);
    let plan = &budget.plan;
    let design = saltelli_design(
        N_VARS,
        plan,
        |rng, x| {
            let mut s = Sample([0.0; N_VARS]);
            scenario.draw(rng, &mut s);
            x.copy_from_slice(&s.0);
        },
        |x| {
            let mut s = Sample([0.0; N_VARS]);
            s.0.copy_from_slice(x);
            land(&scenario.case(&s), &cond).vi
        },
    );
    let all: Vec<usize> = (0..design.rows).collect();
    let limit = budget.limits.tail();
    let tail = |v: f64| f64::from(u8::from(v > limit));
    let vi = sobol_indices(&design, &all, |v| v);
    let ti = sobol_indices(&design, &all, tail);
    let (vi_f, vi_t) = bootstrap_indices(&design, |v| v, bootstrap, plan.seed);
    let (ti_f, ti_t) = bootstrap_indices(&design, tail, bootstrap, plan.seed);
    let ya: Vec<f64> = (0..design.rows).map(|r| design.outputs(r)[0]).collect();
    let hits = ya.iter().filter(|&&v| v > limit).count() as u64;
    let (lo, hi) = wilson95(hits, design.rows as u64);
    let variables = Var::ALL
        .iter()
        .map(|&v| {
            let i = v.index();
            let x: Vec<f64> = (0..design.rows).map(|r| design.a[r * N_VARS + i]).collect();
            let (rho, rho_ci) = spearman(&x, &ya);
            VariableSensitivity {
                variable: v.key(),
                symbol: v.symbol(),
                spearman: rho,
                spearman_ci95: rho_ci,
                first: vi.first[i],
                first_ci95: vi_f[i],
                total: vi.total[i],
                total_ci95: vi_t[i],
                tail_first: ti.first[i],
                tail_first_ci95: ti_f[i],
                tail_total: ti.total[i],
                tail_total_ci95: ti_t[i],
                exceedance_by_quintile: conditional_exceedance(&x, &ya, limit),
            }
        })
        .collect();
    SensitivityStudy {
        scenario: label.to_string(),
        temperature_k,
        rows: plan.cases,
        model_runs: plan.cases * (N_VARS as u64 + 2),
        seed: plan.seed,
        bootstrap,
        vi_variance: vi.variance,
        tail_limit_mps: limit,
        tail_fraction: hits as f64 / design.rows.max(1) as f64,
        tail_ci95: [lo, hi],
        method: method_notes(bootstrap, limit),
        variables,
    }
}

fn method_notes(bootstrap: usize, limit: f64) -> Vec<String> {
    vec![
        "rho: Spearman rank correlation with Vi over sample A, 95 % Fisher-z interval (se 1.03/sqrt(n-3)).".into(),
        "S1, ST: first-order (Saltelli 2010) and total (Jansen) Sobol indices of Vi on A, B, AB_i drawn from the scenario's own distributions.".into(),
        format!("Intervals of S1 and ST: bootstrap over rows, {bootstrap} seeded resamples, 2.5–97.5 % order statistics."),
        format!("Tail S1, ST: the same indices of the indicator 1{{Vi > {limit}}} (share of the variance p(1-p) of exceeding the limit)."),
        format!("P(Vi>{limit}) by quintile: exceedance among the fifth of sample A with the lowest … highest value of the variable."),
        "A constant variable (σ = 0) has indices exactly 0 and no rank correlation (—).".into(),
    ]
}

/// "0.123 [0.100, 0.150]".
fn with_ci(x: f64, ci: [f64; 2]) -> String {
    format!(
        "{} [{}, {}]",
        decimal(x, 3),
        decimal(ci[0], 3),
        decimal(ci[1], 3)
    )
}

impl Report for SensitivityStudy {
    fn heading(&self) -> Vec<String> {
        vec![
            format!(
                "study sensitivity of {} at {:.0} K: {} rows of A and B, {} model runs (seed {}), {} bootstrap resamples",
                self.scenario,
                self.temperature_k,
                crate::output::wording::count(self.rows),
                crate::output::wording::count(self.model_runs),
                self.seed,
                crate::output::wording::count(self.bootstrap as u64)
            ),
            format!(
                "Var(Vi) = {:.5} m²/s²; P(Vi > {}) = {} % [{}, {}] over sample A (95 % Wilson).",
                self.vi_variance,
                self.tail_limit_mps,
                percent_number(self.tail_fraction, 3),
                percent_number(self.tail_ci95[0], 3),
                percent_number(self.tail_ci95[1], 3)
            ),
        ]
    }

    fn table(&self) -> Table {
        let by_quintile = format!("P(Vi>{}) % by quintile Q1…Q5", self.tail_limit_mps);
        let mut t = Table::new(&[
            "var",
            "rho [95 %]",
            "S1 [95 %]",
            "ST [95 %]",
            "tail S1",
            "tail ST [95 %]",
            &by_quintile,
        ]);
        for v in &self.variables {
            let q: Vec<String> = v
                .exceedance_by_quintile
                .iter()
                .map(|(p, _)| decimal(100.0 * p, 2))
                .collect();
            t.rows.push(vec![
                v.symbol.to_string(),
                with_ci(v.spearman, v.spearman_ci95),
                with_ci(v.first, v.first_ci95),
                with_ci(v.total, v.total_ci95),
                decimal(v.tail_first, 3),
                with_ci(v.tail_total, v.tail_total_ci95),
                q.join(" "),
            ]);
        }
        t
    }

    fn csv_table(&self) -> Table {
        let limit = self.tail_limit_mps;
        let mut header: Vec<String> = vec!["variable".into(), "symbol".into()];
        for index in ["rho", "s1", "st", "tail_s1", "tail_st"] {
            header.extend([
                index.to_string(),
                format!("{index}_lo"),
                format!("{index}_hi"),
            ]);
        }
        for q in 1..=BINS {
            let p = format!("p_vi_gt_{limit}_q{q}");
            header.extend([
                format!("{p}_pct"),
                format!("{p}_lo_pct"),
                format!("{p}_hi_pct"),
            ]);
        }
        let mut t = Table::with_columns(
            header
                .into_iter()
                .map(crate::output::table::Column::right)
                .collect(),
        );
        for v in &self.variables {
            let mut row = vec![v.variable.to_string(), v.symbol.to_string()];
            for (x, ci) in [
                (v.spearman, v.spearman_ci95),
                (v.first, v.first_ci95),
                (v.total, v.total_ci95),
                (v.tail_first, v.tail_first_ci95),
                (v.tail_total, v.tail_total_ci95),
            ] {
                row.extend([x, ci[0], ci[1]].map(|y| csv_number(y, 5)));
            }
            for (p, ci) in &v.exceedance_by_quintile {
                row.extend([*p, ci[0], ci[1]].map(|f| csv_number(100.0 * f, 4)));
            }
            t.rows.push(row);
        }
        t
    }

    fn notes(&self) -> Vec<String> {
        let mut notes = self.method.clone();
        if let Some(top) = self
            .variables
            .iter()
            .filter(|v| v.tail_total.is_finite())
            .max_by(|a, b| a.tail_total.total_cmp(&b.tail_total))
        {
            notes.push(format!(
                "The tail is driven most by {} (tail ST {:.3}).",
                top.symbol, top.tail_total
            ));
        } else {
            notes.push(format!(
                "No case of sample A exceeds {} m/s: tail indices are undefined (—).",
                self.tail_limit_mps
            ));
        }
        notes
    }

    fn panel_size(&self) -> (u32, u32) {
        (1100, 360)
    }

    fn plots(&self) -> Vec<PlotSpec> {
        let names: Vec<String> = self
            .variables
            .iter()
            .map(|v| v.symbol.to_string())
            .collect();
        let pick = |f: fn(&VariableSensitivity) -> (f64, [f64; 2])| -> Vec<(f64, [f64; 2])> {
            self.variables.iter().map(f).collect()
        };
        vec![
            index_panel(
                &format!(
                    "Sobol indices of Vi — {} at {:.0} K (bootstrap 95 %)",
                    self.scenario, self.temperature_k
                ),
                &names,
                &[
                    ("first-order S1", pick(|v| (v.first, v.first_ci95))),
                    ("total ST", pick(|v| (v.total, v.total_ci95))),
                ],
                "Index",
            ),
            index_panel(
                &format!(
                    "Tail: indices of 1{{Vi > {}}} — {} at {:.0} K (bootstrap 95 %)",
                    self.tail_limit_mps, self.scenario, self.temperature_k
                ),
                &names,
                &[
                    ("first-order", pick(|v| (v.tail_first, v.tail_first_ci95))),
                    ("total", pick(|v| (v.tail_total, v.tail_total_ci95))),
                ],
                "Index",
            ),
            index_panel(
                &format!(
                    "Spearman rank correlation with Vi — {} at {:.0} K (95 %)",
                    self.scenario, self.temperature_k
                ),
                &names,
                &[("rho", pick(|v| (v.spearman, v.spearman_ci95)))],
                "rho",
            ),
        ]
    }
}

/// One bar group of an index panel: legend label and (value, 95 % interval) per variable.
type BarGroup<'a> = (&'a str, Vec<(f64, [f64; 2])>);

/// Grouped bars over the variables with interval whiskers.
fn index_panel(title: &str, names: &[String], groups: &[BarGroup<'_>], y_label: &str) -> PlotSpec {
    let mut spec = PlotSpec::new(title, "Independent variable", y_label);
    spec.font_size = 13.0;
    spec.x_categories = names.to_vec();
    spec.x_range = Some((-0.6, names.len() as f64 - 0.4));
    spec.y_ticks = TickFormat {
        decimals: 2,
        ..TickFormat::default()
    };
    let width = 0.8 / groups.len() as f64;
    for (g, (label, values)) in groups.iter().enumerate() {
        let offset = (g as f64 + 0.5) * width - 0.4;
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        spec.series.push(Series {
            label: Some(label.to_string()),
            color: PALETTE[g % PALETTE.len()],
            shape: Shape::Bars {
                bars: values
                    .iter()
                    .enumerate()
                    .map(|(i, (x, _))| (i as f64 + offset, width * 0.9, finite(*x)))
                    .collect(),
            },
        });
        spec.series.push(Series {
            label: None,
            color: PALETTE[6],
            shape: Shape::ErrorBars {
                points: values
                    .iter()
                    .enumerate()
                    .filter(|(_, (x, ci))| x.is_finite() && ci[0].is_finite())
                    .map(|(i, (x, ci))| ErrorPoint {
                        x: i as f64 + offset,
                        y: *x,
                        low: ci[0],
                        high: ci[1],
                    })
                    .collect(),
                marker: Marker::Circle,
                size: 1.5,
            },
        });
    }
    spec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::sampling::SamplingDesign;

    /// Y = Σ a_i X_i with X_i ~ N(0, σ_i): S_i = ST_i = a_i² σ_i² / Σ a_j² σ_j².
    fn toy(a: &[f64], sd: &[f64], n: u64, seed: u64) -> (SaltelliDesign, Vec<f64>) {
        let design = saltelli_design(
            a.len(),
            &RunPlan::new(n, seed, SamplingDesign::Random),
            |rng, x| {
                for (xi, s) in x.iter_mut().zip(sd) {
                    *xi = s * rng.normal();
                }
            },
            |x| x.iter().zip(a).map(|(xi, ai)| xi * ai).sum(),
        );
        let parts: Vec<f64> = a.iter().zip(sd).map(|(ai, s)| (ai * s).powi(2)).collect();
        let total: f64 = parts.iter().sum();
        (design, parts.iter().map(|p| p / total).collect())
    }

    #[test]
    fn linear_toy_indices_match_the_closed_form_within_their_standard_error() {
        let (a, sd) = ([1.0, 2.0, 0.5, 3.0], [1.0, 0.5, 2.0, 0.0]);
        let (design, exact) = toy(&a, &sd, 20_000, 11);
        let all: Vec<usize> = (0..design.rows).collect();
        let ix = sobol_indices(&design, &all, |v| v);
        for (i, &want) in exact.iter().enumerate() {
            // 4 standard errors: a false alarm once in ~16,000 runs per index.
            let (e1, et) = (4.0 * ix.first_se[i], 4.0 * ix.total_se[i]);
            assert!(
                (ix.first[i] - want).abs() <= e1 + 1e-12,
                "S1[{i}] {} vs {}",
                ix.first[i],
                want
            );
            assert!(
                (ix.total[i] - want).abs() <= et + 1e-12,
                "ST[{i}] {} vs {}",
                ix.total[i],
                want
            );
        }
    }

    #[test]
    fn a_variable_with_zero_sigma_has_index_zero() {
        let (design, _) = toy(&[1.0, 1.0, 1.0], &[1.0, 0.0, 1.0], 5_000, 5);
        let all: Vec<usize> = (0..design.rows).collect();
        let ix = sobol_indices(&design, &all, |v| v);
        // Bound from the sample size: |S| ≤ 4/√n covers any index estimator whose
        // per-row term has standard deviation ≤ V, which holds for an inert input.
        let bound = 4.0 / (design.rows as f64).sqrt();
        assert!(ix.first[1].abs() <= bound && ix.total[1].abs() <= bound);
        let (f, t) = bootstrap_indices(&design, |v| v, 50, 1);
        assert!(f[1][0].abs() <= bound && t[1][1].abs() <= bound);
    }

    #[test]
    fn bootstrap_interval_covers_the_exact_index() {
        let (design, exact) = toy(&[1.0, 2.0], &[1.0, 1.0], 4_000, 3);
        let (f, t) = bootstrap_indices(&design, |v| v, 200, 9);
        for i in 0..2 {
            // Widened by the standard error of an interval end from 200 resamples.
            let slack = 0.2 * (f[i][1] - f[i][0]);
            assert!(
                f[i][0] - slack <= exact[i] && exact[i] <= f[i][1] + slack,
                "{:?} {}",
                f[i],
                exact[i]
            );
            assert!(
                t[i][0] - slack <= exact[i] && exact[i] <= t[i][1] + slack,
                "{:?} {}",
                t[i],
                exact[i]
            );
        }
    }

    #[test]
    fn spearman_of_a_monotone_map_is_one_and_ties_are_averaged() {
        let x: Vec<f64> = (0..100).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| v.powi(3)).collect();
        assert!((spearman(&x, &y).0 - 1.0).abs() < 1e-12);
        assert_eq!(ranks(&[3.0, 1.0, 3.0]), vec![2.5, 1.0, 2.5]);
        assert!(spearman(&[1.0; 10], &y[..10]).0.is_nan());
    }

    #[test]
    fn results_do_not_depend_on_thread_count() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let budget = Budget::fixed(RunPlan::new(10_000, 2, SamplingDesign::Random));
        let run = |threads| {
            crate::montecarlo::engine::thread_pool(Some(threads))
                .expect("pool")
                .install(|| sensitivity_study("system I", &s, 233.0, &budget, 20))
        };
        let (one, three) = (run(1), run(3));
        // Compared as printed, so that the constant weighing error's rank correlation
        // (NaN, shown as —) compares equal; the shortest round-trip digits of every
        // other number are equal only when the numbers are.
        assert_eq!(format!("{one:?}"), format!("{three:?}"));
    }
}
