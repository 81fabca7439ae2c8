//! The one-body descent model: regions I–IV of the report (eqs. 1–15, Appendix B) with
//! the errata of docs/model.md §6 applied, and every regime the report left open resolved.
//!
//! Sign convention: velocities positive downward, heights above local ground. The load
//! moves upslope at `Vh`, so the ground rises under it at `w = Vh·tan α` and the closing
//! speed is `V + w` in every region.
//!
//! Region II (primary burn) is solved exactly. With `a = G − Rp/M` (signed),
//! `B = G/V0²` and `ω = sqrt(|a|·B)`, the report's tan/ln cos solution (eqs. 5–6) can be
//! written without any inverse trigonometric function:
//!
//! ```text
//! D(t) = C(t) + V0·B·S(t)          fallen(t) = ln D(t) / B
//! V(t) = (V0·C(t) + a·S(t)) / D(t)
//! ```
//!
//! where `C = cos ωt`, `S = sin(ωt)/ω` when thrust exceeds weight (`a < 0`), and
//! `C = cosh ωt`, `S = sinh(ωt)/ω` when it does not (`a > 0`, the hyperbolic case);
//! `a = 0` is the common limit `C = 1`, `S = t`. This is algebraically identical to the
//! printed form (checked against Table C1) and costs one `sin_cos` (or `exp`) and one `ln`.

use crate::model::units::G;

mod batch;
pub mod fastmath;
pub use batch::{land_batch, land_batch_above, CaseSource, LandingBatch, BATCH};

/// Independent variables of one landing, in SI units (angles in radians,
/// thrust/mass as accelerations in m/s²). Burn times and thrusts are the nominal
/// 288 K values; [`Conditions`] applies the temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// System mass M, kg.
    pub mass_kg: f64,
    /// Sea-level pressure P0, kPa.
    pub p0_kpa: f64,
    /// Drag area NFCDS, m².
    pub drag_area_m2: f64,
    /// Altitude factor Af (1 at sea level).
    pub altitude_factor: f64,
    /// Horizontal velocity Vh, m/s.
    pub horizontal_velocity_mps: f64,
    /// Terrain slope α, rad (positive uphill).
    pub slope_rad: f64,
    /// Oscillation (swing) angle θ, rad.
    pub swing_rad: f64,
    /// Probe length L, m.
    pub probe_length_m: f64,
    /// Sensor delay and thrust build-up tr, s.
    pub sensor_delay_s: f64,
    /// Primary burn time at 288 K, tpn, s.
    pub primary_burn_time_s: f64,
    /// Primary thrust/mass Rpn/M at 288 K, m/s².
    pub primary_accel_mps2: f64,
    /// Sustainer thrust/mass Rsn/M at 288 K, m/s².
    pub sustainer_accel_mps2: f64,
    /// Sustainer burn time at 288 K, tsn, s.
    pub sustainer_burn_time_s: f64,
    /// Delay between primary burnout and sustainer ignition td, s.
    pub delay_s: f64,
}

/// How the sustainer equation (report eq. 14) treats the slope term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SlopeForm {
    /// Closing speed `V3 + w`, consistent with eqs. 2, 6 and 12 (erratum 3 in docs/model.md).
    #[default]
    Corrected,
    /// The printed eq. 14, `(−V3 + Vh·tan α)`: closing speed `V3 − w`. For comparison only.
    Printed,
}

/// Propellant temperature sensitivities (report eqs. 10, 15, 17, 18).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemperatureModel {
    /// Relative thrust change per kelvin above 288 K (report: 0.00198).
    pub thrust_per_k: f64,
    /// Relative burn-time change per kelvin above 288 K (report: −0.0013).
    pub burn_time_per_k: f64,
}

/// Largest |sensitivity| of the temperature model, per K: keeps the factors
/// 1 + k·(T − 288) within [0.31, 1.69] over 150–400 K (the report's are 0.00198 and
/// −0.0013).
pub const MAX_SENSITIVITY_PER_K: f64 = 0.005;

impl TemperatureModel {
    /// Check both sensitivities against [`MAX_SENSITIVITY_PER_K`].
    ///
    /// # Errors
    /// The key of the first one out of range, with what is accepted.
    pub fn check(&self) -> Result<(), SensitivityError> {
        for (key, k) in [
            ("thrust_per_k", self.thrust_per_k),
            ("burn_time_per_k", self.burn_time_per_k),
        ] {
            if !(k.is_finite() && k.abs() <= MAX_SENSITIVITY_PER_K) {
                return Err(SensitivityError { key, value: k });
            }
        }
        Ok(())
    }
}

/// A temperature sensitivity refused by [`TemperatureModel::check`]: the message starts
/// with `temperature_model.KEY: `.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "temperature_model.{key}: {} is outside [-{m}, {m}] per K (a thrust or burn time that changes by 1 + k·(T − 288) must stay positive over 150–400 K)",
    crate::model::units::number(*.value),
    m = MAX_SENSITIVITY_PER_K
)]
pub struct SensitivityError {
    /// `thrust_per_k` or `burn_time_per_k`.
    pub key: &'static str,
    /// The refused sensitivity, per K.
    pub value: f64,
}

impl Default for TemperatureModel {
    fn default() -> Self {
        TemperatureModel {
            thrust_per_k: 0.00198,
            burn_time_per_k: -0.0013,
        }
    }
}

/// The environment of a run: ambient (= propellant) temperature and model options,
/// with the temperature factors computed once rather than per case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Ambient temperature T, K (the propellant temperature Tp is taken equal to it).
    pub temperature_k: f64,
    /// Thrust multiplier 1 + 0.00198 (T − 288).
    pub thrust_factor: f64,
    /// Burn-time multiplier 1 − 0.0013 (T − 288).
    pub burn_factor: f64,
    /// Slope term of eq. 14.
    pub slope_form: SlopeForm,
}

impl Conditions {
    /// Conditions at `temperature_k` with the given propellant sensitivities.
    pub fn new(temperature_k: f64, tm: &TemperatureModel, slope_form: SlopeForm) -> Self {
        let dt = temperature_k - crate::model::units::T_STANDARD_K;
        Conditions {
            temperature_k,
            thrust_factor: 1.0 + tm.thrust_per_k * dt,
            burn_factor: 1.0 + tm.burn_time_per_k * dt,
            slope_form,
        }
    }
}

/// Which phase of the descent the impact happened in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// Ground reached during the sensor delay, before any thrust (H1 < 0).
    BeforeIgnition,
    /// Ground reached while the primary motors burn (H2 < 0: burnout below ground).
    PrimaryBurn,
    /// Ground reached in free fall between primary burnout and sustainer ignition (H3 < 0).
    Delay,
    /// Ground reached while the sustainer burns: the designed case.
    Sustainer,
    /// The sustainer burned out above ground (ti > ts, or it held the load up) and
    /// the load fell freely from there.
    AfterSustainerBurnout,
}

impl Regime {
    /// Every regime, in the order of the descent.
    pub const ALL: [Regime; 5] = [
        Regime::BeforeIgnition,
        Regime::PrimaryBurn,
        Regime::Delay,
        Regime::Sustainer,
        Regime::AfterSustainerBurnout,
    ];

    /// Position in [`Regime::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The snake_case name used in JSON and CSV.
    pub fn name(self) -> &'static str {
        match self {
            Regime::BeforeIgnition => "before_ignition",
            Regime::PrimaryBurn => "primary_burn",
            Regime::Delay => "delay",
            Regime::Sustainer => "sustainer",
            Regime::AfterSustainerBurnout => "after_sustainer_burnout",
        }
    }
}

/// The nine dependent variables of one landing, plus how it ended.
///
/// Heights are those the undisturbed formulas give at the end of each region, so
/// `h2 < 0` means the primary would have burned out below ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// Height at probe contact H0, m.
    pub h0: f64,
    /// Height at start of primary thrust H1, m.
    pub h1: f64,
    /// Height at primary burnout H2, m.
    pub h2: f64,
    /// Height at sustainer ignition H3, m.
    pub h3: f64,
    /// Descent velocity V0, m/s.
    pub v0: f64,
    /// Velocity at primary burnout V2, m/s (negative: climbing).
    pub v2: f64,
    /// Velocity at sustainer ignition V3, m/s.
    pub v3: f64,
    /// Time to impact ti, s, as the report defines it for the regime: from sustainer
    /// ignition (sustainer, after burnout), from primary burnout (delay), from primary
    /// ignition (primary burn), from probe contact (before ignition).
    pub ti: f64,
    /// Vertical impact velocity Vi, m/s.
    pub vi: f64,
    /// Phase in which the ground was reached.
    pub regime: Regime,
    /// The load was moving upward at primary burnout (V2 < 0).
    pub climbing: bool,
}

/// Closed-form state of the primary burn (region II) for one case.
#[derive(Debug, Clone, Copy)]
struct Burn {
    v0: f64,
    /// a = G − Rp/M, m/s² (negative when thrust exceeds weight).
    a: f64,
    /// B = G/V0², 1/m.
    b: f64,
    /// ω = sqrt(|a|·B), 1/s.
    omega: f64,
}

impl Burn {
    #[inline(always)]
    fn new(v0: f64, primary_accel: f64) -> Burn {
        let a = G - primary_accel;
        let b = G / (v0 * v0);
        Burn {
            v0,
            a,
            b,
            omega: (a.abs() * b).sqrt(),
        }
    }

    /// C(t) and S(t) of the module documentation.
    #[inline]
    fn c_s(&self, t: f64) -> (f64, f64) {
        let x = self.omega * t;
        if x < SERIES_MAX {
            // Series about ωt = 0: exact to f64 precision here, and the a = 0 limit.
            let x2 = if self.a < 0.0 { -x * x } else { x * x };
            (1.0 + 0.5 * x2, t * (1.0 + x2 / 6.0))
        } else if self.a < 0.0 {
            let (s, c) = x.sin_cos();
            (c, s / self.omega)
        } else {
            let e = x.exp();
            let ei = 1.0 / e;
            (0.5 * (e + ei), 0.5 * (e - ei) / self.omega)
        }
    }

    /// D = C + V0·B·S.
    #[inline(always)]
    fn denominator(&self, c: f64, s: f64) -> f64 {
        c + self.v0 * self.b * s
    }

    /// Distance fallen and velocity from C, S, D and ln D (D > 0).
    #[inline(always)]
    fn state(&self, c: f64, s: f64, d: f64, ln_d: f64) -> (f64, f64) {
        (ln_d / self.b, (self.v0 * c + self.a * s) / d)
    }

    /// Distance fallen and velocity after burning for `t` seconds.
    #[inline]
    fn at(&self, t: f64) -> (f64, f64) {
        if self.a > 0.0 && self.omega * t > EXP_MAX {
            // Thrust below weight for so long that cosh ωt would overflow: the load
            // has reached its terminal speed u = sqrt(a/B). With e^(−2ωt) = 0,
            // D = e^(ωt)/2 · (1 + V0/u) and V = u exactly.
            let u = (self.a / self.b).sqrt();
            let ln_d = self.omega * t - std::f64::consts::LN_2 + (self.v0 / u).ln_1p();
            return (ln_d / self.b, u);
        }
        let (c, s) = self.c_s(t);
        let d = self.denominator(c, s);
        if d > 0.0 {
            self.state(c, s, d, d.ln())
        } else {
            self.beyond_reversal(t)
        }
    }

    /// Far outside the documented ranges (very long burns) the printed solution, which
    /// keeps the drag term's sign after the load turns upward, diverges. There the drag
    /// is taken to oppose the motion: after the velocity reaches zero at t0 the load
    /// climbs towards the terminal upward speed sqrt(|a|/B). Only reached with a < 0.
    fn beyond_reversal(&self, t: f64) -> (f64, f64) {
        let abs_a = -self.a;
        let t0 = (self.v0 * self.omega / abs_a).atan() / self.omega;
        let (c0, s0) = self.c_s(t0);
        let fallen0 = self.denominator(c0, s0).ln() / self.b;
        let x = self.omega * (t - t0);
        let u_t = (abs_a / self.b).sqrt();
        // ln cosh x without overflow: |x| − ln 2 + ln(1 + e^(−2|x|)) far out.
        let ln_cosh = if x.abs() > EXP_MAX {
            x.abs() - std::f64::consts::LN_2 + (-2.0 * x.abs()).exp().ln_1p()
        } else {
            x.cosh().ln()
        };
        let rise = ln_cosh / self.b;
        (fallen0 - rise, -u_t * x.tanh())
    }
}

/// Above this argument `exp` and `cosh` come near overflow (e^709.8 is the largest
/// f64); the burn takes its limiting forms there.
const EXP_MAX: f64 = 700.0;

/// Below this ωt the burn uses its series (see [`Burn::c_s`]).
const SERIES_MAX: f64 = 1e-4;

/// Smallest positive t with `h − u·t − g·t²/2 = 0`, if any (h ≥ 0).
#[inline]
fn first_ground_contact(h: f64, u: f64, g: f64) -> Option<f64> {
    if h <= 0.0 {
        return Some(0.0);
    }
    if g == 0.0 {
        return (u > 0.0).then(|| h / u);
    }
    let disc = u * u + 2.0 * g * h;
    if disc < 0.0 {
        return None;
    }
    if u > 0.0 || g > 0.0 {
        Some(contact_time(h, u, g, disc.sqrt()))
    } else {
        // Moving away from the ground while decelerated upward: never meets it.
        None
    }
}

/// The first positive root of `h − u·t − g·t²/2 = 0` given `root` = sqrt(u² + 2gh),
/// for u > 0 or g > 0: the stable form for u > 0 (for g < 0 the root exists since
/// u > 0), the plain one otherwise. A select, not a branch, in the batch kernel.
#[inline(always)]
fn contact_time(h: f64, u: f64, g: f64, root: f64) -> f64 {
    if u > 0.0 {
        2.0 * h / (u + root)
    } else {
        (root - u) / g
    }
}

/// Region I: the ground's rise under the drift `w = Vh·tan α`, the descent velocity,
/// and the heights at probe contact and at ignition (eqs. 1–4).
#[derive(Debug, Clone, Copy)]
struct Approach {
    w: f64,
    v0: f64,
    h0: f64,
    h1: f64,
}

impl Approach {
    #[inline(always)]
    fn new(case: &Case, cond: &Conditions, tan_a: f64, (sin_t, cos_t): (f64, f64)) -> Approach {
        let w = case.horizontal_velocity_mps * tan_a;
        let v0 = crate::model::atmosphere::descent_velocity(
            case.mass_kg,
            cond.temperature_k,
            case.p0_kpa,
            case.drag_area_m2,
            case.altitude_factor,
        );
        let h0 = case.probe_length_m * (cos_t + sin_t * tan_a);
        let h1 = h0 - (v0 + w) * case.sensor_delay_s;
        Approach { w, v0, h0, h1 }
    }

    /// A landing that ends here (before ignition) until later regions say otherwise.
    #[inline(always)]
    fn landing(&self) -> Landing {
        Landing {
            h0: self.h0,
            h1: self.h1,
            h2: self.h1,
            h3: self.h1,
            v0: self.v0,
            v2: self.v0,
            v3: self.v0,
            ti: 0.0,
            vi: self.v0,
            regime: Regime::BeforeIgnition,
            climbing: false,
        }
    }
}

/// Region III: free fall for `td` from burnout at height `h2`, velocity `v2`
/// (erratum 2: G·td²/2). Returns (V3, H3).
#[inline(always)]
fn coast(v2: f64, h2: f64, w: f64, td: f64) -> (f64, f64) {
    (v2 + G * td, h2 - v2 * td - 0.5 * G * td * td - w * td)
}

/// Region IV's constants: burn time ts, net downward acceleration G − Rs/M, and the
/// closing speed at ignition (eq. 14 in the chosen form).
#[derive(Debug, Clone, Copy)]
struct Sustain {
    ts: f64,
    g: f64,
    u: f64,
}

impl Sustain {
    #[inline(always)]
    fn new(case: &Case, cond: &Conditions, v3: f64, w: f64) -> Sustain {
        Sustain {
            ts: case.sustainer_burn_time_s * cond.burn_factor,
            g: G - case.sustainer_accel_mps2 * cond.thrust_factor,
            u: match cond.slope_form {
                SlopeForm::Corrected => v3 + w,
                SlopeForm::Printed => v3 - w,
            },
        }
    }
}

/// Land one case: regions I–IV and the regimes between them.
///
/// Almost every case takes a common path — the sustainer lands it, or the ground is
/// reached in the delay before it, every argument within the domains of
/// [`crate::model::descent::fastmath`] — and is landed by one straight line of
/// arithmetic that [`land_batch`] runs on many cases at once. Any other case goes
/// through the general path. A case gives the same bits landed here or in a batch.
#[inline]
pub fn land(case: &Case, cond: &Conditions) -> Landing {
    let (l, common) = land_common(case, cond);
    if common {
        l
    } else {
        land_general(case, cond)
    }
}

/// The common paths without a branch: the landing, and whether it is valid (impact
/// under the sustainer or in the delay before it, every elementary function within
/// its polynomial's domain).
/// Where it is not valid the values are meaningless and [`land_general`] decides.
#[inline(always)]
fn land_common(case: &Case, cond: &Conditions) -> (Landing, bool) {
    use crate::model::descent::fastmath::{self, LN_MAX, LN_MIN, TRIG_MAX};
    let r1 = Approach::new(
        case,
        cond,
        fastmath::tan(case.slope_rad),
        fastmath::sin_cos(case.swing_rad),
    );
    let tp = case.primary_burn_time_s * cond.burn_factor;
    let burn = Burn::new(r1.v0, case.primary_accel_mps2 * cond.thrust_factor);
    // Burn::c_s's trigonometric branch, with the polynomial sine and cosine.
    let x = burn.omega * tp;
    let (sin_x, c) = fastmath::sin_cos(x);
    let s = sin_x / burn.omega;
    let d = burn.denominator(c, s);
    let (fallen, v2) = burn.state(c, s, d, fastmath::ln(d));
    let h2 = r1.h1 - fallen - r1.w * tp;
    let (v3, h3) = coast(v2, h2, r1.w, case.delay_s);
    // Region III: first_ground_contact(h2, v2 + w, G) for h2 > 0 (then disc > 0).
    let u3 = v2 + r1.w;
    let t3 = contact_time(h2, u3, G, (u3 * u3 + 2.0 * G * h2).sqrt());
    // Region IV: first_ground_contact(h3, u, g) for h3 > 0, g ≠ 0, disc ≥ 0.
    let sus = Sustain::new(case, cond, v3, r1.w);
    let disc = sus.u * sus.u + 2.0 * sus.g * h3;
    let t4 = contact_time(h3, sus.u, sus.g, disc.sqrt());
    let in_delay = h3 < 0.0;
    let lands_in_delay = h2 > 0.0;
    let lands_under_sustainer = (h3 > 0.0)
        & (sus.g != 0.0)
        & (disc >= 0.0)
        & ((sus.u > 0.0) | (sus.g > 0.0))
        & (t4 <= sus.ts);
    let valid = (case.slope_rad.abs() <= TRIG_MAX)
        & (case.swing_rad.abs() <= TRIG_MAX)
        & (r1.h1 >= 0.0)
        & (burn.a < 0.0)
        & (SERIES_MAX..=TRIG_MAX).contains(&x)
        & (LN_MIN..=LN_MAX).contains(&d)
        & (h2 >= 0.0)
        & if in_delay {
            lands_in_delay
        } else {
            lands_under_sustainer
        };
    let l = Landing {
        h2,
        h3,
        v2,
        v3,
        ti: if in_delay { t3 } else { t4 },
        vi: if in_delay {
            v2 + G * t3
        } else {
            v3 + sus.g * t4
        },
        regime: if in_delay {
            Regime::Delay
        } else {
            Regime::Sustainer
        },
        climbing: v2 < 0.0,
        ..r1.landing()
    };
    (l, valid)
}

/// Every regime, with the standard library's functions.
fn land_general(case: &Case, cond: &Conditions) -> Landing {
    land_general_above(case, cond, f64::INFINITY)
}

/// [`land_general`], except for a case the ground reaches during a primary burn that
/// decelerates it (thrust above weight: the velocity only falls while it burns) whose
/// velocity at burnout V2 is already above `floor`: its impact velocity is at least V2,
/// so the impact time is not solved for and `vi` is V2, a lower bound (and `ti` the
/// burn time, an upper bound). Enough to count the case above every limit up to
/// `floor`, and nothing else.
pub(crate) fn land_general_above(case: &Case, cond: &Conditions, floor: f64) -> Landing {
    // Region I: probe contact and sensor delay.
    let r1 = Approach::new(case, cond, case.slope_rad.tan(), case.swing_rad.sin_cos());
    let (w, v0, h0, h1) = (r1.w, r1.v0, r1.h0, r1.h1);
    let mut out = r1.landing();
    if h1 < 0.0 {
        out.ti = if v0 + w > 0.0 { h0 / (v0 + w) } else { 0.0 };
        return out;
    }

    // Region II: primary burn, exact solution.
    let tp = case.primary_burn_time_s * cond.burn_factor;
    let burn = Burn::new(v0, case.primary_accel_mps2 * cond.thrust_factor);
    let (fallen, v2) = burn.at(tp);
    let h2 = h1 - fallen - w * tp;
    out.h2 = h2;
    out.v2 = v2;
    out.climbing = v2 < 0.0;
    if h2 < 0.0 {
        // Far enough above the floor that the rounding of V(t) for a t just short of
        // the burn time cannot take it below.
        if burn.a < 0.0 && v2 > floor + 1e-9 * floor.abs().max(1.0) {
            out.h3 = h2;
            out.v3 = v2;
            out.ti = tp;
            out.vi = v2;
            out.regime = Regime::PrimaryBurn;
            return out;
        }
        let t = burn_impact_time(&burn, h1, w, tp);
        out.h3 = h2;
        out.v3 = v2;
        out.ti = t;
        out.vi = burn.at(t).1;
        out.regime = Regime::PrimaryBurn;
        return out;
    }

    // Region III: free fall during the delay.
    let (v3, h3) = coast(v2, h2, w, case.delay_s);
    out.v3 = v3;
    out.h3 = h3;
    if h3 < 0.0 {
        let t = first_ground_contact(h2, v2 + w, G).unwrap_or(0.0);
        out.ti = t;
        out.vi = v2 + G * t;
        out.regime = Regime::Delay;
        return out;
    }

    // Region IV: sustainer burn, then free fall if it burns out above ground.
    let Sustain { ts, g: g_s, u } = Sustain::new(case, cond, v3, w);
    let ground_w = u - v3;
    match first_ground_contact(h3, u, g_s) {
        Some(t) if t <= ts => {
            out.ti = t;
            out.vi = v3 + g_s * t;
            out.regime = Regime::Sustainer;
        }
        _ => {
            let h_s = h3 - u * ts - 0.5 * g_s * ts * ts;
            let v_s = v3 + g_s * ts;
            let t = first_ground_contact(h_s, v_s + ground_w, G).unwrap_or(0.0);
            out.ti = ts + t;
            out.vi = v_s + G * t;
            out.regime = Regime::AfterSustainerBurnout;
        }
    }
    out
}

/// Time into the primary burn at which the load reaches the ground, given that it is
/// above ground at ignition (`h1 ≥ 0`) and below at burnout. The height is unimodal in
/// time (velocity only decreases while the primary burns), so the first crossing is
/// the only one before burnout; safeguarded Newton on a bisection bracket finds it.
fn burn_impact_time(burn: &Burn, h1: f64, w: f64, tp: f64) -> f64 {
    let height = |t: f64| {
        let (fallen, v) = burn.at(t);
        (h1 - fallen - w * t, v + w)
    };
    let (mut lo, mut hi) = (0.0_f64, tp);
    let mut t = tp * h1 / (h1 - height(tp).0).max(f64::MIN_POSITIVE);
    for _ in 0..100 {
        let (h, closing) = height(t);
        if h > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        if hi - lo < 1e-12 {
            break;
        }
        let newton = t + h / closing;
        t = if closing > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if h.abs() < 1e-12 {
            break;
        }
    }
    t.clamp(0.0, tp)
}

/// Height and velocity during the primary burn, `t` seconds after ignition, from
/// height `h1` with no slope: the one-body column of the report's Table C1.
pub fn primary_burn_profile(v0: f64, primary_accel_mps2: f64, h1: f64, t: f64) -> (f64, f64) {
    let burn = Burn::new(v0, primary_accel_mps2);
    let (fallen, v) = burn.at(t);
    (h1 - fallen, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::units::deg_to_rad;

    /// The report's standard case at its means (system I, 288 K).
    pub(crate) fn mean_case() -> Case {
        Case {
            mass_kg: 2975.0,
            p0_kpa: 101.33,
            drag_area_m2: 186.7,
            altitude_factor: 0.916,
            horizontal_velocity_mps: 5.0,
            slope_rad: 0.0,
            swing_rad: 0.0,
            probe_length_m: 3.42,
            sensor_delay_s: 0.039,
            primary_burn_time_s: 0.26,
            primary_accel_mps2: 7.0 * G,
            sustainer_accel_mps2: 0.7 * G,
            sustainer_burn_time_s: 1.1,
            delay_s: 0.15,
        }
    }

    fn at(t: f64) -> Conditions {
        Conditions::new(t, &TemperatureModel::default(), SlopeForm::Corrected)
    }

    #[test]
    fn closed_form_equals_printed_tan_solution() {
        // Eqs. 5–9 as printed (with erratum 1), evaluated directly.
        let (v0, rpm, h1) = (15.5, 7.0 * G, 2.0);
        let a = G - rpm;
        let b = -G / (v0 * v0);
        let q = (a * b).sqrt();
        let c = (v0 * q / a).atan() / q;
        for i in 0..=10 {
            let t = 0.03 * f64::from(i);
            let v_printed = a / q * (q * (t + c)).tan();
            let x_printed = h1 + (1.0 / b) * ((q * (t + c)).cos().ln() - (q * c).cos().ln());
            let (x, v) = primary_burn_profile(v0, rpm, h1, t);
            assert!((v - v_printed).abs() < 1e-9, "t={t}: {v} vs {v_printed}");
            assert!((x - x_printed).abs() < 1e-9, "t={t}: {x} vs {x_printed}");
        }
    }

    #[test]
    fn hyperbolic_branch_is_continuous_through_weight_equals_thrust() {
        // Thrust/mass just below, at and just above G must give nearly the same state.
        let (v0, h1, t) = (16.0, 3.0, 0.26);
        let below = primary_burn_profile(v0, G * (1.0 - 1e-7), h1, t);
        let equal = primary_burn_profile(v0, G, h1, t);
        let above = primary_burn_profile(v0, G * (1.0 + 1e-7), h1, t);
        // At a = 0 exactly: V = V0/(1 + B·V0·t), fallen = ln(1 + B·V0·t)/B.
        let b = G / (v0 * v0);
        let v_exact = v0 / (1.0 + b * v0 * t);
        let x_exact = h1 - (1.0 + b * v0 * t).ln() / b;
        for (x, v) in [below, equal, above] {
            assert!(
                (v - v_exact).abs() < 1e-5 && (x - x_exact).abs() < 1e-5,
                "{x} {v}"
            );
        }
    }

    #[test]
    fn burn_start_decelerates_at_exactly_the_thrust_ratio() {
        // At ignition the drag equals the weight (B·V0² = G), so the net deceleration is
        // Rp/M: V ≈ V0 − (Rp/M)·t and x ≈ H1 − V0·t + (Rp/M)·t²/2 for small t, with the
        // next term O(t³) (drag falls as V² falls).
        let (v0, rpm, h1) = (16.0, 7.0 * G, 3.0);
        for t in [1e-4, 1e-3, 5e-3] {
            let (x, v) = primary_burn_profile(v0, rpm, h1, t);
            let v_lin = v0 - rpm * t;
            let x_quad = h1 - v0 * t + rpm * t * t / 2.0;
            // Third-order bounds: |dV/dt − (−Rp/M)| ≤ 2·B·V0·|ΔV| ≈ 2 (G/V0) Rp/M t.
            let bound_v = 2.0 * G / v0 * rpm * t * t;
            assert!((v - v_lin).abs() <= bound_v, "t={t}: {v} vs {v_lin}");
            assert!((x - x_quad).abs() <= bound_v * t, "t={t}: {x} vs {x_quad}");
        }
    }

    #[test]
    fn delay_and_sustainer_follow_drag_free_kinematics() {
        // Regions III and IV are drag-free in the report: with no slope and no wind,
        // H3 and V3 follow constant-G kinematics from burnout and the sustainer lands at
        // the positive root of H3 = V3·t + g'·t²/2, g' = G − Rs/M.
        let mut c = mean_case();
        c.horizontal_velocity_mps = 0.0;
        let cond = at(288.0);
        let l = land(&c, &cond);
        let td = c.delay_s;
        assert!((l.v3 - (l.v2 + G * td)).abs() < 1e-12);
        assert!((l.h3 - (l.h2 - l.v2 * td - G * td * td / 2.0)).abs() < 1e-12);
        assert_eq!(l.regime, Regime::Sustainer);
        let g1 = G - 0.7 * G;
        let t = (-l.v3 + (l.v3 * l.v3 + 2.0 * g1 * l.h3).sqrt()) / g1;
        assert!((l.ti - t).abs() < 1e-12);
        assert!((l.vi - (l.v3 + g1 * t)).abs() < 1e-12);
        // Region I with no swing and no slope: H0 = L, H1 = L − V0·tr.
        assert_eq!(l.h0, c.probe_length_m);
        assert!((l.h1 - (c.probe_length_m - l.v0 * c.sensor_delay_s)).abs() < 1e-12);
    }

    #[test]
    fn slope_and_swing_enter_region_one_as_eq_1_and_2() {
        let mut c = mean_case();
        c.slope_rad = deg_to_rad(5.0);
        c.swing_rad = deg_to_rad(-10.0);
        let l = land(&c, &at(288.0));
        let h0 = c.probe_length_m * (c.swing_rad.cos() + c.swing_rad.sin() * c.slope_rad.tan());
        assert!((l.h0 - h0).abs() < 1e-12);
        let w = c.horizontal_velocity_mps * c.slope_rad.tan();
        assert!((l.h1 - (h0 - (l.v0 + w) * c.sensor_delay_s)).abs() < 1e-12);
    }

    #[test]
    fn printed_eq14_differs_only_by_the_sign_of_the_slope_term() {
        let mut c = mean_case();
        c.slope_rad = 0.0;
        let a = land(
            &c,
            &Conditions::new(288.0, &TemperatureModel::default(), SlopeForm::Printed),
        );
        let b = land(&c, &at(288.0));
        assert_eq!(a, b, "no slope: both forms agree");
        c.slope_rad = deg_to_rad(4.0);
        let printed = land(
            &c,
            &Conditions::new(288.0, &TemperatureModel::default(), SlopeForm::Printed),
        );
        let corrected = land(&c, &at(288.0));
        assert_eq!(printed.h3, corrected.h3);
        // Upslope the ground rises to meet the load: the corrected form lands sooner.
        assert!(corrected.ti < printed.ti);
    }

    #[test]
    fn impact_during_primary_burn_is_resolved() {
        let mut c = mean_case();
        c.probe_length_m = 1.2;
        let l = land(&c, &at(311.0));
        assert_eq!(l.regime, Regime::PrimaryBurn);
        assert!(l.h2 < 0.0 && l.ti > 0.0 && l.ti < 0.26);
        // Vi is the velocity at the crossing, between V0 and V2.
        assert!(l.vi < l.v0 && l.vi > l.v2, "{l:?}");
        let (x, _) = primary_burn_profile(l.v0, 7.0 * G * at(311.0).thrust_factor, l.h1, l.ti);
        assert!(x.abs() < 1e-9);
    }

    #[test]
    fn impact_during_delay_is_free_fall_from_burnout() {
        let mut c = mean_case();
        c.probe_length_m = 3.0;
        c.delay_s = 0.6;
        let l = land(&c, &at(288.0));
        assert_eq!(l.regime, Regime::Delay, "{l:?}");
        assert!(l.h2 >= 0.0 && l.h3 < 0.0);
        let fall = l.h2 - (l.v2 * l.ti + G * l.ti * l.ti / 2.0);
        assert!(fall.abs() < 1e-9);
        assert!((l.vi - (l.v2 + G * l.ti)).abs() < 1e-12);
    }

    #[test]
    fn sustainer_burnout_before_impact_falls_from_burnout() {
        let mut c = mean_case();
        c.sustainer_burn_time_s = 0.1;
        c.probe_length_m = 5.0;
        let l = land(&c, &at(288.0));
        assert_eq!(l.regime, Regime::AfterSustainerBurnout);
        assert!(l.ti > 0.1);
    }

    #[test]
    fn sustainer_stronger_than_weight_hovers_then_falls() {
        let mut c = mean_case();
        c.sustainer_accel_mps2 = 1.3 * G;
        c.probe_length_m = 5.0;
        let l = land(&c, &at(288.0));
        assert_eq!(l.regime, Regime::AfterSustainerBurnout, "{l:?}");
        assert!(l.vi.is_finite() && l.vi > 0.0);
    }

    #[test]
    fn strong_primary_makes_the_load_climb() {
        let mut c = mean_case();
        c.primary_accel_mps2 = 9.0 * G;
        let l = land(&c, &at(233.0));
        assert!(l.climbing && l.v2 < 0.0);
        assert!(l.vi.is_finite());
    }

    #[test]
    fn primary_weaker_than_weight_uses_the_hyperbolic_solution() {
        let mut c = mean_case();
        c.primary_accel_mps2 = 0.8 * G;
        let l = land(&c, &at(288.0));
        assert!(l.vi.is_finite() && l.vi > 10.0, "{l:?}");
    }

    #[test]
    fn very_long_burn_stays_finite() {
        let mut c = mean_case();
        c.primary_burn_time_s = 3.0;
        c.probe_length_m = 50.0;
        let l = land(&c, &at(233.0));
        assert!(l.vi.is_finite() && l.h2.is_finite(), "{l:?}");
        assert!(l.v2 < 0.0);
    }
}
