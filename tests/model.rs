//! The descent model against the report: Table C1, the design conditions, invariants,
//! and a sweep of the documented ranges that must never give NaN or infinity.

use retrorig::model::descent::{
    land, primary_burn_profile, Conditions, Regime, SlopeForm, TemperatureModel,
};
use retrorig::model::units::G;
use retrorig::montecarlo::sampling::{chunk_rng, Dist, Sample, Scenario, Var, N_VARS};
use retrorig::study::calibrate::{design_condition, DesignCondition};

fn cond(t: f64) -> Conditions {
    Conditions::new(t, &TemperatureModel::default(), SlopeForm::Corrected)
}

#[test]
fn table_c1_one_body_column_to_a_hundredth() {
    // Report Appendix C: 8680 kg, H1 = 2.00 m, V0 = 15.50 m/s, Rp/M = 7 G, no slope, no tr.
    let text = include_str!("reference/tableC1-one-body.csv");
    let mut rows = 0;
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.trim().parse().unwrap()).collect();
        let (t, h, v, decel) = (f[0], f[1], f[2], f[3]);
        let (x, vel) = primary_burn_profile(15.5, 7.0 * G, 2.0, t);
        // Deceleration in G: thrust/mass plus drag (V/V0)²·G less gravity.
        let d = 7.0 + (vel / 15.5).powi(2) - 1.0;
        assert!((x - h).abs() <= 0.005 + 1e-9, "t={t}: height {x:.4} vs {h}");
        assert!(
            (vel - v).abs() <= 0.005 + 1e-9,
            "t={t}: velocity {vel:.4} vs {v}"
        );
        assert!(
            (d - decel).abs() <= 0.005 + 1e-9,
            "t={t}: deceleration {d:.4} vs {decel}"
        );
        rows += 1;
    }
    assert_eq!(rows, 6);
}

/// Every variable clamped into its 3.5 σ box (uniform ones into their range).
fn clamp_to_box(s: &Scenario, x: &mut Sample) {
    for v in Var::ALL {
        let (lo, hi) = match s.dist(v) {
            Dist::Normal { mean, sd } => (mean - 3.5 * sd, mean + 3.5 * sd),
            Dist::Uniform { min, max } => (min, max),
        };
        x.0[v.index()] = x.0[v.index()].clamp(lo, hi);
    }
}

#[test]
fn design_condition_one_is_the_lowest_burnout_in_the_envelope() {
    // H2 falls monotonically with V0 (mass up, pressure, drag area and altitude factor
    // down), with less thrust and with upslope travel, and H0 = L(cos θ + sin θ tan α)
    // is smallest at θ = −10°, α = +5° over the box: so design condition 1 bounds H2
    // from below for every case whose other variables sit at their means.
    let s = retrorig::data::Dataset::embedded()
        .expect("embedded data")
        .scenario;
    for t in [233.0, 288.0, 311.0] {
        let dc1 = land(
            &s.case(&design_condition(&s, DesignCondition::One)),
            &cond(t),
        );
        // Everything pushed 3.5 σ the wrong way at once: the primary burns out below ground.
        assert_eq!(dc1.regime, Regime::PrimaryBurn, "{t} K: {dc1:?}");
        let mut rng = chunk_rng(3, 0);
        let mut x = Sample([0.0; N_VARS]);
        let means = s.mean_sample();
        for _ in 0..20_000 {
            s.draw(&mut rng, &mut x);
            clamp_to_box(&s, &mut x);
            for v in [
                Var::ProbeLength,
                Var::SensorDelay,
                Var::PrimaryBurnTime,
                Var::Delay,
                Var::SustainerThrust,
                Var::SustainerBurnTime,
            ] {
                x.0[v.index()] = means.0[v.index()];
            }
            let l = land(&s.case(&x), &cond(t));
            assert!(
                l.h2 >= dc1.h2 - 1e-9,
                "{t} K: {} below design condition 1 ({})",
                l.h2,
                dc1.h2
            );
        }
    }
}

#[test]
fn design_condition_two_climbs_at_burnout() {
    let s = retrorig::data::Dataset::embedded()
        .expect("embedded data")
        .scenario;
    for t in [233.0, 288.0, 311.0] {
        let dc2 = land(
            &s.case(&design_condition(&s, DesignCondition::Two)),
            &cond(t),
        );
        let mean = land(&s.case(&s.mean_sample()), &cond(t));
        let dc1 = land(
            &s.case(&design_condition(&s, DesignCondition::One)),
            &cond(t),
        );
        assert!(dc2.climbing && dc2.v2 < 0.0, "{t} K: {dc2:?}");
        assert!(dc2.h2 > mean.h2 && mean.h2 > dc1.h2);
        assert!(dc2.v0 < mean.v0 && mean.v0 < dc1.v0);
        assert!(dc2.vi.is_finite() && dc2.ti > 0.0);
    }
}

#[test]
fn more_primary_thrust_never_lowers_the_burnout_height() {
    // (The issue words it "never raises"; physically more thrust decelerates harder, so
    // the load falls less during the burn: H2 can only go up.)
    let s = retrorig::data::Dataset::embedded()
        .expect("embedded data")
        .scenario;
    let mut x = s.mean_sample();
    for t in [233.0, 311.0] {
        let mut last = f64::NEG_INFINITY;
        for i in 0..=80 {
            x.0[Var::PrimaryThrust.index()] = 0.5 + 0.125 * f64::from(i); // 0.5 … 10.5 G
            let l = land(&s.case(&x), &cond(t));
            assert!(
                l.h2 >= last - 1e-12,
                "{t} K, {} G: {} < {last}",
                x.0[Var::PrimaryThrust.index()],
                l.h2
            );
            last = l.h2;
        }
    }
}

#[test]
fn a_heavier_load_descends_faster() {
    let s = retrorig::data::Dataset::embedded()
        .expect("embedded data")
        .scenario;
    let mut x = s.mean_sample();
    let mut last = 0.0;
    for m in (900..=25_000).step_by(100) {
        x.0[Var::Mass.index()] = f64::from(m);
        let l = land(&s.case(&x), &cond(288.0));
        assert!(l.v0 > last);
        last = l.v0;
    }
}

#[test]
fn no_nan_or_infinity_anywhere_in_the_documented_ranges() {
    // Every corner of the 3.5 σ box (2^14 cases) at the envelope's temperatures, plus
    // thrust ratios a study can reach (primary at or below G, sustainer at or above G).
    let s = retrorig::data::Dataset::embedded()
        .expect("embedded data")
        .scenario;
    let box_of = |v: Var| match s.dist(v) {
        Dist::Normal { mean, sd } => (mean - 3.5 * sd, mean + 3.5 * sd),
        Dist::Uniform { min, max } => (min, max),
    };
    let mut checked = 0;
    for t in [233.0, 260.0, 288.0, 311.0] {
        for corner in 0u32..(1 << N_VARS) {
            let mut x = Sample([0.0; N_VARS]);
            for v in Var::ALL {
                let (lo, hi) = box_of(v);
                x.0[v.index()] = if corner >> v.index() & 1 == 1 { hi } else { lo };
            }
            for (rp, rs) in [
                (None, None),
                (Some(1.0), None),
                (Some(0.6), Some(1.2)),
                (Some(12.0), Some(0.0)),
            ] {
                if let Some(rp) = rp {
                    x.0[Var::PrimaryThrust.index()] = rp;
                }
                if let Some(rs) = rs {
                    x.0[Var::SustainerThrust.index()] = rs;
                }
                let l = land(&s.case(&x), &cond(t));
                for (name, val) in [
                    ("h0", l.h0),
                    ("h1", l.h1),
                    ("h2", l.h2),
                    ("h3", l.h3),
                    ("v0", l.v0),
                    ("v2", l.v2),
                    ("v3", l.v3),
                    ("ti", l.ti),
                    ("vi", l.vi),
                ] {
                    assert!(val.is_finite(), "{name} = {val} at {t} K for {x:?}");
                }
                assert!(l.ti >= 0.0);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 4 * 4 * (1 << N_VARS));
}
