//! `retrorig lookup 6600 lb`: the rigger's question — the row a load's weight falls in,
//! its rig, and the verdict the chart gives it. The answer comes from a chart: `--chart
//! FILE` (a validation.json or rigging-chart.csv), or `out/validation.json` where one
//! exists; its set's manifest `chart-set.json` must vouch for it and it must have been
//! made from the data given. Without such a chart there is no answer (exit 1): a rig
//! solved from the catalogue is not a rig to drop with.
//!
//! Exit codes: 0 the row passes; 1 the row does not pass (DO NOT RIG, with what to do
//! instead), or no chart vouched for; 2 bad input (a weight, a flag, a chart file that
//! is not one, a chart made from other data); 3 the file system failed.

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use super::{chart_path, held_chart, riggable, to_json, DataArgs, Failure};
use retrorig::chart::ballast::{row_rule, Ballast, BallastRow, Instruction};
use retrorig::chart::held::{HeldChart, HeldRig, HeldRow};
use retrorig::chart::model::{ChartKind, Deciding, DO_NOT_RIG};
use retrorig::data::Dataset;
use retrorig::lookup::{
    describe_held, lookup_held, parse_weight, ChartRange, LookupError, LookupFailure, Weight,
};
use retrorig::model::units::kg_to_lb;
use retrorig::output::wording::MassRange;
use retrorig::verdict::validate::Verdict;

#[derive(Args, Debug)]
pub(crate) struct LookupArgs {
    /// The load's weight and unit: `6600 lb`, `6600lb`, `2994 kg`. (A weight that
    /// starts with `-` reaches the weight check, which says what is accepted.)
    #[arg(value_name = "WEIGHT", allow_hyphen_values = true)]
    weight: String,
    /// The unit, when not written with the weight: `lb` or `kg`.
    #[arg(value_name = "UNIT")]
    unit: Option<String>,
    /// The chart the rigger holds: its validation.json or rigging-chart.csv, with the
    /// set's chart-set.json beside it (default: out/validation.json).
    #[arg(long, value_name = "FILE")]
    chart: Option<PathBuf>,
    #[command(flatten)]
    data: DataArgs,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// A number as `--json` prints it: to `decimals` places (a weight to 0.1 kg, a share
/// to a millionth), so the answer carries no digits the chart does not.
fn rounded(x: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (x * scale).round() / scale
}

/// The answer as `--json` prints it, every field named.
#[derive(Serialize)]
struct JsonAnswer<'a> {
    load: JsonLoad,
    chart: JsonChart<'a>,
    row: JsonRow,
    /// "RIG" or "DO NOT RIG".
    instruction: &'a str,
    verdict: Verdict,
    /// The figure that decided the verdict, in the chart's words.
    deciding_figure: &'a str,
    deciding: Option<JsonDeciding>,
    /// What this load does: "rig", "ballast" or "refer" (to the engineering
    /// authority), the chart's rule for its row applied to its weight.
    action: &'static str,
    /// The row's rig, only for a row that passes: a row not to be rigged has no rig
    /// to fit.
    #[serde(skip_serializing_if = "Option::is_none")]
    rig: Option<JsonRig<'a>>,
    /// What to do instead, for a row not to be rigged.
    instead: Option<String>,
    /// The ballast that takes this load to a passing row (`null` on a PASS, or where
    /// no row above passes within a quarter of the load's weight).
    ballast: Option<JsonBallast>,
    /// For the engineering authority only, on a row not to be rigged: the rig the
    /// row was tried with and failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    engineering: Option<JsonEngineering<'a>>,
}

#[derive(Serialize)]
struct JsonEngineering<'a> {
    /// The rig the row was judged with: not to be fitted.
    rig_tried: JsonRig<'a>,
}

#[derive(Serialize)]
struct JsonLoad {
    kg: f64,
    lb: f64,
}

#[derive(Serialize)]
struct JsonChart<'a> {
    file: &'a str,
    id: &'a str,
    kind: ChartKind,
}

#[derive(Serialize)]
struct JsonRow {
    number: usize,
    from_kg: f64,
    to_kg: f64,
    from_lb: f64,
    to_lb: f64,
}

#[derive(Serialize)]
struct JsonDeciding {
    temperature_k: f64,
    limit_mps: f64,
    max_fraction: f64,
    fraction: f64,
    lower: f64,
    upper: f64,
    cases: u64,
    mean_vi_mps: f64,
}

impl JsonDeciding {
    fn of(d: &Deciding) -> JsonDeciding {
        JsonDeciding {
            temperature_k: rounded(d.temperature_k, 2),
            limit_mps: d.limit_mps,
            max_fraction: d.max_fraction,
            fraction: rounded(d.fraction, 6),
            lower: rounded(d.lower, 6),
            upper: rounded(d.upper, 6),
            cases: d.cases,
            mean_vi_mps: rounded(d.mean_vi_mps, 4),
        }
    }
}

#[derive(Serialize)]
struct JsonPack<'a> {
    pack: &'a str,
    thrust_kn: f64,
}

#[derive(Serialize)]
struct JsonRig<'a> {
    parachutes: &'a str,
    parachute_detail: Option<&'a str>,
    primary: JsonPack<'a>,
    sustainer: JsonPack<'a>,
    probe_length_m: f64,
    delay_s: f64,
}

impl<'a> JsonRig<'a> {
    fn of(r: &'a HeldRig) -> JsonRig<'a> {
        JsonRig {
            parachutes: &r.parachutes,
            parachute_detail: r.parachute_detail.as_deref(),
            primary: JsonPack {
                pack: &r.primary.0,
                thrust_kn: rounded(r.primary.1, 3),
            },
            sustainer: JsonPack {
                pack: &r.sustainer.0,
                thrust_kn: rounded(r.sustainer.1, 3),
            },
            probe_length_m: rounded(r.probe_length_m, 3),
            delay_s: rounded(r.delay_s, 3),
        }
    }
}

#[derive(Serialize)]
struct JsonBallast {
    /// The passing row to rig from, and its range.
    row: usize,
    from_kg: f64,
    to_kg: f64,
    /// Ballast this load to a weight between these, kg.
    target_kg: f64,
    ceiling_kg: f64,
    /// Ballast to add to this load: at least, at most, kg.
    least_kg: f64,
    most_kg: f64,
}

impl JsonBallast {
    fn of(b: &Ballast, load_kg: f64) -> JsonBallast {
        JsonBallast {
            row: b.row,
            from_kg: b.from_kg,
            to_kg: b.to_kg,
            target_kg: b.target_kg,
            ceiling_kg: b.ceiling_kg,
            least_kg: b.least_kg(load_kg),
            most_kg: b.most_kg(load_kg),
        }
    }
}

pub(crate) fn run(a: LookupArgs) -> Result<(), Failure> {
    let text = match &a.unit {
        Some(unit) => format!("{} {unit}", a.weight),
        None => a.weight.clone(),
    };
    // A weight that is not one, or lies outside every chart of the data, is bad input
    // (2) whether or not there is a chart.
    let data = a.data.load()?;
    let sys = data.catalogue.system();
    let range = ChartRange {
        min_kg: sys.min_mass_kg,
        max_kg: sys.max_mass_kg,
    };
    let checked = parse_weight(&text).map(|w| range.snap(w)).and_then(|w| {
        if (range.min_kg..=range.max_kg).contains(&w.kg) {
            Ok(w)
        } else {
            Err(LookupError::OutOfChart {
                mass_kg: w.kg,
                range,
            })
        }
    });
    if let Err(error) = checked {
        return Err(Failure::usage(format!(
            "lookup {text}: {}",
            LookupFailure { error, range }
        )));
    }
    let path = chart_path(
        a.chart.as_deref(),
        &format!("lookup {text}: no chart to answer from"),
        "its validation.json or rigging-chart.csv",
    )?;
    from_chart(&a, &data, &path, &text)
}

fn from_chart(a: &LookupArgs, data: &Dataset, path: &Path, text: &str) -> Result<(), Failure> {
    let shown = path.display().to_string();
    let held = held_chart(&a.data, data, path)?;
    riggable(data, &held, path)?;
    let sd_rel = data.catalogue.system().environment.weighing_sd_rel;
    let (w, i) =
        lookup_held(&held, text).map_err(|e| Failure::usage(format!("lookup {text}: {e}")))?;
    let Some(row) = held.rows.get(i) else {
        return Err(Failure::usage(format!(
            "lookup {text}: no row {i} in {shown}"
        )));
    };
    let pass = row.verdict == Verdict::Pass;
    let todo = row_rule(&BallastRow::of_held(&held.rows), i, sd_rel).for_load(w.kg);
    let ballast = match todo {
        Instruction::Ballast { ballast, .. } => Some(ballast),
        _ => None,
    };
    let instead = todo.instead();
    let chart_words = format!("{} chart {} ({shown})", held.kind.label(), held.id);
    if a.json {
        let range = MassRange::of_row(row.from_kg, row.to_kg, i + 1 == held.rows.len());
        let answer = JsonAnswer {
            load: JsonLoad {
                kg: rounded(w.kg, 1),
                lb: rounded(kg_to_lb(w.kg), 1),
            },
            chart: JsonChart {
                file: &shown,
                id: &held.id,
                kind: held.kind,
            },
            row: JsonRow {
                number: row.row,
                from_kg: row.from_kg,
                to_kg: row.to_kg,
                from_lb: range.from_lb,
                to_lb: range.to_lb,
            },
            instruction: &row.instruction,
            verdict: row.verdict,
            deciding_figure: &row.deciding_words,
            deciding: row.deciding.as_ref().map(JsonDeciding::of),
            action: match todo {
                Instruction::Rig => "rig",
                Instruction::Ballast { .. } => "ballast",
                Instruction::Refer => "refer",
            },
            rig: pass.then(|| JsonRig::of(&row.rig)),
            instead: instead.clone(),
            ballast: ballast.as_ref().map(|b| JsonBallast::of(b, w.kg)),
            engineering: (!pass).then(|| JsonEngineering {
                rig_tried: JsonRig::of(&row.rig),
            }),
        };
        outln!("{}", to_json(&answer)?);
    } else {
        out!(
            "{}",
            card(&held, i, row, &w, instead.as_deref(), &chart_words)
        );
    }
    let refusal = format!(
        "row {}, {} is {} in {shown}: {DO_NOT_RIG}",
        row.row,
        MassRange::row(row.from_kg, row.to_kg).kg(),
        row.verdict.label()
    );
    let answer = if pass {
        let r = &row.rig;
        format!(
            "lookup {text}: row {}, RIG {} parachutes, primary {}, sustainer {}, probe {:.2} m, delay {:.2} s ({chart_words})",
            row.row, r.parachutes, r.primary.0, r.sustainer.0, r.probe_length_m, r.delay_s
        )
    } else {
        format!("lookup {text}: {refusal}")
    };
    super::stream::answer_delivered(&answer)?;
    if pass {
        return Ok(());
    }
    Err(Failure::gate(refusal))
}

/// The rigger's card: for a row that passes, its rig and the figure that passed it;
/// for one that does not, DO NOT RIG with the figure that decided it and what to do
/// instead — and no rig.
fn card(
    held: &HeldChart,
    index: usize,
    row: &HeldRow,
    w: &Weight,
    instead: Option<&str>,
    chart: &str,
) -> String {
    if row.verdict == Verdict::Pass {
        format!(
            "{}  Verdict:     {}: {}\n  Chart:       {chart}\n",
            describe_held(held, index, w),
            row.verdict.label(),
            row.deciding_words
        )
    } else {
        let range = MassRange::of_row(row.from_kg, row.to_kg, index + 1 == held.rows.len());
        format!(
            "Load {}: row {}, {range}\n  {DO_NOT_RIG}:  this row is {}: {}\n  Instead:     {}\n  Chart:       {chart}\n",
            retrorig::lookup::load_words(w),
            row.row,
            row.verdict.label(),
            row.deciding_words,
            instead.unwrap_or(retrorig::chart::model::REFER),
        )
    }
}
