//! `design --suggest`: the answers a maker reads — the best single hardware change and
//! the best combination — each judged on its whole chart, designed anew over the whole
//! range; the trials behind them; and the charts it publishes. Each test designs a
//! narrow mass range of the default catalogue (a test data directory whose
//! `system.json` is edited), with few cases, so that it runs in seconds.

use std::fs;
use std::path::Path;

use retrorig::output::wording::mass;
use serde_json::Value;

mod common;

/// A copy of the default data for the lightest loads, 900–1100 kg, where the report's
/// catalogue leaves a row that no rig of the design space passes, with `suggest` as
/// the catalogue changes to try.
fn light_data(suggest: Value) -> tempfile::TempDir {
    common::light_data_with(|s| {
        s["min_mass_kg"] = 900.into();
        s["max_mass_kg"] = 1100.into();
        s["design"]["suggest"] = suggest;
        // The report's criterion, under which these light rows' numbers were found
        // (the tests are of the suggestion's mechanics, not of which criterion frees a
        // row).
        s["acceptance"]["loads"] = "uniform".into();
    })
}

/// `retrorig design --suggest` on `data` into `out` with `cases`, seed 11, and
/// `extra`.
fn run_suggest(data: &Path, out: &Path, cases: &str, extra: &[&str]) -> std::process::Output {
    common::on_data(
        "design",
        data,
        out,
        &[&["--cases", cases, "--seed", "11", "--suggest"], extra].concat(),
    )
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .expect("json")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// The kilograms of a chart's rows that do not pass, from its validation.json.
fn kg_not_passing(chart: &Value) -> f64 {
    chart["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .filter(|r| r["verdict"] != "pass")
        .map(|r| num(&r["to_kg"]) - num(&r["from_kg"]))
        .sum()
}

/// The verdict of the row of `chart` holding `kg`.
fn verdict_at(chart: &Value, kg: f64) -> String {
    chart["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .find(|r| num(&r["from_kg"]) <= kg && kg < num(&r["to_kg"]))
        .and_then(|r| r["verdict"].as_str())
        .unwrap_or("none")
        .to_string()
}

/// The lines `--suggest` prints after the chart's own summary: from its heading on.
fn suggestion_block(stdout: &str) -> Vec<&str> {
    let lines: Vec<&str> = stdout.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("Suggestions for the "))
        .unwrap_or_else(|| panic!("no suggestion heading:\n{stdout}"));
    lines[at..].to_vec()
}

#[test]
fn suggest_has_nothing_to_do_where_every_row_passes() {
    let dir = common::light_data_with(|s| {
        s["acceptance"]["criteria"][0]["max_fraction"] = 0.25.into();
    });
    let out = tempfile::tempdir().expect("out");
    let o = run_suggest(dir.path(), out.path(), "1000", &["--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.path().join("suggestions.json"));
    assert_eq!(s["not_passing"].as_array().map(Vec::len), Some(0));
    assert_eq!(s["trials"].as_array().map(Vec::len), Some(0));
    assert!(s["hardware"].is_null() && s["combination"].is_null());
    assert!(!out.path().join("suggested").exists());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("no catalogue change to suggest"),
        "{stdout}"
    );
}

/// The trial list of these tests: a specification change listed first and a hardware
/// change after it, each refined by one probe between its grid points. 10 kN is in
/// the catalogue already (refused, and said so); 5 kN gives packs between its 10 kN
/// steps.
fn motor_and_burn() -> Value {
    serde_json::json!([
        { "change": "primary_burn_time", "factor": { "values": [0.9, 0.95] }, "refine": 1 },
        { "change": "add_primary_motor", "thrust_kn": { "values": [5, 10] }, "refine": 1 }
    ])
}

/// Each answer's figure — printed and in suggestions.json — is its whole chart's: the
/// rows and the kilograms not passing of the chart written under OUT/suggested/, and
/// the weights whose verdict differs between that chart and the current one.
#[test]
fn each_answers_figure_is_its_whole_charts() {
    let dir = light_data(motor_and_burn());
    let out = tempfile::tempdir().expect("out");
    let o = run_suggest(dir.path(), out.path(), "20000", &[]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.path().join("suggestions.json"));
    let current = json(&out.path().join("validation.json"));
    let before = kg_not_passing(&current);
    assert!(
        before > 0.0,
        "the light loads leave a row not passing: {stdout}"
    );
    let mut judged = 0;
    for role in ["hardware", "combination"] {
        let a = &s[role];
        if a.is_null() {
            continue;
        }
        let c = &a["chart"];
        let dir_name = c["dir"].as_str().expect("the chart's directory");
        assert!(dir_name.starts_with("suggested/"), "{dir_name}");
        let chart = json(&out.path().join(dir_name).join("validation.json"));
        // The kilograms not passing are those of the chart written, and before, of
        // the current chart.
        let after = kg_not_passing(&chart);
        assert!(
            (num(&c["kg_not_passing_after"]) - after).abs() < 1e-6,
            "{role}: {c}"
        );
        assert!(
            (num(&c["kg_not_passing_before"]) - before).abs() < 1e-6,
            "{role}: {c}"
        );
        let rows = chart["rows"].as_array().expect("rows");
        let pass = rows.iter().filter(|r| r["verdict"] == "pass").count();
        assert_eq!(c["rows"].as_u64(), Some(rows.len() as u64), "{role}");
        assert_eq!(c["passed"].as_u64(), Some(pass as u64), "{role}");
        // What was lost and gained is the difference: before − gained + lost = after.
        let (lost, gained) = (num(&c["kg_lost"]), num(&c["kg_gained"]));
        assert!((before - gained + lost - after).abs() < 1e-6, "{role}: {c}");
        // Each range gained passes in the suggestion's chart and not in the current
        // one, each range lost the other way; in kg and lb.
        for (list, now, then) in [("gained", true, false), ("lost", false, true)] {
            let ranges = c[list].as_array().expect("ranges");
            let sum: f64 = ranges
                .iter()
                .map(|w| num(&w["to_kg"]) - num(&w["from_kg"]))
                .sum();
            assert!((sum - num(&c[&format!("kg_{list}")])).abs() < 1e-6, "{c}");
            for w in ranges {
                let mid = 0.5 * (num(&w["from_kg"]) + num(&w["to_kg"]));
                assert_eq!(verdict_at(&chart, mid) == "pass", now, "{role} {list} {w}");
                assert_eq!(
                    verdict_at(&current, mid) == "pass",
                    then,
                    "{role} {list} {w}"
                );
                assert!(num(&w["from_lb"]) < num(&w["to_lb"]), "{w}");
            }
        }
        // The printed figure is the same, whatever the screening said.
        let printed = format!(
            "its whole chart: {pass} of {} rows pass; {} → {} kg not passing",
            rows.len(),
            mass(before),
            mass(after)
        );
        assert!(
            stdout.contains(&printed),
            "{role}: {printed:?} in\n{stdout}"
        );
        // Where the screening on the failing loads and the whole chart disagree, the
        // line says so and the whole chart's figure stands.
        let certified = a["screening"]["certifies"] == true;
        let says = stdout
            .lines()
            .any(|l| l.contains(&printed) && l.contains("the whole chart is the figure"));
        assert_eq!(says, certified != (after <= 1e-9), "{role}\n{stdout}");
        // Its data and chart are marked not for rigging.
        assert!(chart["not_for_rigging"]
            .as_str()
            .is_some_and(|w| w.contains("not for rigging")));
        let csv =
            fs::read_to_string(out.path().join(dir_name).join("rigging-chart.csv")).expect("csv");
        assert!(
            csv.lines()
                .nth(1)
                .is_some_and(|l| l.starts_with("# NOT FOR RIGGING: a catalogue changed")),
            "{csv}"
        );
        // Confirmed on a stream of its own.
        assert_eq!(chart["provenance"]["seed"].as_u64(), c["seed"].as_u64());
        assert_ne!(c["seed"].as_u64(), Some(11));
        judged += 1;
    }
    // On these data and seed both answers exist (a run that found none would leave
    // the claims above unchecked, and fails here instead).
    assert!(judged >= 1 && !s["hardware"].is_null(), "{stdout}");
    assert!(!s["combination"].is_null(), "{stdout}");
    let hw = &s["hardware"];
    assert_eq!(hw["classes"], serde_json::json!(["hardware"]));
    assert_eq!(hw["changes"].as_array().map(Vec::len), Some(1));
    // The trial it was picked from left the fewest failing kg of the hardware kinds'.
    let trials = s["trials"].as_array().expect("trials");
    let picked = &trials[hw["trial"].as_u64().expect("index") as usize];
    assert_eq!(picked["changes"], hw["changes"]);
    let fewest = trials
        .iter()
        .filter(|t| t["refused"].is_null() && t["changes"].as_array().is_some_and(|c| c.len() == 1))
        .filter(|t| t["changes"][0]["kind"] == "add_primary_motor")
        .map(|t| num(&t["kg_not_passing"]))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(num(&picked["kg_not_passing"]), fewest);
    assert_eq!(num(&hw["screening"]["kg_not_passing"]), fewest);
}

/// Hardware is tried and ranked first, whatever order the data list it in; every size
/// the search made up lies on the grid a maker specifies (0.5 kN, 2 %); the default
/// output is the short answer, and `--explain` holds the trials behind it; the same
/// seed gives the same suggestions.json, and every published chart regenerates from
/// the command printed for it; a later run without `--suggest` removes them.
#[test]
fn hardware_first_on_a_makers_grid_short_answer_first() {
    let dir = light_data(motor_and_burn());
    let tmp = tempfile::tempdir().expect("out");
    let (short, long) = (tmp.path().join("short"), tmp.path().join("long"));
    let o = run_suggest(dir.path(), &short, "20000", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    let s = json(&short.join("suggestions.json"));
    let trials = s["trials"].as_array().expect("trials");
    let kind = |t: &Value| t["changes"][0]["kind"].as_str().unwrap_or("").to_string();
    let single = |t: &Value| t["changes"].as_array().is_some_and(|c| c.len() == 1);
    // The data list the burn time first; the motor, hardware, is tried first.
    let singles: Vec<String> = trials.iter().filter(|t| single(t)).map(kind).collect();
    let first_spec = singles.iter().position(|k| k == "primary_burn_time");
    let last_hw = singles.iter().rposition(|k| k == "add_primary_motor");
    assert!(
        last_hw.is_some() && first_spec.is_some() && last_hw < first_spec,
        "{singles:?}"
    );
    assert_eq!(s["kinds"][0]["kind"], "add_primary_motor");
    assert_eq!(s["table"][0]["kinds"][0]["kind"], "add_primary_motor");
    // Every size tried is the data's own or on the maker's grid.
    let grid = [
        ("add_primary_motor", 0.0, 0.5, vec![5.0, 10.0]),
        ("primary_burn_time", 1.0, 0.02, vec![0.9, 0.95]),
    ];
    let mut made_up = 0;
    for t in trials {
        for c in t["changes"].as_array().expect("changes") {
            let (_, origin, step, own) = grid
                .iter()
                .find(|g| c["kind"] == g.0)
                .expect("a kind of the list");
            let v = num(&c["value"]);
            if own.contains(&v) {
                continue;
            }
            let k = (v - origin) / step;
            assert!((k - k.round()).abs() < 1e-6, "{v} is off the {step} grid");
            made_up += 1;
        }
    }
    // The refinements did probe between the grid points (one each, where a kind's
    // values leave something to refine).
    assert!(made_up > 0, "{trials:?}");
    // Printed at that precision, in a maker's words.
    assert!(
        !stdout.contains(".25 kN") && !stdout.contains(".75 kN"),
        "{stdout}"
    );
    // The short answer: its heading, then per answer a line naming it and three of
    // its whole chart (rows and kg, weights lost, weights gained), the line pointing
    // to the trials, and per chart written the directory and the command that
    // regenerates it: 1 + 2 × 4 + 1 + 2 × 2 = 14 lines at most.
    let block = suggestion_block(&stdout);
    assert!(
        block.len() <= 14,
        "{} lines:\n{}",
        block.len(),
        block.join("\n")
    );
    assert!(block[1].starts_with("Best hardware change: "), "{block:?}");
    assert!(
        block.iter().any(|l| l.starts_with("Best combination: ")),
        "{block:?}"
    );
    // The weights lost come before those gained.
    let lost = block.iter().position(|l| l.contains("weights lost"));
    let gained = block.iter().position(|l| l.contains("weights gained"));
    assert!(lost.is_some() && lost < gained, "{block:?}");
    assert!(!stdout.contains("Changes tried for"), "{stdout}");
    assert!(
        stdout.contains("suggestions.json, or --explain"),
        "{stdout}"
    );
    // --explain: the same answers, then every trial (its class in a maker's words)
    // and both tables.
    let o = run_suggest(dir.path(), &long, "20000", &["--explain", "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let explained = String::from_utf8_lossy(&o.stdout).into_owned();
    let tried = explained.find("\nChanges tried for").expect("the trials");
    assert!(explained.find("Best hardware change: ") < Some(tried));
    for t in trials {
        let words = t["words"].as_str().expect("words");
        assert!(explained.contains(words), "{words}");
    }
    assert!(explained.contains("  [hardware] add a "), "{explained}");
    assert!(explained.contains("  [specification] primary burn time × "));
    assert!(!explained.contains("catalogue addition") && !explained.contains("catalogue property"));
    assert!(explained.contains("What it would take") && explained.contains("Kind by kind"));
    // The same data and seed: the same suggestions, byte for byte.
    assert_eq!(
        fs::read(short.join("suggestions.json")).expect("written"),
        fs::read(long.join("suggestions.json")).expect("written")
    );
    // Each chart published regenerates from the command printed for it: the same
    // bytes (its comparison with the current chart included).
    let regens: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.split_once(" chart with: retrorig ").map(|(_, c)| c))
        .collect();
    let dirs: Vec<&str> = ["hardware", "combination"]
        .iter()
        .filter_map(|r| s[r]["chart"]["dir"].as_str())
        .collect();
    let distinct: std::collections::BTreeSet<&str> = dirs.iter().copied().collect();
    assert_eq!(regens.len(), distinct.len(), "{stdout}");
    for regen in regens {
        let (cmd, own_out) = regen.rsplit_once(" --out ").expect("its own --out");
        let published = Path::new(own_out).parent().expect("the chart's directory");
        assert!(published.starts_with(short.join("suggested")), "{regen}");
        let again = tmp.path().join("again");
        let o = common::retrorig()
            .args(cmd.split_whitespace())
            .arg("--out")
            .arg(&again)
            .arg("--quiet")
            .output()
            .expect("runs");
        // `--compare` exits 1 where the suggestion loses weights the current chart
        // passed, after writing.
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        for name in [
            "validation.json",
            "rigging-chart.csv",
            "design.json",
            "changes.csv",
        ] {
            assert!(
                fs::read(published.join(name)).expect("published")
                    == fs::read(again.join(name)).expect("regenerated"),
                "{name} of {} regenerates",
                published.display()
            );
        }
        fs::remove_dir_all(&again).expect("removed");
    }
    // A later run without --suggest takes the suggestions away with the set they
    // belonged to.
    let o = common::on_data(
        "design",
        dir.path(),
        &short,
        &["--cases", "1000", "--seed", "5", "--quiet"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!short.join("suggestions.json").exists());
    assert!(
        !short.join("suggested").exists(),
        "the earlier suggested charts are removed"
    );
}

/// A suggestion's changed data and chart say they are not the hardware: one added line
/// in its system.json, every page of its PDF; lookup and plan give no rig from it.
#[test]
fn a_suggested_chart_is_not_for_rigging() {
    let dir = light_data(serde_json::json!([
        { "change": "add_primary_motor", "thrust_kn": { "values": [5] }, "refine": 0 }
    ]));
    let out = tempfile::tempdir().expect("out");
    let o = run_suggest(dir.path(), out.path(), "20000", &["--quiet"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.path().join("suggestions.json"));
    // 5 kN frees some load on these data and seed (else there were no chart to read,
    // and the test fails here rather than pass quietly).
    let sugg = out.path().join(
        s["hardware"]["chart"]["dir"]
            .as_str()
            .unwrap_or_else(|| panic!("no hardware chart: {stdout}")),
    );
    assert_eq!(sugg, out.path().join("suggested/hardware"));
    let csv = fs::read_to_string(sugg.join("data/primary-motors.csv")).expect("data written");
    assert!(csv.lines().any(|l| l.starts_with("P-5-added,5,")), "{csv}");
    let sys_before = fs::read_to_string(dir.path().join("system.json")).expect("data");
    let sys_after = fs::read_to_string(sugg.join("data/system.json")).expect("data written");
    let added: Vec<&str> = sys_after
        .lines()
        .filter(|l| !sys_before.lines().any(|b| b == *l))
        .collect();
    assert!(
        added.iter().any(|l| l.trim_start().starts_with(
            "\"not_for_rigging\": \"a catalogue changed by retrorig design --suggest (add a 5 kN primary motor)"
        )),
        "{added:?}"
    );
    let pdf = common::pdftotext(&sugg.join("rigging-chart.pdf"));
    let pages = pdf.split('\u{c}').filter(|p| !p.trim().is_empty()).count();
    assert!(pages > 1, "{pages}");
    assert_eq!(
        pdf.matches("NOT FOR RIGGING — study only").count(),
        pages,
        "{pdf}"
    );
    let (chart_file, data_dir) = (sugg.join("validation.json"), sugg.join("data"));
    for args in [
        vec!["lookup", "1000", "kg"],
        vec![
            "plan",
            "1000",
            "kg",
            "--elevation",
            "0",
            "--temperature",
            "288",
            "--wind",
            "0..3",
        ],
    ] {
        let o = common::retrorig()
            .args(&args)
            .arg("--chart")
            .arg(&chart_file)
            .arg("--data")
            .arg(&data_dir)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("not for rigging") && o.stdout.is_empty(),
            "{args:?}: {err}"
        );
    }
    // The chart of the data as they are has no such mark.
    let main_csv = fs::read_to_string(out.path().join("rigging-chart.csv")).expect("csv");
    assert!(!main_csv.contains("NOT FOR RIGGING"));
}

/// A weight the suggestion's chart loses is named first, with the design's own reason
/// for it, in suggestions.json as in the chart's changes.csv. On 2,650–4,300 kg of the
/// embedded data (seed 5, 2,000 cases), an added 5 kN primary frees failing loads and,
/// designed anew, loses weights the current chart passed (the settings budget spends
/// its values elsewhere): the fixture's purpose, which the first assertion checks.
#[test]
fn a_weight_the_suggestion_loses_is_named_first_with_its_reason() {
    let tmp = tempfile::tempdir().expect("tmp");
    let data = common::small_data(tmp.path(), |s| {
        s["max_mass_kg"] = 4300.into();
        s["design"]["suggest"] = serde_json::json!([
            { "change": "add_primary_motor", "thrust_kn": { "values": [5] }, "refine": 0 }
        ]);
    });
    let out = tmp.path().join("out");
    let o = common::on_data(
        "design",
        &data,
        &out,
        &["--cases", "2000", "--seed", "5", "--suggest", "--quiet"],
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.join("suggestions.json"));
    let c = &s["hardware"]["chart"];
    let lost = c["lost"].as_array().expect("lost");
    assert!(!lost.is_empty(), "the fixture loses a weight: {stdout}");
    // Each loss has its reason, the one the chart's own comparison gives it.
    let csv = fs::read_to_string(
        out.join(c["dir"].as_str().expect("dir"))
            .join("changes.csv"),
    )
    .expect("the chart's comparison with the current one");
    for w in lost {
        let why = w["reason"].as_str().expect("a reason");
        let line = csv
            .lines()
            .find(|l| {
                l.starts_with("weight no longer passes,")
                    && l.contains(&format!(",{:.1},", num(&w["from_kg"])))
            })
            .unwrap_or_else(|| panic!("{w} in\n{csv}"));
        assert!(line.ends_with(why), "{line} / {why}");
    }
    // The short answer names the weights lost before those gained, in kg and lb.
    let block = suggestion_block(&stdout);
    let lost_line = block
        .iter()
        .position(|l| l.starts_with("  weights lost"))
        .expect("the weights lost");
    let first = &lost[0];
    let shown = format!(
        "{}–{} kg ({}–{} lb)",
        mass(num(&first["from_kg"])),
        mass(num(&first["to_kg"])),
        mass(num(&first["from_lb"])),
        mass(num(&first["to_lb"]))
    );
    assert!(block[lost_line].contains(&shown), "{shown} in {block:?}");
    assert!(
        block[lost_line + 1].starts_with("  weights gained"),
        "{block:?}"
    );
    // Where the combination is the hardware change and certifies nothing, no line
    // claims it is enough.
    if s["combination"]["screening"]["certifies"] == false {
        assert!(!stdout.contains("no other change is needed"), "{stdout}");
    }
}

#[test]
fn a_row_freed_by_a_design_space_relaxation_is_reported_as_such() {
    // Every level window shut (0 G: the solver's packs only), the solver's cluster
    // only, settings per row: rows the solver's packs cannot pass stay failing, and
    // widening the primary window (a bound of the design space, no new hardware) is
    // the one change listed, bisected from 1.5 G.
    let dir = common::light_data_with(|s| {
        s["design"]["primary"] = serde_json::json!({ "ratio_within_g": 0.0 });
        s["design"]["sustainer"] = serde_json::json!({ "ratio_within_g": 0.0 });
        s["design"]["parachutes"] = serde_json::json!({ "any_in_band": false });
        for k in ["probe_length_m", "delay_s"] {
            if let Some(m) = s["design"][k].as_object_mut() {
                m.remove("distinct");
            }
        }
        s["design"]["suggest"] =
            serde_json::json!([{ "change": "primary_window", "up_to_g": 1.5, "probes": 3 }]);
        // The report's criterion, under which this catalogue's numbers were found: the
        // test is of how a relaxation is reported, not of which criterion frees a row.
        s["acceptance"]["loads"] = "uniform".into();
    });
    let out = tempfile::tempdir().expect("out");
    let o = run_suggest(dir.path(), out.path(), "4000", &["--quiet", "--explain"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = json(&out.path().join("suggestions.json"));
    let rows = s["not_passing"].as_array().expect("rows").len();
    assert!(rows > 0, "the shut windows leave rows failing: {stdout}");
    // No hardware is listed: one line says so, and the combination goes on.
    assert!(s["hardware"].is_null());
    assert!(
        stdout.contains(
            "Best hardware change: none listed (design.suggest adds no motor or canopy)."
        ),
        "{stdout}"
    );
    assert!(stdout.contains("\nBest combination: "), "{stdout}");
    // The relaxation's trials: the largest first, then halvings, each on a stream of
    // its own.
    let trials = s["trials"].as_array().expect("trials");
    assert_eq!(trials[0]["changes"][0]["value"], 1.5);
    let seeds: std::collections::BTreeSet<u64> =
        trials.iter().filter_map(|t| t["seed"].as_u64()).collect();
    assert_eq!(seeds.len(), trials.len(), "one stream per trial");
    assert!(!seeds.contains(&11), "never the chart's stream");
    // On these data and seed it frees a row (the test says so rather than passing
    // quietly when none is freed): the table names the relaxation for that row, and
    // the printed trial says it is one of the design space.
    let freed: Vec<&Value> = s["table"]
        .as_array()
        .expect("table")
        .iter()
        .filter(|r| !r["kinds"][0]["change"].is_null())
        .collect();
    assert!(!freed.is_empty(), "{stdout}");
    for r in &freed {
        assert_eq!(r["kinds"][0]["kind"], "primary_window");
        let size = num(&r["kinds"][0]["change"]["value"]);
        assert!(size > 0.0 && size <= 1.5, "{size}");
        // The size named freed the row in a trial of its own.
        assert!(trials.iter().any(|t| t["changes"][0]["value"] == size
            && t["freed"]
                .as_array()
                .is_some_and(|f| f.iter().any(|x| x == true))));
    }
    assert!(
        stdout.contains("[design space] widen the primary window by 1.5 G"),
        "{stdout}"
    );
    // The combination is the relaxation, judged on its whole chart.
    let c = &s["combination"];
    assert_eq!(c["classes"][0], "design_space");
    let chart = json(
        &out.path()
            .join(c["chart"]["dir"].as_str().expect("a chart"))
            .join("validation.json"),
    );
    assert!((num(&c["chart"]["kg_not_passing_after"]) - kg_not_passing(&chart)).abs() < 1e-6);
}
