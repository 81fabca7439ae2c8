//! A row's scenario: its own rig over the envelope, and its seed.

use super::*;

/// The scenario of one row: its own rig over the envelope (see the module docs).
pub fn row_scenario(base: &Scenario, row: &RiggingRow, env: &Environment) -> Scenario {
    let mut s = base.clone();
    let rel = |v: Var| {
        let d = base.dist(v);
        if d.mean() == 0.0 {
            0.0
        } else {
            d.sd() / d.mean().abs()
        }
    };
    let normal = |mean: f64, sd: f64| Dist::Normal { mean, sd };
    s.set_dist(
        Var::Mass,
        Dist::Uniform {
            min: row.from_kg,
            max: row.to_kg,
        },
    );
    let area = row.parachutes.drag_area_m2;
    s.set_dist(Var::DragArea, normal(area, rel(Var::DragArea) * area));
    let tp = row.primary.burn_time_s;
    s.set_dist(
        Var::PrimaryBurnTime,
        normal(tp, rel(Var::PrimaryBurnTime) * tp),
    );
    let ts = row.sustainer.burn_time_s;
    s.set_dist(
        Var::SustainerBurnTime,
        normal(ts, rel(Var::SustainerBurnTime) * ts),
    );
    s.set_dist(
        Var::ProbeLength,
        normal(row.probe_length_m, base.dist(Var::ProbeLength).sd()),
    );
    s.set_dist(Var::Delay, normal(row.delay_s, base.dist(Var::Delay).sd()));
    s.primary = Thrust::Pack {
        thrust_n: row.primary.thrust_kn * 1e3,
        factor: normal(1.0, row.primary.thrust_sigma_frac),
    };
    s.sustainer = Thrust::Pack {
        thrust_n: row.sustainer.thrust_kn * 1e3,
        factor: normal(1.0, row.sustainer.thrust_sigma_frac),
    };
    s.set_dist(
        Var::PrimaryThrust,
        normal(1.0, row.primary.thrust_sigma_frac),
    );
    s.set_dist(
        Var::SustainerThrust,
        normal(1.0, row.sustainer.thrust_sigma_frac),
    );
    apply_environment(&mut s, env);
    // The row's mass column is the measured weight; the true mass is measured ÷ (1 + ε).
    s.set_dist(Var::WeighingError, normal(0.0, env.weighing_sd_rel));
    s
}

/// The envelope's variables: altitude factor and wind uniform over their ranges, slope
/// and swing normal about the range centre with the ends at 3.5 σ (the report's rule).
pub fn apply_environment(s: &mut Scenario, env: &Environment) {
    let [a0, a1] = env.altitude_m;
    s.set_dist(
        Var::AltitudeFactor,
        Dist::Uniform {
            min: altitude_factor(a1.max(a0)),
            max: altitude_factor(a0.min(a1)),
        },
    );
    let [w0, w1] = env.wind_mps;
    s.set_dist(Var::HorizontalVelocity, Dist::Uniform { min: w0, max: w1 });
    let ends_at_3_5_sigma = |[lo, hi]: [f64; 2]| Dist::Normal {
        mean: 0.5 * (lo + hi),
        sd: (hi - lo) / 7.0,
    };
    s.set_dist(Var::Slope, ends_at_3_5_sigma(env.slope_deg));
    s.set_dist(Var::Swing, ends_at_3_5_sigma(env.swing_deg));
}

/// Seed of one row and temperature: from the master seed and the row's mass range, so a
/// row that a catalogue change leaves alone keeps its random numbers (common random
/// numbers make `--compare` show real changes, not noise).
pub fn row_seed(seed: u64, row: &RiggingRow, temperature_k: f64) -> u64 {
    let mut h = seed ^ 0x5851_F42D_4C95_7F2D;
    for x in [row.from_kg, row.to_kg, temperature_k] {
        h = (h ^ (x * 1000.0).round() as i64 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        h ^= h >> 29;
    }
    h
}
