//! The 14 independent variables of the report's standard case, their distributions, and seeded streams of
//! samples: plain random sampling or Latin hypercube, stratified within each chunk.
//!
//! Distributions are data (`data/variables.json`, read by [`crate::data::variables`]),
//! never constants in code. A sample is the 14 independent draws in the units of that
//! file; [`Scenario::case`] turns one into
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

use crate::model::descent::{Case, CaseSource, TemperatureModel, BATCH};
use crate::model::units::{deg_to_rad, G};
use crate::montecarlo::rng::Streams;
use crate::output::wording::number;

/// Number of independent variables.
pub const N_VARS: usize = 14;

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
pub const NORMAL_SIGMAS_IN_RANGE: f64 = 3.0;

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
];

/// The range of a chart-row pack's thrust factor (its thrust over the nominal).
pub const PACK_FACTOR_RANGE: Range = Range {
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
    pub fn fill(&self, rng: &mut Streams, out: &mut [f64]) {
        match *self {
            Dist::Normal { mean, sd } => rng.fill_normal(out, mean, sd),
            Dist::Uniform { min, max } => rng.fill_uniform(out, min, max),
        }
    }

    /// The value at cumulative probability `u` in (0, 1): used by Latin hypercube sampling.
    pub fn quantile(&self, u: f64) -> f64 {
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
    pub(crate) fn check_in(&self, key: &str, range: &Range) -> Result<(), String> {
        self.check(key)?;
        let (lo, hi, what) = match *self {
            Dist::Normal { mean, sd } => {
                if !range.contains(mean) {
                    return Err(format!(
                        "{key}: mean {} is outside {}",
                        number(mean),
                        range.accepted()
                    ));
                }
                let k = NORMAL_SIGMAS_IN_RANGE;
                (mean - k * sd, mean + k * sd, format!("mean ± {k} sd"))
            }
            Dist::Uniform { min, max } => (min, max, "[min, max]".to_string()),
        };
        if range.contains(lo) && range.contains(hi) {
            Ok(())
        } else {
            Err(format!(
                "{key}: {what} = [{}, {}] leaves {}",
                number(lo),
                number(hi),
                range.accepted()
            ))
        }
    }

    /// Check the parameters: finite, σ ≥ 0, min ≤ max; the message names `key`.
    pub(crate) fn check(&self, key: &str) -> Result<(), String> {
        let finite = |x: f64| x.is_finite();
        match *self {
            Dist::Normal { mean, sd } => {
                if !finite(mean) || !finite(sd) {
                    return Err(format!("{key}: mean and sd must be finite numbers"));
                }
                if sd < 0.0 {
                    return Err(format!("{key}: sd must not be negative (got {sd})"));
                }
            }
            Dist::Uniform { min, max } => {
                if !finite(min) || !finite(max) {
                    return Err(format!("{key}: min and max must be finite numbers"));
                }
                if min > max {
                    return Err(format!("{key}: min {min} is above max {max}"));
                }
            }
        }
        Ok(())
    }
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

/// The distributions of all 14 variables plus the propellant temperature model: what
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
    /// A scenario of the report's aggregate mode: the 14 distributions, indexed by
    /// [`Var::index`] (the thrusts as thrust/mass ratios in G), and the temperature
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
    pub fn check(&self) -> Result<(), String> {
        for v in Var::ALL {
            self.dist(v).check_in(v.key(), &self.range(v))?;
        }
        self.temperature_model.check()
    }

    /// Replace the distribution of `v` (for the thrusts this keeps the mode: in pack
    /// mode `d` is the thrust factor's distribution).
    pub fn set_dist(&mut self, v: Var, d: Dist) {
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

    /// Turn one sample of independent draws into a model case.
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
        let mass = x[Var::Mass.index()];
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
        for (slot, d) in out.0.iter_mut().zip(&self.dists) {
            *slot = d.draw(rng);
        }
    }
}

/// The 14 independent draws of one case, indexed by [`Var::index`], in the units of
/// `variables.json` (degrees, G or pack factor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample(pub [f64; N_VARS]);

/// Sampling design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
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
pub fn for_each_batch(
    scenario: &Scenario,
    design: Design,
    seed: u64,
    chunk: u64,
    len: usize,
    buf: &mut LhsBuffer,
    mut f: impl FnMut(&SampleBatch),
) {
    let mut rng = chunk_rng(seed, chunk);
    let mut batch = SampleBatch::default();
    if design == Design::Lhs {
        fill_lhs(scenario, &mut rng, len, buf);
    }
    let mut start = 0;
    while start < len {
        let n = (len - start).min(BATCH);
        for (j, col) in batch.columns.iter_mut().enumerate() {
            match design {
                Design::Random => scenario.dists[j].fill(&mut rng, &mut col[..n]),
                Design::Lhs => {
                    col[..n].copy_from_slice(&buf.columns[j * len + start..j * len + start + n])
                }
            }
        }
        batch.len = n;
        f(&batch);
        start += n;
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
        for i in (1..len).rev() {
            let j = rng.random_range(0..=i);
            buf.perm.swap(i, j);
        }
        let col = &mut buf.columns[v.index() * len..(v.index() + 1) * len];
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
        for_each_batch(&s, Design::Lhs, 7, 0, n, &mut buf, |batch| {
            for i in 0..batch.len() {
                let m = batch.get(i).0[Var::Mass.index()];
                let k = ((m - lo) / (hi - lo) * n as f64) as usize;
                assert!(!seen[k], "stratum {k} twice");
                seen[k] = true;
            }
        });
        assert!(seen.iter().all(|&b| b));
    }

    #[test]
    fn chunk_streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..4).map(|_| chunk_rng(1, 0).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(chunk_rng(1, 0).next_u64(), chunk_rng(1, 1).next_u64());
        assert_ne!(chunk_rng(1, 0).next_u64(), chunk_rng(2, 0).next_u64());
    }
}
