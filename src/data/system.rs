//! `system.json`: the mass range, the descent-velocity band, the two packs' rules and
//! thrust levels, the probe length and delay, the envelope, the acceptance criteria
//! and the aggregate presets.
//!
//! Read in two steps. Deserialising checks every value on its own (the newtypes of
//! [`super::checked`]) and refuses unknown keys; then the checks that compare values —
//! the maximum mass above the minimum, each criterion's limit among the exceedance
//! limits, a schedule's increments in order — run on the read values, each refusal
//! naming the line of the key it concerns.

use serde::Deserialize;

use super::checked::{
    AltitudeRange, CaseCap, Confidence, Counts, DelayS, ErrorRate, Fraction, Limits, MassKg,
    MaxMotors, Name, Newtons, Positive, RatioG, ResolutionMps, SigmaG, SlopeRange, SwingRange,
    Temperatures, WeighingSdRel, WindRange,
};
use super::json;
use super::{
    n_to_kn, Acceptance, Criterion, DataError, DescentVelocity, Environment, Family, Increment,
    JudgedOn, Levels, LoadCriterion, Motor, Pack, PackRules, Place, Preset, System,
    DEFAULT_ERROR_RATE, DEFAULT_WEIGHING_SD_REL, MAX_LEVELS, SYSTEM_FILE,
};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSystem {
    min_mass_kg: MassKg,
    max_mass_kg: MassKg,
    descent_velocity: RawDescentVelocity,
    primary: RawPack,
    sustainer: RawPack,
    probe_length_m: Positive,
    delay_s: DelayS,
    environment: RawEnvironment,
    acceptance: RawAcceptance,
    aggregate_presets: Vec<RawPreset>,
    /// What `design` may change; checked by [`crate::design::space`]. Absent, the
    /// embedded data's section applies.
    #[serde(default)]
    design: Option<serde_json::Value>,
    /// Why these data are not for rigging (a suggestion's changed catalogue): every
    /// chart made from them says so, and `lookup` and `plan` refuse to answer from it.
    #[serde(default)]
    not_for_rigging: Option<Name>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDescentVelocity {
    target_mps: Positive,
    band_mps: [f64; 2],
    band_resolution_mps: ResolutionMps,
    /// A parachute class whose V0 leaves the band is kept (flagged) instead of refused.
    #[serde(default)]
    allow_out_of_band: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPack {
    target_thrust_ratio_g: RatioG,
    pack: RawRules,
    levels: RawLevels,
    /// Levels of an explicit list no motor combination makes are skipped (their masses
    /// go to the neighbouring levels) instead of refused.
    #[serde(default)]
    allow_dropped_rows: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRules {
    max_motors: MaxMotors,
    allowed_counts: Counts,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum RawLevels {
    Schedule(Vec<RawIncrement>),
    ExplicitKn(Vec<Newtons>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIncrement {
    step_kn: Newtons,
    up_to_kn: Option<Newtons>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEnvironment {
    temperatures_k: Temperatures,
    altitude_m: AltitudeRange,
    wind_mps: WindRange,
    slope_deg: SlopeRange,
    swing_deg: SwingRange,
    /// Absent: [`DEFAULT_WEIGHING_SD_REL`], the embedded data's value.
    #[serde(default)]
    weighing_sd_rel: Option<WeighingSdRel>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAcceptance {
    exceedance_limits_mps: Limits,
    confidence_level: Confidence,
    #[serde(default)]
    error_rate: Option<ErrorRate>,
    #[serde(default)]
    family: Option<Family>,
    #[serde(default)]
    loads: Option<LoadCriterion>,
    #[serde(default)]
    undecided_max_cases: Option<CaseCap>,
    criteria: Vec<RawCriterion>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCriterion {
    limit_mps: f64,
    max_fraction: Fraction,
    judged_on: JudgedOn,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPreset {
    name: Name,
    min_mass_kg: MassKg,
    primary_sigma_g: SigmaG,
    sustainer_sigma_g: SigmaG,
}

/// Reads `system.json` and builds the system and the two packs from it and the motors.
///
/// # Errors
/// The first bad value, named by line and key path.
pub fn read(
    bytes: &[u8],
    primary_motors: Vec<Motor>,
    sustainer_motors: Vec<Motor>,
) -> Result<(System, Pack, Pack), DataError> {
    let text = super::json_text(SYSTEM_FILE, bytes)?;
    let raw: RawSystem = json::parse(text).map_err(|f| DataError::from_json(SYSTEM_FILE, f))?;
    let c = Check { text };
    let system = system(&c, &raw)?;
    let primary = pack(&c, "primary", raw.primary, primary_motors)?;
    let sustainer = pack(&c, "sustainer", raw.sustainer, sustainer_motors)?;
    Ok((system, primary, sustainer))
}

/// Refuses a value of `system.json` at the line of its key.
struct Check<'a> {
    text: &'a str,
}

impl Check<'_> {
    fn err(&self, path: &str, message: impl Into<String>) -> DataError {
        DataError::invalid(SYSTEM_FILE, json::line_of(self.text, path), path, message)
    }

    fn ensure(
        &self,
        ok: bool,
        path: &str,
        message: impl FnOnce() -> String,
    ) -> Result<(), DataError> {
        if ok {
            Ok(())
        } else {
            Err(self.err(path, message()))
        }
    }

    fn place(&self, path: &str) -> Place {
        Place {
            file: SYSTEM_FILE.to_string(),
            line: json::line_of(self.text, path),
            field: path.to_string(),
        }
    }
}

fn system(c: &Check, raw: &RawSystem) -> Result<System, DataError> {
    let (min, max) = (raw.min_mass_kg.0, raw.max_mass_kg.0);
    c.ensure(max >= min + 1.0, "max_mass_kg", || {
        format!("{max} must exceed min_mass_kg {min} by at least 1 kg (the chart's rows are whole kilograms)")
    })?;
    let dv = &raw.descent_velocity;
    let (target, [lo, hi]) = (dv.target_mps.0, dv.band_mps);
    c.ensure(
        lo <= target && target <= hi,
        "descent_velocity.band_mps",
        || format!("[{lo}, {hi}] must hold the target {target}"),
    )?;
    let acceptance = acceptance(c, &raw.acceptance)?;
    let aggregate_presets = presets(c, &raw.aggregate_presets, min, max)?;
    let design =
        crate::data::design_space::DesignSpace::from_section(raw.design.as_ref(), max - min)
            .map_err(|e| c.err(&e.path, e.message))?;
    let env = &raw.environment;
    Ok(System {
        min_mass_kg: min,
        max_mass_kg: max,
        descent_velocity: DescentVelocity {
            target_mps: target,
            band_mps: dv.band_mps,
            band_resolution_mps: dv.band_resolution_mps.0,
            allow_out_of_band: dv.allow_out_of_band,
            band_place: c.place("descent_velocity.band_mps"),
        },
        probe_length_m: raw.probe_length_m.0,
        delay_s: raw.delay_s.0,
        environment: Environment {
            temperatures_k: env.temperatures_k.0.clone(),
            altitude_m: env.altitude_m.0,
            wind_mps: env.wind_mps.0,
            slope_deg: env.slope_deg.0,
            swing_deg: env.swing_deg.0,
            weighing_sd_rel: env.weighing_sd_rel.map_or(DEFAULT_WEIGHING_SD_REL, |w| w.0),
        },
        acceptance,
        aggregate_presets,
        design,
        not_for_rigging: not_for_rigging(c, raw.not_for_rigging.as_ref())?,
    })
}

/// Longest `not_for_rigging` reason, characters (it is printed on the chart's title
/// page and in one-line refusals).
pub const MAX_NOT_FOR_RIGGING_CHARS: usize = 600;

/// The `not_for_rigging` reason, one line of at most [`MAX_NOT_FOR_RIGGING_CHARS`].
fn not_for_rigging(c: &Check, raw: Option<&Name>) -> Result<Option<String>, DataError> {
    let Some(Name(why)) = raw else {
        return Ok(None);
    };
    let n = why.chars().count();
    c.ensure(
        n <= MAX_NOT_FOR_RIGGING_CHARS && !why.contains(['\n', '\r']),
        "not_for_rigging",
        || {
            format!(
                "{n} characters{}; one line of at most {MAX_NOT_FOR_RIGGING_CHARS} is accepted",
                if why.contains(['\n', '\r']) {
                    " over several lines"
                } else {
                    ""
                }
            )
        },
    )?;
    Ok(Some(why.trim().to_string()))
}

fn acceptance(c: &Check, raw: &RawAcceptance) -> Result<Acceptance, DataError> {
    let limits = &raw.exceedance_limits_mps.0;
    c.ensure(!raw.criteria.is_empty(), "acceptance.criteria", || {
        "no criterion".into()
    })?;
    for (i, crit) in raw.criteria.iter().enumerate() {
        // Two criteria on one limit: the chart would judge one and print the other.
        let first = raw.criteria[..i]
            .iter()
            .position(|o| o.limit_mps == crit.limit_mps);
        c.ensure(
            first.is_none(),
            &format!("acceptance.criteria[{i}].limit_mps"),
            || {
                format!(
                    "{} m/s has a criterion already (acceptance.criteria[{}])",
                    crit.limit_mps,
                    first.unwrap_or(0)
                )
            },
        )?;
        c.ensure(
            limits.contains(&crit.limit_mps),
            &format!("acceptance.criteria[{i}].limit_mps"),
            || format!("{} is not one of exceedance_limits_mps", crit.limit_mps),
        )?;
        c.ensure(
            crit.judged_on == JudgedOn::Estimate
                || (crit.max_fraction.0 > 0.0 && crit.max_fraction.0 < 1.0),
            &format!("acceptance.criteria[{i}].max_fraction"),
            || {
                format!(
                    "{} cannot be judged on the upper bound: a sequential test needs a limit within (0, 1)",
                    crit.max_fraction.0
                )
            },
        )?;
    }
    Ok(Acceptance {
        exceedance_limits_mps: limits.clone(),
        confidence_level: raw.confidence_level.0,
        error_rate: raw.error_rate.map_or(DEFAULT_ERROR_RATE, |e| e.0),
        family: raw.family.unwrap_or_default(),
        loads: raw.loads.unwrap_or_default(),
        undecided_max_cases: raw.undecided_max_cases.map(|c| c.0),
        criteria: raw
            .criteria
            .iter()
            .map(|crit| Criterion {
                limit_mps: crit.limit_mps,
                max_fraction: crit.max_fraction.0,
                judged_on: crit.judged_on,
            })
            .collect(),
    })
}

fn presets(c: &Check, raw: &[RawPreset], min: f64, max: f64) -> Result<Vec<Preset>, DataError> {
    let mut presets: Vec<Preset> = Vec::with_capacity(raw.len());
    for (i, p) in raw.iter().enumerate() {
        let name = &p.name.0;
        c.ensure(
            presets.iter().all(|q| &q.name != name),
            &format!("aggregate_presets[{i}].name"),
            || format!("duplicate preset {name:?}"),
        )?;
        let m = p.min_mass_kg.0;
        c.ensure(
            m >= min && m < max,
            &format!("aggregate_presets[{i}].min_mass_kg"),
            || format!("{m} must be within [{min}, {max})"),
        )?;
        presets.push(Preset {
            name: name.clone(),
            min_mass_kg: m,
            primary_sigma_g: p.primary_sigma_g.0,
            sustainer_sigma_g: p.sustainer_sigma_g.0,
        });
    }
    Ok(presets)
}

fn pack(c: &Check, name: &str, raw: RawPack, motors: Vec<Motor>) -> Result<Pack, DataError> {
    let max_motors = raw.pack.max_motors.0;
    let counts = raw.pack.allowed_counts.0;
    if let Some(bad) = counts.iter().find(|&&n| n > max_motors) {
        return Err(c.err(
            &format!("{name}.pack.allowed_counts"),
            format!("{bad} must be within 1..={max_motors}"),
        ));
    }
    let levels_path = format!("{name}.levels");
    Ok(Pack {
        target_ratio_g: raw.target_thrust_ratio_g.0,
        motors,
        rules: PackRules {
            max_motors,
            allowed_counts: counts,
        },
        levels: levels(c, &levels_path, raw.levels)?,
        levels_place: c.place(&levels_path),
        allow_dropped_rows: raw.allow_dropped_rows,
        motors_file: if name == "primary" {
            super::PRIMARY_MOTORS_FILE
        } else {
            super::SUSTAINER_MOTORS_FILE
        },
    })
}

fn levels(c: &Check, levels_path: &str, raw: RawLevels) -> Result<Levels, DataError> {
    match raw {
        RawLevels::ExplicitKn(list) => {
            let path = format!("{levels_path}.explicit_kn");
            c.ensure(!list.is_empty(), &path, || "empty".into())?;
            c.ensure(list.len() <= MAX_LEVELS, &path, || {
                format!("more than {MAX_LEVELS} levels")
            })?;
            for (i, pair) in list.windows(2).enumerate() {
                c.ensure(pair[0].0 < pair[1].0, &format!("{path}[{}]", i + 1), || {
                    format!("{} must exceed the level before it", n_to_kn(pair[1].0))
                })?;
            }
            Ok(Levels::Explicit(list.iter().map(|n| n.0).collect()))
        }
        RawLevels::Schedule(list) => {
            let path = format!("{levels_path}.schedule");
            c.ensure(!list.is_empty(), &path, || "empty".into())?;
            let last = list.len() - 1;
            let mut increments: Vec<Increment> = Vec::with_capacity(list.len());
            for (i, inc) in list.iter().enumerate() {
                let here = format!("{path}[{i}]");
                let up_to_n = inc.up_to_kn.map(|n| n.0);
                c.ensure(up_to_n.is_some() || i == last, &here, || {
                    "up_to_kn is missing (only the last increment may run without end)".into()
                })?;
                let previous_end = increments.last().and_then(|p| p.up_to_n).unwrap_or(0);
                c.ensure(
                    up_to_n.is_none_or(|end| end > previous_end),
                    &format!("{here}.up_to_kn"),
                    || "must exceed the previous increment's up_to_kn".into(),
                )?;
                increments.push(Increment {
                    step_n: inc.step_kn.0,
                    up_to_n,
                });
            }
            Ok(Levels::Schedule(increments))
        }
    }
}
