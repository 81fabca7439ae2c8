//! Property tests: any valid catalogue gives contiguous classes covering the mass
//! range and a consistent rigging chart; the loader never panics, whatever the bytes.

mod common;

use proptest::prelude::*;
use retrorig::data::Catalogue;
use retrorig::lookup::find_row;
use retrorig::solver::{solve, Tables};

const FILES: [&str; 4] = [
    "parachutes.csv",
    "primary-motors.csv",
    "sustainer-motors.csv",
    "system.json",
];
const DEFAULTS: [&str; 4] = [
    include_str!("../data/parachutes.csv"),
    include_str!("../data/primary-motors.csv"),
    include_str!("../data/sustainer-motors.csv"),
    include_str!("../data/system.json"),
];

/// A random but valid catalogue, as the four file texts.
#[derive(Debug, Clone)]
struct Spec {
    diameters_dm: Vec<u32>,
    drag_coefficient: f64,
    counts: Vec<u32>,
    primary_hn: Vec<u32>,
    sustainer_hn: Vec<u32>,
    max_motors: u32,
    extra_counts: Vec<u32>,
    min_mass_kg: u32,
    /// Heaviest load as a fraction of what the largest primary pack lifts at the target ratio.
    reach: f64,
    ratio_p: f64,
    ratio_s: f64,
    explicit_sustainer: bool,
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        prop::collection::btree_set(20_u32..300, 1..=4),
        50_u32..120,
        prop::collection::btree_set(1_u32..=8, 1..=4),
        (10_u32..300, prop::collection::btree_set(1_u32..=24, 1..=4)),
        (10_u32..100, prop::collection::btree_set(1_u32..=10, 1..=3)),
        2_u32..=12,
        prop::collection::btree_set(1_u32..=12, 1..=8),
        (100_u32..1000, 0.3_f64..1.5),
        (2.0_f64..10.0, 0.3_f64..0.9),
        any::<bool>(),
    )
        .prop_map(
            |(d, cd, counts, p, s, max_motors, extra, (min, reach), (rp, rs), explicit)| Spec {
                diameters_dm: d.into_iter().collect(),
                drag_coefficient: f64::from(cd) / 100.0,
                counts: counts.into_iter().collect(),
                // Motor sizes are multiples of a base, as catalogues tend to be
                // (the report's 10/50/100/200 kN), so that many levels are made.
                primary_hn: p.1.into_iter().map(|m| m * p.0).collect(),
                sustainer_hn: s.1.into_iter().map(|m| m * s.0).collect(),
                max_motors,
                extra_counts: extra.into_iter().filter(|&c| c <= max_motors).collect(),
                min_mass_kg: min,
                reach,
                ratio_p: rp,
                ratio_s: rs,
                explicit_sustainer: explicit,
            },
        )
}

fn motors_csv(prefix: &str, hundreds_of_newtons: &[u32]) -> String {
    let mut s = String::from("name,thrust_kn,burn_time_s,thrust_sigma_frac\n");
    for hn in hundreds_of_newtons {
        s += &format!("{prefix}{hn},{},0.3,0.018\n", f64::from(*hn) / 10.0);
    }
    s
}

fn files(spec: &Spec) -> [String; 4] {
    let header: Vec<String> = spec.counts.iter().map(|n| format!("factor_{n}")).collect();
    let mut chutes = format!("name,diameter_m,drag_coefficient,{}\n", header.join(","));
    for d in &spec.diameters_dm {
        let factors: Vec<String> = spec
            .counts
            .iter()
            .map(|n| format!("{:.3}", 1.0 - 0.03 * f64::from(*n)))
            .collect();
        chutes += &format!(
            "C{d},{},{},{}\n",
            f64::from(*d) / 10.0,
            spec.drag_coefficient,
            factors.join(",")
        );
    }
    // The smallest allowed count of the smallest motor is always a level.
    let counts = |extra: &[u32]| {
        let mut c = vec![2.min(spec.max_motors)];
        c.extend_from_slice(extra);
        c.sort_unstable();
        c.dedup();
        c
    };
    let primary_counts = counts(&spec.extra_counts);
    let step_p = f64::from(spec.primary_hn[0] * primary_counts[0]) / 10.0;
    let sustainer_counts = counts(&spec.extra_counts);
    let step_s = f64::from(spec.sustainer_hn[0] * sustainer_counts[0]) / 10.0;
    let sustainer_levels = if spec.explicit_sustainer {
        let list: Vec<String> = (1..=40)
            .map(|i| format!("{}", f64::from(i) * step_s))
            .collect();
        format!("{{\"explicit_kn\": [{}]}}", list.join(", "))
    } else {
        format!(
            "{{\"schedule\": [{{\"step_kn\": {step_s}, \"up_to_kn\": {}}}, {{\"step_kn\": {}}}]}}",
            step_s * 5.0,
            step_s * 2.0
        )
    };
    let largest_kn = f64::from(spec.primary_hn[spec.primary_hn.len() - 1]) / 10.0;
    let lifted_kg = largest_kn * 1e3 * f64::from(spec.max_motors) / (spec.ratio_p * 9.8);
    let max_mass_kg = (lifted_kg * spec.reach)
        .round()
        .max(f64::from(spec.min_mass_kg) + 100.0);
    let system = format!(
        r#"{{
  "min_mass_kg": {min}, "max_mass_kg": {max},
  "descent_velocity": {{"target_mps": 16.0, "band_mps": [15.0, 17.0], "band_resolution_mps": 0.1,
                        "allow_out_of_band": true}},
  "primary": {{"target_thrust_ratio_g": {rp}, "pack": {{"max_motors": {mm}, "allowed_counts": {pc:?}}},
              "levels": {{"schedule": [{{"step_kn": {step_p}}}]}}}},
  "sustainer": {{"target_thrust_ratio_g": {rs}, "pack": {{"max_motors": {mm}, "allowed_counts": {sc:?}}},
              "levels": {sustainer_levels}, "allow_dropped_rows": true}},
  "probe_length_m": 3.42, "delay_s": 0.15,
  "environment": {{"temperatures_k": [233, 288, 311], "altitude_m": [0, 1525], "wind_mps": [0, 10],
                  "slope_deg": [-5, 5], "swing_deg": [-10, 10]}},
  "acceptance": {{"exceedance_limits_mps": [3.0, 3.5], "confidence_level": 0.95,
                 "criteria": [{{"limit_mps": 3.5, "max_fraction": 0.01, "judged_on": "upper_bound"}}]}},
  "aggregate_presets": []
}}"#,
        min = spec.min_mass_kg,
        max = max_mass_kg,
        rp = spec.ratio_p,
        rs = spec.ratio_s,
        mm = spec.max_motors,
        pc = primary_counts,
        sc = sustainer_counts,
    );
    [
        chutes,
        motors_csv("P", &spec.primary_hn),
        motors_csv("S", &spec.sustainer_hn),
        system,
    ]
}

fn load(texts: &[Vec<u8>; 4]) -> Result<Catalogue, retrorig::data::DataError> {
    let pairs: Vec<(&str, &[u8])> = FILES
        .iter()
        .zip(texts)
        .map(|(n, t)| (*n, t.as_slice()))
        .collect();
    Catalogue::from_bytes(&pairs)
}

fn assert_contiguous(
    name: &str,
    spans: &[(f64, f64)],
    min: f64,
    max: f64,
) -> Result<(), TestCaseError> {
    prop_assert!(!spans.is_empty(), "{} has classes", name);
    prop_assert_eq!(spans[0].0, min);
    prop_assert_eq!(spans[spans.len() - 1].1, max);
    for w in spans.windows(2) {
        prop_assert_eq!(w[0].1, w[1].0, "{} contiguous", name);
    }
    for s in spans {
        prop_assert!(s.0 < s.1, "{} class {:?} not empty", name, s);
    }
    Ok(())
}

fn assert_consistent(t: &Tables) -> Result<(), TestCaseError> {
    let (min, max) = (t.min_mass_kg, t.max_mass_kg);
    let chute: Vec<_> = t
        .parachute_classes
        .iter()
        .map(|c| (c.from_kg, c.to_kg))
        .collect();
    let primary: Vec<_> = t
        .primary_classes
        .iter()
        .map(|c| (c.from_kg, c.to_kg))
        .collect();
    let sustainer: Vec<_> = t
        .sustainer_classes
        .iter()
        .map(|c| (c.from_kg, c.to_kg))
        .collect();
    let rows: Vec<_> = t
        .rigging_rows
        .iter()
        .map(|r| (r.from_kg, r.to_kg))
        .collect();
    assert_contiguous("parachute", &chute, min, max)?;
    assert_contiguous("primary", &primary, min, max)?;
    assert_contiguous("sustainer", &sustainer, min, max)?;
    assert_contiguous("rigging", &rows, min, max)?;
    for c in t.primary_classes.iter().chain(&t.sustainer_classes) {
        let sum = common::motors_sum_n(&c.pack);
        prop_assert_eq!(sum, (c.pack.thrust_kn * 1e3).round() as i64);
    }
    for row in &t.rigging_rows {
        let found = find_row(t, row.from_kg);
        prop_assert_eq!(found, Ok(row));
        let p = t
            .primary_classes
            .iter()
            .find(|c| c.from_kg <= row.from_kg && row.to_kg <= c.to_kg);
        prop_assert_eq!(p.map(|c| &c.pack), Some(&row.primary));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn valid_catalogues_give_contiguous_classes(spec in spec()) {
        let texts = files(&spec).map(String::into_bytes);
        let cat = load(&texts).map_err(|e| TestCaseError::fail(format!("refused: {e}")))?;
        let t = solve(&cat, cat.system().min_mass_kg).map_err(|e| TestCaseError::fail(e.to_string()))?;
        assert_consistent(&t)?;
        // Every class uses the fewest motors any legal pack needs for its level.
        for (pack, classes) in [(cat.primary(), &t.primary_classes), (cat.sustainer(), &t.sustainer_classes)] {
            let fewest = common::fewest_motors(pack);
            for c in classes {
                let level = (c.pack.thrust_kn * 1e3).round() as i64;
                prop_assert_eq!(Some(&c.pack.motor_count), fewest.get(&level));
            }
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(which in 0_usize..4, bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let mut texts = DEFAULTS.map(|t| t.as_bytes().to_vec());
        texts[which] = bytes;
        let _ = load(&texts);
    }

    #[test]
    fn edited_files_never_panic_and_loaded_ones_solve(
        which in 0_usize..4,
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0_u8..3), 1..6),
    ) {
        let mut texts = DEFAULTS.map(|t| t.as_bytes().to_vec());
        let text = &mut texts[which];
        for (at, byte, op) in edits {
            let len = text.len();
            match op {
                0 if len > 0 => text[at.index(len)] = byte,
                1 => text.insert(at.index(len + 1), byte),
                _ if len > 0 => { text.remove(at.index(len)); }
                _ => {}
            }
        }
        if let Ok(cat) = load(&texts) {
            // An edit may move a class out of the band or leave an explicit level
            // unmade: the data's own rules refuse that, naming the place.
            match solve(&cat, cat.system().min_mass_kg) {
                Ok(t) => assert_consistent(&t)?,
                Err(retrorig::solver::SolveError::Refused { at, .. }) => {
                    prop_assert!(at.line > 0, "{}", at);
                }
                Err(e) => return Err(TestCaseError::fail(e.to_string())),
            }
        }
    }
}
