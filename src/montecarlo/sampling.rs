//! The 14 independent variables of the report's standard case and a 15th, the rigger's
//! weighing error; their distributions, and seeded streams of samples: plain random
//! sampling or Latin hypercube, stratified within each chunk.
//!
//! Distributions are data (`data/variables.json`, read by [`crate::data::variables`]),
//! never constants in code. A sample is the 15 independent draws in the units of that
//! file (the weighing error, not a key of it, is 0 in the aggregate mode and
//! normal(0, `environment.weighing_sd_rel`) in a chart row); [`Scenario::case`] turns one into
//! a model [`Case`]. In the report's aggregate mode the thrust/mass
//! ratios are themselves drawn; for a chart row they are derived from the pack's thrust,
//! a drawn thrust factor and the drawn mass, so mass, descent velocity and thrust ratio
//! stay correlated as they are in the air.
//!
//! Reproducibility: chunk `k` of a run draws from its own generator seeded from the
//! master seed and `k`, so the samples do not depend on how chunks are spread over
//! threads.

use rand::RngExt;
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal as StatrsNormal};

use crate::model::descent::{Case, CaseSource, SensitivityError, TemperatureModel, BATCH};
use crate::model::units::number;
use crate::model::units::{deg_to_rad, G};
use crate::montecarlo::rng::Streams;

/// Number of independent variables: the report's 14 and the weighing error.
pub const N_VARS: usize = 15;

/// The independent variables, in the report's order of description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Var {
    /// M, system mass, kg.
    Mass,
    /// P0, sea-level pressure, kPa.
    SeaLevelPressure,
    /// NFCDS, drag area, m².
    DragArea,
    /// Af, altitude factor.
    AltitudeFactor,
    /// Vh, horizontal velocity, m/s.
    HorizontalVelocity,
    /// α, terrain slope, degrees.
    Slope,
    /// θ, oscillation angle, degrees.
    Swing,
    /// L, probe length, m.
    ProbeLength,
    /// tr, sensor delay and thrust build-up, s.
    SensorDelay,
    /// tpn, primary burn time at 288 K, s.
    PrimaryBurnTime,
    /// Rp/M at 288 K in G (aggregate mode) or the primary pack's thrust factor (row mode).
    PrimaryThrust,
    /// Rs/M at 288 K in G (aggregate mode) or the sustainer pack's thrust factor.
    SustainerThrust,
    /// tsn, sustainer burn time at 288 K, s.
    SustainerBurnTime,
    /// td, delay after primary burnout, s.
    Delay,
    /// ε, the relative error of the rigged weight: the scale reads (1 + ε) × the true
    /// mass. Not one of the report's variables, so appended last: the first 14 columns
    /// of a sample draw the numbers they drew before it existed, and while its σ is 0 it
    /// draws none at all ([`fill_column`]). 0 in the aggregate mode (it is no key of
    /// `variables.json`); normal(0, `environment.weighing_sd_rel`) in a chart row, whose
    /// mass column is then the measured weight.
    WeighingError,
}

impl Var {
    /// All variables, index order.
    pub const ALL: [Var; N_VARS] = [
        Var::Mass,
        Var::SeaLevelPressure,
        Var::DragArea,
        Var::AltitudeFactor,
        Var::HorizontalVelocity,
        Var::Slope,
        Var::Swing,
        Var::ProbeLength,
        Var::SensorDelay,
        Var::PrimaryBurnTime,
        Var::PrimaryThrust,
        Var::SustainerThrust,
        Var::SustainerBurnTime,
        Var::Delay,
        Var::WeighingError,
    ];

    /// Position in a sample.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Key in `variables.json` and in `--set KEY.FIELD=VALUE`.
    pub fn key(self) -> &'static str {
        match self {
            Var::Mass => "mass_kg",
            Var::SeaLevelPressure => "sea_level_pressure_kpa",
            Var::DragArea => "drag_area_m2",
            Var::AltitudeFactor => "altitude_factor",
            Var::HorizontalVelocity => "horizontal_velocity_mps",
            Var::Slope => "slope_deg",
            Var::Swing => "swing_deg",
            Var::ProbeLength => "probe_length_m",
            Var::SensorDelay => "sensor_delay_s",
            Var::PrimaryBurnTime => "primary_burn_time_s",
            Var::PrimaryThrust => "primary_tmr_g",
            Var::SustainerThrust => "sustainer_tmr_g",
            Var::SustainerBurnTime => "sustainer_burn_time_s",
            Var::Delay => "delay_s",
            Var::WeighingError => "weighing_error",
        }
    }

    /// The report's symbol, also accepted on the command line.
    pub fn symbol(self) -> &'static str {
        match self {
            Var::Mass => "M",
            Var::SeaLevelPressure => "P0",
            Var::DragArea => "NFCDS",
            Var::AltitudeFactor => "Af",
            Var::HorizontalVelocity => "Vh",
            Var::Slope => "alpha",
            Var::Swing => "theta",
            Var::ProbeLength => "L",
            Var::SensorDelay => "tr",
            Var::PrimaryBurnTime => "tpn",
            Var::PrimaryThrust => "Rp/M",
            Var::SustainerThrust => "Rs/M",
            Var::SustainerBurnTime => "tsn",
            Var::Delay => "td",
            Var::WeighingError => "eps",
        }
    }

    /// Find a variable by key or symbol (case-insensitive).
    pub fn parse(name: &str) -> Option<Var> {
        Var::ALL
            .into_iter()
            .find(|v| v.key().eq_ignore_ascii_case(name) || v.symbol().eq_ignore_ascii_case(name))
    }
}

/// The physical range of a variable's values: what a distribution of it may describe
/// and where every draw is held ([`Scenario::case`]). Ranges are closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lowest value.
    pub lo: f64,
    /// Highest value.
    pub hi: f64,
    /// The unit, as written after a number (`kg`, `°`, or empty).
    pub unit: &'static str,
    /// Why the range ends where it does, in words.
    pub reason: &'static str,
}

impl Range {
    /// Whether `x` is a finite number in the range.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite() && self.lo <= x && x <= self.hi
    }

    /// `[lo, hi] unit (reason)`, as a refusal says what is accepted.
    pub fn accepted(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "[{}, {}]{unit} ({})",
            number(self.lo),
            number(self.hi),
            self.reason
        )
    }
}

/// A normal distribution is accepted when its mean ± this many σ lies in the variable's
/// range: a draw beyond the range (a chance below 0.14 %, and none for any spread of
/// the report's) is held at the range's end.
pub(crate) const NORMAL_SIGMAS_IN_RANGE: f64 = 3.0;

impl Var {
    /// The physical range of the variable in aggregate mode (the thrusts as
    /// thrust/mass ratios in G). See `data/README.md`.
    pub fn range(self) -> Range {
        let (unit, reason) = match self {
            Var::Mass => ("kg", "a load that is carried and landed"),
            Var::SeaLevelPressure => ("kPa", "sea-level pressures on Earth lie within 87–109 kPa"),
            Var::DragArea => ("m²", "a parachute cluster's drag area"),
            Var::AltitudeFactor => (
                "",
                "(1 − A/44334)^5.2561 for drop zones from −1,500 m to 12,000 m",
            ),
            Var::HorizontalVelocity => (
                "m/s",
                "the wind speeds of system.json, upslope (+) or downslope (−)",
            ),
            Var::Slope => ("°", "the slopes of system.json"),
            Var::Swing => ("°", "the swing angles of system.json"),
            Var::ProbeLength => ("m", "the probe lengths of the design"),
            Var::SensorDelay => ("s", "a delay from probe contact to thrust"),
            Var::PrimaryBurnTime | Var::SustainerBurnTime => {
                ("s", "the burn times of the motor files")
            }
            Var::PrimaryThrust | Var::SustainerThrust => {
                ("G", "the thrust/mass ratios of system.json")
            }
            Var::Delay => ("s", "the delays of system.json"),
            Var::WeighingError => ("", "a scale's relative error of reading"),
        };
        let (lo, hi) = BOUNDS[self.index()];
        Range {
            lo,
            hi,
            unit,
            reason,
        }
    }
}

/// `(lo, hi)` of [`Var::range`] by [`Var::index`], for holding draws cheaply.
const BOUNDS: [(f64, f64); N_VARS] = [
    (1.0, 1e6),
    (50.0, 150.0),
    (0.01, 1e5),
    (0.2, 1.2),
    (-100.0, 100.0),
    (-45.0, 45.0),
    (-60.0, 60.0),
    (0.01, 20.0),
    (0.0, 10.0),
    (0.001, 100.0),
    (0.0, 100.0),
    (0.0, 100.0),
    (0.001, 100.0),
    (0.0, 10.0),
    (-0.5, 0.5),
];

/// The range of a chart-row pack's thrust factor (its thrust over the nominal).
pub(crate) const PACK_FACTOR_RANGE: Range = Range {
    lo: 0.0,
    hi: 10.0,
    unit: "",
    reason: "a multiple of the pack's nominal thrust",
};

/// A checked distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// Normal with mean and standard deviation (σ ≥ 0; σ = 0 is a constant).
    Normal { mean: f64, sd: f64 },
    /// Uniform on [min, max] (min ≤ max).
    Uniform { min: f64, max: f64 },
}

impl Dist {
    /// Mean of the distribution.
    pub fn mean(&self) -> f64 {
        match *self {
            Dist::Normal { mean, .. } => mean,
            Dist::Uniform { min, max } => 0.5 * (min + max),
        }
    }

    /// Standard deviation of the distribution.
    pub fn sd(&self) -> f64 {
        match *self {
            Dist::Normal { sd, .. } => sd,
            Dist::Uniform { min, max } => (max - min) / 12f64.sqrt(),
        }
    }

    /// Draw one value.
    #[inline]
    pub fn draw(&self, rng: &mut Streams) -> f64 {
        match *self {
            Dist::Normal { mean, sd } => mean + sd * rng.normal(),
            Dist::Uniform { min, max } => min + (max - min) * rng.uniform(),
        }
    }

    /// Fill `out` with independent draws.
    #[inline]
    pub(crate) fn fill(&self, rng: &mut Streams, out: &mut [f64]) {
        match *self {
            Dist::Normal { mean, sd } => rng.fill_normal(out, mean, sd),
            Dist::Uniform { min, max } => rng.fill_uniform(out, min, max),
        }
    }

    /// The value at cumulative probability `u` in (0, 1): used by Latin hypercube sampling.
    pub(crate) fn quantile(&self, u: f64) -> f64 {
        match *self {
            Dist::Normal { mean, sd } => {
                if sd == 0.0 {
                    return mean;
                }
                // statrs' inverse CDF; the construction cannot fail for sd > 0.
                match StatrsNormal::new(mean, sd) {
                    Ok(n) => n.inverse_cdf(u),
                    Err(_) => mean,
                }
            }
            Dist::Uniform { min, max } => min + (max - min) * u,
        }
    }

    /// Check the parameters against the variable's physical range: a uniform's ends
    /// within it, a normal's mean ± [`NORMAL_SIGMAS_IN_RANGE`] σ within it. The
    /// message names `key` and says what is accepted.
    pub(crate) fn check_in(&self, key: &'static str, range: &Range) -> Result<(), DistError> {
        self.check(key)?;
        let (lo, hi, what) = match *self {
            Dist::Normal { mean, sd } => {
                if !range.contains(mean) {
                    return Err(DistError::MeanOutside {
                        key,
                        mean,
                        accepted: range.accepted(),
                    });
                }
                let k = NORMAL_SIGMAS_IN_RANGE;
                (mean - k * sd, mean + k * sd, format!("mean ± {k} sd"))
            }
            Dist::Uniform { min, max } => (min, max, "[min, max]".to_string()),
        };
        if range.contains(lo) && range.contains(hi) {
            Ok(())
        } else {
            Err(DistError::Leaves {
                key,
                what,
                lo,
                hi,
                accepted: range.accepted(),
            })
        }
    }

    /// Check the parameters: finite, σ ≥ 0, min ≤ max; the message names `key`.
    pub(crate) fn check(&self, key: &'static str) -> Result<(), DistError> {
        let finite = |x: f64| x.is_finite();
        match *self {
            Dist::Normal { mean, sd } => {
                if !finite(mean) || !finite(sd) {
                    return Err(DistError::NormalNotFinite { key });
                }
                if sd < 0.0 {
                    return Err(DistError::NegativeSd { key, sd });
                }
            }
            Dist::Uniform { min, max } => {
                if !finite(min) || !finite(max) {
                    return Err(DistError::UniformNotFinite { key });
                }
                if min > max {
                    return Err(DistError::Reversed { key, min, max });
                }
            }
        }
        Ok(())
    }
}

/// A distribution refused by `Dist::check` or `Dist::check_in`; the message starts
/// with the variable's key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DistError {
    /// A normal's mean or sd not finite.
    #[error("{key}: mean and sd must be finite numbers")]
    NormalNotFinite { key: &'static str },
    /// A normal's negative sd.
    #[error("{key}: sd must not be negative (got {sd})")]
    NegativeSd { key: &'static str, sd: f64 },
    /// A uniform's min or max not finite.
    #[error("{key}: min and max must be finite numbers")]
    UniformNotFinite { key: &'static str },
    /// A uniform's min above its max.
    #[error("{key}: min {min} is above max {max}")]
    Reversed {
        key: &'static str,
        min: f64,
        max: f64,
    },
    /// A normal's mean outside the variable's range (`accepted` says the range).
    #[error("{key}: mean {} is outside {accepted}", number(*.mean))]
    MeanOutside {
        key: &'static str,
        mean: f64,
        accepted: String,
    },
    /// The span `what` = [lo, hi] (a uniform's ends, a normal's mean ± k sd) leaves
    /// the variable's range.
    #[error("{key}: {what} = [{}, {}] leaves {accepted}", number(*.lo), number(*.hi))]
    Leaves {
        key: &'static str,
        what: String,
        lo: f64,
        hi: f64,
        accepted: String,
    },
}

/// A scenario refused by [`Scenario::check`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A variable's distribution.
    #[error(transparent)]
    Dist(#[from] DistError),
    /// The temperature model.
    #[error(transparent)]
    Temperature(#[from] SensitivityError),
}

/// How a pack's thrust enters the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Thrust {
    /// Aggregate mode: thrust/mass at 288 K is drawn directly, in G.
    RatioG(Dist),
    /// Chart-row mode: a pack of `thrust_n` newtons (288 K) whose thrust is multiplied
    /// by a drawn factor; thrust/mass is then thrust / drawn mass.
    Pack { thrust_n: f64, factor: Dist },
}

impl Thrust {
    fn dist(&self) -> Dist {
        match *self {
            Thrust::RatioG(d) => d,
            Thrust::Pack { factor, .. } => factor,
        }
    }

    /// The range of the drawn value: a ratio in G, or a pack's thrust factor.
    fn range(&self, v: Var) -> Range {
        match self {
            Thrust::RatioG(_) => v.range(),
            Thrust::Pack { .. } => PACK_FACTOR_RANGE,
        }
    }
}

/// The distributions of all 15 variables plus the propellant temperature model: what
/// one Monte Carlo run samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    dists: [Dist; N_VARS],
    /// Primary pack thrust model.
    pub primary: Thrust,
    /// Sustainer pack thrust model.
    pub sustainer: Thrust,
    /// Propellant temperature sensitivities.
    pub temperature_model: TemperatureModel,
}

impl Scenario {
    /// A scenario of the report's aggregate mode: the 15 distributions, indexed by
    /// [`Var::index`] (the thrusts as thrust/mass ratios in G; the weighing error
    /// normal(0, 0) from `variables.json`, which has no key for it), and the temperature
    /// model. [`crate::data::Dataset`] builds the one of the data files.
    pub fn new(dists: [Dist; N_VARS], temperature_model: TemperatureModel) -> Scenario {
        Scenario {
            primary: Thrust::RatioG(dists[Var::PrimaryThrust.index()]),
            sustainer: Thrust::RatioG(dists[Var::SustainerThrust.index()]),
            dists,
            temperature_model,
        }
    }

    /// The distribution of variable `v` (for the thrusts: ratio in G, or pack factor).
    pub fn dist(&self, v: Var) -> Dist {
        match v {
            Var::PrimaryThrust => self.primary.dist(),
            Var::SustainerThrust => self.sustainer.dist(),
            _ => self.dists[v.index()],
        }
    }

    /// The distributions as the random design draws them, in [`Var::index`] order (the
    /// thrusts' as their models hold them).
    pub(crate) fn dists_in_order(&self) -> &[Dist; N_VARS] {
        &self.dists
    }

    /// The physical range of the values of `v` in this scenario (for the thrusts: the
    /// ratio's range in aggregate mode, the factor's in pack mode).
    pub fn range(&self, v: Var) -> Range {
        match v {
            Var::PrimaryThrust => self.primary.range(v),
            Var::SustainerThrust => self.sustainer.range(v),
            _ => v.range(),
        }
    }

    /// Check every distribution against its variable's physical range, and the
    /// temperature model.
    ///
    /// # Errors
    /// The first variable out of range, named by key, with what is accepted.
    pub fn check(&self) -> Result<(), ScenarioError> {
        for v in Var::ALL {
            self.dist(v).check_in(v.key(), &self.range(v))?;
        }
        Ok(self.temperature_model.check()?)
    }

    /// Replace the distribution of `v` (for the thrusts this keeps the mode: in pack
    /// mode `d` is the thrust factor's distribution).
    pub(crate) fn set_dist(&mut self, v: Var, d: Dist) {
        match (v, &mut self.primary, &mut self.sustainer) {
            (Var::PrimaryThrust, Thrust::RatioG(x), _) => *x = d,
            (Var::PrimaryThrust, Thrust::Pack { factor, .. }, _) => *factor = d,
            (Var::SustainerThrust, _, Thrust::RatioG(x)) => *x = d,
            (Var::SustainerThrust, _, Thrust::Pack { factor, .. }) => *factor = d,
            _ => {}
        }
        self.dists[v.index()] = d;
    }

    /// Set σ of the aggregate thrust ratios Rp/M and Rs/M (in G), keeping their means:
    /// an aggregate preset's spread of the motor classes.
    pub fn set_thrust_ratio_sigmas(&mut self, primary_sigma_g: f64, sustainer_sigma_g: f64) {
        for (v, sd) in [
            (Var::PrimaryThrust, primary_sigma_g),
            (Var::SustainerThrust, sustainer_sigma_g),
        ] {
            let mean = self.dist(v).mean();
            self.set_dist(v, Dist::Normal { mean, sd });
        }
    }

    /// Turn one sample of independent draws into a model case. The sample's mass is the
    /// measured weight W; the case's mass is the true mass W / (1 + ε), ε the sample's
    /// weighing error, and the thrust/mass ratios of a chart row's packs and the drag
    /// loading follow it. With ε = 0 the case is the one of the exact-scale model, bit
    /// for bit (W / 1 is W).
    #[inline]
    pub fn case(&self, s: &Sample) -> Case {
        // Every draw held within its variable's physical range: the parameters are
        // checked to keep mean ± 3 σ inside it, so this only cuts a normal's far tail
        // (a negative mass, a pressure of zero), which the model has no answer for.
        let mut x = s.0;
        for (i, slot) in x.iter_mut().enumerate() {
            *slot = slot.clamp(BOUNDS[i].0, BOUNDS[i].1);
        }
        for (v, t) in [
            (Var::PrimaryThrust, &self.primary),
            (Var::SustainerThrust, &self.sustainer),
        ] {
            if let Thrust::Pack { .. } = t {
                let slot = &mut x[v.index()];
                *slot = s.0[v.index()].clamp(PACK_FACTOR_RANGE.lo, PACK_FACTOR_RANGE.hi);
            }
        }
        // The mass column is the rigger's measured weight W = (1 + ε)·M; the model
        // flies the true mass M = W/(1 + ε) (exactly W when ε = 0).
        let mass = x[Var::Mass.index()] / (1.0 + x[Var::WeighingError.index()]);
        let accel = |t: &Thrust, draw: f64| match *t {
            Thrust::RatioG(_) => draw * G,
            Thrust::Pack { thrust_n, .. } => thrust_n * draw / mass,
        };
        Case {
            mass_kg: mass,
            p0_kpa: x[Var::SeaLevelPressure.index()],
            drag_area_m2: x[Var::DragArea.index()],
            altitude_factor: x[Var::AltitudeFactor.index()],
            horizontal_velocity_mps: x[Var::HorizontalVelocity.index()],
            slope_rad: deg_to_rad(x[Var::Slope.index()]),
            swing_rad: deg_to_rad(x[Var::Swing.index()]),
            probe_length_m: x[Var::ProbeLength.index()],
            sensor_delay_s: x[Var::SensorDelay.index()],
            primary_burn_time_s: x[Var::PrimaryBurnTime.index()],
            primary_accel_mps2: accel(&self.primary, x[Var::PrimaryThrust.index()]),
            sustainer_accel_mps2: accel(&self.sustainer, x[Var::SustainerThrust.index()]),
            sustainer_burn_time_s: x[Var::SustainerBurnTime.index()],
            delay_s: x[Var::Delay.index()],
        }
    }

    /// A sample with every variable at its mean.
    pub fn mean_sample(&self) -> Sample {
        let mut s = Sample([0.0; N_VARS]);
        for v in Var::ALL {
            s.0[v.index()] = self.dist(v).mean();
        }
        s
    }

    /// Draw one sample by plain random sampling.
    #[inline]
    pub fn draw(&self, rng: &mut Streams, out: &mut Sample) {
        // `dists` mirrors the thrust models' distributions (kept so by `set_dist`).
        for ((slot, d), v) in out.0.iter_mut().zip(&self.dists).zip(Var::ALL) {
            *slot = if draws_nothing(v, d) {
                d.mean()
            } else {
                d.draw(rng)
            };
        }
    }
}

/// The 15 independent draws of one case, indexed by [`Var::index`], in the units of
/// `variables.json` (degrees, G or pack factor; the weighing error unitless). The mass
/// is the measured weight: [`Scenario::case`] lands the true mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample(pub [f64; N_VARS]);

/// Sampling design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SamplingDesign {
    /// Independent random draws.
    #[default]
    Random,
    /// Latin hypercube, stratified within each chunk of cases.
    Lhs,
}

/// The random streams of chunk `chunk` of a run with master seed `seed`.
pub fn chunk_rng(seed: u64, chunk: u64) -> Streams {
    // SplitMix64 finaliser of (seed, chunk): distinct chunks get unrelated states.
    let z = seed
        ^ chunk
            .wrapping_add(1)
            .wrapping_mul(crate::montecarlo::rng::GOLDEN_GAMMA);
    Streams::new(crate::montecarlo::rng::mix64(z))
}

/// Reusable buffers for Latin hypercube chunks (one per worker, not per case).
#[derive(Default)]
pub struct LhsBuffer {
    columns: Vec<f64>,
    perm: Vec<u32>,
}

/// Up to [`BATCH`] samples, one column per variable.
#[derive(Debug, Clone)]
pub struct SampleBatch {
    /// Samples held (the first `len` of each column).
    pub(crate) len: usize,
    /// One column per variable, [`Var::index`] order.
    pub(crate) columns: [[f64; BATCH]; N_VARS],
}

impl Default for SampleBatch {
    fn default() -> Self {
        SampleBatch {
            len: 0,
            columns: [[0.0; BATCH]; N_VARS],
        }
    }
}

impl SampleBatch {
    /// Samples held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// No sample held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Sample `i` (< `len`).
    #[inline(always)]
    pub fn get(&self, i: usize) -> Sample {
        Sample(std::array::from_fn(|j| self.columns[j][i]))
    }

    /// The cases these samples make under `scenario`, for [`crate::model::descent::land_batch`].
    pub fn cases<'a>(&'a self, scenario: &'a Scenario) -> BatchCases<'a> {
        BatchCases {
            scenario,
            samples: self,
        }
    }
}

/// A [`SampleBatch`] read as model cases through [`Scenario::case`].
#[derive(Clone, Copy)]
pub struct BatchCases<'a> {
    scenario: &'a Scenario,
    samples: &'a SampleBatch,
}

impl CaseSource for BatchCases<'_> {
    fn len(&self) -> usize {
        self.samples.len
    }

    #[inline(always)]
    fn case(&self, i: usize) -> Case {
        self.scenario.case(&self.samples.get(i))
    }
}

/// Visit the `len` samples of chunk `chunk` of a run seeded with `seed`, [`BATCH`] at a
/// time. The random design fills each batch column by column (variable by variable)
/// from the chunk's streams; Latin hypercube fills the chunk's columns into `buf`
/// first. Nothing is allocated per sample.
#[inline]
pub(crate) fn for_each_batch(
    scenario: &Scenario,
    design: SamplingDesign,
    seed: u64,
    chunk: u64,
    len: usize,
    buf: &mut LhsBuffer,
    mut f: impl FnMut(&SampleBatch),
) {
    let mut rng = chunk_rng(seed, chunk);
    let mut batch = SampleBatch::default();
    if design == SamplingDesign::Lhs {
        fill_lhs(scenario, &mut rng, len, buf);
    }
    let mut start = 0;
    while start < len {
        let n = (len - start).min(BATCH);
        for (j, col) in batch.columns.iter_mut().enumerate() {
            match design {
                SamplingDesign::Random => {
                    fill_column(Var::ALL[j], &scenario.dists[j], &mut rng, &mut col[..n])
                }
                SamplingDesign::Lhs => {
                    col[..n].copy_from_slice(&buf.columns[j * len + start..j * len + start + n])
                }
            }
        }
        batch.len = n;
        f(&batch);
        start += n;
    }
}

/// Whether `v` draws no random number under `d`: the weighing error while its σ is 0
/// (it is then its mean, 0, exactly). The report's 14 variables always draw, constant or
/// not, so that their streams are what they were.
#[inline(always)]
pub(crate) fn draws_nothing(v: Var, d: &Dist) -> bool {
    v == Var::WeighingError && d.sd() == 0.0
}

/// Fill `out` with independent draws of `d`, the distribution of `v`: every batch
/// column of the random design and of the tail estimator's constants is filled here.
/// The weighing error draws nothing while its σ is 0 (`draws_nothing`), so that an
/// exact-scale run draws from each chunk's streams exactly the numbers it drew before
/// the variable was added, and lands the same cases bit for bit.
#[inline]
pub fn fill_column(v: Var, d: &Dist, rng: &mut Streams, out: &mut [f64]) {
    if draws_nothing(v, d) {
        out.fill(d.mean());
    } else {
        d.fill(rng, out);
    }
}

/// Latin hypercube over `len` cases: for each variable an independent random
/// permutation of the `len` equal-probability strata, one uniform draw inside each.
fn fill_lhs(scenario: &Scenario, streams: &mut Streams, len: usize, buf: &mut LhsBuffer) {
    let rng = streams.spare();
    buf.columns.resize(N_VARS * len, 0.0);
    buf.perm.clear();
    buf.perm.extend(0..len as u32);
    let n = len as f64;
    for v in Var::ALL {
        let d = scenario.dist(v);
        let col = &mut buf.columns[v.index() * len..(v.index() + 1) * len];
        if draws_nothing(v, &d) {
            // Last in the order, so skipping it changes no other column's draws.
            col.fill(d.mean());
            continue;
        }
        for i in (1..len).rev() {
            let j = rng.random_range(0..=i);
            buf.perm.swap(i, j);
        }
        for (slot, &stratum) in col.iter_mut().zip(buf.perm.iter()) {
            // (stratum + U)/n with U in (0, 1): never exactly 0 or 1.
            let u: f64 = rng.random::<f64>().max(f64::EPSILON);
            *slot = d.quantile((f64::from(stratum) + u) / n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn embedded() -> Scenario {
        crate::data::Dataset::embedded()
            .expect("embedded data set")
            .scenario
    }

    #[test]
    fn lhs_puts_exactly_one_draw_in_each_stratum() {
        let s = embedded();
        let mut buf = LhsBuffer::default();
        let n = 1000;
        let mut seen = vec![false; n];
        let (lo, hi) = (2650.0, 3300.0);
        for_each_batch(&s, SamplingDesign::Lhs, 7, 0, n, &mut buf, |batch| {
            for i in 0..batch.len() {
                let m = batch.get(i).0[Var::Mass.index()];
                let k = ((m - lo) / (hi - lo) * n as f64) as usize;
                assert!(!seen[k], "stratum {k} twice");
                seen[k] = true;
            }
        });
        assert!(seen.iter().all(|&b| b));
    }

    /// The embedded scenario with the mass uniform on [a, b] (the measured weight) and
    /// the weighing error normal(0, σ), as a chart row has them.
    fn weighed(a: f64, b: f64, sigma: f64) -> Scenario {
        let mut s = embedded();
        s.set_dist(Var::Mass, Dist::Uniform { min: a, max: b });
        s.set_dist(
            Var::WeighingError,
            Dist::Normal {
                mean: 0.0,
                sd: sigma,
            },
        );
        s
    }

    /// Measured weight W ~ U[a, b], ε ~ normal(0, σ) independent of it, true mass
    /// M = W/(1 + ε). Then E[M] = E[W]·E[(1+ε)⁻¹] and E[M²] = E[W²]·E[(1+ε)⁻²], with
    /// E[W] = (a + b)/2, E[W²] = (a² + ab + b²)/3, and, expanding (1+ε)⁻¹ = Σ(−ε)^k,
    /// (1+ε)⁻² = Σ(k+1)(−ε)^k and taking E[ε^2j] = (2j − 1)!!·σ^2j (odd moments 0):
    ///
    /// E[(1+ε)⁻¹] = 1 + σ² + 3σ⁴ + 15σ⁶ + 105σ⁸ + …,
    /// E[(1+ε)⁻²] = 1 + 3σ² + 15σ⁴ + 105σ⁶ + 945σ⁸ + …
    ///
    /// (an asymptotic series: ε is held within [−0.5, 0.5], which at σ = 0.03 cuts
    /// 16.7 σ tails, a probability of order 1e-62, and the terms after σ⁸ are below
    /// 1e-12 relative). At σ = 0.03 the weighing moves E[M] by 0.090 % (2.7 kg on
    /// 2,975) and E[M²] by 0.27 %; with 2²⁰ cases the sample means' standard errors
    /// are 0.20 kg and 0.014 % of E[M²]: the effect is over 13 standard errors. Each
    /// moment must lie within 4 standard errors (of the sample itself) of its closed
    /// form, and the exact scale's moments E[W], E[W²] must be rejected at 8.
    #[test]
    fn true_mass_of_a_row_has_the_closed_form_moments() {
        let (a, b, sigma) = (2650.0, 3300.0, 0.03);
        let s = weighed(a, b, sigma);
        let (s2, s4, s6, s8) = (sigma.powi(2), sigma.powi(4), sigma.powi(6), sigma.powi(8));
        let inv1 = 1.0 + s2 + 3.0 * s4 + 15.0 * s6 + 105.0 * s8;
        let inv2 = 1.0 + 3.0 * s2 + 15.0 * s4 + 105.0 * s6 + 945.0 * s8;
        let ew = 0.5 * (a + b);
        let ew2 = (a * a + a * b + b * b) / 3.0;
        let (mut n, mut m1, mut m2, mut m4) = (0.0f64, 0.0, 0.0, 0.0);
        let mut buf = LhsBuffer::default();
        for chunk in 0..16 {
            for_each_batch(
                &s,
                SamplingDesign::Random,
                11,
                chunk,
                1 << 16,
                &mut buf,
                |batch| {
                    for i in 0..batch.len() {
                        let m = s.case(&batch.get(i)).mass_kg;
                        n += 1.0;
                        m1 += m;
                        m2 += m * m;
                        m4 += m * m * m * m;
                    }
                },
            );
        }
        let (m1, m2, m4) = (m1 / n, m2 / n, m4 / n);
        let se1 = ((m2 - m1 * m1) / n).sqrt();
        let se2 = ((m4 - m2 * m2) / n).sqrt();
        let z1 = (m1 - ew * inv1) / se1;
        let z2 = (m2 - ew2 * inv2) / se2;
        assert!(z1.abs() < 4.0, "E[M] {m1} vs {} ({z1:.2} se)", ew * inv1);
        assert!(z2.abs() < 4.0, "E[M²] {m2} vs {} ({z2:.2} se)", ew2 * inv2);
        // The test has the power to see the weighing: the exact scale's moments are
        // far outside.
        assert!((m1 - ew) / se1 > 8.0, "E[M] {m1} vs E[W] {ew}");
        assert!((m2 - ew2) / se2 > 8.0, "E[M²] {m2} vs E[W²] {ew2}");
    }

    /// With σ = 0 the weighing error draws no number: every batch's first 14 columns
    /// are the ones the 14-variable sampler drew (each chunk's streams filled column
    /// by column, batch by batch, as before the 15th variable), ε is 0, and each
    /// case's mass is the drawn weight bit for bit. With σ > 0 the 14 columns of the
    /// first batch are still those (ε is drawn after them).
    #[test]
    fn an_exact_scale_draws_and_lands_what_the_fourteen_variables_did() {
        let exact = weighed(2650.0, 3300.0, 0.0);
        let len = 3 * BATCH + 17;
        let mut before = chunk_rng(5, 3);
        let mut visited = false;
        let mut buf = LhsBuffer::default();
        for_each_batch(
            &exact,
            SamplingDesign::Random,
            5,
            3,
            len,
            &mut buf,
            |batch| {
                let n = batch.len();
                for (j, col) in batch.columns.iter().enumerate().take(14) {
                    let mut old = [0.0; BATCH];
                    exact.dists[j].fill(&mut before, &mut old[..n]);
                    let same = col[..n]
                        .iter()
                        .zip(&old[..n])
                        .all(|(x, y)| x.to_bits() == y.to_bits());
                    assert!(same, "column {j} differs from the 14-variable draws");
                }
                for i in 0..n {
                    let smp = batch.get(i);
                    assert_eq!(
                        smp.0[Var::WeighingError.index()].to_bits(),
                        0.0f64.to_bits()
                    );
                    let c = exact.case(&smp);
                    assert_eq!(c.mass_kg.to_bits(), smp.0[Var::Mass.index()].to_bits());
                }
                visited = true;
            },
        );
        assert!(visited);
        // σ > 0: the first batch's 14 columns unchanged, ε drawn, the mass divided.
        let noisy = weighed(2650.0, 3300.0, 0.005);
        let mut seen = false;
        for_each_batch(&exact, SamplingDesign::Random, 5, 3, BATCH, &mut buf, |e| {
            for_each_batch(
                &noisy,
                SamplingDesign::Random,
                5,
                3,
                BATCH,
                &mut LhsBuffer::default(),
                |w| {
                    assert_eq!(e.columns[..14], w.columns[..14]);
                    let smp = w.get(0);
                    let eps = smp.0[Var::WeighingError.index()];
                    assert!(eps != 0.0 && eps.abs() < 0.05);
                    let m = noisy.case(&smp).mass_kg;
                    assert_eq!(m, smp.0[Var::Mass.index()] / (1.0 + eps));
                    seen = true;
                },
            );
        });
        assert!(seen);
    }

    #[test]
    fn chunk_streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..4).map(|_| chunk_rng(1, 0).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(chunk_rng(1, 0).next_u64(), chunk_rng(1, 1).next_u64());
        assert_ne!(chunk_rng(1, 0).next_u64(), chunk_rng(2, 0).next_u64());
    }
}
