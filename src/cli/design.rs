//! `retrorig design`: the main job — catalogue in, certified chart out. Solve the
//! tables, search every row's rig (splitting rows nothing passes whole), confirm each
//! chosen rig on random numbers the search never saw, and write the chart exactly as
//! `chart` does (PDF, CSV, validation.json, from the confirmations) plus `design.json`.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::chart::{
    load_layout, progress_bar, strict_gate, validation_plan, write_chart, ChartJobArgs,
};
use super::Failure;
use retrorig::chart::export::Exporter;
use retrorig::design::output::{assemble, DesignJson};
use retrorig::design::result::DesignReport;
use retrorig::design::run::{design, Budget};
use retrorig::validate::Verdict;
use retrorig::wording::{self, MassRange};

#[derive(Args, Debug)]
pub(crate) struct DesignArgs {
    // --cases are the confirmation's (the search's budget follows them); the search
    // draws from a stream independent of --seed's.
    #[command(flatten)]
    pub(crate) job: ChartJobArgs,
}

pub(crate) fn run(a: DesignArgs) -> Result<(), Failure> {
    let started = Instant::now();
    let (data, tables) = a.job.source.load()?;
    let layout = load_layout(a.job.templates.as_deref())?;
    let sys = data.catalogue.system();
    let plan = validation_plan(&a.job.mc, a.job.max_cases, &sys.environment.temperatures_k);
    let budget = Budget::for_cases(plan.cases);
    // A setting held for the chart designs every row twice (free, then held).
    let space = &sys.design;
    let passes = if space.probe_length_m.per_row && space.delay_s.per_row {
        1
    } else {
        2
    };
    let bar = progress_bar(
        passes * tables.rigging_rows.len() as u64,
        a.job.quiet,
        "designing solver rows",
    );
    let tick = || bar.inc(1);
    let designed = design(&data, &tables, &plan, budget, &tick);
    bar.finish_and_clear();
    let (chart, record) = assemble(
        &data,
        &tables,
        &plan,
        &budget,
        designed,
        &layout.template_files,
    );
    let json = DesignJson { design: &record };
    let extra: [&dyn Exporter; 1] = [&json];
    let (written, _) = write_chart(&a.job.out, &chart, &layout, &extra)?;
    print_summary(&record, &written, started.elapsed().as_secs_f64());
    strict_gate(a.job.strict, record.totals.failed, record.totals.undecided)
}

fn print_summary(d: &DesignReport, written: &[PathBuf], seconds: f64) {
    for p in written {
        println!("wrote {}", p.display());
    }
    let not_passing: Vec<_> = d
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .collect();
    if !not_passing.is_empty() {
        println!(
            "\nRows that do not pass with any rig of the design space ({}):",
            not_passing.len()
        );
        for r in not_passing {
            let worst = r
                .margins
                .iter()
                .min_by(|a, b| a.margin.total_cmp(&b.margin));
            let at = worst.map_or_else(String::new, |m| {
                format!(
                    ": best P(Vi > {} m/s) = {} at {} K",
                    m.limit_mps,
                    wording::percent_interval(m.fraction, m.ci95),
                    m.worst_temperature_k
                )
            });
            println!(
                "  {}  {}{at}",
                MassRange::row(r.from_kg, r.to_kg).kg(),
                r.verdict.label()
            );
        }
    }
    let t = &d.totals;
    eprintln!(
        "rows {} (solver {}, {} split), passed {}, failed {}, undecided {}; {} changed; {} candidates, {:.1} M search, {:.1} M confirmation and {:.1} M held-setting cases — {seconds:.1} s",
        t.rows,
        t.solver_rows,
        t.solver_rows_split,
        t.passed,
        t.failed,
        t.undecided,
        t.rows_changed,
        t.candidates_tried,
        t.search_cases as f64 / 1e6,
        t.confirmation_cases as f64 / 1e6,
        t.held_setting_cases as f64 / 1e6,
    );
}
