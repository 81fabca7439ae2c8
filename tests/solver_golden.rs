//! Tables 4, 8 and 9 of the report regenerated from the embedded catalogue, checked
//! against the transcriptions in `tests/reference/` (copied from shared/reference).
//!
//! Tolerances and why:
//! - Table 8 boundaries ±1 kg: the report rounded each midpoint (R₁ + R₂)/(2·7·G) to a
//!   whole kilogram, and so do we (sometimes the other way: 1020.4 → report 1021).
//! - Table 9 boundaries ±1 kg, except two the report printed ~22 kg above the rule
//!   (3433, 3958) and its last class, which stops at 24,898 kg.
//! - Table 4 boundaries within 2.5 %: the report rounded them by hand to 10–50 kg.

mod common;

use std::path::Path;

use retrorig::data::{Catalogue, Pack};
use retrorig::model::units::G;
use retrorig::solver::{solve, Tables, ThrustClass};

fn tables() -> Tables {
    let cat = Catalogue::embedded().expect("embedded catalogue is valid");
    solve(&cat, 900.0).expect("embedded catalogue solves")
}

/// Rows of a reference CSV as numbers (header skipped).
fn reference(name: &str) -> Vec<Vec<f64>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(name);
    let mut reader = csv::Reader::from_path(&path).expect("reference file");
    reader
        .records()
        .map(|r| {
            r.expect("reference row")
                .iter()
                .map(|f| f.parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

fn thrusts(classes: &[ThrustClass]) -> Vec<f64> {
    classes.iter().map(|c| c.pack.thrust_kn).collect()
}

#[test]
fn table8_levels_and_boundaries() {
    let t = tables();
    let reference = reference("table8-primary-classes.csv");
    let ours = &t.primary_classes;
    let levels: Vec<f64> = reference.iter().map(|r| r[0]).collect();
    assert_eq!(thrusts(ours), levels);
    for (c, r) in ours.iter().zip(&reference) {
        assert!(
            (c.from_kg - r[1]).abs() <= 1.0,
            "{} kN from {} vs {}",
            r[0],
            c.from_kg,
            r[1]
        );
    }
    let (last, last_ref) = (
        ours.last().expect("classes"),
        reference.last().expect("rows"),
    );
    for (c, r) in ours.iter().zip(&reference).take(ours.len() - 1) {
        assert!(
            (c.to_kg - r[2]).abs() <= 1.0,
            "{} kN to {} vs {}",
            r[0],
            c.to_kg,
            r[2]
        );
    }
    // The report ends its last class at the midpoint to the next (unused) level of the
    // schedule, 1800 kN, which lies beyond the chart; ours stops at the chart's end.
    assert_eq!(last.to_kg, 25_000.0);
    assert!(((1700.0e3 + 1800.0e3) / (2.0 * 7.0 * G) - last_ref[2]).abs() <= 1.0);
}

#[test]
fn table8_thrust_ratios_at_class_ends() {
    // The report's R/M columns are thrust / (mass · G) at the printed ends.
    let t = tables();
    for c in &t.primary_classes {
        assert!((c.tmr_from_g - c.pack.thrust_kn * 1e3 / (c.from_kg * G)).abs() < 1e-12);
        assert!(c.tmr_from_g > c.tmr_to_g);
    }
    // Report: "for the mass range of 900 to 25,000 kg the variation of Rp/M is from
    // 6.00 to 7.99 G" and σ 0.29 G. The extremes of the rule are 6 and 8 G exactly
    // (2·k·R₁/(R₁+R₂) for 60/80 kN); rounding 1020.4 kg to 1020 lifts the max by 0.003.
    let p = t.thrust_ratio_summary.primary;
    assert!(
        (p.min_g - 6.0).abs() < 0.005 && (p.max_g - 8.0).abs() < 0.005,
        "{p:?}"
    );
    // σ = (8 − 6)/7 = 0.2857, printed 0.29 by the report.
    assert!((p.sigma_g - 2.0 / 7.0).abs() < 0.001, "{p:?}");
    // Report: Rs/M from 0.56 to 0.84 G, σ 0.04 G.
    let s = t.thrust_ratio_summary.sustainer;
    assert!(
        (s.min_g - 0.56).abs() < 0.005 && (s.max_g - 0.84).abs() < 0.005,
        "{s:?}"
    );
    assert!((s.sigma_g - 0.04).abs() < 0.001, "{s:?}");
}

#[test]
fn table8_printed_combinations_are_valid_but_ours_use_no_more_motors() {
    let t = tables();
    for (c, r) in t
        .primary_classes
        .iter()
        .zip(reference("table8-primary-classes.csv"))
    {
        let printed_sum = r[3] * 10.0 + r[4] * 50.0 + r[5] * 100.0 + r[6] * 200.0;
        assert_eq!(printed_sum, r[0], "the transcription sums");
        let printed_count = (r[3] + r[4] + r[5] + r[6]) as u32;
        assert!(
            c.pack.motor_count <= printed_count,
            "{} kN: ours {} > printed {printed_count}",
            r[0],
            c.pack.motor_count
        );
    }
}

#[test]
fn table9_levels_and_boundaries() {
    let t = tables();
    let reference = reference("table9-sustainer-classes.csv");
    let ours = &t.sustainer_classes;
    let levels: Vec<f64> = reference.iter().map(|r| r[0]).collect();
    assert_eq!(thrusts(ours), levels);
    for (i, (c, r)) in ours.iter().zip(&reference).enumerate() {
        if i + 1 == ours.len() {
            break;
        }
        let printed = r[2];
        if printed == 3433.0 || printed == 3958.0 {
            // Printed ~22 kg above the nearest-ratio midpoint every other boundary
            // follows (21.6/25.2 → 3411, 25.2/28.8 → 3936); ours follow the rule.
            let above = printed - c.to_kg;
            assert!(
                (20.0..=24.0).contains(&above),
                "{printed}: ours {}",
                c.to_kg
            );
        } else {
            assert!(
                (c.to_kg - printed).abs() <= 1.0,
                "{} kN to {} vs {printed}",
                r[0],
                c.to_kg
            );
        }
        assert_eq!(c.to_kg, ours[i + 1].from_kg);
    }
    // The report's last class stops at 24,898 kg: the midpoint to a 174.4 kN level
    // (167.2 + 7.2) it never listed, leaving 24,898–25,000 kg uncovered. Ours reaches
    // the chart's end.
    assert!(((167.2e3 + 174.4e3) / (2.0 * 0.7 * G) - 24_898.0).abs() <= 1.0);
    assert_eq!(ours.last().expect("classes").to_kg, 25_000.0);
}

#[test]
fn table4_counts_sizes_boundaries_and_band() {
    let t = tables();
    let reference = reference("table4-parachute-classes.csv");
    let ours = &t.parachute_classes;
    assert_eq!(ours.len(), reference.len());
    for (c, r) in ours.iter().zip(&reference) {
        assert_eq!((f64::from(c.rig.count), c.rig.diameter_m), (r[2], r[3]));
        for (mine, printed) in [(c.from_kg, r[0]), (c.to_kg, r[1])] {
            assert!(
                (mine - printed).abs() <= 0.025 * printed,
                "{mine} vs {printed}"
            );
        }
        assert!(c.in_band, "{c:?}");
        // In band at the report's 0.1 m/s: never below 14.95 nor above 17.05.
        assert!(c.v0_from_mps >= 14.95 && c.v0_to_mps < 17.05, "{c:?}");
    }
    assert_eq!(ours[0].from_kg, 900.0);
    assert_eq!(ours.last().expect("classes").to_kg, 25_000.0);
}

#[test]
fn table4_erratum_five_canopies() {
    // Erratum 5 (docs/model.md): 5 × 6.5 m at its heavy end is ≈ 16.5 m/s, not the printed 17.0.
    let t = tables();
    let c = t
        .parachute_classes
        .iter()
        .find(|c| c.rig.count == 5 && c.rig.diameter_m == 6.5)
        .expect("5 × 6.5 m class");
    let at_1700 = retrorig::solver::standard_v0(1700.0, c.rig.drag_area_m2);
    assert!((at_1700 - 16.5).abs() < 0.05, "{at_1700}");
    // Our class ends where 6 × 6.5 m becomes nearer 16 m/s, a little above 1700 kg.
    assert!(c.v0_to_mps < 17.0 && c.to_kg > 1700.0, "{c:?}");
}

fn check_combinations(pack: &Pack, classes: &[ThrustClass]) {
    let best = common::fewest_motors(pack);
    for c in classes {
        let thrust_n = (c.pack.thrust_kn * 1e3).round() as i64;
        let sum = common::motors_sum_n(&c.pack);
        assert_eq!(sum, thrust_n, "{} kN sums exactly", c.pack.thrust_kn);
        assert!(c.pack.motor_count <= pack.rules.max_motors);
        for m in &c.pack.motors {
            assert!(pack.rules.allowed_counts.contains(&m.count), "{m:?}");
        }
        assert_eq!(
            Some(&c.pack.motor_count),
            best.get(&thrust_n),
            "{} kN uses the fewest motors",
            c.pack.thrust_kn
        );
    }
}

#[test]
fn combinations_are_exact_legal_and_fewest() {
    let cat = Catalogue::embedded().expect("embedded");
    let t = solve(&cat, 900.0).expect("solves");
    check_combinations(cat.primary(), &t.primary_classes);
    check_combinations(cat.sustainer(), &t.sustainer_classes);
    assert!(t.skipped_levels.primary_kn.is_empty() && t.skipped_levels.sustainer_kn.is_empty());
}

#[test]
fn rigging_rows_are_the_union_of_boundaries() {
    let t = tables();
    let mut cuts: Vec<f64> = t
        .parachute_classes
        .iter()
        .map(|c| c.from_kg)
        .chain(t.primary_classes.iter().map(|c| c.from_kg))
        .chain(t.sustainer_classes.iter().map(|c| c.from_kg))
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let froms: Vec<f64> = t.rigging_rows.iter().map(|r| r.from_kg).collect();
    assert_eq!(froms, cuts);
    for (row, next) in t.rigging_rows.iter().zip(t.rigging_rows.iter().skip(1)) {
        assert_eq!(row.to_kg, next.from_kg);
        assert!(row != next || row.from_kg != next.from_kg);
    }
    for row in &t.rigging_rows {
        let chute = t
            .parachute_classes
            .iter()
            .find(|c| c.from_kg <= row.from_kg && row.to_kg <= c.to_kg)
            .expect("a parachute class contains the row");
        assert_eq!(chute.rig, row.parachutes);
        assert_eq!((row.probe_length_m, row.delay_s), (3.42, 0.15));
    }
}

#[test]
fn json_has_the_issue_names() {
    let t = tables();
    let v = serde_json::to_value(&t).expect("serialises");
    for key in [
        "parachute_classes",
        "primary_classes",
        "sustainer_classes",
        "thrust_ratio_summary",
        "rigging_rows",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    let pc = &v["parachute_classes"][0];
    for key in [
        "from_kg",
        "to_kg",
        "count",
        "diameter_m",
        "v0_from_mps",
        "v0_to_mps",
    ] {
        assert!(pc.get(key).is_some(), "parachute class {key}");
    }
    let tc = &v["primary_classes"][0];
    for key in [
        "thrust_kn",
        "from_kg",
        "to_kg",
        "tmr_from_g",
        "tmr_to_g",
        "motors",
    ] {
        assert!(tc.get(key).is_some(), "thrust class {key}");
    }
    assert!(tc["motors"][0].get("thrust_kn").is_some() && tc["motors"][0].get("count").is_some());
    for key in ["min_g", "max_g", "sigma_g"] {
        assert!(
            v["thrust_ratio_summary"]["sustainer"].get(key).is_some(),
            "{key}"
        );
    }
    let row = &v["rigging_rows"][0];
    for key in [
        "from_kg",
        "to_kg",
        "parachutes",
        "primary",
        "sustainer",
        "probe_length_m",
        "delay_s",
    ] {
        assert!(row.get(key).is_some(), "row {key}");
    }
    assert!(row["parachutes"].get("count").is_some() && row["primary"].get("motors").is_some());
    let back: Tables = serde_json::from_value(v).expect("round trip");
    assert_eq!(back, t);
}
