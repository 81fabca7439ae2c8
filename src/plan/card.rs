//! The load card: the record that travels with a planned load — its weight, the
//! chart and row it is rigged from with the row's verdict, the rig (parachutes,
//! primary and sustainer motors by name and count, probe mark, delay), the drop's
//! conditions, the plan's verdict with its figure, and boxes for rigged-by,
//! inspected-by and date. [`LoadCard`] is what the JSON holds and what the text and
//! the PDF page say; [`cards_document`] lays out one page per card (after a mission's
//! summary) as [`Sheets`] for the chart's PDF renderer.

use std::fmt::Write as _;

use serde::Serialize;

use crate::chart::ballast::{row_rule, BallastRow, Instruction};
use crate::chart::held::{HeldChart, HeldRow};
use crate::chart::model::{ChartKind, DO_NOT_RIG};
use crate::data::Environment;
use crate::lookup::{load_words, Weight};
use crate::model::units::kg_to_lb;
use crate::montecarlo::sampling::{Scenario, Var};
use crate::output::cells::write_record;
use crate::output::wording::{self, MassRange};
use crate::plan::conditions::{dist_words, override_words, Condition, DropConditions, Quantity};
use crate::plan::{DropPlan, DropVerdict};
use crate::render::pdf::sheet::{Block, Sheet, Sheets};
use crate::solver::{PackRig, RiggingRow};
use crate::verdict::validate::{Deciding, Verdict};

/// A number as the card's JSON gives it: to `decimals` places.
fn rounded(x: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (x * scale).round() / scale
}

/// One planned load, as its card, its JSON and its text say it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadCard {
    /// The load's id in a mission (`None` for a single plan).
    pub id: Option<String>,
    /// Its drop zone's name in a mission.
    pub drop_zone: Option<String>,
    pub load: CardLoad,
    pub chart: CardChart,
    pub row: CardRow,
    /// What is done with the load: "GO", "NO GO" or "UNDECIDED" on a row the chart
    /// passes, "DO NOT RIG" on one it does not (whatever the drop's own figure).
    pub decision: String,
    /// The chart's instruction for this load (its row's rule applied to its weight).
    pub instruction: Instruction,
    /// What to do instead, for a load not to be rigged.
    pub instead: Option<String>,
    /// The rig to fit: only on a row the chart passes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rig: Option<CardRig>,
    /// For the engineering authority only, on a row not to be rigged: the rig the
    /// row was tried with, which the plan simulated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engineering: Option<CardEngineering>,
    /// Each condition as the plan took it: given, or the data's.
    pub conditions: Vec<CardCondition>,
    /// Where a mission's drop zone had no conditions and was planned over the chart's
    /// whole envelope as asked: that, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub over_the_envelope: Option<String>,
    pub plan: CardPlan,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardLoad {
    /// As given, with the other unit: "2,993.7 kg (6,600 lb)".
    pub words: String,
    pub kg: f64,
    pub lb: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardChart {
    pub id: String,
    pub kind: ChartKind,
    /// The file as given.
    pub file: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardRow {
    pub number: usize,
    pub from_kg: f64,
    pub to_kg: f64,
    /// "2,886–2,995 kg (6,363–6,603 lb)".
    pub range: String,
    /// The chart's verdict for the row, its instruction and its figure.
    pub verdict: Verdict,
    pub instruction: String,
    pub deciding_figure: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardEngineering {
    /// The rig the row was judged with and failed: not to be fitted.
    pub rig_tried: CardRig,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardRig {
    /// "4 × C-9.8 (9.8 m), drag area 186.7 m²".
    pub parachutes: String,
    /// "3 × P-50 (50 kN) + 6 × P-10 (10 kN), 210 kN in all".
    pub primary: String,
    pub sustainer: String,
    pub probe_length_m: f64,
    pub delay_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardCondition {
    pub quantity: Quantity,
    /// The condition given, where it was.
    pub given: Option<Condition>,
    /// In words: "300 m", or "not given: the data's uniform 0 to 10 m/s".
    pub words: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CardPlan {
    pub verdict: DropVerdict,
    /// The figure that decided it, in words.
    pub deciding_figure: String,
    pub deciding: Option<Deciding>,
    /// What failed or stayed open, where and by how much.
    pub reasons: Vec<String>,
    /// Conditions the chart's envelope does not cover.
    pub outside: Vec<String>,
    pub temperatures_k: Vec<f64>,
    /// The conditions as `simulate --set` takes them, in order.
    pub overrides: Vec<String>,
    pub judgements: u64,
    pub error_rate: f64,
    /// The chance that a GO of the output is wrong, at most (the judgements' error
    /// rates summed over the output: the plan, or the whole mission).
    pub wrong_go_bound: f64,
    pub cases: u64,
    pub seed: u64,
}

/// A pack by motor name and count: "3 × P-50 (50 kN) + 6 × P-10 (10 kN), 210 kN in all".
fn pack_words(p: &PackRig) -> String {
    let motors: Vec<String> = p
        .motors
        .iter()
        .map(|m| format!("{} × {} ({})", m.count, m.name, wording::kn(m.thrust_kn)))
        .collect();
    format!(
        "{}, {} in all",
        motors.join(" + "),
        wording::kn(p.thrust_kn)
    )
}

fn rig_of(r: &RiggingRow) -> CardRig {
    let c = &r.parachutes;
    CardRig {
        parachutes: format!(
            "{} × {} ({} m), drag area {:.1} m²",
            c.count,
            c.canopy,
            wording::quantity(c.diameter_m, 3),
            c.drag_area_m2
        ),
        primary: pack_words(&r.primary),
        sustainer: pack_words(&r.sustainer),
        probe_length_m: r.probe_length_m,
        delay_s: r.delay_s,
    }
}

/// Each condition in words: the value or range given, or the distribution the data
/// give it in the row's scenario (`own`, before the plan's changes).
fn condition_words(c: &DropConditions, env: &Environment, own: &Scenario) -> Vec<CardCondition> {
    let list = |t: &[f64]| {
        t.iter()
            .map(|k| wording::quantity(*k, 2))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = Vec::new();
    for q in Quantity::ALL {
        let given = c.get(q);
        let words = match (q, given) {
            (Quantity::Elevation, Some(g)) => g.words("m"),
            (Quantity::Elevation, None) if c.pressure_kpa.is_some() => {
                "from the surface pressure".to_string()
            }
            (Quantity::Elevation, None) => format!(
                "not given: the chart's {} to {} m (altitude factor {})",
                wording::quantity(env.altitude_m[0], 1),
                wording::quantity(env.altitude_m[1], 1),
                dist_words(own.dist(Var::AltitudeFactor), "")
            ),
            (Quantity::Pressure, Some(g @ Condition::Value { .. })) => {
                format!("{} (sea-level pressure × altitude factor)", g.words("kPa"))
            }
            (Quantity::Pressure, Some(g)) => {
                format!("{} (normal, ends at 3.5 σ)", g.words("kPa"))
            }
            (Quantity::Pressure, None) => format!(
                "not given: sea-level pressure {} with the elevation's altitude factor",
                dist_words(own.dist(Var::SeaLevelPressure), "kPa")
            ),
            (Quantity::Temperature, Some(g @ Condition::Value { .. })) => g.words("K"),
            (Quantity::Temperature, Some(g)) => format!(
                "{}, judged at {} K",
                g.words("K"),
                list(&c.temperatures(env))
            ),
            (Quantity::Temperature, None) => format!(
                "not given: the chart's, judged at {} K",
                list(&env.temperatures_k)
            ),
            (Quantity::Wind, Some(g @ Condition::Value { .. })) => g.words("m/s"),
            (Quantity::Wind, Some(g)) => format!("{} (uniform)", g.words("m/s")),
            (Quantity::Wind, None) => format!(
                "not given: the chart's {}",
                dist_words(own.dist(Var::HorizontalVelocity), "m/s")
            ),
            (Quantity::Slope | Quantity::Swing, Some(g @ Condition::Value { .. })) => g.words("°"),
            (Quantity::Slope | Quantity::Swing, Some(g)) => {
                format!("{} (normal, ends at 3.5 σ)", g.words("°"))
            }
            (Quantity::Slope, None) => format!(
                "not given: the chart's {}",
                dist_words(own.dist(Var::Slope), "°")
            ),
            (Quantity::Swing, None) => format!(
                "not given: the chart's {}",
                dist_words(own.dist(Var::Swing), "°")
            ),
        };
        out.push(CardCondition {
            quantity: q,
            given,
            words,
        });
    }
    out
}

/// What a card is made from besides the plan.
pub struct CardInputs<'a> {
    pub id: Option<&'a str>,
    pub drop_zone: Option<&'a str>,
    pub weight: &'a Weight,
    pub chart: &'a HeldChart,
    /// Index of the row in the chart.
    pub index: usize,
    pub conditions: &'a DropConditions,
    pub env: &'a Environment,
    /// The row's own scenario (the data's distributions before the plan's changes).
    pub own: &'a Scenario,
    /// The bound on a wrong GO of the output this card is part of.
    pub wrong_go_bound: f64,
}

/// The card of `plan`.
pub fn load_card(i: &CardInputs<'_>, plan: &DropPlan) -> LoadCard {
    let row: &HeldRow = &i.chart.rows[i.index];
    let last = i.index + 1 == i.chart.rows.len();
    // The rig the plan simulated: the row's whole rig as the chart records it; a rig
    // to fit only where the chart passes the row.
    let rig = rig_of(&plan.result.row);
    let rigged = row.verdict == Verdict::Pass;
    let rule = row_rule(
        &BallastRow::of_held(&i.chart.rows),
        i.index,
        i.env.weighing_sd_rel,
    );
    let instruction = rule.for_load(i.weight.kg);
    let decision = if rigged {
        plan.verdict.label()
    } else {
        DO_NOT_RIG
    };
    LoadCard {
        id: i.id.map(str::to_string),
        drop_zone: i.drop_zone.map(str::to_string),
        load: CardLoad {
            words: load_words(i.weight),
            kg: rounded(i.weight.kg, 1),
            lb: rounded(kg_to_lb(i.weight.kg), 1),
        },
        chart: CardChart {
            id: i.chart.id.clone(),
            kind: i.chart.kind,
            file: i.chart.file.clone(),
        },
        row: CardRow {
            number: row.row,
            from_kg: row.from_kg,
            to_kg: row.to_kg,
            range: MassRange::of_row(row.from_kg, row.to_kg, last).to_string(),
            verdict: row.verdict,
            instruction: row.instruction.clone(),
            deciding_figure: row.deciding_words.clone(),
        },
        decision: decision.to_string(),
        instead: instruction.instead(),
        instruction,
        rig: rigged.then(|| rig.clone()),
        engineering: (!rigged).then_some(CardEngineering { rig_tried: rig }),
        conditions: condition_words(i.conditions, i.env, i.own),
        over_the_envelope: None,
        plan: CardPlan {
            verdict: plan.verdict,
            deciding_figure: plan.deciding_words.clone(),
            deciding: plan.deciding,
            reasons: plan.reasons.clone(),
            outside: plan.outside.iter().map(|o| o.words.clone()).collect(),
            temperatures_k: plan.temperatures_k.clone(),
            overrides: plan.overrides.clone(),
            judgements: plan.judgements,
            error_rate: plan.error_rate,
            wrong_go_bound: i.wrong_go_bound,
            cases: plan.cases,
            seed: plan.seed,
        },
    }
}

/// A rig as label–value lines: parachutes, packs, probe mark, delay.
fn rig_fields(r: &CardRig) -> Vec<(String, String)> {
    vec![
        ("Parachutes".into(), r.parachutes.clone()),
        ("Primary".into(), r.primary.clone()),
        ("Sustainer".into(), r.sustainer.clone()),
        (
            "Probe mark".into(),
            format!("{} m", wording::setting(r.probe_length_m)),
        ),
        ("Delay".into(), format!("{} s", wording::setting(r.delay_s))),
    ]
}

impl LoadCard {
    /// The conditions as `simulate --set` takes them, each to a millionth (the JSON
    /// keeps them whole).
    fn override_words(&self) -> String {
        self.plan
            .overrides
            .iter()
            .map(|o| override_words(o))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Whether the chart passes the load's row (it has a rig to fit).
    pub fn rigged(&self) -> bool {
        self.row.verdict == Verdict::Pass
    }

    /// A load on a row not to be rigged: its drop's own figure, as information for the
    /// engineering authority.
    pub fn drop_figure_words(&self) -> String {
        format!(
            "this drop's own figure is {} — information for the authority's decision; the load stays DO NOT RIG until it decides",
            self.plan.deciding_figure
        )
    }

    /// The row's verdict as the card heads with it: "PASS — RIG", or
    /// "DO NOT RIG — the chart's row is FAIL: …".
    pub fn row_heading(&self) -> String {
        if self.row.verdict == Verdict::Pass {
            format!(
                "Chart: row {} is PASS: {}",
                self.row.number, self.row.deciding_figure
            )
        } else {
            format!(
                "{}. The chart's row {} is {}: {}. This plan gives the engineering authority the drop's own figure; it does not change the chart.",
                self.instruction.headline(),
                self.row.number,
                self.row.verdict.label(),
                self.row.deciding_figure
            )
        }
    }

    /// The plan's verdict with its figure: "GO: P(Vi > 3.5 m/s) at most …".
    pub fn verdict_words(&self) -> String {
        format!(
            "{}: {}",
            self.plan.verdict.label(),
            self.plan.deciding_figure
        )
    }

    /// The deciding judgement's estimate and the test's two bounds: "P(Vi > 3.5 m/s)
    /// = 0.25 % [0.08 %, 0.71 %] at 260 K, 2,048 cases" (empty without a judgement).
    pub fn figure_words(&self) -> String {
        self.plan.deciding.map_or_else(String::new, |d| {
            format!(
                "P(Vi > {} m/s) = {} at {} K, {} cases (estimate and the test's lower and upper bounds)",
                wording::quantity(d.limit_mps, 3),
                wording::percent_interval(d.fraction, [d.lower, d.upper]),
                wording::quantity(d.temperature_k, 2),
                wording::count(d.cases)
            )
        })
    }

    /// How the verdict was decided: cases, temperatures, error rate, seed.
    pub fn decided_words(&self) -> String {
        let temps: Vec<String> = self
            .plan
            .temperatures_k
            .iter()
            .map(|t| wording::quantity(*t, 2))
            .collect();
        format!(
            "{} cases at {} K; {} judgement(s), each at {} by a sequential test by betting (anytime-valid): a GO here is wrong with probability at most {}; seed {}",
            wording::count(self.plan.cases),
            temps.join(", "),
            self.plan.judgements,
            wording::percent(self.plan.error_rate),
            wording::percent(self.plan.wrong_go_bound),
            self.plan.seed
        )
    }

    /// The card as text, as `plan` prints it.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let who = match (&self.id, &self.drop_zone) {
            (Some(id), Some(z)) => format!("Load {id} at {z}, "),
            _ => "Load ".to_string(),
        };
        let _ = writeln!(
            s,
            "{who}{}: row {}, {}",
            self.load.words, self.row.number, self.row.range
        );
        let _ = writeln!(s, "  {}", self.row_heading());
        if let Some(r) = &self.rig {
            for (k, v) in rig_fields(r) {
                let _ = writeln!(s, "  {:<13}{v}", format!("{k}:"));
            }
        }
        if let Some(instead) = &self.instead {
            let _ = writeln!(s, "  {:<13}{instead}", "Instead:");
        }
        if let Some(e) = &self.engineering {
            let tried: Vec<String> = rig_fields(&e.rig_tried)
                .into_iter()
                .map(|(k, v)| format!("{} {v}", k.to_lowercase()))
                .collect();
            let _ = writeln!(
                s,
                "  {:<13}{} (for the engineering authority: not to be fitted)",
                "Rig tried:",
                tried.join("; ")
            );
        }
        let _ = writeln!(s, "Drop conditions:");
        if let Some(o) = &self.over_the_envelope {
            let _ = writeln!(s, "  {}", wording::capital(o));
        }
        for c in &self.conditions {
            let label = format!("{}:", wording::capital(c.quantity.name()));
            let _ = writeln!(s, "  {label:<21}{}", c.words);
        }
        if !self.plan.overrides.is_empty() {
            let _ = writeln!(s, "  {:<21}{}", "As simulate --set:", self.override_words());
        }
        for o in &self.plan.outside {
            let _ = writeln!(s, "  Outside the chart:   {o}");
        }
        if self.rigged() {
            let _ = writeln!(s, "Plan: {}", self.verdict_words());
        } else {
            let _ = writeln!(
                s,
                "For the engineering authority: {}",
                self.drop_figure_words()
            );
        }
        if self.plan.deciding.is_some() {
            let _ = writeln!(s, "  Figure:      {}", self.figure_words());
        }
        for r in &self.plan.reasons {
            let _ = writeln!(s, "  {r}");
        }
        let _ = writeln!(s, "  Decided:     {}", self.decided_words());
        let _ = writeln!(
            s,
            "  Chart:       {} chart {} ({})",
            self.chart.kind.label(),
            self.chart.id,
            self.chart.file
        );
        s
    }

    /// The card's page.
    fn sheet(&self) -> Sheet {
        let mut b = Vec::new();
        let title = match &self.id {
            Some(id) => format!("Load card {id}"),
            None => "Load card".to_string(),
        };
        b.push(Block::Title(title));
        let mut head = vec![("Load".to_string(), self.load.words.clone())];
        if let Some(z) = &self.drop_zone {
            head.push(("Drop zone".into(), z.clone()));
        }
        head.push((
            "Chart and row".into(),
            format!(
                "{} chart {}, row {}, {}",
                self.chart.kind.label(),
                self.chart.id,
                self.row.number,
                self.row.range
            ),
        ));
        b.push(Block::Fields(head));
        b.push(Block::Banner {
            text: self.row_heading(),
            alarm: self.row.verdict != Verdict::Pass,
        });
        if let Some(r) = &self.rig {
            b.push(Block::Heading("Rig".into()));
            b.push(Block::Fields(rig_fields(r)));
        }
        if let Some(instead) = &self.instead {
            b.push(Block::Heading("Instead".into()));
            b.push(Block::Text(format!("{}.", wording::capital(instead))));
        }
        b.push(Block::Heading("Drop conditions".into()));
        if let Some(o) = &self.over_the_envelope {
            b.push(Block::Banner {
                text: format!("{}.", wording::capital(o)),
                alarm: false,
            });
        }
        let mut conds: Vec<(String, String)> = self
            .conditions
            .iter()
            .map(|c| (wording::capital(c.quantity.name()), c.words.clone()))
            .collect();
        if !self.plan.overrides.is_empty() {
            conds.push(("As simulate --set".into(), self.override_words()));
        }
        b.push(Block::Fields(conds));
        for o in &self.plan.outside {
            b.push(Block::Text(format!("Outside the chart's envelope: {o}.")));
        }
        if self.rigged() {
            b.push(Block::Heading("Plan".into()));
            b.push(Block::Banner {
                text: self.verdict_words(),
                alarm: self.plan.verdict != DropVerdict::Go,
            });
        } else {
            b.push(Block::Heading("For the engineering authority".into()));
            b.push(Block::Text(format!(
                "{}.",
                wording::capital(&self.drop_figure_words())
            )));
        }
        if self.plan.deciding.is_some() {
            b.push(Block::Text(format!("Figure: {}.", self.figure_words())));
        }
        // A load not to be rigged: its figure says it all (the reasons repeat it).
        if self.rigged() {
            for r in &self.plan.reasons {
                b.push(Block::Text(r.clone()));
            }
        }
        b.push(Block::Text(format!("Decided: {}.", self.decided_words())));
        if let Some(e) = &self.engineering {
            let tried: Vec<String> = rig_fields(&e.rig_tried)
                .into_iter()
                .map(|(k, v)| format!("{} {v}", k.to_lowercase()))
                .collect();
            b.push(Block::Text(format!(
                "Rig the row was tried with (not to be fitted): {}.",
                tried.join("; ")
            )));
        }
        b.push(Block::Gap(4.0));
        if self.rigged() {
            b.push(Block::Boxes(vec![
                "Rigged by".into(),
                "Inspected by".into(),
                "Date".into(),
            ]));
        } else {
            b.push(Block::Text(
                "Engineering authority's decision — the load is not rigged without it:".into(),
            ));
            b.push(Block::Boxes(vec![
                "Authority (name)".into(),
                "Decision reference".into(),
                "Date".into(),
            ]));
        }
        Sheet { blocks: b }
    }
}

/// What decided a load that is not GO, in a few words: "NO GO at 311 K" with the
/// figure.
fn what_decided(c: &LoadCard) -> String {
    if !c.rigged() {
        return format!(
            "row {} is {} in the chart: {}",
            c.row.number,
            c.row.verdict.label(),
            c.instruction
                .headline()
                .trim_start_matches(DO_NOT_RIG)
                .trim_start_matches(" — ")
        );
    }
    match c.plan.verdict {
        DropVerdict::Go => String::new(),
        _ => c.plan.deciding_figure.clone(),
    }
}

/// A mission's summary: one line per load, then the counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionSummary {
    pub loads: usize,
    pub go: usize,
    pub no_go: usize,
    pub undecided: usize,
    /// Loads on a row the chart does not pass: DO NOT RIG, counted apart from the
    /// others whatever their drop's own figure.
    pub do_not_rig: usize,
    /// The chance that any GO of the mission is wrong, at most.
    pub wrong_go_bound: f64,
}

impl MissionSummary {
    pub fn of(cards: &[LoadCard], wrong_go_bound: f64) -> MissionSummary {
        let n = |v: DropVerdict| {
            cards
                .iter()
                .filter(|c| c.rigged() && c.plan.verdict == v)
                .count()
        };
        MissionSummary {
            loads: cards.len(),
            go: n(DropVerdict::Go),
            no_go: n(DropVerdict::NoGo),
            undecided: n(DropVerdict::Undecided),
            do_not_rig: cards.iter().filter(|c| !c.rigged()).count(),
            wrong_go_bound,
        }
    }

    /// "3 loads: 2 GO, 1 NO GO, 0 UNDECIDED; 1 on a row the chart does not pass".
    pub fn words(&self) -> String {
        format!(
            "{} load(s): {} GO, {} NO GO, {} UNDECIDED; {} DO NOT RIG (on a row the chart does not pass: not to be rigged unless the engineering authority decides). The chance that any GO of this mission is wrong is at most {}.",
            self.loads,
            self.go,
            self.no_go,
            self.undecided,
            self.do_not_rig,
            wording::percent(self.wrong_go_bound)
        )
    }
}

/// The mission's results, one CSV line per load.
///
/// # Errors
/// The CSV writer's (it writes to memory).
pub fn results_csv(cards: &[LoadCard]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    write_record(
        &mut w,
        [
            "id",
            "drop_zone",
            "weight_kg",
            "weight_lb",
            "chart_id",
            "row",
            "row_verdict",
            "instruction",
            "instead",
            "plan_verdict",
            "deciding_figure",
            "temperature_k",
            "estimate",
            "lower",
            "upper",
            "outside_envelope",
            "cases",
            "seed",
        ],
    )?;
    for c in cards {
        let d = c.plan.deciding;
        let f = |x: Option<f64>, decimals: i32| {
            x.map_or(String::new(), |v| rounded(v, decimals).to_string())
        };
        write_record(
            &mut w,
            [
                c.id.clone().unwrap_or_default(),
                c.drop_zone.clone().unwrap_or_default(),
                c.load.kg.to_string(),
                c.load.lb.to_string(),
                c.chart.id.clone(),
                c.row.number.to_string(),
                c.row.verdict.label().to_string(),
                c.row.instruction.clone(),
                c.instead.clone().unwrap_or_default(),
                c.decision.clone(),
                c.plan.deciding_figure.clone(),
                f(d.map(|d| d.temperature_k), 2),
                f(d.map(|d| d.fraction), 6),
                f(d.map(|d| d.lower), 6),
                f(d.map(|d| d.upper), 6),
                c.plan.outside.join("; "),
                c.plan.cases.to_string(),
                c.plan.seed.to_string(),
            ],
        )?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// The PDF's sheets: with `summary`, a summary page first (the loads, their verdicts
/// and what decided each NO GO), then one load card per page.
pub fn cards_document(cards: &[LoadCard], summary: Option<&MissionSummary>) -> Sheets {
    let mut sheets = Vec::new();
    let chart = cards.first().map(|c| &c.chart);
    if let Some(s) = summary {
        let mut b = vec![
            Block::Title("Mission plan".into()),
            Block::Text(s.words()),
            Block::Heading("Loads".into()),
        ];
        let rows = cards
            .iter()
            .map(|c| {
                vec![
                    c.id.clone().unwrap_or_default(),
                    c.drop_zone.clone().unwrap_or_default(),
                    c.load.words.clone(),
                    format!("{} ({})", c.row.number, c.row.verdict.label()),
                    c.decision.clone(),
                    what_decided(c),
                    match (c.plan.outside.is_empty(), &c.over_the_envelope) {
                        (false, _) => "outside".to_string(),
                        (true, Some(_)) => "no conditions: whole envelope".to_string(),
                        (true, None) => String::new(),
                    },
                ]
            })
            .collect();
        b.push(Block::Table {
            columns: vec![
                ("Load".into(), 1.0),
                ("Drop zone".into(), 1.2),
                ("Weight".into(), 2.0),
                ("Row".into(), 1.3),
                ("Plan".into(), 1.0),
                ("What decided a load not GO".into(), 4.0),
                ("Envelope".into(), 1.0),
            ],
            rows,
            marked: cards.iter().map(|c| !c.rigged()).collect(),
        });
        b.push(Block::Text(
            "Shaded, in bold, with a bar in the margin: DO NOT RIG, a load on a row the chart does not pass — its card gives the instruction and a box for the engineering authority's decision, no sign-off. “outside”: a condition of the drop zone lies outside the chart's envelope; its card names it. Each load's card follows, one a page.".into(),
        ));
        sheets.push(Sheet { blocks: b });
    }
    sheets.extend(cards.iter().map(LoadCard::sheet));
    let (id, kind) =
        chart.map_or_else(|| (String::new(), "no"), |c| (c.id.clone(), c.kind.label()));
    let seed = cards.first().map_or(0, |c| c.plan.seed);
    Sheets {
        title: if summary.is_some() {
            "Mission plan and load cards".into()
        } else {
            "Load card".into()
        },
        subject: format!("Drop plan from the {kind} chart {id}"),
        creator: concat!("retrorig ", env!("CARGO_PKG_VERSION")).into(),
        header_right: format!("{kind} chart {id}"),
        footer_left: format!(
            "retrorig {} · plan of the {kind} chart {id} · seed {seed}",
            env!("CARGO_PKG_VERSION")
        ),
        sheets,
    }
}
