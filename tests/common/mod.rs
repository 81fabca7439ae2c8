//! Helpers shared by the integration tests. Each test binary uses some of them.
#![allow(dead_code)]

use std::collections::HashMap;

use retrorig::data::{
    Pack, PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE, SYSTEM_FILE, VARIABLES_FILE,
};
use retrorig::solver::PackRig;

/// The five files of a data directory, as the loader names them.
pub const DATA_FILES: [&str; 5] = [
    PARACHUTES_FILE,
    PRIMARY_MOTORS_FILE,
    SUSTAINER_MOTORS_FILE,
    SYSTEM_FILE,
    VARIABLES_FILE,
];

/// Least number of motors reaching each total thrust (N), by enumerating every
/// count vector the pack rules allow (an odometer over {0} ∪ allowed counts per size).
pub fn fewest_motors(pack: &Pack) -> HashMap<i64, u32> {
    let mut best: HashMap<i64, u32> = HashMap::new();
    let choices: Vec<u32> = std::iter::once(0)
        .chain(pack.rules.allowed_counts.iter().copied())
        .collect();
    let mut digits = vec![0_usize; pack.motors.len()];
    loop {
        let total: u32 = digits.iter().map(|&i| choices[i]).sum();
        if total <= pack.rules.max_motors {
            let thrust: i64 = digits
                .iter()
                .zip(&pack.motors)
                .map(|(&i, m)| i64::from(choices[i]) * m.thrust_n)
                .sum();
            let entry = best.entry(thrust).or_insert(total);
            *entry = (*entry).min(total);
        }
        let mut k = 0;
        loop {
            if k == digits.len() {
                return best;
            }
            digits[k] += 1;
            if digits[k] < choices.len() {
                break;
            }
            digits[k] = 0;
            k += 1;
        }
    }
}

/// Total thrust of a pack's motors in whole newtons (count × motor thrust, summed).
pub fn motors_sum_n(pack: &PackRig) -> i64 {
    pack.motors
        .iter()
        .map(|m| (m.thrust_kn * 1e3).round() as i64 * i64::from(m.count))
        .sum()
}
