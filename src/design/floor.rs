//! The narrowest row the chart may hold: no narrower than the rigger's scale tells
//! apart, nor than `design.min_row_kg`.
//!
//! A row is rigged by the load's *measured* weight. A scale of relative error σ puts a
//! load whose true mass is at a row's middle into that row with probability at least
//! 95 % only when the row is at least 2 × 1.96 σ × its mass wide
//! ([`crate::data::Environment::narrowest_row_kg`]); a narrower row is one riggers
//! cannot tell from its neighbours. The design never cuts a row narrower than that,
//! and a solver row narrower than that is joined to a neighbour before the design.

use std::fmt;

use crate::data::System;
use crate::output::wording;
use crate::solver::RiggingRow;

/// The narrowest row allowed at each mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowFloor {
    /// The absolute floor, kg (`design.min_row_kg`).
    pub min_kg: f64,
    /// The scale's part: the narrowest row it resolves per kilogram of load (the
    /// resolution is proportional to the mass).
    pub per_kg: f64,
}

impl RowFloor {
    /// The floor of `sys`: its `design.min_row_kg` and its scale.
    pub fn of(sys: &System) -> RowFloor {
        RowFloor {
            min_kg: sys.design.min_row_kg,
            per_kg: sys.environment.narrowest_row_kg(1.0),
        }
    }

    /// The narrowest row allowed for loads `from_kg`–`to_kg` (the scale's resolution at
    /// the row's middle, or the absolute floor), kg.
    pub fn narrowest_kg(&self, from_kg: f64, to_kg: f64) -> f64 {
        self.min_kg.max(self.per_kg * 0.5 * (from_kg + to_kg))
    }

    /// Whether loads `from_kg`–`to_kg` may be a row.
    pub fn allows(&self, from_kg: f64, to_kg: f64) -> bool {
        to_kg - from_kg >= self.narrowest_kg(from_kg, to_kg) - 1e-9
    }

    /// The whole kilogram nearest the geometric middle of `from`–`to` (which halves the
    /// spread of the thrust/mass ratio) such that both parts are allowed; `None` when
    /// no cut leaves two allowed parts.
    pub fn middle(&self, from: f64, to: f64) -> Option<f64> {
        // allows(from, m) holds from a lowest m on, allows(m, to) up to a highest: each
        // part's width grows faster than its floor (per_kg / 2 < 1).
        let h = 0.5 * self.per_kg;
        if h >= 1.0 {
            return None;
        }
        let lo = (from + self.min_kg).max(from * (1.0 + h) / (1.0 - h));
        let hi = (to - self.min_kg).min(to * (1.0 - h) / (1.0 + h));
        let (lo, hi) = ((lo - 1e-9).ceil(), (hi + 1e-9).floor());
        (lo <= hi && self.allows(from, lo) && self.allows(hi, to))
            .then(|| (from * to).sqrt().round().clamp(lo, hi))
    }
}

/// A solver row joined with a neighbour because it is narrower than the floor; in
/// words (`Display`) for the design record.
#[derive(Debug, Clone, PartialEq)]
pub struct Joined {
    /// The joined range, kg.
    pub from_kg: f64,
    /// Its heaviest load, kg.
    pub to_kg: f64,
    /// The two rows joined, the lighter first: each its lightest and heaviest load, kg.
    pub rows: [(f64, f64); 2],
    /// The one of them narrower than the floor, kg.
    pub narrow: (f64, f64),
    /// The narrowest row the floor allows there, kg.
    pub narrowest_kg: f64,
}

impl fmt::Display for Joined {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let range =
            |(from, to): (f64, f64)| format!("{}–{} kg", wording::mass(from), wording::mass(to));
        write!(
            f,
            "solver rows {} and {} joined: {} is narrower than the {} kg the scale tells apart there",
            range(self.rows[0]),
            range(self.rows[1]),
            range(self.narrow),
            wording::mass(self.narrowest_kg.ceil())
        )
    }
}

/// The solver's rows with every row narrower than `floor` joined to its narrower
/// neighbour (repeatedly, narrowest first), the joined row taking the rig of the wider
/// of the two; and the joins made.
pub fn join_narrow(rows: &[RiggingRow], floor: &RowFloor) -> (Vec<RiggingRow>, Vec<Joined>) {
    let mut out: Vec<RiggingRow> = rows.to_vec();
    let mut joins = Vec::new();
    let width = |r: &RiggingRow| r.to_kg - r.from_kg;
    loop {
        let narrow = (0..out.len())
            .filter(|&i| !floor.allows(out[i].from_kg, out[i].to_kg))
            .min_by(|&a, &b| width(&out[a]).total_cmp(&width(&out[b])).then(a.cmp(&b)));
        let Some(i) = narrow.filter(|_| out.len() > 1) else {
            break;
        };
        let j = match (i.checked_sub(1), (i + 1 < out.len()).then_some(i + 1)) {
            (Some(a), Some(b)) => {
                if width(&out[a]) <= width(&out[b]) {
                    a
                } else {
                    b
                }
            }
            (Some(a), None) => a,
            (None, Some(b)) => b,
            (None, None) => break,
        };
        let (lo, hi) = (i.min(j), i.max(j));
        let (a, b) = (&out[lo], &out[hi]);
        let rig = if width(a) >= width(b) { a } else { b };
        let joined = RiggingRow {
            from_kg: a.from_kg,
            to_kg: b.to_kg,
            ..rig.clone()
        };
        let range = |r: &RiggingRow| (r.from_kg, r.to_kg);
        let n = &out[i];
        joins.retain(|w: &Joined| !(w.from_kg >= joined.from_kg && w.to_kg <= joined.to_kg));
        joins.push(Joined {
            from_kg: joined.from_kg,
            to_kg: joined.to_kg,
            rows: [range(a), range(b)],
            narrow: range(n),
            narrowest_kg: floor.narrowest_kg(n.from_kg, n.to_kg),
        });
        out.splice(lo..=hi, [joined]);
    }
    (out, joins)
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXACT: RowFloor = RowFloor {
        min_kg: 10.0,
        per_kg: 0.0,
    };

    #[test]
    fn middles_are_whole_kilograms_and_never_narrower_than_allowed() {
        assert_eq!(EXACT.middle(900.0, 1020.0), Some(958.0));
        assert_eq!(EXACT.middle(900.0, 919.0), None);
        assert_eq!(EXACT.middle(900.0, 920.0), Some(910.0));
        let scale = RowFloor {
            min_kg: 10.0,
            per_kg: 2.0 * 1.959964 * 0.005,
        };
        for f in [
            EXACT,
            scale,
            RowFloor {
                min_kg: 50.0,
                per_kg: 0.05,
            },
        ] {
            for (a, b) in [
                (900.0, 1020.0),
                (4738.0, 4752.0),
                (2500.0, 2700.0),
                (20000.0, 25000.0),
            ] {
                if let Some(c) = f.middle(a, b) {
                    assert!(
                        f.allows(a, c) && f.allows(c, b) && c.fract() == 0.0,
                        "{f:?} {a} {b}: {c}"
                    );
                }
            }
        }
        // At 2,600 kg and σ 0.5 % the scale resolves 51 kg: a 100 kg row cannot be cut.
        assert!(scale.narrowest_kg(2550.0, 2650.0) > 50.0);
        assert_eq!(scale.middle(2550.0, 2650.0), None);
        assert!(scale.middle(2500.0, 2700.0).is_some());
    }
}
