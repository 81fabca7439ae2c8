//! `retrorig lookup 6600 lb`: the rigger's question — the row a load's weight falls in,
//! its rig, and the verdict the chart gives it. With `--chart FILE` (a validation.json
//! or rigging-chart.csv), or `out/validation.json` where one exists, the answer comes
//! from that chart, which must have been made from the data given; otherwise the rig is
//! solved from the data and said to be unvalidated.

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use super::{to_json, ChartSource, DataArgs, Failure};
use retrorig::chart::ballast::{Ballast, BallastRow};
use retrorig::chart::held::{HeldBound, HeldChart, HeldRig};
use retrorig::chart::model::FileHash;
use retrorig::data::Dataset;
use retrorig::lookup::{describe, describe_held, lookup, lookup_held, Answer};
use retrorig::output::wording::{self, MassRange};
use retrorig::verdict::validate::Verdict;

/// The chart `lookup` reads when `--chart` is not given, where it exists.
const DEFAULT_CHART: &str = "out/validation.json";

#[derive(Args, Debug)]
pub(crate) struct LookupArgs {
    /// The load's weight and unit: `6600 lb`, `6600lb`, `2994 kg`. (A weight that
    /// starts with `-` reaches the weight check, which says what is accepted.)
    #[arg(value_name = "WEIGHT", allow_hyphen_values = true)]
    weight: String,
    /// The unit, when not written with the weight: `lb` or `kg`.
    #[arg(value_name = "UNIT")]
    unit: Option<String>,
    /// The chart the rigger holds: its validation.json or rigging-chart.csv (default:
    /// out/validation.json where it exists; else the rig is solved and unvalidated).
    #[arg(long, value_name = "FILE", conflicts_with = "min_mass")]
    chart: Option<PathBuf>,
    #[command(flatten)]
    source: ChartSource,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// The answer from a held chart, as `--json` prints it.
#[derive(Serialize)]
struct HeldAnswer<'a> {
    mass_kg: f64,
    /// The row's number in the chart.
    row: usize,
    chart: &'a str,
    from_kg: f64,
    to_kg: f64,
    rig: &'a HeldRig,
    verdict: Verdict,
    worst: Option<HeldBound>,
    /// Where the row does not pass: the passing row ballast reaches and the weights to
    /// aim at (`null` when the row passes or no row above it does).
    ballast: Option<Ballast>,
}

pub(crate) fn run(a: LookupArgs) -> Result<(), Failure> {
    let text = match &a.unit {
        Some(unit) => format!("{} {unit}", a.weight),
        None => a.weight.clone(),
    };
    let chart = a.chart.clone().or_else(|| {
        let p = PathBuf::from(DEFAULT_CHART);
        p.is_file().then_some(p)
    });
    match chart {
        Some(path) => from_chart(&a, &path, &text),
        None => {
            let (_, t) = a.source.load()?;
            let (w, i) =
                lookup(&t, &text).map_err(|e| Failure::usage(format!("lookup {text}: {e}")))?;
            if a.json {
                println!("{}", to_json(&Answer::new(&t, i, &w))?);
            } else {
                print!("{}", describe(&t, i, &w));
                println!(
                    "\n  UNVALIDATED: solved from the catalogue, not read from a validated chart.\n  Do not rig from this answer; use the chart (`retrorig design`, then `lookup --chart`)."
                );
            }
            Ok(())
        }
    }
}

/// The chart `--chart FILE` names, read as a rigger's chart is read: the manifest
/// beside it (`chart-set.json`, where there is one) must vouch for it, and it must have
/// been made from `data` (the data of `data_args`, named in the refusal); with its text.
///
/// # Errors
/// Exit 2 naming `--chart FILE` for a file that is missing, not vouched for, not a
/// chart, or made from other data; 3 for one that cannot be read.
pub(crate) fn held_chart(
    path: &Path,
    data: &Dataset,
    data_args: &DataArgs,
) -> Result<(HeldChart, String), Failure> {
    let shown = path.display().to_string();
    let body = std::fs::read_to_string(path)
        .map_err(|e| Failure::unreadable(&e, format!("--chart {shown}: could not read: {e}")))?;
    retrorig::output::atomic::vouch(path, body.as_bytes())
        .map_err(|e| Failure::usage(format!("--chart {e}")))?;
    let held =
        HeldChart::parse(&body, &shown).map_err(|e| Failure::usage(format!("--chart {e}")))?;
    let sources: Vec<FileHash> = data
        .sources
        .iter()
        .map(|s| FileHash {
            name: s.file.clone(),
            sha256: s.sha256.clone(),
        })
        .collect();
    let differ = held.data_mismatch(&sources);
    if !differ.is_empty() {
        let which = data_args.data.as_ref().map_or_else(
            || "the embedded data".to_string(),
            |d| d.display().to_string(),
        );
        return Err(Failure::usage(format!(
            "--chart {shown}: made from other data than {which} (different: {}); give the --data it was made from, or make the chart again",
            differ.join(", ")
        )));
    }
    Ok((held, body))
}

fn from_chart(a: &LookupArgs, path: &Path, text: &str) -> Result<(), Failure> {
    let shown = path.display().to_string();
    let data = a.source.data.load()?;
    let (held, _) = held_chart(path, &data, &a.source.data)?;
    let (w, i) =
        lookup_held(&held, text).map_err(|e| Failure::usage(format!("lookup {text}: {e}")))?;
    let Some(row) = held.rows.get(i) else {
        return Err(Failure::usage(format!(
            "lookup {text}: no row {i} in {shown}"
        )));
    };
    let ballast = (row.verdict != Verdict::Pass)
        .then(|| {
            let rows: Vec<BallastRow> = held
                .rows
                .iter()
                .map(|r| BallastRow {
                    number: r.row,
                    from_kg: r.from_kg,
                    to_kg: r.to_kg,
                    pass: r.verdict == Verdict::Pass,
                })
                .collect();
            Ballast::above(
                &rows,
                i,
                data.catalogue.system().environment.weighing_sd_rel,
            )
        })
        .flatten()
        .filter(|b| b.practical(w.kg));
    if a.json {
        let answer = HeldAnswer {
            mass_kg: w.kg,
            row: row.row,
            chart: &shown,
            from_kg: row.from_kg,
            to_kg: row.to_kg,
            rig: &row.rig,
            verdict: row.verdict,
            worst: row.worst,
            ballast,
        };
        println!("{}", to_json(&answer)?);
    } else {
        print!("{}", describe_held(&held, i, &w));
        let bound = row.worst.map_or_else(String::new, |b| {
            format!(
                ": P(Vi > {} m/s) at most {} (upper bound, worst at {} K)",
                b.limit_mps,
                wording::percent(b.upper),
                b.temperature_k
            )
        });
        println!(
            "  Verdict:     {}{bound}, from {shown}",
            row.verdict.label()
        );
        if row.verdict != Verdict::Pass {
            println!(
                "  Ballast:     {}",
                ballast.map_or_else(
                    || "no row above this one passes within a quarter of the load's weight: no ballast within the chart helps"
                        .to_string(),
                    |b| b.for_load(w.kg)
                )
            );
        }
    }
    if row.verdict != Verdict::Pass {
        let instead = ballast.map_or_else(String::new, |b| format!("{}; or ", b.for_load(w.kg)));
        return Err(Failure {
            code: 1,
            message: format!(
                "{} is {} in {shown}: do not rig this row — {instead}refer to the engineering authority",
                MassRange::row(row.from_kg, row.to_kg).kg(),
                row.verdict.label()
            ),
        });
    }
    Ok(())
}
