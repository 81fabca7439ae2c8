//! Ballast for a load whose row does not pass: the field answer is to make the load
//! heavier, into the lightest passing row above it. The ballast brings the load's
//! weight clear of that row's lower boundary by twice the scale's error (so that the
//! load, weighed again, reads inside the row with probability about 97.7 %), and no
//! further than the same margin below its upper boundary; where the row is narrower
//! than both margins, to its middle.

use serde::Serialize;

use crate::chart::held::HeldRow;
use crate::chart::model::{DO_NOT_RIG, REFER};
use crate::model::units::kg_to_lb;
use crate::output::wording::{self, MassRange};
use crate::solver::row_number;
use crate::verdict::validate::{RowResult, Verdict};

/// How many of the scale's standard deviations the ballasted weight keeps from a
/// boundary of the row it is rigged from.
pub const CLEAR_SIGMAS: f64 = 2.0;

/// The most ballast proposed, as a share of the load's weight: beyond a quarter of it
/// the rigged platform is another load (its centre of gravity, its tie-down, the
/// aircraft's allowable), and the answer is the engineering authority's.
pub const MAX_BALLAST_SHARE: f64 = 0.25;

/// One row as ballast reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallastRow {
    /// The row's number in the chart.
    pub number: usize,
    /// Lightest load, kg.
    pub from_kg: f64,
    /// Heaviest load, kg.
    pub to_kg: f64,
    /// The row passes.
    pub pass: bool,
}

impl BallastRow {
    /// The validated rows of a chart, numbered as the chart numbers them.
    pub fn of_results(rows: &[RowResult]) -> Vec<BallastRow> {
        rows.iter()
            .enumerate()
            .map(|(i, r)| BallastRow {
                number: row_number(i),
                from_kg: r.row.from_kg,
                to_kg: r.row.to_kg,
                pass: r.verdict == Verdict::Pass,
            })
            .collect()
    }

    /// The rows of a chart read back ([`HeldRow`]), numbered as that chart numbers them.
    pub fn of_held(rows: &[HeldRow]) -> Vec<BallastRow> {
        rows.iter()
            .map(|r| BallastRow {
                number: r.row,
                from_kg: r.from_kg,
                to_kg: r.to_kg,
                pass: r.verdict == Verdict::Pass,
            })
            .collect()
    }
}

/// The reason row `index` of `rows` gets when it does not pass: its rule
/// ([`Rule::reason`]).
pub fn reason(rows: &[BallastRow], index: usize, sd_rel: f64) -> String {
    let from_kg = rows.get(index).map_or(0.0, |r| r.from_kg);
    row_rule(rows, index, sd_rel).reason(from_kg)
}

/// Where ballast takes a load: the row to rig from and the weights to aim at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ballast {
    /// The row to rig from (the lightest passing row above).
    pub row: usize,
    /// Its range, kg.
    pub from_kg: f64,
    pub to_kg: f64,
    /// The lightest weight to ballast to, kg (clear of the row's lower boundary).
    pub target_kg: f64,
    /// The heaviest weight to ballast to, kg (clear of its upper boundary).
    pub ceiling_kg: f64,
    /// The lightest load the ballast is proposed for, kg (whole): below it, reaching
    /// `target_kg` takes more than [`MAX_BALLAST_SHARE`] of the load's weight.
    pub lightest_load_kg: f64,
}

impl Ballast {
    /// The lightest passing row above row `index` of `rows`, and the weights to aim
    /// at with a scale of relative error `sd_rel`; `None` when no row above passes
    /// or when no load of row `index` reaches it with at most [`MAX_BALLAST_SHARE`]
    /// of its weight.
    pub fn above(rows: &[BallastRow], index: usize, sd_rel: f64) -> Option<Ballast> {
        let heaviest = rows.get(index)?.to_kg;
        let r = rows.iter().skip(index + 1).find(|r| r.pass)?;
        let k = CLEAR_SIGMAS * sd_rel;
        let (mut lo, mut hi) = (r.from_kg * (1.0 + k), r.to_kg * (1.0 - k));
        if lo > hi {
            let mid = 0.5 * (r.from_kg + r.to_kg);
            (lo, hi) = (mid, mid);
        }
        let target_kg = lo.ceil();
        let b = Ballast {
            row: r.number,
            from_kg: r.from_kg,
            to_kg: r.to_kg,
            target_kg,
            ceiling_kg: hi.floor().max(target_kg),
            lightest_load_kg: (target_kg / (1.0 + MAX_BALLAST_SHARE)).ceil(),
        };
        (b.lightest_load_kg < heaviest).then_some(b)
    }

    /// Whether a load of `load_kg` reaches the row with at most [`MAX_BALLAST_SHARE`]
    /// of its weight in ballast: it weighs at least [`Ballast::lightest_load_kg`]
    /// (the whole ballast [`Ballast::least_kg`] is then within the share too).
    pub fn practical(&self, load_kg: f64) -> bool {
        load_kg >= self.lightest_load_kg
    }

    /// The ballast for a load of `load_kg`: at least this many kilograms (whole).
    pub fn least_kg(&self, load_kg: f64) -> f64 {
        (self.target_kg - load_kg).max(0.0).ceil()
    }

    /// At most this many kilograms (whole).
    pub fn most_kg(&self, load_kg: f64) -> f64 {
        (self.ceiling_kg - load_kg).max(0.0).floor()
    }

    /// The weights to ballast to, kg and lb (pounds inwards): "2,420–2,455 kg
    /// (5,336–5,412 lb)", or one weight where the two meet.
    pub fn target_words(&self) -> String {
        kg_lb_span(self.target_kg, self.ceiling_kg)
    }

    /// The row to rig from, in words: "row 18, 1,312–1,329 kg (2,893–2,930 lb)".
    fn row_words(&self) -> String {
        format!(
            "row {}, {}",
            self.row,
            MassRange::row(self.from_kg, self.to_kg)
        )
    }

    /// Who the ballast is for, within a row from `from_kg`: "" for every load of it,
    /// else "loads of 1,061 kg (2,340 lb) and above: ".
    fn for_whom(&self, from_kg: f64) -> String {
        if self.lightest_load_kg > from_kg {
            format!(
                "for loads of {} and above, ",
                kg_lb_up(self.lightest_load_kg)
            )
        } else {
            String::new()
        }
    }
}

/// What the chart tells the riggers of one row: the row's instruction, decided once
/// ([`row_rule`]) and read by every output (the table's cells, the CSV's `instead`,
/// the reasons, `lookup`, the load card) through [`Rule::for_load`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "action", rename_all = "snake_case")]
pub enum Rule {
    /// The row passes: rig it.
    Rig,
    /// The row does not pass; ballast takes its loads from `ballast.lightest_load_kg`
    /// to a passing row (`refer_below`: lighter loads of the row are referred).
    Ballast { ballast: Ballast, refer_below: bool },
    /// The row does not pass and no ballast within the rule helps any of its loads.
    Refer,
}

/// What one load does: the row's [`Rule`] applied to its weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "action", rename_all = "snake_case")]
pub enum Instruction {
    /// Rig it with its row's rig.
    Rig,
    /// Ballast it into another row, then weigh it again and rig from that row.
    Ballast {
        ballast: Ballast,
        /// Ballast to add: at least, at most, kg.
        least_kg: f64,
        most_kg: f64,
    },
    /// Refer it to the engineering authority.
    Refer,
}

/// The rule of row `index` of `rows` with a scale of relative error `sd_rel`.
pub fn row_rule(rows: &[BallastRow], index: usize, sd_rel: f64) -> Rule {
    let Some(row) = rows.get(index) else {
        return Rule::Refer;
    };
    if row.pass {
        return Rule::Rig;
    }
    match Ballast::above(rows, index, sd_rel) {
        Some(ballast) => Rule::Ballast {
            ballast,
            refer_below: ballast.lightest_load_kg > row.from_kg,
        },
        None => Rule::Refer,
    }
}

impl Rule {
    /// The instruction for a load of `load_kg` of the row.
    pub fn for_load(&self, load_kg: f64) -> Instruction {
        match *self {
            Rule::Rig => Instruction::Rig,
            Rule::Ballast { ballast, .. } if ballast.practical(load_kg) => Instruction::Ballast {
                ballast,
                least_kg: ballast.least_kg(load_kg),
                most_kg: ballast.most_kg(load_kg),
            },
            Rule::Ballast { .. } | Rule::Refer => Instruction::Refer,
        }
    }

    /// What the row's rig cells read in place of a rig (`None`: the row is rigged):
    /// "DO NOT RIG — ballast to 2,420–2,455 kg (5,336–5,412 lb), row 27".
    pub fn cell(&self) -> Option<String> {
        match *self {
            Rule::Rig => None,
            Rule::Ballast {
                ballast,
                refer_below,
            } => {
                let tail = if refer_below {
                    "; lighter: refer to the engineering authority"
                } else {
                    ""
                };
                Some(format!(
                    "{DO_NOT_RIG} — {}ballast to {}, row {}{tail}",
                    if refer_below {
                        format!("from {}: ", kg_lb_up(ballast.lightest_load_kg))
                    } else {
                        String::new()
                    },
                    ballast.target_words(),
                    ballast.row
                ))
            }
            Rule::Refer => Some(format!("{DO_NOT_RIG} — {REFER}")),
        }
    }

    /// What every load of a row not to be rigged does instead (`None` on a PASS):
    /// "ballast to 1,326–1,386 kg (…) and rig from row 4, …; or refer to the
    /// engineering authority".
    pub fn instead(&self, from_kg: f64) -> Option<String> {
        match *self {
            Rule::Rig => None,
            Rule::Ballast {
                ballast,
                refer_below,
            } => {
                let lighter = if refer_below {
                    format!("; lighter loads: {REFER} ({NO_ROW_ABOVE})")
                } else {
                    String::new()
                };
                Some(format!(
                    "{}ballast to {} and rig from {}, or {REFER}{lighter}",
                    ballast.for_whom(from_kg),
                    ballast.target_words(),
                    ballast.row_words()
                ))
            }
            Rule::Refer => Some(format!("{REFER} ({NO_ROW_ABOVE})")),
        }
    }

    /// The reason a row from `from_kg` not passing gets (empty on a PASS): the rule,
    /// with the most ballast it proposes and for which load.
    pub fn reason(&self, from_kg: f64) -> String {
        match *self {
            Rule::Rig => String::new(),
            Rule::Ballast {
                ballast,
                refer_below,
            } => {
                let lightest = ballast.lightest_load_kg.max(from_kg);
                let lighter = if refer_below {
                    format!(" Lighter loads of this row: {REFER} ({NO_ROW_ABOVE}).")
                } else {
                    String::new()
                };
                format!(
                    "Ballast: {}ballast the load to {} and rig from {} (at most {} of ballast, for a load of {}: no more than a quarter of its weight).{lighter}",
                    ballast.for_whom(from_kg),
                    ballast.target_words(),
                    ballast.row_words(),
                    kg_lb_up(ballast.least_kg(lightest)),
                    kg_lb_up(lightest)
                )
            }
            Rule::Refer => NO_BALLAST.to_string(),
        }
    }
}

impl Instruction {
    /// "RIG", "BALLAST" or "REFER".
    pub fn label(&self) -> &'static str {
        match self {
            Instruction::Rig => "RIG",
            Instruction::Ballast { .. } => "BALLAST",
            Instruction::Refer => "REFER",
        }
    }

    /// What a load not to be rigged does instead, in words (`None` on RIG).
    pub fn instead(&self) -> Option<String> {
        match self {
            Instruction::Rig => None,
            Instruction::Ballast {
                ballast,
                least_kg,
                most_kg,
            } => Some(format!(
                "add {} of ballast, to {}: rig from {}; weigh the rigged load again and look it up again; or {REFER}",
                kg_lb_span(*least_kg, *most_kg),
                ballast.target_words(),
                ballast.row_words()
            )),
            Instruction::Refer => Some(format!("{REFER} ({NO_ROW_ABOVE})")),
        }
    }

    /// The instruction in one line after DO NOT RIG, as a card's banner gives it:
    /// "DO NOT RIG — ballast to 2,420–2,455 kg (5,336–5,412 lb), row 27".
    pub fn headline(&self) -> String {
        match self {
            Instruction::Rig => "RIG".to_string(),
            Instruction::Ballast {
                ballast,
                least_kg,
                most_kg,
            } => format!(
                "{DO_NOT_RIG} — add {} of ballast, to {}, and rig from row {}",
                kg_lb_span(*least_kg, *most_kg),
                ballast.target_words(),
                ballast.row
            ),
            Instruction::Refer => format!("{DO_NOT_RIG} — {REFER}"),
        }
    }
}

/// Why no ballast is proposed.
const NO_ROW_ABOVE: &str =
    "no passing row above this one is reached with ballast of at most a quarter of the load's weight";

/// `kg` in whole pounds, rounded up (a ballast or a target is never short of it).
fn lb_up(kg: f64) -> String {
    wording::count(kg_to_lb(kg).ceil() as u64)
}

/// "1,061 kg (2,340 lb)", pounds rounded up.
fn kg_lb_up(kg: f64) -> String {
    format!("{} kg ({} lb)", wording::count(kg as u64), lb_up(kg))
}

/// A span of whole kilograms with its pounds inwards (the lower rounded up, the upper
/// down): "76–136 kg (168–299 lb)"; one figure where the two meet.
fn kg_lb_span(lo: f64, hi: f64) -> String {
    let (lo_lb, hi_lb) = (kg_to_lb(lo).ceil(), kg_to_lb(hi).floor());
    if hi > lo && hi_lb > lo_lb {
        format!(
            "{}–{} kg ({}–{} lb)",
            wording::count(lo as u64),
            wording::count(hi as u64),
            wording::count(lo_lb as u64),
            wording::count(hi_lb as u64)
        )
    } else {
        kg_lb_up(lo)
    }
}

/// The reason a row not passing gets when no ballast within the rule helps any of
/// its loads.
pub const NO_BALLAST: &str =
    "Ballast: no passing row above this one is reached with ballast of at most a quarter of the load's weight, so no ballast within the chart helps: refer to the engineering authority.";

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<BallastRow> {
        [
            (900.0, 1020.0, true),
            (1020.0, 1100.0, false),
            (1100.0, 1312.0, false),
            (1312.0, 1400.0, true),
            (1400.0, 1410.0, true),
            (1410.0, 1500.0, false),
        ]
        .iter()
        .enumerate()
        .map(|(i, &(a, b, pass))| BallastRow {
            number: i + 1,
            from_kg: a,
            to_kg: b,
            pass,
        })
        .collect()
    }

    #[test]
    fn ballast_takes_the_load_to_the_lightest_passing_row_above_clear_of_its_ends() {
        let rows = rows();
        let b = Ballast::above(&rows, 1, 0.005).expect("row 4 passes");
        assert_eq!(b.row, 4);
        // 1,312 kg × (1 + 2 × 0.5 %) = 1,325.12 kg, up; 1,400 × 0.99 = 1,386 kg.
        assert_eq!((b.target_kg, b.ceiling_kg), (1326.0, 1386.0));
        assert_eq!(b.least_kg(1250.0), 76.0);
        assert_eq!(b.most_kg(1250.0), 136.0);
        let i = row_rule(&rows, 1, 0.005).for_load(1250.0);
        let words = i.instead().unwrap_or_default();
        assert!(words.starts_with("add 76–136 kg (168–299 lb) of ballast, to 1,326–1,386 kg (2,924–3,055 lb): rig from row 4, 1,312–1,400 kg"), "{words}");
        // An exact scale: the boundary itself.
        let exact = Ballast::above(&rows, 2, 0.0).expect("passes");
        assert_eq!((exact.target_kg, exact.ceiling_kg), (1312.0, 1400.0));
        // Nothing above the last failing row passes.
        assert_eq!(Ballast::above(&rows, 5, 0.005), None);
        // More than a quarter of the load's weight is not proposed: a 900 kg load
        // does not take 426 kg to reach 1,326 kg.
        let heavy = [
            BallastRow {
                number: 1,
                from_kg: 800.0,
                to_kg: 900.0,
                pass: false,
            },
            rows[3],
        ];
        assert_eq!(Ballast::above(&heavy, 0, 0.005), None);
        assert!(!b.practical(1000.0) && b.practical(1100.0));
        // The rule holds for every load it is given to: from the lightest load it
        // proposes ballast for, at most a quarter of its weight.
        assert_eq!(b.lightest_load_kg, 1061.0);
        assert!(b.least_kg(1061.0) <= 0.25 * 1061.0 && b.least_kg(1060.0) > 0.25 * 1060.0);
        // A passing row narrower than both margins: aim at its middle.
        let narrow = [
            rows[1],
            BallastRow {
                number: 9,
                from_kg: 1200.0,
                to_kg: 1210.0,
                pass: true,
            },
        ];
        let n = Ballast::above(&narrow, 0, 0.005).expect("passes");
        assert_eq!((n.target_kg, n.ceiling_kg), (1205.0, 1205.0));
    }
}
