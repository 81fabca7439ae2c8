//! `retrorig case`: one deterministic landing — the means (or a design condition) with
//! any variable set by its own flag, the nine dependent variables and the regime.

use std::fmt::Write as _;

use clap::Args;
use serde::Serialize;

use super::{parse_temperature, to_json, Condition, DataArgs, Failure, ScenarioArgs};
use retrorig::model::descent::{land, Conditions, Landing};
use retrorig::montecarlo::sampling::{Var, N_VARS};
use retrorig::study::calibrate;

#[derive(Args, Debug)]
pub(crate) struct CaseArgs {
    /// Ambient temperature, K (150–400).
    #[arg(long, value_name = "K", default_value_t = 288.0, value_parser = parse_temperature, allow_hyphen_values = true)]
    temperature: f64,
    /// Start from one of the report's design conditions instead of the means.
    #[arg(long, value_enum, value_name = "CHOICE")]
    design_condition: Option<Condition>,
    /// System mass M, kg.
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    mass_kg: Option<f64>,
    /// Sea-level pressure P0, kPa.
    #[arg(long, value_name = "KPA", allow_negative_numbers = true)]
    sea_level_pressure_kpa: Option<f64>,
    /// Drag area NFCDS, m².
    #[arg(long, value_name = "M2", allow_negative_numbers = true)]
    drag_area_m2: Option<f64>,
    /// Altitude factor Af (1 at sea level, 0.832 at 1525 m).
    #[arg(long, value_name = "FACTOR", allow_negative_numbers = true)]
    altitude_factor: Option<f64>,
    /// Horizontal velocity Vh, m/s.
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    horizontal_velocity_mps: Option<f64>,
    /// Terrain slope α, degrees (+ uphill).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    slope_deg: Option<f64>,
    /// Oscillation angle θ, degrees.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    swing_deg: Option<f64>,
    /// Probe length L, m.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    probe_length_m: Option<f64>,
    /// Sensor delay and thrust build-up tr, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    sensor_delay_s: Option<f64>,
    /// Primary burn time at 288 K, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    primary_burn_time_s: Option<f64>,
    /// Primary thrust/mass at 288 K, G.
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    primary_tmr_g: Option<f64>,
    /// Sustainer thrust/mass at 288 K, G.
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    sustainer_tmr_g: Option<f64>,
    /// Sustainer burn time at 288 K, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    sustainer_burn_time_s: Option<f64>,
    /// Delay between primary burnout and sustainer ignition, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    delay_s: Option<f64>,
    /// Weighing error ε (default 0): the mass given is then the measured weight, and
    /// the case lands the true mass, mass ÷ (1 + ε).
    #[arg(long, value_name = "FACTOR", allow_hyphen_values = true)]
    weighing_error: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    data: DataArgs,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

impl CaseArgs {
    /// The variables given by their own flags.
    fn given(&self) -> [(Var, Option<f64>); N_VARS] {
        [
            (Var::Mass, self.mass_kg),
            (Var::SeaLevelPressure, self.sea_level_pressure_kpa),
            (Var::DragArea, self.drag_area_m2),
            (Var::AltitudeFactor, self.altitude_factor),
            (Var::HorizontalVelocity, self.horizontal_velocity_mps),
            (Var::Slope, self.slope_deg),
            (Var::Swing, self.swing_deg),
            (Var::ProbeLength, self.probe_length_m),
            (Var::SensorDelay, self.sensor_delay_s),
            (Var::PrimaryBurnTime, self.primary_burn_time_s),
            (Var::PrimaryThrust, self.primary_tmr_g),
            (Var::SustainerThrust, self.sustainer_tmr_g),
            (Var::SustainerBurnTime, self.sustainer_burn_time_s),
            (Var::Delay, self.delay_s),
            (Var::WeighingError, self.weighing_error),
        ]
    }
}

#[derive(Serialize)]
struct CaseOutput {
    temperature_k: f64,
    inputs: serde_json::Map<String, serde_json::Value>,
    h0_m: f64,
    h1_m: f64,
    h2_m: f64,
    h3_m: f64,
    v0_mps: f64,
    v2_mps: f64,
    v3_mps: f64,
    ti_s: f64,
    vi_mps: f64,
    regime: &'static str,
    climbing: bool,
}

pub(crate) fn run(a: CaseArgs) -> Result<(), Failure> {
    let data = a.data.load()?;
    let mut scenario = data.scenario;
    a.scenario.apply(&mut scenario)?;
    let mut sample = match a.design_condition {
        Some(dc) => calibrate::design_condition(&scenario, dc.into()),
        None => scenario.mean_sample(),
    };
    for (v, x) in a.given() {
        if let Some(x) = x {
            check_case_value(v, x)?;
            sample.0[v.index()] = x;
        }
    }
    let cond = Conditions::new(
        a.temperature,
        &scenario.temperature_model,
        a.scenario.eq14.into(),
    );
    let l = land(&scenario.case(&sample), &cond);
    if let Some((name, _)) = [
        ("H0", l.h0),
        ("H1", l.h1),
        ("H2", l.h2),
        ("H3", l.h3),
        ("V0", l.v0),
        ("V2", l.v2),
        ("V3", l.v3),
        ("ti", l.ti),
        ("Vi", l.vi),
    ]
    .into_iter()
    .find(|(_, x)| !x.is_finite())
    {
        return Err(Failure::usage(format!(
            "case: {name} is not a finite number: the model has no answer for these inputs"
        )));
    }
    let mut inputs = serde_json::Map::new();
    for v in Var::ALL {
        inputs.insert(v.key().to_string(), serde_json::json!(sample.0[v.index()]));
    }
    let out = case_output(a.temperature, inputs, &l);
    if a.json {
        outln!("{}", to_json(&out)?);
    } else {
        out!("{}", case_text(&out));
    }
    Ok(())
}

fn check_case_value(v: Var, x: f64) -> Result<(), Failure> {
    let flag = format!("--{}", v.key().replace('_', "-"));
    let range = v.range();
    if range.contains(x) {
        Ok(())
    } else {
        Err(Failure::usage(format!(
            "{flag}: {} is outside {}",
            retrorig::output::wording::number(x),
            range.accepted()
        )))
    }
}

fn case_output(
    t: f64,
    inputs: serde_json::Map<String, serde_json::Value>,
    l: &Landing,
) -> CaseOutput {
    CaseOutput {
        temperature_k: t,
        inputs,
        h0_m: l.h0,
        h1_m: l.h1,
        h2_m: l.h2,
        h3_m: l.h3,
        v0_mps: l.v0,
        v2_mps: l.v2,
        v3_mps: l.v3,
        ti_s: l.ti,
        vi_mps: l.vi,
        regime: l.regime.name(),
        climbing: l.climbing,
    }
}

fn case_text(o: &CaseOutput) -> String {
    let mut s = format!("One landing at {} K\n\ninputs:\n", o.temperature_k);
    for (k, v) in &o.inputs {
        // Round away binary noise (0.916 rather than 0.9159999999999999).
        let shown = v
            .as_f64()
            .map_or(v.to_string(), |x| format!("{}", (x * 1e9).round() / 1e9));
        let _ = writeln!(s, "  {k:<24} {shown}");
    }
    let _ = writeln!(s, "\n  H0 {:>8.4} m    height at probe contact", o.h0_m);
    let _ = writeln!(s, "  H1 {:>8.4} m    height at primary ignition", o.h1_m);
    let _ = writeln!(s, "  H2 {:>8.4} m    height at primary burnout", o.h2_m);
    let _ = writeln!(s, "  H3 {:>8.4} m    height at sustainer ignition", o.h3_m);
    let _ = writeln!(s, "  V0 {:>8.4} m/s  descent velocity", o.v0_mps);
    let _ = writeln!(
        s,
        "  V2 {:>8.4} m/s  velocity at primary burnout{}",
        o.v2_mps,
        if o.climbing { " (climbing)" } else { "" }
    );
    let _ = writeln!(
        s,
        "  V3 {:>8.4} m/s  velocity at sustainer ignition",
        o.v3_mps
    );
    let _ = writeln!(s, "  ti {:>8.4} s    time to impact", o.ti_s);
    let _ = writeln!(s, "  Vi {:>8.4} m/s  impact velocity", o.vi_mps);
    let _ = writeln!(s, "\n  regime: {}", o.regime);
    s
}
