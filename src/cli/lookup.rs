//! `retrorig lookup 6600 lb`: the rigger's question — the row a load's weight falls in
//! and its rig.

use clap::Args;

use super::{to_json, ChartSource, Failure};
use retrorig::lookup::{describe, lookup, Answer};

#[derive(Args, Debug)]
pub(crate) struct LookupArgs {
    /// The load's weight and unit: `6600 lb`, `6600lb`, `2994 kg`.
    #[arg(required = true, num_args = 1..=2, value_name = "WEIGHT [UNIT]", allow_negative_numbers = true)]
    weight: Vec<String>,
    #[command(flatten)]
    source: ChartSource,
    /// Print JSON `{"mass_kg", "row"}`.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(a: LookupArgs) -> Result<(), Failure> {
    let (_, t) = a.source.load()?;
    let text = a.weight.join(" ");
    let (w, row) = lookup(&t, &text).map_err(|e| Failure::usage(format!("lookup {text}: {e}")))?;
    if a.json {
        println!("{}", to_json(&Answer { mass_kg: w.kg, row })?);
    } else {
        print!("{}", describe(row, w.kg));
    }
    Ok(())
}
