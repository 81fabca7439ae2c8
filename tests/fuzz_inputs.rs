//! Fuzzing the inputs a user controls: any `--set` override of the default scenario and
//! any value of `variables.json` is either refused (an error, never a panic) or runs a
//! small Monte Carlo whose every output is a finite number. Bounded: 64 cases each, a
//! few hundred landings per case.

use proptest::prelude::*;
use retrorig::data::variables::{DesignSettings, EMBEDDED_VARIABLES};
use retrorig::data::{Dataset, Variables};
use retrorig::model::descent::{land, Conditions, SlopeForm};
use retrorig::montecarlo::engine::{simulate, RunPlan};
use retrorig::montecarlo::overrides::{Field, Override};
use retrorig::montecarlo::sampling::{SamplingDesign, Scenario, Var};
use serde_json::Value;

const REPORT: DesignSettings = DesignSettings {
    probe_length_m: 3.42,
    delay_s: 0.15,
    primary_burn_time_s: 0.26,
    sustainer_burn_time_s: 1.1,
};

/// Every number under `v`, with its path; a JSON `null` is where serde_json wrote a
/// NaN or an infinity.
fn non_finite_paths(v: &Value, path: &str, out: &mut Vec<String>) {
    match v {
        Value::Null => out.push(path.to_string()),
        Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => out.push(path.to_string()),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                non_finite_paths(x, &format!("{path}[{i}]"), out);
            }
        }
        Value::Object(m) => {
            for (k, x) in m {
                non_finite_paths(x, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

/// A small run of `s` at `temperature_k` and its mean-case landing: every output
/// finite, or the reason it is not.
fn run_is_finite(s: &Scenario, temperature_k: f64, design: SamplingDesign) -> Result<(), String> {
    let cond = Conditions::new(temperature_k, &s.temperature_model, SlopeForm::Corrected);
    let l = land(&s.case(&s.mean_sample()), &cond);
    for (name, x) in [("vi", l.vi), ("ti", l.ti), ("h2", l.h2), ("v2", l.v2)] {
        if !x.is_finite() {
            return Err(format!("mean case {name} = {x}"));
        }
    }
    let run = simulate(s, &cond, &RunPlan::new(300, 7, design), &[3.0, 3.5]);
    run.check_finite().map_err(|e| e.to_string())?;
    let summary = serde_json::to_value(run.summary(temperature_k)).expect("serialises");
    let mut bad = Vec::new();
    non_finite_paths(&summary, "summary", &mut bad);
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!("not finite: {bad:?}"))
    }
}

/// Numbers a fuzzer should try: ordinary ones, huge and tiny ones, negative ones.
fn wild_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        -1e4..1e4f64,
        -1e300..1e300f64,
        Just(0.0),
        Just(-0.0),
        Just(1e-300),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
    ]
}

fn var() -> impl Strategy<Value = Var> {
    (0..Var::ALL.len()).prop_map(|i| Var::ALL[i])
}

fn field() -> impl Strategy<Value = Field> {
    (0..Field::ALL.len()).prop_map(|i| Field::ALL[i])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `--set VAR.FIELD=VALUE`, one or two of them, on the default scenario (and a
    /// preset's σ), as the command line applies them.
    #[test]
    fn any_set_override_is_refused_or_runs_finite(
        sets in prop::collection::vec((var(), field(), wild_number()), 1..=2),
        temperature_k in 150.0..=400.0f64,
        lhs in any::<bool>(),
    ) {
        let mut s = Dataset::embedded().expect("embedded").scenario;
        let before = s.clone();
        let overrides: Vec<Override> = sets
            .iter()
            .map(|&(var, field, value)| Override { var, field, value })
            .collect();
        match s.apply_all(&overrides) {
            Err((o, e)) => {
                // Refused in words, the scenario as valid as before.
                prop_assert!(!e.to_string().is_empty(), "{o}");
                prop_assert!(s.check().is_ok());
                // And left as it was before the refused override: the overrides ahead
                // of it applied (each on a copy, kept only if taken), nothing of it.
                let mut expected = before.clone();
                let mut refused_one = None;
                for x in &overrides {
                    let mut next = expected.clone();
                    if next.apply(x).is_err() {
                        refused_one = Some(*x);
                        break;
                    }
                    expected = next;
                }
                prop_assert_eq!(refused_one, Some(o), "the first override refused");
                prop_assert_eq!(&s, &expected, "refused {} changed the scenario", o);
                if overrides.len() == 1 {
                    prop_assert_eq!(&s, &before, "refused {} changed the scenario", o);
                }
            }
            Ok(()) => {
                prop_assert!(s.check().is_ok(), "accepted {overrides:?} but {:?}", s.check());
                let design = if lhs { SamplingDesign::Lhs } else { SamplingDesign::Random };
                let r = run_is_finite(&s, temperature_k, design);
                prop_assert!(r.is_ok(), "{overrides:?} at {temperature_k} K: {r:?}");
            }
        }
    }

    /// One number of `variables.json` changed: the loader refuses it with one line
    /// naming the file, or the scenario it gives runs finite.
    #[test]
    fn any_variables_json_value_is_refused_or_runs_finite(
        pick in any::<prop::sample::Index>(),
        value in wild_number(),
        temperature_k in 150.0..=400.0f64,
    ) {
        let mut doc: Value = serde_json::from_str(EMBEDDED_VARIABLES).expect("embedded JSON");
        // Every numeric leaf: the temperature model and each variable's parameters.
        let mut leaves: Vec<Vec<String>> = Vec::new();
        for key in ["thrust_per_k", "burn_time_per_k"] {
            leaves.push(vec!["temperature_model".into(), key.into()]);
        }
        for (var, params) in doc["variables"].as_object().expect("variables") {
            for (k, x) in params.as_object().expect("variable") {
                if x.is_number() {
                    leaves.push(vec!["variables".into(), var.clone(), k.clone()]);
                }
            }
        }
        let leaf = pick.get(&leaves).clone();
        let mut slot = &mut doc;
        for k in &leaf {
            slot = &mut slot[k.as_str()];
        }
        // JSON has no NaN or infinity: serde_json writes f64::MAX as a number.
        *slot = serde_json::json!(value);
        let text = serde_json::to_string_pretty(&doc).expect("JSON");
        match Variables::from_json(&text, "variables.json") {
            Err(e) => {
                let e = e.to_string();
                prop_assert!(e.starts_with("variables.json:"), "{e}");
                prop_assert_eq!(e.lines().count(), 1, "{}", e);
            }
            Ok(vars) => match vars.checked_scenario(&REPORT) {
                Err(e) => prop_assert!(e.to_string().starts_with("variables.json:"), "{e}"),
                Ok(s) => {
                    prop_assert!(s.check().is_ok(), "{leaf:?} = {value}: {:?}", s.check());
                    let r = run_is_finite(&s, temperature_k, SamplingDesign::Random);
                    prop_assert!(r.is_ok(), "{leaf:?} = {value} at {temperature_k} K: {r:?}");
                }
            },
        }
    }
}

/// The ends of every variable's range, together, at the ends of the temperature range:
/// the model still answers with finite numbers.
#[test]
fn every_variable_at_the_ends_of_its_range_lands_finite() {
    let s = Dataset::embedded().expect("embedded").scenario;
    // 2^14 corners is too many; each variable alone at each end, the rest at a corner.
    for corner in [0.0, 1.0] {
        for v in Var::ALL {
            for end in [0.0, 1.0] {
                let mut sample = s.mean_sample();
                for w in Var::ALL {
                    let r = w.range();
                    let at = if w == v { end } else { corner };
                    sample.0[w.index()] = r.lo + at * (r.hi - r.lo);
                }
                for t in [150.0, 400.0] {
                    let cond = Conditions::new(t, &s.temperature_model, SlopeForm::Corrected);
                    let l = land(&s.case(&sample), &cond);
                    assert!(
                        [l.h0, l.h1, l.h2, l.h3, l.v0, l.v2, l.v3, l.ti, l.vi]
                            .iter()
                            .all(|x| x.is_finite()),
                        "{v:?} at {end}, others at {corner}, {t} K: {l:?}"
                    );
                }
            }
        }
    }
}
