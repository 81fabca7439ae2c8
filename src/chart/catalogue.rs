//! The catalogue a chart was made from, as `validation.json` records it (`catalogue`):
//! every canopy and motor by name with the quantities a row takes from it — a canopy's
//! diameter, drag coefficient and cluster factors, a motor's thrust, burn time and thrust
//! tolerance — in the order of the data files. Two of them diffed say in words what
//! changed in the data between two charts ("P-5 (5 kN) added to primary-motors.csv",
//! "primary thrust 10 → 12 kN (P-10)"), which the hashes of the files alone cannot.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::data::{Catalogue, Motor, PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE};
use crate::output::wording;

/// The canopies and motors of a catalogue with the quantities rows use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CatalogueRecord {
    /// The canopies of `parachutes.csv`, in its order.
    pub parachutes: Vec<CanopyRecord>,
    /// The motors of `primary-motors.csv`, in its order.
    pub primary_motors: Vec<MotorRecord>,
    /// The motors of `sustainer-motors.csv`, in its order.
    pub sustainer_motors: Vec<MotorRecord>,
}

/// One canopy as the chart used it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CanopyRecord {
    /// Catalogue name.
    pub name: String,
    /// Nominal diameter, m.
    pub diameter_m: f64,
    /// Drag coefficient CD.
    pub drag_coefficient: f64,
    /// Cluster factor F for each number of canopies the file allows.
    pub cluster_factors: BTreeMap<u32, f64>,
}

/// One motor size as the chart used it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotorRecord {
    /// Catalogue name.
    pub name: String,
    /// Thrust at 288 K, kN.
    pub thrust_kn: f64,
    /// Burn time at 288 K, s.
    pub burn_time_s: f64,
    /// 1-σ relative thrust tolerance.
    pub thrust_sigma_frac: f64,
}

impl MotorRecord {
    fn of(m: &Motor) -> MotorRecord {
        MotorRecord {
            name: m.name.clone(),
            thrust_kn: m.thrust_kn(),
            burn_time_s: m.burn_time_s,
            thrust_sigma_frac: m.thrust_sigma_frac,
        }
    }
}

impl CatalogueRecord {
    /// The record of `catalogue`.
    pub fn of(catalogue: &Catalogue) -> CatalogueRecord {
        // In the file's order (the loader keeps its motors by thrust; a motor not read
        // from a file, line 0, keeps that place).
        let motors = |ms: &[Motor]| {
            let mut in_file: Vec<&Motor> = ms.iter().collect();
            in_file.sort_by_key(|m| m.line);
            in_file.into_iter().map(MotorRecord::of).collect()
        };
        CatalogueRecord {
            parachutes: catalogue
                .parachutes()
                .iter()
                .map(|c| CanopyRecord {
                    name: c.name.clone(),
                    diameter_m: c.diameter_m,
                    drag_coefficient: c.drag_coefficient,
                    cluster_factors: c.cluster_factors.clone(),
                })
                .collect(),
            primary_motors: motors(&catalogue.primary().motors),
            sustainer_motors: motors(&catalogue.sustainer().motors),
        }
    }

    /// What changed from `old` to `self` in the data file `file` (one of the three this
    /// record holds), one line a change, each naming the file: canopies or motors
    /// added, then removed, then each quantity that changed, with the names it changed
    /// for ("sustainer-motors.csv: sustainer burn time 1.1 → 1.5 s (S-3.6, S-20)").
    /// Empty when the file's canopies or motors and their quantities are the same (or
    /// `file` is none of the three).
    pub fn changes_since(&self, old: &CatalogueRecord, file: &str) -> Vec<String> {
        match file {
            PARACHUTES_FILE => canopy_changes(&old.parachutes, &self.parachutes),
            PRIMARY_MOTORS_FILE => motor_changes(
                &old.primary_motors,
                &self.primary_motors,
                "primary",
                PRIMARY_MOTORS_FILE,
            ),
            SUSTAINER_MOTORS_FILE => motor_changes(
                &old.sustainer_motors,
                &self.sustainer_motors,
                "sustainer",
                SUSTAINER_MOTORS_FILE,
            ),
            _ => Vec::new(),
        }
    }
}

/// Phrases of changed quantities, each with the names it holds for, in first-seen order.
#[derive(Default)]
struct Grouped(Vec<(String, Vec<String>)>);

impl Grouped {
    fn add(&mut self, phrase: String, name: &str) {
        match self.0.iter_mut().find(|(p, _)| *p == phrase) {
            Some((_, names)) => names.push(name.to_string()),
            None => self.0.push((phrase, vec![name.to_string()])),
        }
    }

    /// "file: phrase (name, name)" for each phrase.
    fn lines(self, file: &str) -> Vec<String> {
        self.0
            .into_iter()
            .map(|(phrase, names)| format!("{file}: {phrase} ({})", names.join(", ")))
            .collect()
    }
}

/// "a → b unit" of a quantity whose value as a file states it (up to six decimals)
/// differs, else `None`.
fn moved(a: f64, b: f64, unit: &str) -> Option<String> {
    let (x, y) = (wording::quantity(a, 6), wording::quantity(b, 6));
    (x != y).then(|| format!("{x} → {y}{unit}"))
}

/// Lines for what is in one list and not the other, by name: "NAME (SIZE) added to
/// FILE", then "NAME (SIZE) removed from FILE".
fn added_removed<T>(
    old: &[T],
    new: &[T],
    name: impl Fn(&T) -> &str,
    size: impl Fn(&T) -> String,
    file: &str,
) -> Vec<String> {
    let missing = |from: &[T], other: &[T]| -> Vec<String> {
        from.iter()
            .filter(|x| !other.iter().any(|y| name(y) == name(x)))
            .map(|x| format!("{} ({})", name(x), size(x)))
            .collect()
    };
    let mut out: Vec<String> = missing(new, old)
        .into_iter()
        .map(|w| format!("{w} added to {file}"))
        .collect();
    out.extend(
        missing(old, new)
            .into_iter()
            .map(|w| format!("{w} removed from {file}")),
    );
    out
}

fn motor_changes(old: &[MotorRecord], new: &[MotorRecord], kind: &str, file: &str) -> Vec<String> {
    let mut out = added_removed(
        old,
        new,
        |m| m.name.as_str(),
        |m| wording::kn(m.thrust_kn),
        file,
    );
    let mut changed = Grouped::default();
    for n in new {
        let Some(o) = old.iter().find(|o| o.name == n.name) else {
            continue;
        };
        let quantities = [
            ("thrust", moved(o.thrust_kn, n.thrust_kn, " kN")),
            ("burn time", moved(o.burn_time_s, n.burn_time_s, " s")),
            (
                "thrust tolerance (1 σ)",
                moved(
                    100.0 * o.thrust_sigma_frac,
                    100.0 * n.thrust_sigma_frac,
                    " %",
                ),
            ),
        ];
        for (what, change) in quantities {
            if let Some(c) = change {
                changed.add(format!("{kind} {what} {c}"), &n.name);
            }
        }
    }
    out.extend(changed.lines(file));
    out
}

fn canopy_changes(old: &[CanopyRecord], new: &[CanopyRecord]) -> Vec<String> {
    let file = PARACHUTES_FILE;
    let mut out = added_removed(
        old,
        new,
        |c| c.name.as_str(),
        |c| format!("{} m", wording::quantity(c.diameter_m, 6)),
        file,
    );
    let mut changed = Grouped::default();
    for n in new {
        let Some(o) = old.iter().find(|o| o.name == n.name) else {
            continue;
        };
        if let Some(c) = moved(o.diameter_m, n.diameter_m, " m") {
            changed.add(format!("canopy diameter {c}"), &n.name);
        }
        if let Some(c) = moved(o.drag_coefficient, n.drag_coefficient, "") {
            changed.add(format!("drag coefficient {c}"), &n.name);
        }
        let counts: std::collections::BTreeSet<u32> = o
            .cluster_factors
            .keys()
            .chain(n.cluster_factors.keys())
            .copied()
            .collect();
        for k in counts {
            let phrase = match (o.cluster_factors.get(&k), n.cluster_factors.get(&k)) {
                (Some(&a), Some(&b)) => {
                    moved(a, b, "").map(|c| format!("cluster factor of {k} canopies {c}"))
                }
                (None, Some(&b)) => Some(format!(
                    "clusters of {k} canopies allowed, factor {}",
                    wording::quantity(b, 6)
                )),
                (Some(_), None) => Some(format!("clusters of {k} canopies no longer allowed")),
                (None, None) => None,
            };
            if let Some(p) = phrase {
                changed.add(p, &n.name);
            }
        }
    }
    out.extend(changed.lines(file));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor(name: &str, thrust_kn: f64, burn_time_s: f64) -> MotorRecord {
        MotorRecord {
            name: name.into(),
            thrust_kn,
            burn_time_s,
            thrust_sigma_frac: 0.018,
        }
    }

    fn canopy(name: &str, diameter_m: f64) -> CanopyRecord {
        CanopyRecord {
            name: name.into(),
            diameter_m,
            drag_coefficient: 0.75,
            cluster_factors: [(3, 0.86), (4, 0.825)].into_iter().collect(),
        }
    }

    fn record() -> CatalogueRecord {
        CatalogueRecord {
            parachutes: vec![canopy("C-6.5", 6.5), canopy("C-9.8", 9.8)],
            primary_motors: vec![motor("P-10", 10.0, 0.26), motor("P-50", 50.0, 0.26)],
            sustainer_motors: vec![motor("S-3.6", 3.6, 1.1), motor("S-20", 20.0, 1.1)],
        }
    }

    #[test]
    fn the_same_catalogue_has_no_changes_in_any_file() {
        let r = record();
        for f in [PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE] {
            assert!(r.changes_since(&r, f).is_empty(), "{f}");
        }
    }

    #[test]
    fn added_and_removed_motors_are_named_with_their_size_and_file() {
        let old = record();
        let mut new = record();
        new.primary_motors.insert(0, motor("P-5", 5.0, 0.26));
        new.primary_motors.retain(|m| m.name != "P-50");
        assert_eq!(
            new.changes_since(&old, PRIMARY_MOTORS_FILE),
            [
                "P-5 (5 kN) added to primary-motors.csv",
                "P-50 (50 kN) removed from primary-motors.csv"
            ]
        );
        // The other files are untouched by it.
        assert!(new.changes_since(&old, SUSTAINER_MOTORS_FILE).is_empty());
    }

    #[test]
    fn a_quantity_changed_alike_for_several_motors_is_one_line_naming_them() {
        let old = record();
        let mut new = record();
        for m in &mut new.sustainer_motors {
            m.burn_time_s = 1.5;
        }
        new.primary_motors[0].thrust_kn = 12.0;
        assert_eq!(
            new.changes_since(&old, SUSTAINER_MOTORS_FILE),
            ["sustainer-motors.csv: sustainer burn time 1.1 → 1.5 s (S-3.6, S-20)"]
        );
        assert_eq!(
            new.changes_since(&old, PRIMARY_MOTORS_FILE),
            ["primary-motors.csv: primary thrust 10 → 12 kN (P-10)"]
        );
    }

    #[test]
    fn canopy_changes_name_the_canopy_and_the_cluster_count() {
        let old = record();
        let mut new = record();
        new.parachutes.retain(|c| c.name != "C-9.8");
        new.parachutes[0].drag_coefficient = 0.8;
        new.parachutes[0].cluster_factors.insert(5, 0.8);
        new.parachutes[0].cluster_factors.insert(4, 0.81);
        assert_eq!(
            new.changes_since(&old, PARACHUTES_FILE),
            [
                "C-9.8 (9.8 m) removed from parachutes.csv",
                "parachutes.csv: drag coefficient 0.75 → 0.8 (C-6.5)",
                "parachutes.csv: cluster factor of 4 canopies 0.825 → 0.81 (C-6.5)",
                "parachutes.csv: clusters of 5 canopies allowed, factor 0.8 (C-6.5)",
            ]
        );
    }

    #[test]
    fn the_record_keeps_the_order_of_the_files() {
        use crate::data::SYSTEM_FILE;
        // The primary motors listed heaviest first: the loader keeps them by thrust,
        // the record as the file lists them.
        let primary = include_str!("../../data/primary-motors.csv");
        let (header, rows) = primary.split_once('\n').unwrap_or_default();
        let reversed: Vec<&str> = rows.lines().rev().collect();
        let primary = format!("{header}\n{}\n", reversed.join("\n"));
        let all: [(&str, &[u8]); 4] = [
            (PARACHUTES_FILE, include_bytes!("../../data/parachutes.csv")),
            (
                SUSTAINER_MOTORS_FILE,
                include_bytes!("../../data/sustainer-motors.csv"),
            ),
            (SYSTEM_FILE, include_bytes!("../../data/system.json")),
            (PRIMARY_MOTORS_FILE, primary.as_bytes()),
        ];
        let catalogue = Catalogue::from_bytes(&all);
        let record = catalogue.as_ref().map(CatalogueRecord::of);
        let names = |r: &CatalogueRecord| -> Vec<String> {
            r.primary_motors.iter().map(|m| m.name.clone()).collect()
        };
        let in_file: Vec<String> = reversed
            .iter()
            .filter_map(|l| l.split(',').next())
            .map(String::from)
            .collect();
        assert_eq!(record.as_ref().map(names).ok(), Some(in_file));
        // The catalogue itself orders them by thrust: the record does not follow it.
        let loaded: Option<Vec<i64>> = catalogue
            .ok()
            .map(|c| c.primary().motors.iter().map(|m| m.thrust_n).collect());
        assert!(loaded.is_some_and(|t| t.windows(2).all(|w| w[0] < w[1])));
    }

    #[test]
    fn the_record_reads_back_as_written() {
        let r = record();
        let text = serde_json::to_string(&r).unwrap_or_default();
        let back: Result<CatalogueRecord, _> = serde_json::from_str(&text);
        assert_eq!(back.ok(), Some(r), "{text}");
    }
}
