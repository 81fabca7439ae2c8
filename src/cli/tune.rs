//! `retrorig tune`: the report's four calibrations (probe length, primary burn time,
//! delay, sustainer burn time) on an aggregate preset, in the report's order.

use clap::Args;

use super::{
    find_preset, parse_temperature, preset_scenario, to_json, DataArgs, Failure, McArgs,
    ScenarioArgs,
};
use retrorig::calibrate::{self, Envelope};

#[derive(Args, Debug)]
pub(crate) struct TuneArgs {
    /// One of the data's aggregate presets (the report's systems I–VI).
    #[arg(long, default_value = "I")]
    system: String,
    /// Cold end of the envelope, K.
    #[arg(long, default_value_t = 233.0, value_parser = parse_temperature, allow_hyphen_values = true)]
    cold: f64,
    /// Hot end of the envelope, K.
    #[arg(long, default_value_t = 311.0, value_parser = parse_temperature, allow_hyphen_values = true)]
    hot: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    data: DataArgs,
    #[command(flatten)]
    pub(crate) mc: McArgs,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

pub(crate) fn run(a: TuneArgs) -> Result<(), Failure> {
    if a.cold >= a.hot {
        return Err(Failure::usage(format!(
            "--cold {} must be below --hot {}",
            a.cold, a.hot
        )));
    }
    let data = a.data.load()?;
    let p = find_preset(&data, &a.system)?;
    let scenario = preset_scenario(&data, p, &a.scenario)?;
    let plan = a.mc.plan(100_000);
    let (t, _) = calibrate::tune(
        &scenario,
        Envelope {
            cold_k: a.cold,
            hot_k: a.hot,
        },
        &plan,
        a.scenario.eq14.into(),
    );
    if a.json {
        println!("{}", to_json(&t)?);
        return Ok(());
    }
    println!(
        "Calibration of system {} ({} cases per evaluation, seed {}), in the report's order:\n",
        p.name, t.cases, t.seed
    );
    for c in &t.calibrations {
        println!(
            "  {:<22} {:>8.4} (data {:>7.4})  {}",
            c.variable, c.value, c.before, c.criterion
        );
        println!("  {:<22} {:>8}  reached: {}", "", "", c.reached);
    }
    Ok(())
}
