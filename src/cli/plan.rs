//! `retrorig plan 6600 lb --elevation 300 --temperature 260..290 --wind 0..6`: one
//! drop's risk in its own conditions, from the rig of the chart the rigger holds
//! (`--chart`, vouched for by its manifest and made from `--data`, as `lookup`
//! checks it), simulated and decided as the chart decides a row; its load card as PDF
//! and JSON, published as one set in a directory of its own (`--card DIR`). `plan
//! --loads FILE.csv [--zones FILE.csv]`: a whole mission, every load planned, one PDF
//! of load cards after a summary page, a CSV and a JSON of the results, published as
//! one set in `--out` ([`retrorig::plan::sets`]).
//!
//! Exit codes: 0 GO (every load of a mission GO) on a row the chart passes, every
//! condition inside the chart's envelope; 1 NO GO or UNDECIDED, a load on a row the
//! chart marks DO NOT RIG (the chart stands until the engineering authority decides), a
//! GO with a condition outside the chart's envelope, or no chart vouched for; 2 bad input (a weight, a
//! condition, a mission line, a chart file that is not one or was made from other
//! data); 3 the file system failed.

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use super::chart::{fault_hook, load_layout, EstimatorArg};
use super::{case_count, chart_path, held_chart, riggable, to_json, DataArgs, Failure, McArgs};
use retrorig::data::Dataset;
use retrorig::io::{set_clash, Input, PublishError, SetError, MANIFEST};
use retrorig::job::plan::Planner;
use retrorig::lookup::{ChartRange, LookupFailure};
use retrorig::plan::card::{cards_document, results_csv, LoadCard, MissionSummary};
use retrorig::plan::mission::{parse_mission, MissionLoad};
use retrorig::plan::sets::{publish_card_with, publish_mission_with, CARD_FILES, MISSION_FILES};
use retrorig::plan::{parse_condition, Condition, DropConditions, DropVerdict, Quantity};
use retrorig::render::pdf::sheet::render_sheets;

#[derive(Args, Debug)]
pub(crate) struct PlanArgs {
    /// The load's weight and unit: `6600 lb`, `2994 kg` (or --loads for a mission).
    #[arg(
        value_name = "WEIGHT",
        allow_hyphen_values = true,
        required_unless_present = "loads"
    )]
    weight: Option<String>,
    /// The unit, when not written with the weight: `lb` or `kg`.
    #[arg(value_name = "UNIT")]
    unit: Option<String>,
    /// The chart the rigger holds: its validation.json, with the set's chart-set.json
    /// beside it (default: out/validation.json).
    #[arg(long, value_name = "FILE")]
    chart: Option<PathBuf>,
    /// Drop-zone elevation above sea level, m: a value or LO..HI.
    #[arg(long, value_name = "M", value_parser = condition, conflicts_with = "pressure")]
    elevation: Option<Condition>,
    /// Surface pressure at the drop zone, kPa (in place of --elevation): a value or LO..HI.
    #[arg(long, value_name = "KPA", value_parser = condition)]
    pressure: Option<Condition>,
    /// Ground temperature, K: a value or a forecast range LO..HI (judged at its ends and
    /// at every temperature of the chart inside it).
    #[arg(long, value_name = "K", value_parser = condition)]
    temperature: Option<Condition>,
    /// Wind (the load's horizontal velocity), m/s: a value or LO..HI.
    #[arg(long, value_name = "M/S", value_parser = condition)]
    wind: Option<Condition>,
    /// Terrain slope, degrees (uphill +): a value or LO..HI.
    #[arg(long, value_name = "DEG", value_parser = condition)]
    slope: Option<Condition>,
    /// Swing (oscillation) angle, degrees: a value or LO..HI.
    #[arg(long, value_name = "DEG", value_parser = condition)]
    swing: Option<Condition>,
    /// Write the load card into DIR, a directory of its own, as one set: load-card.pdf
    /// (one page), load-card.json and their chart-set.json.
    #[arg(long, value_name = "DIR", conflicts_with = "loads")]
    card: Option<PathBuf>,
    /// A mission: one CSV line per load (id, weight, unit, drop_zone; the drop zone's
    /// conditions in the columns elevation_m, pressure_kpa, temperature_k, wind_mps,
    /// slope_deg, swing_deg, or in --zones).
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["elevation", "pressure", "temperature", "wind", "slope", "swing"])]
    loads: Option<PathBuf>,
    /// The drop zones' conditions for --loads: drop_zone and the condition columns.
    #[arg(long, value_name = "FILE.csv", requires = "loads")]
    zones: Option<PathBuf>,
    /// Plan a mission's loads whose drop zones have no conditions (no --zones, no
    /// condition columns) over the chart's whole envelope, every such card saying so;
    /// without it such a mission is refused.
    #[arg(long, requires = "loads")]
    over_the_envelope: bool,
    /// Where a mission's load-cards.pdf, mission.csv and mission.json go.
    #[arg(
        long,
        value_name = "DIR",
        default_value = "out/mission",
        requires = "loads"
    )]
    out: PathBuf,
    /// Templates directory (the chart's layout: page size, margins, fonts).
    #[arg(long, value_name = "DIR")]
    templates: Option<PathBuf>,
    #[command(flatten)]
    data: DataArgs,
    #[command(flatten)]
    pub(crate) mc: McArgs,
    /// Cap on the cases of each judgement (default 262144).
    #[arg(long, value_name = "N", value_parser = case_count(), allow_negative_numbers = true)]
    max_cases: Option<u64>,
    /// How a judgement open after the first look goes on, as `chart --estimator`.
    #[arg(long, value_enum, value_name = "CHOICE", default_value = "tail")]
    estimator: EstimatorArg,
    /// Print JSON (the load cards) instead of text.
    #[arg(long)]
    json: bool,
}

fn condition(s: &str) -> Result<Condition, String> {
    parse_condition(s).map_err(|e| e.to_string())
}

pub(crate) fn run(a: PlanArgs) -> Result<(), Failure> {
    let data = a.data.load()?;
    // Every condition is checked before the chart is read.
    let conds = DropConditions {
        elevation_m: a.elevation,
        pressure_kpa: a.pressure,
        temperature_k: a.temperature,
        wind_mps: a.wind,
        slope_deg: a.slope,
        swing_deg: a.swing,
    };
    conds
        .check()
        .map_err(|(q, e)| Failure::usage(format!("{}: {e}", flag(q))))?;
    if let Some(card) = &a.card {
        old_card_form(card)?;
    }
    let mission = match &a.loads {
        Some(path) => Some(read_mission(path, a.zones.as_deref())?),
        None => None,
    };
    let single = match (&a.weight, &mission) {
        (Some(w), None) => Some(weight_text(w, a.unit.as_deref(), &data)?),
        _ => None,
    };
    let layout = load_layout(a.templates.as_deref())?;
    let path = chart_path(
        a.chart.as_deref(),
        "plan: no chart to plan from",
        "its validation.json",
    )?;
    // The card's set or the mission's lands on no input of the run and in no
    // directory holding another set, before anything is planned.
    if let Some(card) = &a.card {
        set_may_land("--card", card, &CARD_FILES, &run_inputs(&a, &path))?;
    }
    if a.loads.is_some() {
        set_may_land("--out", &a.out, &MISSION_FILES, &run_inputs(&a, &path))?;
    }
    let held = held_chart(&a.data, &data, &path)?;
    riggable(&data, &held, &path)?;
    let cases = a.mc.cases(a.max_cases, a.estimator.into());
    let ctx = Planner::new(data, held, &cases)
        .map_err(|e| Failure::usage(format!("--chart {}: {e}", path.display())))?;
    match (single, mission) {
        (Some(text), _) => plan_one(&a, &ctx, &text, &conds, &layout),
        (None, Some(loads)) => plan_mission(&a, &ctx, &loads, &layout),
        (None, None) => Err(Failure::usage("plan: give a WEIGHT, or --loads FILE.csv")),
    }
}

/// `--card` as it was once given, a file `FILE.pdf` with `FILE.json` written beside it:
/// refused (2), saying what the flag takes now.
fn old_card_form(card: &Path) -> Result<(), Failure> {
    if card
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pdf"))
    {
        return Err(Failure::usage(format!(
            "--card {}: --card takes a directory now, not a .pdf file: {}, {} and {MANIFEST} are published there as one set (give e.g. --card {})",
            card.display(),
            CARD_FILES[0],
            CARD_FILES[1],
            card.with_extension("").display()
        )));
    }
    Ok(())
}

/// The set of the files named `own` may be published into `dir`: refused, naming
/// `flag` and the directory, when `dir` is an input of this run or lies in one (the
/// chart's, `--data`, `--templates`, `--loads`, `--zones`), when a file or special file
/// is where it goes, when its manifest vouches for another set (a chart's, a mission's
/// where a card goes) or when one of its files would land on something it must not
/// ([`set_clash`]).
fn set_may_land(flag: &str, dir: &Path, own: &[&str], inputs: &[Input<'_>]) -> Result<(), Failure> {
    match set_clash(dir, inputs, own) {
        Some(c) => Err(clash_failure(
            &c,
            format!("{flag} {}: {}", dir.display(), c.why),
        )),
        None => Ok(()),
    }
}

/// A publish into `flag`'s `dir` that failed: another set found there under the lock,
/// or a manifest that reads but is not one, is bad usage (2); a read or write the file
/// system refused, its failure (3).
fn publish_failure(flag: &str, dir: &Path, e: &PublishError) -> Failure {
    let message = format!("{flag} {}: {e}", dir.display());
    match e {
        PublishError::Another { .. } => Failure::usage(message),
        PublishError::Manifest(SetError::Read { .. }) | PublishError::Write(_) => {
            Failure::io(message)
        }
        PublishError::Manifest(_) => Failure::usage(message),
    }
}

/// The files of a set published into `dir`: `written` (as the publish returns them)
/// and its manifest last — what the "wrote" lines and the JSON's `written` name.
fn with_manifest(written: &[PathBuf], dir: &Path) -> Vec<PathBuf> {
    written
        .iter()
        .cloned()
        .chain([dir.join(MANIFEST)])
        .collect()
}

/// What `--json` prints: the card's or the mission's JSON and, when files were
/// written, their paths (`written`, the manifest last).
#[derive(Serialize)]
struct Printed<'a, T: Serialize> {
    #[serde(flatten)]
    body: &'a T,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    written: Vec<String>,
}

impl<'a, T: Serialize> Printed<'a, T> {
    fn new(body: &'a T, written: &[PathBuf]) -> Printed<'a, T> {
        Printed {
            body,
            written: written.iter().map(|p| p.display().to_string()).collect(),
        }
    }
}

/// An output refused by [`retrorig::io::output_clash`] or [`set_clash`]: a directory or
/// special file in the way is the file system's (3, as a write onto it would be), any
/// other clash bad usage (2).
pub(crate) fn clash_failure(c: &retrorig::io::Clash, message: String) -> Failure {
    if c.in_the_way {
        Failure::io(message)
    } else {
        Failure::usage(message)
    }
}

/// The files and directories a plan reads, by flag: what no output of it may land on.
fn run_inputs<'a>(a: &'a PlanArgs, chart: &'a Path) -> Vec<Input<'a>> {
    let mut inputs = vec![Input {
        flag: "--chart",
        path: chart,
    }];
    let given = [
        ("--data", a.data.data.as_deref()),
        ("--templates", a.templates.as_deref()),
        ("--loads", a.loads.as_deref()),
        ("--zones", a.zones.as_deref()),
    ];
    for (flag, path) in given {
        if let Some(path) = path {
            inputs.push(Input { flag, path });
        }
    }
    inputs
}

/// The flag of a condition.
fn flag(q: Quantity) -> &'static str {
    match q {
        Quantity::Elevation => "--elevation",
        Quantity::Pressure => "--pressure",
        Quantity::Temperature => "--temperature",
        Quantity::Wind => "--wind",
        Quantity::Slope => "--slope",
        Quantity::Swing => "--swing",
    }
}

/// The weight as typed, checked against the data's range (bad input, 2, with or
/// without a chart, as `lookup` checks it).
fn weight_text(w: &str, unit: Option<&str>, data: &Dataset) -> Result<String, Failure> {
    let text = match unit {
        Some(u) => format!("{w} {u}"),
        None => w.to_string(),
    };
    let sys = data.catalogue.system();
    let range = ChartRange {
        min_kg: sys.min_mass_kg,
        max_kg: sys.max_mass_kg,
    };
    let checked = retrorig::lookup::parse_weight(&text)
        .map(|w| range.snap(w))
        .and_then(|w| {
            if (range.min_kg..=range.max_kg).contains(&w.kg) {
                Ok(w)
            } else {
                Err(retrorig::lookup::LookupError::OutOfChart {
                    mass_kg: w.kg,
                    range,
                })
            }
        });
    match checked {
        Ok(_) => Ok(text),
        Err(error) => Err(Failure::usage(format!(
            "plan {text}: {}",
            LookupFailure { error, range }
        ))),
    }
}

fn read_text(path: &Path, flag: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| {
        Failure::unreadable(
            &e,
            format!("{flag} {}: could not read: {e}", path.display()),
        )
    })
}

fn read_mission(loads: &Path, zones: Option<&Path>) -> Result<Vec<MissionLoad>, Failure> {
    let text = read_text(loads, "--loads")?;
    let zones_text = match zones {
        Some(z) => Some((read_text(z, "--zones")?, z.display().to_string())),
        None => None,
    };
    Ok(parse_mission(
        &text,
        &loads.display().to_string(),
        zones_text.as_ref().map(|(t, f)| (t.as_str(), f.as_str())),
    )?)
}

fn plan_one(
    a: &PlanArgs,
    ctx: &Planner,
    text: &str,
    conds: &DropConditions,
    layout: &retrorig::render::layout::Layout,
) -> Result<(), Failure> {
    let card = ctx
        .plan_load(text, conds)
        .map_err(|e| Failure::usage(format!("plan {text}: {e}")))?;
    let mut written = Vec::new();
    if let Some(dir) = &a.card {
        let doc = cards_document(std::slice::from_ref(&card), None);
        let pdf = render_sheets(&doc, layout)
            .map_err(|e| Failure::usage(format!("--card {}: {e}", dir.display())))?;
        let json = to_json(&card)? + "\n";
        // One set with its manifest: a kill leaves the old card's two files or the
        // new one's, never a new PDF beside an old JSON.
        let files = publish_card_with(dir, &pdf, json.as_bytes(), &mut fault_hook())
            .map_err(|e| publish_failure("--card", dir, &e))?;
        written = with_manifest(&files, dir);
    }
    if a.json {
        outln!("{}", to_json(&Printed::new(&card, &written))?);
    } else {
        out!("{}", card.text());
        for p in &written {
            outln!("wrote {}", p.display());
        }
    }
    super::stream::answer_delivered(&format!(
        "plan {text}: row {}, {}",
        card.row.number,
        card.verdict_words()
    ))?;
    gate(std::slice::from_ref(&card))
}

/// Exit 0 only when every load is GO on a row the chart passes.
fn gate(cards: &[LoadCard]) -> Result<(), Failure> {
    let not_go: Vec<String> = cards
        .iter()
        .filter(|c| c.rigged() && c.plan.verdict != DropVerdict::Go)
        .map(|c| who(c, c.plan.verdict.label()))
        .collect();
    let on_dnr: Vec<String> = cards
        .iter()
        .filter(|c| !c.rigged())
        .map(|c| {
            who(
                c,
                &format!(
                    "DO NOT RIG: row {} is {} in the chart; {}",
                    c.row.number,
                    c.row.verdict.label(),
                    c.instead
                        .as_deref()
                        .unwrap_or(retrorig::chart::model::REFER)
                ),
            )
        })
        .collect();
    // A GO in conditions the chart was not validated for is the plan's figure alone:
    // not the plain GO that exits 0.
    let outside: Vec<String> = cards
        .iter()
        .filter(|c| c.rigged() && c.plan.verdict == DropVerdict::Go && !c.plan.outside.is_empty())
        .map(|c| {
            who(
                c,
                &format!(
                    "GO outside the chart's envelope ({})",
                    c.plan.outside.join("; ")
                ),
            )
        })
        .collect();
    if not_go.is_empty() && on_dnr.is_empty() && outside.is_empty() {
        return Ok(());
    }
    let mut parts = not_go;
    parts.extend(on_dnr);
    parts.extend(outside);
    if parts.len() <= GATE_NAMED {
        return Err(Failure::gate(format!("plan: {}", parts.join("; "))));
    }
    // A mission of hundreds of loads is summarised: the count and the first few by
    // id; every load's verdict is in the mission's files.
    let plain_go =
        |c: &LoadCard| c.rigged() && c.plan.verdict == DropVerdict::Go && c.plan.outside.is_empty();
    let first: Vec<String> = cards
        .iter()
        .filter(|c| !plain_go(c))
        .take(GATE_NAMED)
        .map(|c| {
            let id = c.id.clone().unwrap_or_else(|| c.load.words.clone());
            if !c.rigged() {
                format!("{id} on a row marked DO NOT RIG")
            } else if c.plan.verdict != DropVerdict::Go {
                format!("{id} {}", c.plan.verdict.label())
            } else {
                format!("{id} GO outside the chart's envelope")
            }
        })
        .collect();
    Err(Failure::gate(format!(
            "plan: {} of {} loads are not a GO within the envelope on a row the chart passes ({}, and {} more): every load's verdict is in mission.csv and on the summary page",
            parts.len(),
            cards.len(),
            first.join(", "),
            parts.len() - first.len()
        )))
}

/// The most loads a failed gate names one by one.
const GATE_NAMED: usize = 3;

/// The most load lines a mission's summary prints: a mission of at most this many
/// loads is printed whole, a larger one shows only the loads not GO, this many.
const MISSION_LINES: usize = 12;

/// The most GO loads a large mission's summary names by id.
const MISSION_GO_IDS: usize = 10;

fn who(c: &LoadCard, what: &str) -> String {
    match &c.id {
        Some(id) => format!("load {id} {what}"),
        None => format!("load {} {what}", c.load.words),
    }
}

#[derive(Serialize)]
struct MissionJson<'a> {
    summary: &'a MissionSummary,
    loads: &'a [LoadCard],
}

fn plan_mission(
    a: &PlanArgs,
    ctx: &Planner,
    loads: &[MissionLoad],
    layout: &retrorig::render::layout::Layout,
) -> Result<(), Failure> {
    let file = a
        .loads
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    refuse_missing_glyphs(a, loads, &file)?;
    // Every line's row is found before anything is planned.
    let mut found = Vec::with_capacity(loads.len());
    for l in loads {
        let (w, i) = ctx
            .find(&l.weight_text)
            .map_err(|e| Failure::usage(format!("{file}:{}: `weight`: {e}", l.line)))?;
        found.push((w, i));
    }
    let bare = bare_zones(a, loads, &file)?;
    let shares = ctx.shares(loads.iter().map(|l| &l.conditions));
    let mut cards = Vec::with_capacity(loads.len());
    for (l, (w, i)) in loads.iter().zip(&found) {
        let card = ctx
            .card(
                w,
                *i,
                &l.conditions,
                (Some(&l.id), Some(&l.drop_zone)),
                &shares,
            )
            .map_err(|m| Failure::usage(format!("{file}:{}: {m}", l.line)))?;
        let mut card = card;
        if bare.contains(&l.drop_zone.as_str()) {
            card.over_the_envelope = Some(format!(
                "drop zone {} has no conditions: planned over the chart's whole envelope, as asked (--over-the-envelope)",
                l.drop_zone
            ));
        }
        cards.push(card);
    }
    let summary = MissionSummary::of(&cards, shares.wrong_go_bound);
    let doc = cards_document(&cards, Some(&summary));
    let pdf = render_sheets(&doc, layout)
        .map_err(|e| Failure::usage(format!("--out {}: {e}", a.out.display())))?;
    let csv = results_csv(&cards)
        .map_err(|e| Failure::usage(format!("could not write the results CSV: {e}")))?;
    let json = to_json(&MissionJson {
        summary: &summary,
        loads: &cards,
    })? + "\n";
    // One set with its manifest, as a chart is published: a kill leaves the old
    // mission's three files or the new one's, never a new PDF beside an old CSV.
    // A directory holding another set (a chart, a card) is not the mission's to
    // replace.
    let files = publish_mission_with(
        &a.out,
        &pdf,
        csv.as_bytes(),
        json.as_bytes(),
        &mut fault_hook(),
    )
    .map_err(|e| publish_failure("--out", &a.out, &e))?;
    let written = with_manifest(&files, &a.out);
    print_mission(a, &summary, &cards, &written)?;
    super::stream::answer_delivered(&format!(
        "{} (every load in {})",
        summary.words(),
        a.out.join(MISSION_FILES[1]).display()
    ))?;
    gate(&cards)
}

/// Every id and drop zone is set on the cards: a character the font lacks is refused
/// at its line (of `file`) before anything is planned, not after, naming --out.
fn refuse_missing_glyphs(a: &PlanArgs, loads: &[MissionLoad], file: &str) -> Result<(), Failure> {
    let texts = loads
        .iter()
        .flat_map(|l| [l.id.as_str(), l.drop_zone.as_str()]);
    if let Some((i, ch)) = retrorig::render::pdf::missing_glyph(texts)
        .map_err(|e| Failure::usage(format!("--out {}: {e}", a.out.display())))?
    {
        let l = &loads[i / 2];
        let column = if i % 2 == 0 { "id" } else { "drop_zone" };
        return Err(Failure::usage(format!(
            "{file}:{}: `{column}`: character {ch:?} (U+{:04X}) is not in the embedded font (DejaVu Sans) the load cards are set in; replace it",
            l.line, ch as u32
        )));
    }
    Ok(())
}

/// The drop zones of `loads` with no conditions at all: refused (2) unless asked for
/// in so many words (`--over-the-envelope`), so that none is planned as if it had none
/// to give.
fn bare_zones<'a>(
    a: &PlanArgs,
    loads: &'a [MissionLoad],
    file: &str,
) -> Result<Vec<&'a str>, Failure> {
    let mut bare: Vec<&str> = Vec::new();
    for l in loads {
        if Quantity::ALL.iter().all(|&q| l.conditions.get(q).is_none())
            && !bare.contains(&l.drop_zone.as_str())
        {
            bare.push(&l.drop_zone);
        }
    }
    if !bare.is_empty() && !a.over_the_envelope {
        return Err(Failure::usage(format!(
            "--loads {file}: drop zone(s) {} have no conditions ({}): give them in --zones FILE.csv, or plan them over the chart's whole envelope with --over-the-envelope",
            bare.join(", "),
            if a.zones.is_some() {
                "their lines and their --zones lines give none"
            } else {
                "no --zones, and their lines give none"
            }
        )));
    }
    Ok(bare)
}

/// What `plan --loads` prints: the mission as JSON, or its summary first and then
/// every load's line for a mission that fits a screen, else the loads that need a
/// decision (not a plain GO) and the GO loads counted; the files written last.
fn print_mission(
    a: &PlanArgs,
    summary: &MissionSummary,
    cards: &[LoadCard],
    written: &[PathBuf],
) -> Result<(), Failure> {
    if a.json {
        let body = MissionJson {
            summary,
            loads: cards,
        };
        outln!("{}", to_json(&Printed::new(&body, written))?);
    } else {
        // The summary first; every load's line for a mission that fits a screen, else
        // the loads that need a decision (not a plain GO) and the GO loads counted.
        outln!("{}", summary.words());
        let plain_go = |c: &LoadCard| {
            c.rigged() && c.plan.verdict == DropVerdict::Go && c.plan.outside.is_empty()
        };
        let whole = cards.len() <= MISSION_LINES;
        let mut shown = 0;
        let mut held_back = 0;
        for c in cards.iter().filter(|c| whole || !plain_go(c)) {
            if shown == MISSION_LINES {
                held_back += 1;
                continue;
            }
            shown += 1;
            let mut line = format!(
                "{:<8} {:<10} {:<26} row {:>3} {:<10} {}",
                c.id.as_deref().unwrap_or(""),
                c.drop_zone.as_deref().unwrap_or(""),
                c.load.words,
                c.row.number,
                c.row.verdict.label(),
                if c.rigged() {
                    c.verdict_words()
                } else {
                    c.instruction.headline()
                }
            );
            if !c.plan.outside.is_empty() {
                line += " [outside the chart's envelope]";
            }
            outln!("{}", line.trim_end());
        }
        if held_back > 0 {
            outln!("… and {held_back} more not GO (every load: mission.csv, load-cards.pdf)");
        }
        if !whole {
            let go: Vec<&LoadCard> = cards.iter().filter(|c| plain_go(c)).collect();
            if !go.is_empty() {
                let ids: Vec<&str> = go
                    .iter()
                    .take(MISSION_GO_IDS)
                    .map(|c| c.id.as_deref().unwrap_or("(no id)"))
                    .collect();
                let more = if go.len() > MISSION_GO_IDS {
                    ", …"
                } else {
                    ""
                };
                outln!("GO ({}): {}{more}", go.len(), ids.join(", "));
            }
        }
        outln!("{}", super::chart::wrote_line(written));
    }
    Ok(())
}
