//! Calibration of the four design constants (report, section Statistical Analysis;
//! docs/model.md §3), the report's two design conditions, and quantiles of any dependent
//! variable over a run.
//!
//! Every search uses the same seed at every trial value (common random numbers), so
//! the objective is a smooth function of the constant rather than Monte Carlo noise.

use serde::Serialize;

use crate::model::descent::{Conditions, Landing, SlopeForm};
use crate::model::units::G;
use crate::montecarlo::engine::{for_each_case, run_chunks, RunPlan};
use crate::montecarlo::sampling::{Dist, LhsBuffer, Sample, Scenario, Var};
use crate::montecarlo::stats::{Histogram, Moments};

/// The bins of the histogram a quantile is read from: `count` bins of `width` from `lo`
/// (its resolution is `width`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bins {
    /// Lower edge of the first bin, in the variable's unit.
    pub lo: f64,
    /// Width of each bin.
    pub width: f64,
    /// Number of bins.
    pub count: usize,
}

impl Bins {
    fn histogram(self) -> Histogram {
        Histogram::new(self.lo, self.width, self.count)
    }
}

/// Quantiles (`fractions`, ascending) and mean of one dependent variable over a run,
/// through a histogram over `bins`.
pub(crate) fn quantiles_of(
    scenario: &Scenario,
    cond: &Conditions,
    plan: &RunPlan,
    field: fn(&Landing) -> f64,
    bins: Bins,
    fractions: &[f64],
) -> (Vec<f64>, f64) {
    let mut m = Moments::default();
    let workers = run_chunks(
        plan,
        || (bins.histogram(), LhsBuffer::default()),
        |(h, buf), k, len| {
            let mut mk = Moments::default();
            for_each_case(scenario, cond, plan, k, len, buf, |_, l| {
                let x = field(l);
                h.add(x);
                mk.add(x);
            });
            mk
        },
        |mk| m.merge(&mk),
    );
    let mut it = workers.into_iter().map(|w| w.0);
    let mut h = it.next().unwrap_or_else(|| bins.histogram());
    it.for_each(|o| h.merge(&o));
    (h.quantiles(fractions), m.mean())
}

/// The report's design conditions (Figures 2 and 3): every variable that drives the
/// burnout height pushed 3.5 σ (or to the end of its range) one way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum DesignCondition {
    /// Condition 1: fastest descent, least thrust, probe tipped, fastest upslope travel
    /// — the primary burns out lowest.
    One,
    /// Condition 2: slowest descent, most thrust, probe square to the ground, travelling
    /// downslope — the load climbs most at burnout.
    Two,
}

/// Value at 3.5 σ above (`up`) or below the mean, or at the end of a uniform range.
fn extreme(d: Dist, up: bool) -> f64 {
    match d {
        Dist::Normal { mean, sd } => {
            if up {
                mean + 3.5 * sd
            } else {
                mean - 3.5 * sd
            }
        }
        Dist::Uniform { min, max } => {
            if up {
                max
            } else {
                min
            }
        }
    }
}

/// The sample of a design condition; variables it does not name stay at their means.
pub fn design_condition(scenario: &Scenario, dc: DesignCondition) -> Sample {
    let mut s = scenario.mean_sample();
    let one = dc == DesignCondition::One;
    let set = |s: &mut Sample, v: Var, up: bool| s.0[v.index()] = extreme(scenario.dist(v), up);
    // Descent velocity: heavy, low pressure, small drag area, high drop zone (low Af).
    set(&mut s, Var::Mass, one);
    set(&mut s, Var::SeaLevelPressure, !one);
    set(&mut s, Var::DragArea, !one);
    set(&mut s, Var::AltitudeFactor, !one);
    set(&mut s, Var::PrimaryThrust, !one);
    set(&mut s, Var::HorizontalVelocity, true);
    // Upslope travel with the probe tipped away (H0 lowest) in condition 1; downslope
    // travel with the probe tipped so that H0 = L in condition 2.
    set(&mut s, Var::Slope, one);
    set(&mut s, Var::Swing, false);
    s
}

/// One calibrated constant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// Variable key.
    pub variable: &'static str,
    /// Value the data held.
    pub before: f64,
    /// Value found.
    pub value: f64,
    /// The criterion, in words.
    pub criterion: String,
    /// What the criterion measured at the value found.
    pub reached: String,
}

/// Result of `tune`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tuning {
    pub cases: u64,
    pub seed: u64,
    pub calibrations: Vec<Calibration>,
}

fn set_mean(s: &mut Scenario, v: Var, mean: f64) {
    let d = match s.dist(v) {
        Dist::Normal { mean: old, sd } => {
            // Keep a relative σ relative (tpn and tsn have σ = 0.018 × mean).
            let sd = if old != 0.0 && (v == Var::PrimaryBurnTime || v == Var::SustainerBurnTime) {
                sd * mean / old
            } else {
                sd
            };
            Dist::Normal { mean, sd }
        }
        Dist::Uniform { min, max } => {
            let h = 0.5 * (max - min);
            Dist::Uniform {
                min: mean - h,
                max: mean + h,
            }
        }
    };
    s.set_dist(v, d);
}

/// Temperatures of the calibration: the envelope's cold and hot ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    pub cold_k: f64,
    pub hot_k: f64,
}

/// Run the four calibrations of docs/model.md §3 in the report's order — L, tpn (then L again,
/// since H2 depends on the burn time), td, tsn — starting from `scenario`'s means.
/// Returns the calibrations and the tuned scenario.
pub fn tune(
    scenario: &Scenario,
    env: Envelope,
    plan: &RunPlan,
    slope_form: SlopeForm,
) -> (Tuning, Scenario) {
    let mut s = scenario.clone();
    let tm = s.temperature_model;
    let calibrator = Calibrator {
        plan,
        env,
        cold: Conditions::new(env.cold_k, &tm, slope_form),
        hot: Conditions::new(env.hot_k, &tm, slope_form),
    };
    // In this order: each calibration starts from the constants before it.
    let calibrations = vec![
        calibrator.probe_length(&mut s),
        calibrator.primary_burn_time(&mut s),
        calibrator.probe_length(&mut s),
        calibrator.delay(&mut s),
        calibrator.sustainer_burn_time(&mut s),
    ];
    (
        Tuning {
            cases: plan.cases,
            seed: plan.seed,
            calibrations,
        },
        s,
    )
}

/// What every calibration runs on: the run plan, the envelope, and the conditions at
/// its cold and hot ends.
struct Calibrator<'p> {
    plan: &'p RunPlan,
    env: Envelope,
    cold: Conditions,
    hot: Conditions,
}

impl Calibrator<'_> {
    /// L: the 2.5th percentile of H2 at the hot end is zero, found by up to six
    /// one-for-one steps; sets it in `s`.
    fn probe_length(&self, s: &mut Scenario) -> Calibration {
        let before = s.dist(Var::ProbeLength).mean();
        let mut p = f64::NAN;
        for _ in 0..6 {
            let (q, _) = quantiles_of(
                s,
                &self.hot,
                self.plan,
                |l| l.h2,
                Bins {
                    lo: -20.0,
                    width: 1e-4,
                    count: 400_000,
                },
                &[0.025],
            );
            p = q[0];
            // H2 moves one-for-one with L (H0 = L·(cos θ + sin θ tan α) ≈ L).
            let l = s.dist(Var::ProbeLength).mean() - p;
            set_mean(s, Var::ProbeLength, l);
            if p.abs() < 2e-4 {
                break;
            }
        }
        Calibration {
            variable: Var::ProbeLength.key(),
            before,
            value: s.dist(Var::ProbeLength).mean(),
            criterion: format!("2.5th percentile of H2 at {} K is zero", self.env.hot_k),
            reached: format!(
                "H2 p2.5 = {} m before the last step",
                crate::output::wording::with_sign(p, 4)
            ),
        }
    }

    /// tpn: minimise the worse of the 97.5th-percentile impact velocities at the two
    /// extremes (the tail the acceptance criteria judge); at the optimum they are about
    /// equal — the report's criterion. Sets it in `s`.
    fn primary_burn_time(&self, s: &mut Scenario) -> Calibration {
        let (plan, env) = (self.plan, self.env);
        let before = s.dist(Var::PrimaryBurnTime).mean();
        let p97_5 = |s: &Scenario, c: &Conditions| {
            quantiles_of(
                s,
                c,
                plan,
                |l| l.vi,
                Bins {
                    lo: -10.0,
                    width: 1e-3,
                    count: 40_000,
                },
                &[0.975],
            )
            .0[0]
        };
        let objective = |tp: f64| {
            let mut t = s.clone();
            set_mean(&mut t, Var::PrimaryBurnTime, tp);
            let (a, b) = (p97_5(&t, &self.cold), p97_5(&t, &self.hot));
            (a.max(b), a, b)
        };
        let tp = golden_min(|x| objective(x).0, 0.5 * before, 1.5 * before, 1e-4);
        let (_, vc, vh) = objective(tp);
        set_mean(s, Var::PrimaryBurnTime, tp);
        Calibration {
            variable: Var::PrimaryBurnTime.key(),
            before,
            value: tp,
            criterion: format!(
                "97.5th-percentile impact velocity at {} K and {} K about equal and minimal",
                env.cold_k, env.hot_k
            ),
            reached: format!(
                "Vi p97.5 {vc:.3} m/s at {} K, {vh:.3} m/s at {} K",
                env.cold_k, env.hot_k
            ),
        }
    }

    /// td: 70 % of the time gravity takes to stop the 2.5th-percentile (most upward)
    /// V2 at the cold end. Sets it in `s`.
    fn delay(&self, s: &mut Scenario) -> Calibration {
        let before = s.dist(Var::Delay).mean();
        let (q, _) = quantiles_of(
            s,
            &self.cold,
            self.plan,
            |l| l.v2,
            Bins {
                lo: -20.0,
                width: 1e-4,
                count: 400_000,
            },
            &[0.025],
        );
        let v2 = q[0];
        let td = if v2 < 0.0 { 0.7 * (-v2) / G } else { 0.0 };
        set_mean(s, Var::Delay, td);
        Calibration {
            variable: Var::Delay.key(),
            before,
            value: td,
            criterion: format!(
                "70 % of the time that brings the 2.5th-percentile V2 at {} K to zero",
                self.env.cold_k
            ),
            reached: format!(
                "V2 p2.5 = {} m/s, stopped in {:.4} s",
                crate::output::wording::with_sign(v2, 3),
                (-v2).max(0.0) / G
            ),
        }
    }

    /// tsn: the sustainer must still burn at the 99th percentile of ti at the cold end
    /// (ti measured with a sustainer that never burns out). Sets it in `s`.
    fn sustainer_burn_time(&self, s: &mut Scenario) -> Calibration {
        let before = s.dist(Var::SustainerBurnTime).mean();
        let mut long = s.clone();
        set_mean(&mut long, Var::SustainerBurnTime, 1e3);
        let (q, _) = quantiles_of(
            &long,
            &self.cold,
            self.plan,
            |l| l.ti,
            Bins {
                lo: 0.0,
                width: 1e-4,
                count: 400_000,
            },
            &[0.99],
        );
        let tsn = q[0] / self.cold.burn_factor;
        set_mean(s, Var::SustainerBurnTime, tsn);
        Calibration {
            variable: Var::SustainerBurnTime.key(),
            before,
            value: tsn,
            criterion: format!(
                "sustainer burn at {} K covers the 99th percentile of ti",
                self.env.cold_k
            ),
            reached: format!(
                "ti p99 = {:.4} s = tsn × {:.4}",
                q[0], self.cold.burn_factor
            ),
        }
    }
}

/// Golden-section minimum of a unimodal `f` on [a, b], to `tol`.
fn golden_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tol {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        let x = golden_min(|x| (x - 0.3).powi(2), 0.0, 1.0, 1e-8);
        assert!((x - 0.3).abs() < 1e-6);
    }

    #[test]
    fn design_condition_one_pushes_every_variable_the_adverse_way() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let one = design_condition(&s, DesignCondition::One);
        let two = design_condition(&s, DesignCondition::Two);
        assert_eq!(one.0[Var::Mass.index()], 3300.0);
        assert_eq!(two.0[Var::Mass.index()], 2650.0);
        assert!((one.0[Var::PrimaryThrust.index()] - (7.0 - 3.5 * 0.29)).abs() < 1e-12);
        assert!((one.0[Var::Slope.index()] - 5.005).abs() < 1e-9);
        assert!((one.0[Var::Swing.index()] + 10.01).abs() < 1e-9);
    }
}
