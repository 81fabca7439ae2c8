//! What a pack can make: the motor combinations that sum exactly to a thrust level
//! under the pack rules, and the candidate levels of a pack with the best combination
//! of each. The solver's thrust classes are built from these.

use std::collections::{HashMap, HashSet};

use crate::data::{Increment, Levels, Pack, PackRules, MAX_LEVELS};
use crate::model::units::G;

/// Use of one motor size in a combination.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MotorUse {
    /// Index into [`Pack::motors`].
    pub motor: usize,
    /// How many motors of that size.
    pub count: u32,
}

/// A candidate thrust level and the combination realising it, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelOption {
    /// Total thrust, N.
    pub thrust_n: i64,
    /// The best combination (largest motors first), or `None` if no combination exists.
    pub combination: Option<Vec<MotorUse>>,
}

impl Pack {
    /// An upper bound of the total thrust any combination can make, N
    /// (the largest motor times the most motors).
    pub(crate) fn max_thrust_n(&self) -> i64 {
        let largest = self.motors.iter().map(|m| m.thrust_n).max().unwrap_or(0);
        largest.saturating_mul(i64::from(self.rules.max_motors))
    }

    /// The best motor combination summing exactly to `thrust_n`, or `None`
    /// (see [`Pack::combinations`]).
    pub fn combination(&self, thrust_n: i64) -> Option<Vec<MotorUse>> {
        self.combinations(&[thrust_n]).pop().flatten()
    }

    /// The best motor combination for each of `levels` (N), in the same order.
    ///
    /// Rules: each size is used 0 times or an allowed count; at most `max_motors` in
    /// all. Best means fewest motors, then fewest distinct sizes, then more of the
    /// larger motors (compared from the largest size down). Each result lists the
    /// sizes used, largest first; `None` where nothing sums exactly to the level.
    ///
    /// Every combination the rules allow is enumerated once (at most
    /// C(`max_motors` + sizes, sizes) of them, 1,820 for the report's packs), so the
    /// answer is exact and the cost does not grow with the number of levels.
    pub fn combinations(&self, levels: &[i64]) -> Vec<Option<Vec<MotorUse>>> {
        let mut order: Vec<usize> = (0..self.motors.len()).collect();
        order.sort_by(|&a, &b| self.motors[b].thrust_n.cmp(&self.motors[a].thrust_n));
        let thrusts: Vec<i64> = order.iter().map(|&i| self.motors[i].thrust_n).collect();
        let mut best: HashMap<i64, Vec<u32>> = HashMap::new();
        let wanted: HashSet<i64> = levels.iter().copied().filter(|&l| l > 0).collect();
        if thrusts.iter().all(|&t| t > 0) {
            let mut enumeration = Enumeration {
                thrusts: &thrusts,
                rules: &self.rules,
                wanted: &wanted,
                ceiling: wanted.iter().copied().max().unwrap_or(0),
                counts: vec![0; thrusts.len()],
                best: &mut best,
            };
            enumeration.visit(0, 0, 0);
        }
        levels
            .iter()
            .map(|level| {
                best.get(level).map(|counts| {
                    order
                        .iter()
                        .zip(counts)
                        .filter(|(_, c)| **c > 0)
                        .map(|(&motor, &count)| MotorUse { motor, count })
                        .collect()
                })
            })
            .collect()
    }

    /// Every thrust the pack rules can make up to `ceiling_n`, ascending, each with its
    /// best combination: the sums of the motors' thrusts (multiples of their greatest
    /// common divisor), whatever the level table says — the packs a design may use
    /// between the table's levels.
    pub(crate) fn every_pack(&self, ceiling_n: i64) -> Vec<LevelOption> {
        let step = self
            .motors
            .iter()
            .map(|m| m.thrust_n)
            .filter(|&t| t > 0)
            .fold(0, gcd);
        if step == 0 {
            return Vec::new();
        }
        let top = ceiling_n.min(self.max_thrust_n());
        let sums: Vec<i64> = (1..=top / step).map(|k| k * step).collect();
        sums.iter()
            .zip(self.combinations(&sums))
            .filter_map(|(&thrust_n, c)| {
                c.map(|c| LevelOption {
                    thrust_n,
                    combination: Some(c),
                })
            })
            .collect()
    }

    /// The candidate levels, ascending, each with its best combination.
    ///
    /// For an explicit list, the list. For a schedule, the levels it generates, ending
    /// at the schedule's end, at the largest thrust the pack can make, or just after the
    /// first realised level of at least `2·k·G·max_mass_kg` (no higher level can be
    /// nearest the target ratio for any mass of the chart) — whichever comes first.
    /// At most [`MAX_LEVELS`] levels are returned.
    pub fn level_options(&self, max_mass_kg: f64) -> Vec<LevelOption> {
        let options = |levels: &[i64]| -> Vec<LevelOption> {
            levels
                .iter()
                .zip(self.combinations(levels))
                .map(|(&thrust_n, combination)| LevelOption {
                    thrust_n,
                    combination,
                })
                .collect()
        };
        let increments = match &self.levels {
            Levels::Explicit(list) => return options(&list[..list.len().min(MAX_LEVELS)]),
            Levels::Schedule(increments) => increments,
        };
        let enough = 2.0 * self.target_ratio_g * G * max_mass_kg;
        let mut levels = schedule_levels(increments, self.max_thrust_n())
            .take(MAX_LEVELS)
            .peekable();
        // First every level below `enough`; if none at or above it is made by then,
        // the rest in one go (two enumerations at most), cut after the first made.
        let below: Vec<i64> =
            std::iter::from_fn(|| levels.next_if(|&l| (l as f64) < enough)).collect();
        let mut out = options(&below);
        let rest: Vec<i64> = levels.collect();
        for option in options(&rest) {
            let made = option.combination.is_some();
            out.push(option);
            if made {
                break;
            }
        }
        out
    }
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Enumerates every combination the pack rules allow whose sum does not exceed
/// `ceiling`, keeping the best one for each wanted sum.
struct Enumeration<'a> {
    /// Thrust of each size, N, largest first.
    thrusts: &'a [i64],
    rules: &'a PackRules,
    wanted: &'a HashSet<i64>,
    ceiling: i64,
    counts: Vec<u32>,
    best: &'a mut HashMap<i64, Vec<u32>>,
}

impl Enumeration<'_> {
    fn visit(&mut self, depth: usize, sum: i64, used: u32) {
        let Some(&thrust) = self.thrusts.get(depth) else {
            self.offer(sum);
            return;
        };
        self.visit(depth + 1, sum, used);
        for &count in &self.rules.allowed_counts {
            if used + count > self.rules.max_motors {
                break;
            }
            let total = sum.saturating_add(thrust.saturating_mul(i64::from(count)));
            if total > self.ceiling {
                break;
            }
            self.counts[depth] = count;
            self.visit(depth + 1, total, used + count);
        }
        self.counts[depth] = 0;
    }

    fn offer(&mut self, sum: i64) {
        if !self.wanted.contains(&sum) {
            return;
        }
        let better = self
            .best
            .get(&sum)
            .is_none_or(|kept| combination_key(&self.counts) < combination_key(kept));
        if better {
            self.best.insert(sum, self.counts.clone());
        }
    }
}

/// The levels of a schedule up to `cap_n` (inclusive), ascending.
pub(crate) fn schedule_levels(
    increments: &[Increment],
    cap_n: i64,
) -> impl Iterator<Item = i64> + '_ {
    let mut level = 0_i64;
    let mut index = 0;
    std::iter::from_fn(move || loop {
        let inc = increments.get(index)?;
        let next = level.checked_add(inc.step_n)?;
        if inc.step_n <= 0 || next > cap_n {
            return None;
        }
        if inc.up_to_n.is_some_and(|end| next > end) {
            index += 1;
            continue;
        }
        level = next;
        return Some(level);
    })
}

/// Ordering key of a combination given as counts largest size first: smaller is better.
fn combination_key(counts: &[u32]) -> (u32, usize, Vec<std::cmp::Reverse<u32>>) {
    let total = counts.iter().sum();
    let sizes = counts.iter().filter(|&&c| c > 0).count();
    (
        total,
        sizes,
        counts.iter().map(|&c| std::cmp::Reverse(c)).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{kn_to_n, Motor, Place};

    fn pack(thrusts_kn: &[f64], max_motors: u32, counts: &[u32]) -> Pack {
        Pack {
            target_ratio_g: 7.0,
            motors: thrusts_kn
                .iter()
                .map(|&kn| Motor {
                    name: format!("M{kn}"),
                    thrust_n: kn_to_n(kn).unwrap_or(1),
                    burn_time_s: 0.26,
                    thrust_sigma_frac: 0.018,
                    line: 0,
                })
                .collect(),
            rules: PackRules {
                max_motors,
                allowed_counts: counts.to_vec(),
            },
            levels: Levels::Explicit(vec![1]),
            levels_place: Place {
                file: "system.json".into(),
                line: 1,
                field: "primary.levels".into(),
            },
            allow_dropped_rows: false,
            motors_file: "primary-motors.csv",
        }
    }

    #[test]
    fn combination_prefers_fewest_motors_then_larger() {
        let p = pack(
            &[10.0, 50.0, 100.0, 200.0],
            12,
            &[2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12],
        );
        // 300 kN: 3 × 100 beats the report's 2 × 50 + 2 × 100.
        let c = p.combination(300_000).expect("300 kN is realisable");
        assert_eq!(c, vec![MotorUse { motor: 2, count: 3 }]);
        // 1700 kN: 8 × 200 + 2 × 50 and 7 × 200 + 3 × 100 both use 10 motors of
        // 2 sizes; more of the largest size wins.
        let c = p.combination(1_700_000).expect("1700 kN is realisable");
        assert_eq!(
            c,
            vec![
                MotorUse { motor: 3, count: 8 },
                MotorUse { motor: 1, count: 2 }
            ]
        );
        // 10 kN needs a single motor, which the rules forbid.
        assert_eq!(p.combination(10_000), None);
    }

    #[test]
    fn schedule_steps_through_increments() {
        let incs = vec![
            Increment {
                step_n: 20,
                up_to_n: Some(60),
            },
            Increment {
                step_n: 50,
                up_to_n: Some(200),
            },
            Increment {
                step_n: 100,
                up_to_n: None,
            },
        ];
        let levels: Vec<i64> = schedule_levels(&incs, 500).collect();
        assert_eq!(levels, vec![20, 40, 60, 110, 160, 260, 360, 460]);
    }
}
