//! `retrorig tables`: the solved mass-class tables (parachutes, primary and sustainer
//! packs) and the rigging rows, as text, CSV or JSON.

use clap::Args;

use super::{to_json, ChartSource, Failure};
use retrorig::solver::{tables_text, write_tables_csv};

#[derive(Args, Debug)]
pub(crate) struct TablesArgs {
    #[command(flatten)]
    source: ChartSource,
    /// Print CSV.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(a: TablesArgs) -> Result<(), Failure> {
    let (_, t) = a.source.load()?;
    if a.json {
        outln!("{}", to_json(&t)?);
    } else if a.csv {
        let stdout = std::io::stdout();
        write_tables_csv(&t, stdout.lock())
            .map_err(|e| Failure::io(format!("could not write CSV: {e}")))?;
    } else {
        out!("{}", tables_text(&t));
    }
    Ok(())
}
