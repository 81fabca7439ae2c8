//! `retrorig tune`: the report's four calibrations (probe length, primary burn time,
//! delay, sustainer burn time) on an aggregate preset, in the report's order.

use clap::Args;

use super::{
    find_preset, parse_temperature, preset_scenario, to_json, DataArgs, Failure, McArgs,
    ScenarioArgs,
};
use retrorig::study::calibrate::{self, Envelope};

#[derive(Args, Debug)]
pub(crate) struct TuneArgs {
    /// One of the data's aggregate presets (the report's systems I–VI).
    #[arg(long, value_name = "NAME", default_value = "I")]
    system: String,
    /// Ambient temperatures of the envelope's cold and hot ends, K (two, comma-separated,
    /// each 150–400; the calibrations are judged at both).
    #[arg(long, value_name = "K", value_delimiter = ',', default_value = "233,311", value_parser = parse_temperature, allow_hyphen_values = true)]
    temperature: Vec<f64>,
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

/// The envelope of `--temperature COLD,HOT`: two temperatures, the colder first.
fn envelope(temperatures: &[f64]) -> Result<Envelope, Failure> {
    match *temperatures {
        [cold, hot] if cold < hot => Ok(Envelope {
            cold_k: cold,
            hot_k: hot,
        }),
        _ => {
            let given: Vec<String> = temperatures.iter().map(|t| t.to_string()).collect();
            Err(Failure::usage(format!(
                "--temperature {}: `tune` takes the envelope's two ends, the cold one first (e.g. 233,311)",
                given.join(",")
            )))
        }
    }
}

pub(crate) fn run(a: TuneArgs) -> Result<(), Failure> {
    let envelope = envelope(&a.temperature)?;
    let data = a.data.load()?;
    let p = find_preset(&data, &a.system)?;
    let scenario = preset_scenario(&data, p, &a.scenario)?;
    let plan = a.mc.plan(100_000);
    let (t, _) = calibrate::tune(&scenario, envelope, &plan, a.scenario.eq14.into());
    if a.json {
        outln!("{}", to_json(&t)?);
        return Ok(());
    }
    outln!(
        "Calibration of system {} ({} cases per evaluation, seed {}), in the report's order:\n",
        p.name,
        retrorig::output::wording::count(t.cases),
        t.seed
    );
    for c in &t.calibrations {
        outln!(
            "  {:<22} {:>8.4} (data {:>7.4})  {}",
            c.variable,
            c.value,
            c.before,
            c.criterion
        );
        outln!("  {:<22} {:>8}  reached: {}", "", "", c.reached);
    }
    Ok(())
}
