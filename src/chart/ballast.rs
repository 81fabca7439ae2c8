//! Ballast for a load whose row does not pass: the field answer is to make the load
//! heavier, into the lightest passing row above it. The ballast brings the load's
//! weight clear of that row's lower boundary by twice the scale's error (so that the
//! load, weighed again, reads inside the row with probability about 97.7 %), and no
//! further than the same margin below its upper boundary; where the row is narrower
//! than both margins, to its middle.

use serde::Serialize;

use crate::chart::held::HeldRow;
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

/// The reason row `index` of `rows` gets when it does not pass: its ballast for every
/// load of it ([`Ballast::for_row`]), or [`NO_BALLAST`].
pub fn reason(rows: &[BallastRow], index: usize, sd_rel: f64) -> String {
    Ballast::above(rows, index, sd_rel).map_or_else(
        || NO_BALLAST.to_string(),
        |b| b.for_row(rows[index].from_kg),
    )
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
}

impl Ballast {
    /// The lightest passing row above row `index` of `rows`, and the weights to aim
    /// at with a scale of relative error `sd_rel`; `None` when no row above passes.
    ///
    /// Only a row that the heaviest load of row `index` reaches with at most
    /// [`MAX_BALLAST_SHARE`] of its weight is proposed.
    pub fn above(rows: &[BallastRow], index: usize, sd_rel: f64) -> Option<Ballast> {
        let heaviest = rows.get(index)?.to_kg;
        let r = rows.iter().skip(index + 1).find(|r| r.pass)?;
        let k = CLEAR_SIGMAS * sd_rel;
        let (mut lo, mut hi) = (r.from_kg * (1.0 + k), r.to_kg * (1.0 - k));
        if lo > hi {
            let mid = 0.5 * (r.from_kg + r.to_kg);
            (lo, hi) = (mid, mid);
        }
        let b = Ballast {
            row: r.number,
            from_kg: r.from_kg,
            to_kg: r.to_kg,
            target_kg: lo.ceil(),
            ceiling_kg: hi.floor().max(lo.ceil()),
        };
        b.practical(heaviest).then_some(b)
    }

    /// Whether a load of `load_kg` reaches the row with at most [`MAX_BALLAST_SHARE`]
    /// of its weight in ballast.
    pub fn practical(&self, load_kg: f64) -> bool {
        self.least_kg(load_kg) <= MAX_BALLAST_SHARE * load_kg
    }

    /// The ballast for a load of `load_kg`: at least this many kilograms (whole).
    pub fn least_kg(&self, load_kg: f64) -> f64 {
        (self.target_kg - load_kg).max(0.0).ceil()
    }

    /// At most this many kilograms (whole).
    pub fn most_kg(&self, load_kg: f64) -> f64 {
        (self.ceiling_kg - load_kg).max(0.0).floor()
    }

    /// The row to rig from, in words: "row 18, 1,312–1,329 kg".
    fn row_words(&self) -> String {
        format!(
            "row {}, {}",
            self.row,
            MassRange::row(self.from_kg, self.to_kg).kg()
        )
    }

    /// For a load of `load_kg`: "add at least 70 kg (155 lb) of ballast, at most
    /// 96 kg: rig from row 18, 1,312–1,400 kg".
    pub fn for_load(&self, load_kg: f64) -> String {
        let (least, most) = (self.least_kg(load_kg), self.most_kg(load_kg));
        let upto = if most > least {
            format!(", at most {} kg", wording::count(most as u64))
        } else {
            String::new()
        };
        format!(
            "add at least {} kg ({} lb) of ballast{upto}: rig from {}",
            wording::count(least as u64),
            lb_up(least),
            self.row_words()
        )
    }

    /// What every load of the row does instead of rigging it: "bring the load to at
    /// least 1,339 kg (2,952 lb), at most 1,352 kg, and rig from row 18, 1,312–1,400 kg".
    pub fn instead(&self) -> String {
        let to = if self.ceiling_kg > self.target_kg {
            format!(
                "at least {} kg ({} lb), at most {} kg,",
                wording::count(self.target_kg as u64),
                lb_up(self.target_kg),
                wording::count(self.ceiling_kg as u64)
            )
        } else {
            format!(
                "{} kg ({} lb)",
                wording::count(self.target_kg as u64),
                lb_up(self.target_kg)
            )
        };
        format!("bring the load to {to} and rig from {}", self.row_words())
    }

    /// For every load of a row from `from_kg`: "Ballast: bring the load to at least
    /// 1,339 kg (2,952 lb) … and rig from row 18, 1,312–1,400 kg (up to 319 kg of
    /// ballast for the lightest load of this row)."
    pub fn for_row(&self, from_kg: f64) -> String {
        format!(
            "Ballast: {} (up to {} kg of ballast for the lightest load of this row).",
            self.instead(),
            wording::count(self.least_kg(from_kg) as u64)
        )
    }
}

/// What a row that does not pass tells its riggers to do instead, after DO NOT RIG:
/// the ballast to the lightest passing row above it, or the engineering authority.
pub fn instead(rows: &[BallastRow], index: usize, sd_rel: f64) -> String {
    Ballast::above(rows, index, sd_rel).map_or_else(
        || format!("refer to the engineering authority ({NO_ROW_ABOVE})"),
        |b| format!("{}; or refer to the engineering authority", b.instead()),
    )
}

/// Why no ballast is proposed.
const NO_ROW_ABOVE: &str = "no row above this one passes within a quarter of the load's weight";

/// `kg` in whole pounds, rounded up (a ballast or a target is never short of it).
fn lb_up(kg: f64) -> String {
    wording::count(kg_to_lb(kg).ceil() as u64)
}

/// The reason a row not passing gets when no row above it passes within a quarter of
/// its loads' weight.
pub const NO_BALLAST: &str =
    "Ballast: no row above this one passes within a quarter of the load's weight, so no ballast within the chart helps.";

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
        assert!(b.for_load(1250.0).starts_with("add at least 76 kg (168 lb) of ballast, at most 136 kg: rig from row 4, 1,312–1,400 kg"), "{}", b.for_load(1250.0));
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
