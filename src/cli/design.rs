//! `retrorig design`: the main job — catalogue in, certified chart out. Solve the
//! tables, search every row's rig (splitting rows nothing passes whole), confirm each
//! chosen rig on random numbers the search never saw, and write the chart exactly as
//! `chart` does (PDF, CSV, validation.json, from the confirmations) plus `design.json`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::chart::{
    attach_changes, compare_gate, hold_out, load_layout, previous_chart, print_changes, print_head,
    print_not_passing, progress_bar, strict_gate, write_chart, ChartJobArgs,
};
use super::Failure;
use retrorig::chart::compare::ChartKind;
use retrorig::chart::model::Chart;
use retrorig::data::{DataFiles, DATA_FILE_NAMES};
use retrorig::design::floor::{join_narrow, RowFloor};
use retrorig::design::output::JsonFile;
use retrorig::design::result::{Continuation, DesignReport};
use retrorig::io::publish_set;
use retrorig::job::design::{DesignJob, SuggestedChart};
use retrorig::output::wording;
use retrorig::render::export::{Exporter, JsonValidation, KNOWN_FILES};
use retrorig::render::layout::Layout;
use retrorig::suggest::{words, Change, Role, Suggestions, Trial};
use retrorig::verdict::validate::Verdict;

#[derive(Args, Debug)]
pub(crate) struct DesignArgs {
    // --cases are the confirmation's (the search's budget follows them); the search
    // draws from a stream independent of --seed's.
    #[command(flatten)]
    pub(crate) job: ChartJobArgs,
    /// Where rows cannot pass, try the catalogue changes of system.json's
    /// design.suggest on them, hardware first, smallest first; name the best hardware
    /// change and the best combination, each judged on its whole chart, designed anew;
    /// write suggestions.json, and those charts with their data to OUT/suggested/.
    #[arg(long)]
    pub(crate) suggest: bool,
}

pub(crate) fn run(a: DesignArgs) -> Result<(), Failure> {
    let started = Instant::now();
    // The files too: a suggestion edits the very bytes `data` was read from.
    let (files, data, tables) = a.job.source.load_with_files()?;
    let layout = load_layout(a.job.templates.as_deref())?;
    // Read before anything runs or --out is taken, so that a wrong OLD is refused at
    // once and leaves nothing behind.
    let previous = a
        .job
        .compare
        .as_deref()
        .map(|old| previous_chart(old, ChartKind::Designed))
        .transpose()?;
    let _held = hold_out(&a.job.out)?;
    let sys = data.catalogue.system();
    let cases = a.job.mc.cases(a.job.max_cases, a.job.estimator.into());
    let job = DesignJob::new(&data, &tables, &cases, &layout.template_files);
    // A budget of settings designs every row twice (free, then within the first
    // budget's values); the larger budgets redesign only the rows not passing.
    let space = &sys.design;
    let passes = if space.probe_length_m.distinct.is_none() && space.delay_s.distinct.is_none() {
        1
    } else {
        2
    };
    // One tick per segment designed: the solver's rows, narrow ones joined.
    let segments = join_narrow(&tables.rigging_rows, &RowFloor::of(sys))
        .0
        .len() as u64;
    let bar = progress_bar(passes * segments, a.job.quiet, "designing solver rows");
    let tick = || bar.inc(1);
    // Given the chart it replaces, the design keeps what passed there where it can.
    let old_rows = previous.as_ref().map(|p| p.rows());
    let designed = job.design(old_rows.as_deref(), &tick);
    let kept = designed.kept.clone();
    let reasons = designed.loss_reasons();
    let continued = continued_rows(&designed);
    bar.finish_and_clear();
    let suggestions = a.suggest.then(|| {
        // Each trial shows on a transient progress line (a terminal only); the list of
        // every trial is printed once, after, with the suggestion.
        let spinner = progress_spinner(a.job.quiet);
        let report = |t: &Trial| spinner.set_message(format!("suggest: {}", trial_words(t)));
        let found = job.suggest(&files, &designed, &report);
        spinner.finish_and_clear();
        found
    });
    let (mut chart, record) = job.chart(designed);
    if let Some(previous) = &previous {
        attach_changes(&mut chart, previous, &reasons)?;
    }
    let json = JsonFile {
        name: "design.json",
        value: &record,
    };
    // Each answer judged on its whole chart, against this chart as its validation.json
    // records it: suggestions.json carries their figures.
    let (suggestions, answers) = judged(&a, suggestions, &files, &job, &chart)?;
    let (written, _) = match &suggestions {
        Some(s) => {
            let sj = JsonFile {
                name: "suggestions.json",
                value: s,
            };
            write_chart(&a.job.out, &chart, &layout, &[&json, &sj])?
        }
        None => write_chart(&a.job.out, &chart, &layout, &[&json])?,
    };
    print_summary(
        &record,
        &chart,
        &written,
        started.elapsed().as_secs_f64(),
        a.job.quiet,
        a.job.explain,
    );
    print_continued(&continued, a.job.explain);
    if !kept.is_empty() {
        outln!("\nPassing rigs of the chart it replaces, tried again where this design's rows did not pass their weights:");
        for k in &kept {
            outln!(
                "  {}–{} kg: {}",
                wording::mass(k.from_kg),
                wording::mass(k.to_kg),
                k.outcome
            );
        }
    }
    // A suggested chart of an earlier run describes another chart: it goes.
    remove_suggested(&a.job.out.join("suggested"))?;
    if let Some(s) = &suggestions {
        write_suggestion(&a, s, answers, &layout)?;
    }
    strict_gate(a.job.strict, record.totals.failed, record.totals.undecided)?;
    compare_gate(&chart)
}

/// A row of the design whose test was continued past the run's cap: its loads,
/// `6,924–7,074 kg`, and what the continuation found.
struct ContinuedRow {
    range: String,
    continued: Continuation,
}

/// Each row of `designed` whose test was continued past the run's cap.
fn continued_rows(designed: &retrorig::design::run::Designed) -> Vec<ContinuedRow> {
    designed
        .rows
        .iter()
        .filter_map(|r| {
            Some(ContinuedRow {
                range: format!(
                    "{}–{} kg",
                    wording::mass(r.design.from_kg),
                    wording::mass(r.design.to_kg)
                ),
                continued: *r.design.continued()?,
            })
        })
        .collect()
}

/// The most continued rows the default summary names on its one line; more are
/// counted by verdict there and named under `--explain`.
const CONTINUED_NAMED: usize = 3;

/// What the continuation of rows UNDECIDED at the run's cap found, with the cases
/// each took: one line by default (so the summary stays within a terminal's page),
/// a line a row with `explain`.
fn print_continued(rows: &[ContinuedRow], explain: bool) {
    let Some(cap) = rows.iter().map(|r| r.continued.cap).max() else {
        return;
    };
    let head = format!(
        "Rows UNDECIDED at the run's cap, their tests continued on their own streams (at most {} cases a judgement)",
        wording::count(cap)
    );
    let entry = |r: &ContinuedRow| {
        format!(
            "{}: {} after {} cases",
            r.range,
            r.continued.to.label(),
            wording::count(r.continued.cases)
        )
    };
    if explain {
        outln!("\n{head}:");
        for r in rows {
            outln!("  {}", entry(r));
        }
    } else if rows.len() <= CONTINUED_NAMED {
        let named: Vec<String> = rows.iter().map(entry).collect();
        outln!("\n{head}: {}", named.join("; "));
    } else {
        let count = |v: Verdict| rows.iter().filter(|r| r.continued.to == v).count();
        outln!(
            "\n{head}: {} rows, {} now PASS, {} FAIL, {} still UNDECIDED (each row and its cases: --explain or the chart's design page)",
            rows.len(),
            count(Verdict::Pass),
            count(Verdict::Fail),
            count(Verdict::Undecided)
        );
    }
}

/// Remove the suggested charts an earlier `--suggest` wrote in `dir` (`OUT/suggested`),
/// and their data: the hardware change's and the combination's
/// ([`Role::dir`](retrorig::suggest::Role::dir)), and the one chart an earlier version
/// wrote in `dir` itself. Each set is withdrawn as the publishing path does it
/// (manifest first, then only the names this tool writes there), and the directories
/// when they are left empty; a directory without a manifest is not ours and is left
/// alone.
fn remove_suggested(dir: &std::path::Path) -> Result<(), Failure> {
    use retrorig::io::{withdraw_set, MANIFEST};
    let charts: Vec<PathBuf> = std::iter::once(dir.to_path_buf())
        .chain(
            [Role::Hardware, Role::Combination]
                .iter()
                .filter_map(|r| r.dir().strip_prefix("suggested/"))
                .map(|d| dir.join(d)),
        )
        .collect();
    for chart in &charts {
        let data = chart.join("data");
        for (d, known) in [
            (chart.as_path(), &KNOWN_FILES[..]),
            (data.as_path(), &DATA_FILE_NAMES[..]),
        ] {
            if d.join(MANIFEST).is_file() {
                withdraw_set(d, known).map_err(|e| {
                    Failure::io(format!("cannot remove the earlier suggestion: {e}"))
                })?;
            }
        }
    }
    // Left only when something of the user's is in them; the inner ones first.
    for chart in charts.iter().rev() {
        let _ = std::fs::remove_dir(chart.join("data"));
        let _ = std::fs::remove_dir(chart);
    }
    Ok(())
}

/// "add a 5 kN primary motor: 3 of 12 rows pass (40 kg not passing)".
fn trial_words(t: &Trial) -> String {
    match &t.refused {
        Some(why) => format!("{}: not possible ({why})", t.words),
        None if t.certifies() => format!("{}: every row passes", t.words),
        None => format!(
            "{}: {} of {} rows pass ({} kg not passing)",
            t.words,
            t.passed,
            t.rows,
            wording::mass(t.kg_not_passing)
        ),
    }
}

/// The "what it would take" table: a row per failing row, a column per kind, each
/// cell the smallest change of the kind tried that freed the row ("—": none did).
fn print_table(s: &Suggestions) {
    let Some(first) = s.table.first() else {
        return;
    };
    let mut cells: Vec<Vec<String>> = vec![std::iter::once("row".to_string())
        .chain(first.kinds.iter().map(|k| k.kind.heading().to_string()))
        .collect()];
    for r in &s.table {
        cells.push(
            std::iter::once(format!(
                "{}–{} kg",
                wording::mass(r.from_kg),
                wording::mass(r.to_kg)
            ))
            .chain(
                r.kinds
                    .iter()
                    .map(|k| k.change.map_or_else(|| "—".to_string(), |c| c.short())),
            )
            .collect(),
        );
    }
    outln!("\nWhat it would take: per row, the smallest change of each kind tried that freed it (— none did):");
    print_columns(&cells);
}

/// `cells` as left-aligned columns two spaces apart, each line indented by two.
fn print_columns(cells: &[Vec<String>]) {
    let width = |j: usize| {
        cells
            .iter()
            .map(|r| r.get(j).map_or(0, |c| c.chars().count()))
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..cells.first().map_or(0, Vec::len)).map(width).collect();
    for r in cells {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(c, &w)| format!("{c}{}", " ".repeat(w - c.chars().count())))
            .collect();
        outln!("  {}", line.join("  ").trim_end());
    }
}

/// Kind by kind, how far its changes got alone: sizes tried, the largest and the
/// closest with the kg each left, the rows freed, and whether it certifies them all.
fn print_reach(s: &Suggestions) {
    if s.kinds.is_empty() {
        return;
    }
    let base: f64 = s.not_passing.iter().map(|u| u.to_kg - u.from_kg).sum();
    let rows = s.not_passing.len();
    let at = |c: Option<retrorig::suggest::Change>, kg: f64| {
        c.map_or_else(
            || "—".to_string(),
            |c| format!("{} ({} kg)", c.short(), wording::mass(kg)),
        )
    };
    let mut cells: Vec<Vec<String>> = vec![[
        "kind",
        "tried",
        "largest (kg left)",
        "closest (kg left)",
        "rows freed",
        "certifies all",
    ]
    .map(String::from)
    .to_vec()];
    for k in &s.kinds {
        cells.push(vec![
            k.kind.heading().to_string(),
            if k.refused > 0 {
                format!("{} ({} not possible)", k.tried, k.refused)
            } else {
                k.tried.to_string()
            },
            at(k.largest, k.largest_kg_left),
            at(k.closest, k.closest_kg_left),
            format!("{} of {rows}", k.rows_freed),
            k.certifies.map_or_else(|| "no".to_string(), |c| c.short()),
        ]);
    }
    outln!(
        "\nKind by kind, alone ({} kg not passing as the data are):",
        wording::mass(base)
    );
    print_columns(&cells);
}

/// A transient line saying what `--suggest` is trying: hidden with `quiet` or when
/// stderr is not a terminal, cleared when done.
fn progress_spinner(quiet: bool) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let spinner = indicatif::ProgressBar::new_spinner();
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    spinner
}

/// Judge each answer of `suggestions` (when `--suggest` ran) on its whole chart: the
/// changed catalogue designed anew over the whole range, keeping the passing rigs of
/// `chart` (the current chart, read back from its validation.json as a later `design
/// --compare` would read it) where they still pass, and compared with it; the
/// answers' figures go into the suggestions, their charts (with the comparison
/// attached) are returned to be written.
fn judged(
    a: &DesignArgs,
    suggestions: Option<Suggestions>,
    files: &DataFiles,
    job: &DesignJob<'_>,
    chart: &Chart,
) -> Result<(Option<Suggestions>, Vec<SuggestedChart>), Failure> {
    let Some(mut s) = suggestions else {
        return Ok((None, Vec::new()));
    };
    let to_design: Vec<(Role, Vec<Change>)> = s
        .to_design()
        .into_iter()
        .map(|(r, c)| (r, c.to_vec()))
        .collect();
    if to_design.is_empty() {
        return Ok((Some(s), Vec::new()));
    }
    // The current chart as its validation.json will record it: the rows a regenerating
    // `design --compare OUT/validation.json` starts from, and what it compares with.
    let text = JsonValidation
        .render(chart)
        .map_err(|e| Failure::usage(e.to_string()))?;
    let current = retrorig::chart::compare::Previous::parse(
        &String::from_utf8_lossy(&text),
        "validation.json",
        true,
    )
    .map_err(|e| Failure::usage(format!("--suggest: {e}")))?;
    let rows = current.rows();
    // About one tick per segment, twice over (the changed catalogue's rows are not
    // solved yet: the current ones stand in).
    let segments = join_narrow(
        &job.tables.rigging_rows,
        &RowFloor::of(job.data.catalogue.system()),
    )
    .0
    .len() as u64;
    let mut charts = Vec::new();
    for (role, changes) in to_design {
        let what = format!("designing {} chart", role.whose());
        let bar = progress_bar(2 * segments, a.job.quiet, &what);
        let tick = || bar.inc(1);
        let mut sugg = job
            .suggested(&changes, role, files, &rows, &tick)
            .map_err(|e| Failure::usage(format!("--suggest: {}: {e}", words(&changes))))?;
        bar.finish_and_clear();
        // Its comparison with the current chart, with the design's reasons for the
        // weights lost: what `design --compare` of its data attaches.
        attach_changes(&mut sugg.chart, &current, &sugg.reasons)?;
        s.judge(role, sugg.whole.clone());
        charts.push(sugg);
    }
    Ok((Some(s), charts))
}

/// Print what `--suggest` found — the best hardware change and the best combination,
/// each with its whole chart's figure — and write their charts, each with its data, to
/// OUT/suggested/ ([`Role::dir`]), with the command that regenerates each.
fn write_suggestion(
    a: &DesignArgs,
    s: &Suggestions,
    charts: Vec<SuggestedChart>,
    layout: &Layout,
) -> Result<(), Failure> {
    // What --suggest finds is printed; with --quiet, not the files it wrote.
    let say = |line: String| outln!("{line}");
    let wrote = |line: String| {
        if !a.job.quiet {
            outln!("{line}");
        }
    };
    if s.not_passing.is_empty() {
        say("\nEvery row passes: no catalogue change to suggest.".into());
        return Ok(());
    }
    print_found(s, a.job.explain);
    for sugg in charts {
        let SuggestedChart {
            role,
            files: changed,
            seed,
            chart,
            record,
            ..
        } = sugg;
        let dir = a.job.out.join(role.dir());
        // The data first, as one set with its own manifest: a run killed between the
        // two leaves a chart whose recorded data hashes differ from the data beside
        // it, which every reader of the chart refuses.
        let data_dir = dir.join("data");
        let data_files: Vec<(&str, &[u8])> = changed.iter().collect();
        publish_set(&data_dir, &data_files, &DATA_FILE_NAMES)?;
        let json = JsonFile {
            name: "design.json",
            value: &record,
        };
        let (written, _) = write_chart(&dir, &chart, layout, &[&json])?;
        let whose = role.whose();
        if a.job.explain {
            wrote(format!(
                "wrote {}/ ({whose} changed data files)",
                data_dir.display()
            ));
            for p in written {
                wrote(format!("wrote {}", p.display()));
            }
        } else {
            wrote(format!(
                "wrote {}/ ({whose} chart and changed data, NOT FOR RIGGING)",
                dir.display()
            ));
        }
        say(format!(
            "Regenerate {whose} chart with: retrorig design --data {} --seed {seed}{} --compare {} --out {}",
            data_dir.display(),
            run_flags(a),
            a.job.out.join("validation.json").display(),
            dir.join("regenerated").display()
        ));
    }
    Ok(())
}

/// The flags of this run a regenerating `design` repeats: the cases, the case cap,
/// the lightest load and the templates where given, the sampling design and the
/// estimator where not the default (each changes the chart's bytes).
fn run_flags(a: &DesignArgs) -> String {
    use clap::ValueEnum;
    let mut f = String::new();
    let name = |v: Option<clap::builder::PossibleValue>| {
        v.map_or_else(String::new, |v| v.get_name().to_string())
    };
    if a.job.mc.sampling != super::Sampling::Random {
        f.push_str(&format!(
            " --sampling {}",
            name(a.job.mc.sampling.to_possible_value())
        ));
    }
    if a.job.estimator != super::chart::EstimatorArg::Tail {
        f.push_str(&format!(
            " --estimator {}",
            name(a.job.estimator.to_possible_value())
        ));
    }
    if let Some(t) = &a.job.templates {
        f.push_str(&format!(" --templates {}", t.display()));
    }
    if let Some(c) = a.job.mc.cases {
        f.push_str(&format!(" --cases {c}"));
    }
    if let Some(c) = a.job.max_cases {
        f.push_str(&format!(" --max-cases {c}"));
    }
    if let Some(m) = a.job.source.min_mass {
        f.push_str(&format!(" --min-mass {m}"));
    }
    f
}

/// The most weight ranges a line of the short answer names (the rest: `--explain`,
/// suggestions.json).
const RANGES_SHOWN: usize = 3;

/// What `--suggest` found, the answer first: the best single hardware change and the
/// best combination, each with its whole chart's figure (the screening's only where
/// the two disagree, and then the whole chart's is the one that counts); with
/// `explain` every weight changed, every trial and both tables, else where they are.
fn print_found(s: &Suggestions, explain: bool) {
    let say = |line: String| outln!("{line}");
    say(format!(
        "\nSuggestions for the {} row(s) that do not pass ({} kg), each judged on its whole chart, designed anew over the whole range:",
        s.not_passing.len(),
        wording::mass(s.kg_not_passing())
    ));
    match &s.hardware {
        Some(h) => {
            say(format!("Best hardware change: {}", h.words));
            print_answer(h, explain);
        }
        None => say(no_hardware(s)),
    }
    match &s.combination {
        Some(c) if s.combination_is_hardware() => say(if c.screening.certifies {
            "Best combination: the hardware change alone (above); no other change is needed on the failing loads.".into()
        } else {
            "Best combination: none of the list certified the failing loads; the nearest tried is the hardware change alone (above).".into()
        }),
        Some(c) => {
            let alone = if c.changes.len() == 1 { " alone" } else { "" };
            let nearest = if c.screening.certifies {
                ""
            } else {
                " (no change or combination tried certified the failing loads: the nearest)"
            };
            say(format!("Best combination: {}{alone}{nearest}", c.words));
            print_answer(c, explain);
        }
        None => say(
            "Best combination: no change or combination of the list freed any failing load.".into(),
        ),
    }
    if explain {
        say(format!(
            "\nChanges tried for the {} row(s) that do not pass (each designed over their loads and confirmed on random numbers of its own):",
            s.not_passing.len()
        ));
        for t in &s.trials {
            let class = t
                .changes
                .iter()
                .map(|c| c.kind.class().words())
                .collect::<Vec<_>>()
                .join(" + ");
            say(format!("  [{class}] {}", trial_words(t)));
        }
        print_table(s);
        print_reach(s);
    } else {
        say(format!(
            "({} trial(s) on the failing loads behind them, every weight changed, and what each bound of the design space would take: suggestions.json, or --explain.)",
            s.trials.len()
        ));
    }
}

/// The one line saying why there is no hardware answer: no hardware kind listed, or
/// none of its sizes freed any failing load.
fn no_hardware(s: &Suggestions) -> String {
    use retrorig::data::design_space::ChangeClass;
    let hardware: Vec<_> = s
        .kinds
        .iter()
        .filter(|k| k.kind.class() == ChangeClass::Hardware)
        .collect();
    if hardware.is_empty() {
        "Best hardware change: none listed (design.suggest adds no motor or canopy).".into()
    } else {
        format!(
            "Best hardware change: none — no added motor or canopy of the {} size(s) tried freed any failing load.",
            hardware.iter().map(|k| k.tried).sum::<usize>()
        )
    }
}

/// An answer's whole chart in three lines: its rows and the kg not passing before →
/// after, then the weights lost and those gained (kg and lb ranges; with `explain`
/// every range, with its verdicts and reason, else the first few).
fn print_answer(a: &retrorig::suggest::Answer, explain: bool) {
    let Some(c) = &a.chart else {
        return;
    };
    let screening = if !a.disagrees() {
        String::new()
    } else if a.screening.certifies {
        " — the screening on the failing loads alone certified them; the whole chart is the figure"
            .to_string()
    } else {
        format!(
            " — the screening on the failing loads alone left {} kg; the whole chart is the figure",
            wording::mass(a.screening.kg_not_passing)
        )
    };
    outln!(
        "  its whole chart: {} of {} rows pass; {} → {} kg not passing{screening}",
        c.passed,
        c.rows,
        wording::mass(c.kg_not_passing_before),
        wording::mass(c.kg_not_passing_after)
    );
    print_weights("lost (PASS → not PASS)", c.kg_lost, &c.lost, explain);
    print_weights("gained (not PASS → PASS)", c.kg_gained, &c.gained, explain);
}

/// One line of weights lost or gained: the kg and the ranges (with `explain` a line
/// per range, with its verdicts and, for a loss, why).
fn print_weights(what: &str, kg: f64, ranges: &[retrorig::suggest::WeightChange], explain: bool) {
    if ranges.is_empty() {
        outln!("  weights {what}: none");
        return;
    }
    let range =
        |w: &retrorig::suggest::WeightChange| format!("{} ({})", w.range.kg(), w.range.lb());
    if explain {
        outln!("  weights {what}: {} kg", wording::mass(kg));
        for w in ranges {
            let why = w
                .reason
                .as_ref()
                .map_or_else(String::new, |r| format!("; {r}"));
            outln!(
                "    {}: {} → {}{why}",
                range(w),
                w.verdicts.0.label(),
                w.verdicts.1.label()
            );
        }
        return;
    }
    let shown: Vec<String> = ranges.iter().take(RANGES_SHOWN).map(range).collect();
    let more = match ranges.len().saturating_sub(RANGES_SHOWN) {
        0 => String::new(),
        n => format!(" and {n} more range(s)"),
    };
    outln!(
        "  weights {what}: {} kg — {}{more}",
        wording::mass(kg),
        shown.join(", ")
    );
}

/// What `design` prints: by default a screen — the files written, the chart's promise
/// in one sentence, the rows and kilograms passing, one line per row not to rig and
/// the settings budget table; with `explain` the claim's method and every row's
/// diagnosis too.
fn print_summary(
    d: &DesignReport,
    chart: &Chart,
    written: &[PathBuf],
    seconds: f64,
    quiet: bool,
    explain: bool,
) {
    if !quiet {
        print_head(chart, written, explain);
    }
    print_changes(chart, explain);
    let heading = "Do not rig: no rig of the design space passes every load of these rows";
    let detail = |i: usize| -> Vec<String> {
        if !explain {
            return Vec::new();
        }
        {
            d.rows
                .get(i)
                .and_then(|r| r.held_back.as_ref())
                .map_or_else(Vec::new, |h| {
                    let mut lines = vec!["Held back by:".to_string()];
                    lines.extend(h.bounds_words().iter().map(|b| format!("  - {b}")));
                    lines.push(format!("Fails: {}", h.failure.words()));
                    let balance = h.balance_words();
                    if !balance.is_empty() {
                        lines.push(format!("Braking: {balance}"));
                    }
                    let mut families = h.families_words().into_iter();
                    if let Some(lead) = families.next() {
                        lines.push(format!("Families: {lead}"));
                        lines.extend(families.map(|f| format!("  - {f}")));
                    }
                    lines
                })
        }
    };
    print_not_passing(chart, heading, &detail, !explain);
    if quiet {
        return;
    }
    outln!(
        "\nField settings by budget (* the chart's): rows passing the search's test, then their confirmation; kg not passing"
    );
    for b in &d.tradeoff {
        outln!(
            "{} {:<34} search {:>3} of {:>3}, {:>6} kg; confirmed {:>3}, {:>6} kg; probes {}, delays {}",
            if b.chosen { "*" } else { " " },
            b.words(),
            b.rows_passing,
            b.rows,
            wording::mass(b.kg_not_passing),
            b.rows_confirmed,
            wording::mass(b.kg_not_confirmed),
            b.probe_lengths_used,
            b.delays_used
        );
    }
    let t = &d.totals;
    errln!(
        "rows {} (solver {}, {} split), passed {}, failed {}, undecided {}; {} changed; {} candidates, {:.1} M search, {:.1} M confirmation and {:.1} M other budgets' cases — {seconds:.1} s",
        t.rows,
        t.solver_rows,
        t.solver_rows_split,
        t.passed,
        t.failed,
        t.undecided,
        t.rows_changed,
        wording::count(t.candidates_tried as u64),
        t.search_cases as f64 / 1e6,
        t.confirmation_cases as f64 / 1e6,
        t.exploration_cases as f64 / 1e6,
    );
}
