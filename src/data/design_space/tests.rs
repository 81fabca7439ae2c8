//! The design space's reading and checks.

use super::*;

fn section() -> Value {
    let root: Value = serde_json::from_str(EMBEDDED_SYSTEM).expect("embedded parses");
    root["design"].clone()
}

fn refused(edit: impl FnOnce(&mut Value)) -> SpaceError {
    let mut s = section();
    edit(&mut s);
    DesignSpace::check(&s, 24_100.0).expect_err("refused")
}

#[test]
fn embedded_section_is_valid_and_sets_field_values_under_a_budget() {
    let s = DesignSpace::embedded(24_100.0).expect("embedded design space");
    assert_eq!(s.objective.first(), Some(&Objective::Rows));
    // Field sets: probe marks every 0.1 m, fuze delays every 0.05 s, each value a
    // whole number of steps (a rigger reads 3.4, not 3.4000000000000004).
    for (set, step) in [(&s.probe_length_m, 0.1), (&s.delay_s, 0.05)] {
        assert!(set.values.len() > 1);
        for w in set.values.windows(2) {
            assert!((w[1] - w[0] - step).abs() < 1e-9, "{w:?}");
        }
        for v in &set.values {
            assert!(((v / step).round() * step - v).abs() < 1e-9, "{v}");
            assert_eq!(*v, (v * 1e9).round() / 1e9);
        }
        assert!(set
            .distinct
            .is_some_and(|n| n >= 1 && n <= set.values.len()));
    }
    assert!(s.min_row_kg > 0.0);
}

#[test]
fn grid_values_are_exact_decimals() {
    let v = serde_json::json!({"from": 2.6, "to": 2.7, "step": 0.02});
    let s = setting(&v, "p", (0.0, 20.0), "m").expect("grid");
    assert_eq!(s.values, vec![2.6, 2.62, 2.64, 2.66, 2.68, 2.7]);
    assert_eq!(s.distinct, None);
}

#[test]
fn a_budget_is_distinct_or_per_row_false_and_never_both_at_odds() {
    let of = |v: Value| setting(&v, "p", (0.0, 20.0), "m");
    let grid = |extra: Value| {
        let mut v = serde_json::json!({"from": 3.0, "to": 3.4, "step": 0.1});
        for (k, x) in extra.as_object().expect("object") {
            v[k] = x.clone();
        }
        v
    };
    assert_eq!(
        of(grid(serde_json::json!({"distinct": 3})))
            .unwrap()
            .distinct,
        Some(3)
    );
    assert_eq!(
        of(grid(serde_json::json!({"per_row": false})))
            .unwrap()
            .distinct,
        Some(1)
    );
    assert_eq!(
        of(grid(serde_json::json!({"per_row": true})))
            .unwrap()
            .distinct,
        None
    );
    assert_eq!(
        of(grid(serde_json::json!({"per_row": false, "distinct": 1})))
            .unwrap()
            .distinct,
        Some(1)
    );
    for bad in [
        serde_json::json!({"distinct": 0}),
        serde_json::json!({"distinct": 6}),
        serde_json::json!({"distinct": 1.5}),
        serde_json::json!({"per_row": false, "distinct": 2}),
    ] {
        let e = of(grid(bad.clone())).expect_err("refused");
        assert_eq!(e.path, "p.distinct", "{bad}: {e}");
    }
}

#[test]
fn every_bad_value_names_its_key_and_what_is_accepted() {
    type Edit = Box<dyn FnOnce(&mut Value)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "design.probe_length_m.step",
            Box::new(|s| s["probe_length_m"]["step"] = (-0.1).into()),
        ),
        (
            "design.probe_length_m.from",
            Box::new(|s| s["probe_length_m"]["from"] = 0.0.into()),
        ),
        (
            "design.probe_length_m.to",
            Box::new(|s| s["probe_length_m"]["to"] = 1.0.into()),
        ),
        (
            "design.probe_length_m.step",
            Box::new(|s| s["probe_length_m"]["step"] = 1e-6.into()),
        ),
        (
            "design.probe_length_m",
            Box::new(|s| s["probe_length_m"]["values"] = serde_json::json!([3.0])),
        ),
        (
            "design.delay_s.values[1]",
            Box::new(|s| s["delay_s"] = serde_json::json!({"values": [0.2, 0.1]})),
        ),
        (
            "design.delay_s.values[0]",
            Box::new(|s| s["delay_s"] = serde_json::json!({"values": [-0.1]})),
        ),
        (
            "design.delay_s.values",
            Box::new(|s| s["delay_s"] = serde_json::json!({"values": []})),
        ),
        (
            "design.delay_s.per_row",
            Box::new(|s| s["delay_s"]["per_row"] = "yes".into()),
        ),
        (
            "design.delay_s.colour",
            Box::new(|s| s["delay_s"]["colour"] = 1.into()),
        ),
        (
            "design.primary.ratio_within_g",
            Box::new(|s| s["primary"]["ratio_within_g"] = (-1.0).into()),
        ),
        (
            "design.sustainer.ratio_within_g",
            Box::new(|s| s["sustainer"]["ratio_within_g"] = "far".into()),
        ),
        (
            "design.parachutes.any_in_band",
            Box::new(|s| s["parachutes"] = serde_json::json!({})),
        ),
        (
            "design.min_row_kg",
            Box::new(|s| s["min_row_kg"] = 0.into()),
        ),
        (
            "design.min_row_kg",
            Box::new(|s| s["min_row_kg"] = 1e9.into()),
        ),
        (
            "design.objective",
            Box::new(|s| s["objective"] = serde_json::json!(["motors", "rows"])),
        ),
        (
            "design.objective[2]",
            Box::new(|s| s["objective"] = serde_json::json!(["rows", "motors", "motors"])),
        ),
        (
            "design.objective[1]",
            Box::new(|s| s["objective"] = serde_json::json!(["rows", "cost"])),
        ),
        (
            "design.objective",
            Box::new(|s| s["objective"] = "rows".into()),
        ),
        ("design.extra", Box::new(|s| s["extra"] = 1.into())),
        ("design", Box::new(|s| *s = serde_json::json!([1]))),
    ];
    for (path, edit) in cases {
        let e = refused(edit);
        assert_eq!(e.path, path, "{e}");
        assert!(!e.message.is_empty() && !e.message.contains('\n'), "{e}");
    }
}
