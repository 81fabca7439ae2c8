//! The PDF chart parsed back: determinism, pagination (pages filled, headings with
//! their weights), the text of every row in both units, verdict markers that survive
//! grey scale, running headers and footers, the gutter, the rigger's section alone,
//! symbols, embedded fonts.
//!
//! Needs poppler-utils (`pdftotext`, `pdffonts`); the test fails with a clear message
//! when they are missing rather than passing silently.

use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;
use retrorig::chart::model::{
    BandPoint, ChangeKind, ChangeLine, Changes, Chart, ChartRow, Deciding, DesignPage,
    ExceedanceCriterion, ExceedancePoint, FileHash, Provenance, TemperatureBand, Validation,
    Verdict, DO_NOT_RIG, RIG,
};
use retrorig::output::wording::MassRange;
use retrorig::render::layout::{Layout, RowsPerPage};
use retrorig::render::pdf;

mod common;

const ROWS: usize = 70;
const TEMPERATURES: [f64; 5] = [233.0, 250.0, 260.0, 288.0, 311.0];

fn verdict_of(i: usize) -> Verdict {
    if i == 40 {
        Verdict::Undecided
    } else if i % 9 == 4 {
        Verdict::Fail
    } else {
        Verdict::Pass
    }
}

fn row(i: usize) -> ChartRow {
    let from_kg = 1000.0 + 115.0 * i as f64;
    let to_kg = from_kg + 115.0;
    let verdict = verdict_of(i);
    let fraction = match verdict {
        Verdict::Pass => 0.001 + 0.0001 * (i % 7) as f64,
        Verdict::Fail => 0.02 + 0.001 * i as f64,
        Verdict::Undecided => 0.0085,
    };
    let reasons = match verdict {
        Verdict::Pass => Vec::new(),
        Verdict::Fail => vec![format!(
            "P(Vi > 3.5 m/s) = {:.2} % (95 % upper bound {:.2} %) at 233 K exceeds 1 % by {:.2} points",
            fraction * 100.0,
            fraction * 110.0,
            fraction * 110.0 - 1.0
        )],
        Verdict::Undecided => vec![
            "upper bound 1.04 % straddles the 1 % limit at 233 K after 160,000 cases (cap)".into(),
        ],
    };
    let (chutes, big, small) = (3 + i / 20, 1 + i / 12, 2 + i / 25);
    let deciding = Deciding {
        temperature_k: 233.0,
        limit_mps: 3.5,
        max_fraction: 0.01,
        fraction,
        lower: fraction * 0.9,
        upper: fraction * 1.1,
        cases: 2048,
        mean_vi_mps: 2.1 + 0.01 * (i % 13) as f64,
        judged_on: retrorig::data::JudgedOn::UpperBound,
        load_kg: Some(from_kg),
    };
    ChartRow {
        row: i + 1,
        range: MassRange::row(from_kg, to_kg),
        parachute_count: chutes as u32,
        parachute_diameter_m: 9.8,
        parachutes: format!("{chutes} × 9.8 m"),
        // One row has a two-size pack (one line in the default layout).
        primary_thrust_kn: if i == 10 { 250.0 } else { 100.0 * big as f64 },
        primary: if i == 10 {
            "2 × 100 kN + 1 × 50 kN".to_string()
        } else {
            format!("{big} × 100 kN")
        },
        sustainer_thrust_kn: 4.0 * small as f64,
        sustainer: format!("{small} × 4 kN"),
        probe_length_m: 1.5 + 0.05 * (i / 10) as f64,
        delay_s: 0.05,
        instruction: if verdict == Verdict::Pass {
            RIG
        } else {
            DO_NOT_RIG
        }
        .to_string(),
        instead: (verdict != Verdict::Pass)
            .then(|| "refer to the engineering authority".to_string()),
        in_place_of_rig: (verdict != Verdict::Pass)
            .then(|| "DO NOT RIG — refer to the engineering authority".to_string()),
        deciding: Some(deciding),
        deciding_words: deciding.words(verdict),
        verdict,
        reasons,
        notes: Vec::new(),
    }
}

fn bands() -> Vec<TemperatureBand> {
    [5usize, 25, 45, 65]
        .iter()
        .map(|&i| TemperatureBand {
            label: format!(
                "Row {} · {:.0}–{:.0} kg",
                i + 1,
                1000.0 + 115.0 * i as f64,
                1115.0 + 115.0 * i as f64
            ),
            points: TEMPERATURES
                .iter()
                .map(|&t| {
                    let m = 2.0 + (288.0 - t).abs() * 0.01;
                    BandPoint {
                        temperature_k: t,
                        spread: retrorig::montecarlo::stats::Spread {
                            p0: m - 1.6,
                            p2_5: m - 0.9,
                            p25: m - 0.35,
                            p50: m,
                            p75: m + 0.35,
                            p97_5: m + 1.0,
                            p100: m + 2.1,
                        },
                    }
                })
                .collect(),
        })
        .collect()
}

fn exceedance(rows: &[ChartRow]) -> Vec<ExceedancePoint> {
    rows.iter()
        .flat_map(|r| {
            TEMPERATURES.iter().map(move |&t| {
                let f = r.deciding.map_or(0.0, |d| d.fraction) * (1.0 - (t - 233.0) / 200.0);
                ExceedancePoint {
                    mid_mass_kg: (r.range.from_kg + r.range.to_kg) / 2.0,
                    temperature_k: t,
                    fraction: f,
                    ci_low: f * 0.85,
                    ci_high: f * 1.15 + 0.0005,
                }
            })
        })
        .collect()
}

fn sample_doc(layout: &Layout) -> Chart {
    let rows: Vec<ChartRow> = (0..ROWS).map(row).collect();
    let system = retrorig::data::Catalogue::embedded().expect("embedded catalogue");
    Chart {
        // The PDF reads the chart as printed; the statistics behind it are for
        // validation.json, so the synthetic chart has none.
        validation: Validation {
            criteria: system.system().acceptance.clone(),
            environment: system.system().environment.clone(),
            min_mass_kg: 1000.0,
            max_mass_kg: 1000.0 + 115.0 * ROWS as f64,
            skipped_levels: Default::default(),
            claim: retrorig::verdict::validate::Claim::new(
                &system.system().acceptance,
                5 * ROWS as u64,
                5 * ROWS as u64,
                0.025,
                retrorig::montecarlo::sampling::SamplingDesign::Random,
                retrorig::verdict::validate::Estimator::Plain,
            ),
            catalogue: None,
            rows: Vec::new(),
        },
        not_for_rigging: None,
        title: "Rigging chart — retrorocket soft landing".into(),
        system_description: "Synthetic test system: G-11 class parachutes, 100 kN and 10 kN primary motors".into(),
        envelope: vec![
            ("Ambient temperature".into(), "233 K to 311 K (−40 °C to +38 °C)".into()),
            ("Ground wind".into(), "≤ 10 m/s".into()),
            ("Drop-zone altitude".into(), "0 m to 1,500 m".into()),
            ("Motor thrust tolerance".into(), "± 1.8 % (1 σ) per pack".into()),
        ],
        criteria: vec![
            "At most 1 % of landings with Vi > 3.5 m/s at every temperature, judged on the upper 95 % bound.".into(),
            "Sustainer burn time ≥ the 99th percentile of time to impact.".into(),
        ],
        exceedance_criterion: ExceedanceCriterion {
            limit_mps: 3.5,
            max_fraction: 0.01,
        },
        provenance: Provenance {
            tool_version: "retrorig 0.1.0".into(),
            seed: 20_240_611,
            cases_per_row_temperature: 20_000,
            data_files: vec![
                FileHash::of_bytes("parachutes.csv", b"p"),
                FileHash::of_bytes("primary-motors.csv", b"m"),
                FileHash::of_bytes("envelope.json", b"e"),
            ],
            template_files: layout.template_files.clone(),
        },
        temperature_bands: bands(),
        exceedance: exceedance(&rows),
        rows,
        changes: Some(Changes {
            against: "previous/validation.json".into(),
            data: vec!["primary-motors.csv: primary burn time 0.26 → 0.3 s".into()],
            runs: Vec::new(),
            lines: vec![
                ChangeLine {
                    kind: ChangeKind::ResultChanged,
                    row: 41,
                    range: MassRange::row(5600.0, 5715.0),
                    detail: "PASS → FAIL".into(),
                    verdicts: Some((Verdict::Pass, Verdict::Fail)),
                    reason: None,
                },
                ChangeLine {
                    kind: ChangeKind::RigChanged,
                    row: 11,
                    range: MassRange::row(2150.0, 2265.0),
                    detail: "primary 2 × 100 kN → 2 × 100 kN + 1 × 10 kN".into(),
                    verdicts: None,
                    reason: None,
                },
            ],
            kg_not_passing: [0.0, 0.0],
        }),
        design: None,
    }
}

fn tool(name: &str) -> PathBuf {
    let found = Command::new(name).arg("-v").output().is_ok();
    assert!(
        found,
        "`{name}` is not installed: the PDF test needs poppler-utils \
         (apt-get install -y poppler-utils); it refuses to pass without checking the PDF"
    );
    PathBuf::from(name)
}

/// A PDF written for the poppler tools into a directory of its own, removed with it:
/// tests running at the same time (here or in another checkout) never share a file.
struct TempPdf {
    path: PathBuf,
    _dir: tempfile::TempDir,
}

impl std::ops::Deref for TempPdf {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.path
    }
}

fn write_temp(name: &str, bytes: &[u8]) -> TempPdf {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).expect("write pdf");
    TempPdf { path, _dir: dir }
}

fn pdftotext(path: &Path) -> Vec<String> {
    let out = Command::new(tool("pdftotext"))
        .arg("-layout")
        .arg(path)
        .arg("-")
        .output()
        .expect("pdftotext runs");
    assert!(
        out.status.success(),
        "pdftotext failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Pages are separated by form feeds.
    String::from_utf8_lossy(&out.stdout)
        .split('\u{c}')
        .map(str::to_string)
        .filter(|p| !p.trim().is_empty())
        .collect()
}

fn grouped(v: f64) -> String {
    let s = format!("{:.0}", v);
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The last non-blank line of a page: its running footer.
fn footer_of(page: &str) -> String {
    page.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Whether `page` is a chart page: its heading reads "Rigging chart — " and the
/// weights it holds (the running header's title may start "Rigging chart — " too).
fn is_chart_page(page: &str) -> bool {
    page.match_indices("Rigging chart — ").any(|(at, m)| {
        page[at + m.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    })
}

/// The 0-based indices of the chart pages.
fn chart_page_numbers(pages: &[String]) -> Vec<usize> {
    (0..pages.len())
        .filter(|&p| is_chart_page(&pages[p]))
        .collect()
}

/// Title 1 + the chart pages + reasons 1 + band plots 1 + exceedance 1 + changes 1.
fn expected_pages(pages: &[String]) -> usize {
    let chart = chart_page_numbers(pages);
    assert!(!chart.is_empty(), "no chart page");
    assert_eq!(
        chart,
        (1..1 + chart.len()).collect::<Vec<_>>(),
        "chart pages follow the title page"
    );
    // Title, chart pages, what to do instead (one page), the annex's divider, the
    // reasons, the bands, the exceedance page, the changes.
    1 + chart.len() + 1 + 1 + 1 + 1 + 1 + 1
}

#[test]
fn chart_pdf_is_deterministic_and_complete() {
    let layout = Layout::embedded().expect("embedded layout");
    let doc = sample_doc(&layout);
    let first = pdf::render(&doc, &layout).expect("render");
    let second = pdf::render(&doc, &layout).expect("render again");
    assert!(first == second, "two renders of the same chart differ");
    let path = write_temp("chart.pdf", &first);

    let pages = pdftotext(&path);
    let total = expected_pages(&pages);
    assert_eq!(pages.len(), total, "page count");
    for (i, page) in pages.iter().enumerate() {
        assert!(
            page.contains(&doc.title),
            "page {} lacks the title header",
            i + 1
        );
        assert!(
            page.contains(&format!("Page {} of {}", i + 1, total)),
            "page {} lacks its number",
            i + 1
        );
        assert!(
            page.contains("seed 20240611"),
            "page {} lacks provenance",
            i + 1
        );
        assert!(
            page.contains(&doc.provenance.short_data_hash()),
            "page {} lacks the data hash",
            i + 1
        );
        let footer = footer_of(page);
        for (what, said) in [
            ("kind and chart id", format!("solver's chart {}", doc.id())),
            (
                "template hash",
                format!("templates {}", doc.provenance.short_template_hash()),
            ),
            ("seed", "seed 20240611".to_string()),
        ] {
            assert!(
                footer.contains(&said),
                "page {}: footer lacks the {what} ({said}): {footer}",
                i + 1
            );
        }
        assert!(
            !footer.contains('…'),
            "page {}: footer shortened: {footer}",
            i + 1
        );
    }
    check_rows(&doc, &pages);
    let all = pages.join("\n");
    for symbol in ["×", "°", "±", "≤", "≥", "σ", "−40 °C"] {
        assert!(
            all.contains(symbol),
            "symbol {symbol} missing from the text"
        );
    }
    assert!(all.contains("Rows that do not pass"), "reasons page");
    assert!(
        all.contains("straddles the 1 % limit"),
        "undecided reason printed"
    );
    assert!(
        all.contains("Changes against the previous chart"),
        "change page"
    );
    assert!(all.contains("PASS → FAIL"), "change detail");
    assert!(
        all.contains("Weigh the rigged load"),
        "standard notes from templates/notes.md"
    );
    for f in &doc.provenance.data_files {
        assert!(
            all.contains(&f.sha256),
            "hash of {} on the title page",
            f.name
        );
    }
    check_fonts(&path);
}

/// Every row appears on one chart line with both units and its verdict; a row that
/// does not pass reads DO NOT RIG on that line and its verdict on the next.
fn check_rows(doc: &Chart, pages: &[String]) {
    let chart_pages: Vec<&String> = chart_page_numbers(pages)
        .iter()
        .map(|&p| &pages[p])
        .collect();
    for (p, page) in chart_pages.iter().enumerate() {
        assert!(
            page.contains("Parachutes") && page.contains("Primary"),
            "column header repeated on chart page {}",
            p + 1
        );
    }
    let lines: Vec<&str> = chart_pages.iter().flat_map(|p| p.lines()).collect();
    for (i, r) in doc.rows.iter().enumerate() {
        let lb = format!("{}–{}", grouped(r.range.from_lb), grouped(r.range.to_lb));
        let kg = format!("{}–{}", grouped(r.range.from_kg), grouped(r.range.to_kg));
        let at = lines
            .iter()
            .position(|l| l.contains(&lb) && l.contains(&kg))
            .unwrap_or_else(|| panic!("row {} ({lb} lb, {kg} kg) not on one chart line", i + 1));
        let line = lines[at];
        if r.verdict == Verdict::Pass {
            assert!(
                line.trim_end().ends_with("PASS"),
                "row {} reads PASS: {line}",
                i + 1
            );
        } else {
            let next = lines.get(at + 1).copied().unwrap_or("");
            assert!(
                line.trim_end().ends_with(DO_NOT_RIG)
                    && next.trim_end().ends_with(r.verdict.label()),
                "row {} reads DO NOT RIG above {}: {line} / {next}",
                i + 1,
                r.verdict.label()
            );
        }
        // A row not to be rigged shows its instruction in place of its rig.
        let rig_cells = r
            .in_place_of_rig
            .as_deref()
            .map_or(r.parachutes.as_str(), |t| {
                assert!(
                    !line.contains(&r.parachutes),
                    "row {}: a rig to fit: {line}",
                    i + 1
                );
                t.split(" — ").next().unwrap_or(t)
            });
        assert!(line.contains(rig_cells), "row {} parachutes: {line}", i + 1);
    }
    // Lines ending in each marker: one a row, and no other line.
    let count = |word: &str| {
        lines
            .iter()
            .filter(|l| l.trim_end().ends_with(word))
            .count()
    };
    let with = |v: fn(&Verdict) -> bool| doc.rows.iter().filter(|r| v(&r.verdict)).count();
    assert_eq!(
        count(DO_NOT_RIG),
        with(|v| *v != Verdict::Pass),
        "DO NOT RIG markers in the chart"
    );
    assert_eq!(
        count("FAIL"),
        with(|v| *v == Verdict::Fail),
        "FAIL markers in the chart"
    );
    assert_eq!(count("UNDECIDED"), 1, "UNDECIDED markers in the chart");
}

/// Only embedded, subset DejaVu fonts.
fn check_fonts(path: &Path) {
    let out = Command::new(tool("pdffonts"))
        .arg(path)
        .output()
        .expect("pdffonts runs");
    let text = String::from_utf8_lossy(&out.stdout);
    let fonts: Vec<&str> = text
        .lines()
        .skip(2)
        .filter(|l| !l.trim().is_empty())
        .collect();
    assert!(!fonts.is_empty(), "no fonts listed: {text}");
    for f in fonts {
        assert!(f.contains("DejaVu"), "non-DejaVu font: {f}");
        let cols: Vec<&str> = f.split_whitespace().collect();
        // name type [type] encoding emb sub uni object ID: "emb" is 5th from the end.
        let emb = cols
            .get(cols.len().saturating_sub(5))
            .copied()
            .unwrap_or("");
        assert_eq!(emb, "yes", "font not embedded: {f}");
        let sub = cols
            .get(cols.len().saturating_sub(4))
            .copied()
            .unwrap_or("");
        assert_eq!(sub, "yes", "font embedded whole, not subset: {f}");
    }
}

/// Notes that leave no room for one row are what to shorten, whatever rows_per_page
/// says: never "reduce rows_per_page to 0 or less" nor a negative room.
#[test]
fn notes_that_leave_no_room_say_so_and_not_to_reduce_rows_per_page() {
    let text = include_str!("../templates/chart-layout.json")
        .replace("\"rows_per_page\": \"fill\"", "\"rows_per_page\": 20");
    let mut notes = include_str!("../templates/notes.md").to_string();
    for i in 0..400 {
        notes += &format!("- A long note {i} that takes the page's room for itself.\n");
    }
    let layout =
        Layout::from_sources("chart-layout.json", &text, "notes.md", &notes).expect("loads");
    let e = pdf::check_layout(&layout).expect_err("no room").to_string();
    assert!(e.contains("shorten notes.md"), "{e}");
    assert!(!e.contains("0 or less") && !e.contains(" -"), "{e}");
    assert!(!e.contains('\u{2212}'), "{e}");
}

#[test]
fn rows_per_page_from_the_template_drives_pagination() {
    let text = include_str!("../templates/chart-layout.json")
        .replace("\"rows_per_page\": \"fill\"", "\"rows_per_page\": 20");
    let notes = include_str!("../templates/notes.md");
    let layout =
        Layout::from_sources("chart-layout.json", &text, "notes.md", notes).expect("layout");
    assert_eq!(layout.rows_per_page, RowsPerPage::AtMost(20));
    let doc = sample_doc(&layout);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let path = write_temp("chart-20-rows.pdf", &bytes);
    let pages = pdftotext(&path);
    assert_eq!(chart_page_numbers(&pages), [1, 2, 3, 4]);
    assert_eq!(pages.len(), expected_pages(&pages));
    assert!(pages[1].contains("rows 1–20 of 70"), "{}", pages[1]);
    assert!(pages[4].contains("rows 61–70 of 70"), "{}", pages[4]);
}

#[test]
fn chart_without_failures_or_changes_has_no_reason_or_change_page() {
    let layout = Layout::embedded().expect("layout");
    let mut doc = sample_doc(&layout);
    for r in &mut doc.rows {
        r.verdict = Verdict::Pass;
        r.reasons.clear();
    }
    doc.changes = None;
    let bytes = pdf::render(&doc, &layout).expect("render");
    let pages = pdftotext(&write_temp("chart-all-pass.pdf", &bytes));
    // No instructions page, no reasons, no changes.
    assert_eq!(pages.len(), expected_pages(&pages) - 3);
    assert!(!pages.join("").contains("Rows that do not pass"));
    assert!(!pages.join("").contains("A load on a row marked DO NOT RIG"));
}

#[test]
fn a_character_outside_dejavu_is_an_error_not_a_blank() {
    let layout = Layout::embedded().expect("layout");
    let mut doc = sample_doc(&layout);
    doc.rows[3].parachutes = "4 × 9.8 m \u{1F4A5}".into();
    let err = pdf::render(&doc, &layout)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("U+1F4A5"), "{err}");
}

/// Writes the sample chart to `$RETRORIG_RENDER_TO`; run by the test below in a fresh
/// process, so hash-map seeds and process-wide counters differ from this one. Run any
/// other way (`cargo test -- --ignored`) it fails: it has nothing to check on its own.
#[test]
#[ignore = "helper: run by same_bytes_in_another_process"]
fn helper_render_to_env_path() {
    let path = std::env::var_os("RETRORIG_RENDER_TO").unwrap_or_else(|| {
        panic!(
            "RETRORIG_RENDER_TO is not set: this helper only writes a chart for \
             same_bytes_in_another_process and checks nothing on its own"
        )
    });
    let layout = Layout::embedded().expect("layout");
    let bytes = pdf::render(&sample_doc(&layout), &layout).expect("render");
    std::fs::write(path, bytes).expect("write");
}

#[test]
fn same_bytes_in_another_process() {
    let layout = Layout::embedded().expect("layout");
    let here = pdf::render(&sample_doc(&layout), &layout).expect("render");
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("other-process.pdf");
    let exe = std::env::current_exe().expect("test binary");
    let status = Command::new(exe)
        .args(["--ignored", "--exact", "helper_render_to_env_path"])
        .env("RETRORIG_RENDER_TO", &path)
        .status()
        .expect("rerun test binary");
    assert!(status.success(), "the helper process failed");
    let there = std::fs::read(&path).expect("other process wrote the chart");
    assert!(
        here == there,
        "a render in another process gave different bytes"
    );
}

#[test]
fn a4_and_letter_page_sizes_render() {
    let notes = include_str!("../templates/notes.md");
    for (size, width_pt, height_pt) in [
        ("a4", 595, 842),
        ("letter", 612, 792),
        ("handbook", 595, 791),
    ] {
        let text = include_str!("../templates/chart-layout.json").replace(
            "\"page_size\": \"handbook\"",
            &format!("\"page_size\": \"{size}\""),
        );
        let layout =
            Layout::from_sources("chart-layout.json", &text, "notes.md", notes).expect("layout");
        let bytes = pdf::render(&sample_doc(&layout), &layout).expect("render");
        let path = write_temp(&format!("chart-{size}.pdf"), &bytes);
        let info = Command::new(tool("pdfinfo"))
            .arg(&*path)
            .output()
            .expect("pdfinfo runs");
        let info = String::from_utf8_lossy(&info.stdout);
        let line = info
            .lines()
            .find(|l| l.starts_with("Page size:"))
            .unwrap_or_default();
        let dims: Vec<f64> = line
            .split_whitespace()
            .filter_map(|w| w.parse::<f64>().ok())
            .collect();
        assert_eq!(dims.len(), 2, "{line}");
        assert_eq!(
            (dims[0].round() as i64, dims[1].round() as i64),
            (width_pt, height_pt),
            "{size}: {line}"
        );
    }
}

/// Long packs wrap onto extra lines, many band series spill onto a second plot page,
/// and a long file list spills the title page: every row must still be printed.
#[test]
fn long_content_wraps_and_paginates() {
    let layout = Layout::embedded().expect("layout");
    let mut doc = sample_doc(&layout);
    for (i, r) in doc.rows.iter_mut().enumerate() {
        r.primary = format!("{} × 100 kN + 3 × 50 kN + 2 × 10 kN", 1 + i % 7);
        r.sustainer = "4 × 4 kN + 2 × 2 kN".into();
    }
    doc.system_description = "A deliberately long system description that cannot fit in the running header beside the title, so the header must shorten it".into();
    doc.provenance.data_files = (0..40)
        .map(|i| FileHash::of_bytes(&format!("catalogue/part-{i:02}.csv"), &[i as u8]))
        .collect();
    let mut bands = bands();
    bands.extend(bands.clone());
    bands.extend(bands.clone());
    doc.temperature_bands = bands;
    let bytes = pdf::render(&doc, &layout).expect("render");
    let path = write_temp("chart-long.pdf", &bytes);
    let pages = pdftotext(&path);
    let all = pages.join("\n");
    for (i, r) in doc.rows.iter().enumerate() {
        let lb = format!("{}–{}", grouped(r.range.from_lb), grouped(r.range.to_lb));
        assert!(
            all.lines()
                .any(|l| l.contains(&lb) && l.contains(r.verdict.label())),
            "row {} missing",
            i + 1
        );
    }
    assert!(all.contains("continued"), "second band-plot page");
    assert!(all.contains("part-39.csv"), "last data file listed");
    let total = pages.len();
    assert!(all.contains(&format!("Page {total} of {total}")));
}

#[test]
fn an_empty_model_still_renders() {
    let layout = Layout::embedded().expect("layout");
    let mut doc = sample_doc(&layout);
    doc.rows.clear();
    doc.temperature_bands.clear();
    doc.exceedance.clear();
    doc.envelope.clear();
    doc.criteria.clear();
    doc.changes = Some(Changes {
        against: "previous/validation.json".into(),
        data: Vec::new(),
        runs: Vec::new(),
        lines: Vec::new(),
        kg_not_passing: [0.0, 0.0],
    });
    let bytes = pdf::render(&doc, &layout).expect("render");
    let pages = pdftotext(&write_temp("chart-empty.pdf", &bytes));
    // Title, the empty chart page, the annex's divider, the (empty) change page.
    assert_eq!(pages.len(), 4);
    assert!(pages[1].contains("no rows"));
    assert!(first_content_line(&pages[2]).starts_with("Engineering annex"));
    assert!(pages[3].contains("No row changed"));
}

/// A chart whose first `failing` rows fail, each with four reasons ending
/// "(upper bound)", and row 51 with far more reasons than a page holds.
fn many_reasons(layout: &Layout, failing: usize) -> Chart {
    let mut doc = sample_doc(layout);
    for (i, r) in doc.rows.iter_mut().enumerate() {
        if i < failing {
            r.verdict = Verdict::Fail;
            r.reasons = (0..4)
                .map(|k| {
                    format!(
                        "P(Vi > 3.5 m/s) = 2.{k}5 % [1.6{k} %, 2.9{k} %] at {} K (20000 cases): over the 1.00 % limit by 1.9{k} points (upper bound)",
                        233 + 10 * k
                    )
                })
                .collect();
        }
    }
    doc.rows[50].verdict = Verdict::Fail;
    doc.rows[50].reasons = (0..90)
        .map(|k| {
            format!("reason {k} of the long entry: over the limit by 0.{k:02} points (upper bound)")
        })
        .collect();
    doc
}

/// The first line of a page's content, below the running header.
fn first_content_line(page: &str) -> &str {
    page.lines()
        .filter(|l| !l.trim().is_empty())
        .nth(1)
        .unwrap_or("")
        .trim()
}

/// The rows of an instructions page's entries: "Rows 2–4 · …" and "Row 7 · …".
fn instruction_rows(page: &str) -> Vec<usize> {
    let mut rows = Vec::new();
    for line in page.lines().map(str::trim) {
        let Some(rest) = line
            .strip_prefix("Rows ")
            .or_else(|| line.strip_prefix("Row "))
        else {
            continue;
        };
        let Some((numbers, _)) = rest.split_once(" · ") else {
            continue;
        };
        match numbers.split_once('–') {
            Some((a, b)) => {
                if let (Ok(a), Ok(b)) = (a.parse::<usize>(), b.parse::<usize>()) {
                    rows.extend(a..=b);
                }
            }
            None => rows.extend(numbers.parse::<usize>().ok()),
        }
    }
    rows
}

/// Each chart page with a row marked DO NOT RIG names the page of the rigger's part
/// that says what to do instead, and that page has an entry for every such row; the
/// reasons follow in the annex, behind its divider.
#[test]
fn each_chart_page_names_the_page_of_what_to_do_instead() {
    let layout = Layout::embedded().expect("layout");
    let doc = many_reasons(&layout, 60);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let pages = pdftotext(&write_temp("chart-reasons.pdf", &bytes));
    let chart_pages = chart_page_numbers(&pages);
    assert!(chart_pages.len() >= 2);
    let instead = pages
        .iter()
        .position(|p| first_content_line(p).starts_with("A load on a row marked DO NOT RIG"))
        .expect("an instructions page");
    assert_eq!(
        instead,
        chart_pages.last().map_or(0, |p| p + 1),
        "after the chart"
    );
    let instruction_pages: Vec<&String> = pages[instead..]
        .iter()
        .take_while(|p| !first_content_line(p).starts_with("Engineering annex"))
        .collect();
    let listed: Vec<usize> = instruction_pages
        .iter()
        .flat_map(|p| instruction_rows(p))
        .collect();
    let pointer = match instruction_pages.len() {
        1 => format!("what to do instead, page {}", instead + 1),
        n => format!("what to do instead, pages {}–{}", instead + 1, instead + n),
    };
    for &p in &chart_pages {
        let flat = pages[p].split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(flat.contains(&pointer), "chart page {}: {flat}", p + 1);
        assert!(
            !flat.contains("(FAIL),") && !flat.contains("Not passing on this page"),
            "the line repeats the Result column: {flat}"
        );
    }
    let failing: Vec<usize> = doc
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .map(|r| r.row)
        .collect();
    for n in &failing {
        assert!(listed.contains(n), "row {n} has no entry: {listed:?}");
    }
    // The divider, then the reasons, which take several pages.
    let divider = instead + instruction_pages.len();
    assert!(first_content_line(&pages[divider]).starts_with("Engineering annex"));
    assert!(first_content_line(&pages[divider + 1]).starts_with("Rows that do not pass"));
    assert!(!pages[divider + 1].contains("Row 58 ·"));
}

#[test]
fn a_reasons_entry_is_kept_whole_or_continued_under_its_label() {
    let layout = Layout::embedded().expect("layout");
    let doc = many_reasons(&layout, 60);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let pages = pdftotext(&write_temp("chart-reasons-whole.pdf", &bytes));
    let reasons: Vec<&String> = pages
        .iter()
        .skip_while(|p| !p.contains("Rows that do not pass"))
        .take_while(|p| !p.contains("Impact velocity against ambient temperature"))
        .collect();
    assert!(reasons.len() >= 3, "{} reasons pages", reasons.len());
    for (k, page) in reasons.iter().enumerate() {
        let first = first_content_line(page);
        assert!(
            first.starts_with("Rows that do not pass") || first.starts_with("Row "),
            "reasons page {} starts inside an entry without its label: {first:?}",
            k + 1
        );
    }
    // Row 51's entry is longer than a page: it goes on under a label naming it.
    assert!(
        reasons
            .iter()
            .any(|p| first_content_line(p).starts_with("Row 51 ·")
                && first_content_line(p).ends_with("(continued)")),
        "no continuation label for the long entry"
    );
}

/// A word as `pdftotext -bbox` places it: points from the page's top-left corner.
struct Word {
    text: String,
    x_min: f64,
    top: f64,
    bottom: f64,
}

/// The words of each page with their boxes, from `pdftotext -bbox`.
fn word_boxes(path: &Path) -> Vec<Vec<Word>> {
    let out = Command::new(tool("pdftotext"))
        .arg("-bbox")
        .arg(path)
        .arg("-")
        .output()
        .expect("pdftotext runs");
    let html = String::from_utf8_lossy(&out.stdout).to_string();
    let attr = |tag: &str, name: &str| -> f64 {
        let key = format!("{name}=\"");
        tag.find(&key)
            .and_then(|at| {
                let v = &tag[at + key.len()..];
                v[..v.find('"')?].parse().ok()
            })
            .unwrap_or(f64::NAN)
    };
    html.split("<page ")
        .skip(1)
        .map(|page| {
            page.split("<word ")
                .skip(1)
                .map(|w| {
                    let (tag, rest) = w.split_once('>').unwrap_or((w, ""));
                    Word {
                        text: rest.split('<').next().unwrap_or("").to_string(),
                        x_min: attr(tag, "xMin"),
                        top: attr(tag, "yMin"),
                        bottom: attr(tag, "yMax"),
                    }
                })
                .collect()
        })
        .collect()
}

/// Where the footer rule lies, points from the top of the page.
fn footer_rule_pt(layout: &Layout) -> f64 {
    let mm = retrorig::render::layout::MM_PER_PT;
    let hf = layout.fonts.header_footer * mm;
    (layout.page.height_mm - layout.margins.bottom - hf * 1.3 - 0.6) / mm
}

#[test]
fn the_notes_under_a_chart_table_stay_above_the_footer_rule() {
    let layout = Layout::embedded().expect("layout");
    // Every row fails: the line about the marked rows is as long as it gets.
    let doc = many_reasons(&layout, ROWS);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let path = write_temp("chart-notes.pdf", &bytes);
    let chart_pages = chart_page_numbers(&pdftotext(&path));
    let pages = word_boxes(&path);
    let rule = footer_rule_pt(&layout);
    for &p in &chart_pages {
        for w in &pages[p] {
            // The footer's words lie wholly below the rule; all others wholly above.
            if w.top < rule {
                assert!(
                    w.bottom <= rule,
                    "page {}: {:?} reaches {:.1} pt, the footer rule is at {rule:.1} pt",
                    p + 1,
                    w.text,
                    w.bottom
                );
            }
        }
    }
}

/// The default layout fills every chart page but the last, on every page size: the
/// notes under its table end at most two rows above where a full page's end, while
/// more rows follow. Half-empty pages were the complaint; a fixed number of rows a
/// page leaves room on a taller page (36 rows leave 18 mm on A4).
#[test]
fn chart_pages_are_filled_while_rows_follow() {
    let notes = include_str!("../templates/notes.md");
    for size in ["handbook", "a4", "letter"] {
        let text = include_str!("../templates/chart-layout.json").replace(
            "\"page_size\": \"handbook\"",
            &format!("\"page_size\": \"{size}\""),
        );
        let layout =
            Layout::from_sources("chart-layout.json", &text, "notes.md", notes).expect("layout");
        assert_eq!(layout.rows_per_page, RowsPerPage::Fill);
        let mm = retrorig::render::layout::MM_PER_PT;
        let one_line_row = layout.row_height_mm;
        let two_line_row = one_line_row + layout.fonts.table * 1.2 * mm;
        let body_line = layout.fonts.body * 1.3 * mm;
        // What a full page may still leave: the second of the reasons line's two
        // reserved lines, the notes' gaps (under 2 mm) and the 3.4 mm between the
        // content area and the footer rule.
        let full_page_slack = body_line + 2.0 + 3.4;
        let mut all_pass = sample_doc(&layout);
        for r in &mut all_pass.rows {
            r.verdict = Verdict::Pass;
        }
        // Rows that do not pass take two lines (DO NOT RIG above the verdict).
        for (name, doc, row) in [
            ("every row passes", all_pass, one_line_row),
            ("sample", sample_doc(&layout), two_line_row),
            ("every row fails", many_reasons(&layout, ROWS), two_line_row),
        ] {
            let bytes = pdf::render(&doc, &layout).expect("render");
            let path = write_temp("chart-filled.pdf", &bytes);
            let chart_pages = chart_page_numbers(&pdftotext(&path));
            assert!(chart_pages.len() >= 2, "{size}, {name}: one chart page");
            let words = word_boxes(&path);
            let rule = footer_rule_pt(&layout);
            for &p in &chart_pages[..chart_pages.len() - 1] {
                let lowest = words[p]
                    .iter()
                    .filter(|w| w.bottom <= rule)
                    .map(|w| w.bottom)
                    .fold(0.0, f64::max);
                let slack_mm = (rule - lowest) * mm;
                assert!(
                    slack_mm <= 2.0 * row + full_page_slack,
                    "{size}, {name}: chart page {} ends {slack_mm:.1} mm above the footer rule while rows follow",
                    p + 1
                );
            }
        }
    }
}

/// Each chart page's heading, and its running header, give the weights it holds from
/// its first row's lightest weight to its last row's bound, in lb then kg, and the rows.
#[test]
fn chart_headings_give_the_pages_weights_in_lb_and_kg() {
    let layout = Layout::embedded().expect("layout");
    let doc = sample_doc(&layout);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let pages = pdftotext(&write_temp("chart-headings.pdf", &bytes));
    let mut next_row = 1;
    for &p in &chart_page_numbers(&pages) {
        let page = &pages[p];
        let flat = page.split_whitespace().collect::<Vec<_>>().join(" ");
        // The rows printed on the page: those whose pounds start a line.
        let on_page: Vec<&ChartRow> = doc
            .rows
            .iter()
            .filter(|r| {
                let lb = format!("{}–{}", grouped(r.range.from_lb), grouped(r.range.to_lb));
                page.lines()
                    .any(|l| l.split_whitespace().nth(1) == Some(lb.as_str()))
            })
            .collect();
        let (first, last) = (on_page[0], on_page[on_page.len() - 1]);
        assert_eq!(first.row, next_row, "page {}: rows run on", p + 1);
        next_row = last.row + 1;
        let words = format!(
            "{}–{} lb ({}–{} kg) · rows {}–{} of {ROWS}",
            grouped(first.range.from_lb),
            grouped(last.range.to_lb),
            grouped(first.range.from_kg),
            grouped(last.range.to_kg),
            first.row,
            last.row
        );
        assert!(
            flat.contains(&format!("Rigging chart — {words}")),
            "page {}: heading {words}: {page}",
            p + 1
        );
        let header = page.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
        assert!(
            header.trim_end().ends_with(&words),
            "page {}: running header {header:?} says {words}",
            p + 1
        );
    }
    assert_eq!(next_row, ROWS + 1, "every row on a chart page");
    // Other pages keep the chart's loads in their header.
    let title_header = pages[0]
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("");
    assert!(title_header.contains(&doc.title), "{title_header}");
}

/// The gutter is added on the binding side: odd pages' text starts `left + gutter`
/// from the left edge, even pages' `left`; the text block is as wide on both.
#[test]
fn the_gutter_is_on_the_binding_side_of_every_page() {
    let layout = Layout::embedded().expect("layout");
    assert!(layout.margins.gutter > 0.0, "the default layout binds");
    let doc = sample_doc(&layout);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let path = write_temp("chart-gutter.pdf", &bytes);
    let mm = retrorig::render::layout::MM_PER_PT;
    let pages = word_boxes(&path);
    assert!(pages.len() > 4);
    for (i, words) in pages.iter().enumerate() {
        let number = i + 1;
        // The running header's title starts at the text block's left edge; nothing
        // is set left of it.
        let leftmost = words.iter().map(|w| w.x_min).fold(f64::INFINITY, f64::min) * mm;
        let expected = layout.margins.left_of_page(number);
        assert!(
            (leftmost - expected).abs() < 0.2,
            "page {number}: text starts {leftmost:.2} mm from the left edge, not {expected} mm"
        );
        let page_number = words
            .iter()
            .find(|w| w.text == "Page")
            .map(|w| w.x_min * mm)
            .unwrap_or(0.0);
        assert!(
            page_number < expected + layout.text_width_mm(),
            "page {number}: its number lies outside the text block"
        );
    }
}

/// `"sections": "rigger"` prints the rigger's part alone — the title page, the chart
/// pages and what to do instead for the rows not to rig — numbered as printed; those
/// pages are the full chart's first pages, and the full chart goes on with the
/// engineering annex behind its divider.
#[test]
fn the_riggers_section_prints_alone_with_its_own_page_numbers() {
    let notes = include_str!("../templates/notes.md");
    let full_layout = Layout::embedded().expect("layout");
    let text = include_str!("../templates/chart-layout.json")
        .replace("\"sections\": \"all\"", "\"sections\": \"rigger\"");
    let layout =
        Layout::from_sources("chart-layout.json", &text, "notes.md", notes).expect("layout");
    let doc = many_reasons(&layout, 12);
    let full = pdftotext(&write_temp(
        "chart-full.pdf",
        &pdf::render(&doc, &full_layout).expect("render"),
    ));
    let rigger = pdftotext(&write_temp(
        "chart-rigger.pdf",
        &pdf::render(&doc, &layout).expect("render"),
    ));
    let chart = chart_page_numbers(&rigger);
    assert_eq!(chart, chart_page_numbers(&full), "the same chart pages");
    let n = rigger.len();
    assert!(n < full.len());
    // After the chart pages, what to do instead.
    let instead = &rigger[1 + chart.len()..];
    assert!(!instead.is_empty(), "the instructions are printed");
    assert!(first_content_line(&instead[0]).starts_with("A load on a row marked DO NOT RIG"));
    assert!(
        first_content_line(&full[n]).starts_with("Engineering annex"),
        "the full chart goes on with the annex's divider where the rigger's part ends"
    );
    let all = rigger.join("\n");
    for engineer in [
        "Engineering annex",
        "Rows that do not pass",
        "Impact velocity against ambient temperature",
        "Exceedance against mass",
        "Changes against the previous chart",
    ] {
        assert!(
            !all.contains(engineer),
            "{engineer} printed in the rigger's section"
        );
    }
    assert!(
        rigger[0].contains("rigger's pages only"),
        "the title page says what is printed"
    );
    assert_eq!(
        first_content_line(&rigger[1]),
        first_content_line(&full[1]),
        "the title page still fits its page"
    );
    for (p, page) in rigger.iter().enumerate() {
        assert!(
            page.contains(&format!("Page {} of {n}", p + 1)),
            "page {} numbered as printed",
            p + 1
        );
        if p > 0 {
            // The same page as in the full chart, but for the total of its number
            // (pdftotext's spacing follows the footer's width, so words are compared).
            let strip = |t: &str, total: usize| {
                t.replace(&format!(" of {total}"), "")
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            assert_eq!(
                strip(page, n),
                strip(&full[p], full.len()),
                "page {}",
                p + 1
            );
        }
    }
}

/// A bad gutter is refused like any layout key: one line naming the file, its line and
/// the key, exit code 2, before anything is solved or written.
#[test]
fn a_negative_or_too_wide_gutter_is_refused_naming_the_key_and_file() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates");
    let layout = std::fs::read_to_string(root.join("chart-layout.json")).expect("layout");
    std::fs::copy(root.join("notes.md"), tmp.path().join("notes.md")).expect("notes");
    let line = layout
        .lines()
        .position(|l| l.contains("\"gutter\""))
        .map_or(0, |i| i + 1);
    let file = tmp.path().join("chart-layout.json");
    let out = tmp.path().join("never");
    for (gutter, why) in [
        ("-3", "must be 0 or more"),
        ("80", "take more than half the page width"),
    ] {
        let bad = layout.replace("\"gutter\": 6", &format!("\"gutter\": {gutter}"));
        assert_ne!(bad, layout, "the default layout names its gutter");
        std::fs::write(&file, &bad).expect("write layout");
        common::refused(
            &[
                "chart",
                "--templates",
                tmp.path().to_str().expect("utf-8 path"),
                "--out",
                out.to_str().expect("utf-8 path"),
            ],
            &[
                &format!("{}:{line}: margins_mm.gutter: ", file.display()),
                why,
            ],
        );
        assert!(!out.exists(), "a refused layout wrote {}", out.display());
    }
}

/// Charts made from different data, with different templates, by a different command
/// or with another seed differ on every page: each page's footer names the chart's kind
/// and id, its seed and its data and template hashes.
#[test]
fn every_page_footer_tells_charts_of_other_data_templates_seeds_or_commands_apart() {
    let layout = Layout::embedded().expect("layout");
    let base = sample_doc(&layout);
    let footers = |doc: &Chart| -> Vec<String> {
        let bytes = pdf::render(doc, &layout).expect("render");
        pdftotext(&write_temp("chart-footers.pdf", &bytes))
            .iter()
            .map(|p| footer_of(p))
            .collect()
    };
    let mut other_data = base.clone();
    other_data.provenance.data_files[0] = FileHash::of_bytes("parachutes.csv", b"q");
    let mut other_templates = base.clone();
    other_templates.provenance.template_files[1] = FileHash::of_bytes("notes.md", b"edited");
    let mut other_seed = base.clone();
    other_seed.provenance.seed = 7;
    let mut designed = base.clone();
    designed.design = Some(DesignPage {
        summary: vec!["Every row designed.".into()],
        budget: Vec::new(),
        tradeoff: Vec::new(),
        changed: Vec::new(),
        held_back: Vec::new(),
    });
    let first = footers(&base);
    for (what, doc) in [
        ("data", &other_data),
        ("templates", &other_templates),
        ("seed", &other_seed),
        ("command", &designed),
    ] {
        assert_ne!(base.id(), doc.id(), "{what}: the same chart id");
        let theirs = footers(doc);
        for (p, (a, b)) in first.iter().zip(&theirs).enumerate() {
            // Compared without the page numbers: the designed chart has a design page more.
            let strip = |f: &str| f[..f.find("Page ").unwrap_or(f.len())].to_string();
            assert_ne!(
                strip(a),
                strip(b),
                "{what}: page {} footers alike: {a}",
                p + 1
            );
        }
    }
    assert!(
        footers(&designed)
            .iter()
            .all(|f| f.contains(&format!("designed chart {}", designed.id()))),
        "a designed chart says so on every page"
    );
}

/// The numbers of a list as the PDF prints it: "rows 5, 14, 23–25" → [5, 14, 23, 24, 25].
fn listed_rows(text: &str) -> Vec<usize> {
    let mut rows = Vec::new();
    for part in text.split([',', ' ', '\u{a0}']).filter(|p| !p.is_empty()) {
        match part.split_once('–') {
            Some((a, b)) => {
                if let (Ok(a), Ok(b)) = (a.parse::<usize>(), b.parse::<usize>()) {
                    rows.extend(a..=b);
                }
            }
            None => rows.extend(part.parse::<usize>().ok()),
        }
    }
    rows
}

/// The exceedance page names every row not to be rigged, FAIL and UNDECIDED apart, so
/// a reader can name them from the page (the plot labels them by the same numbers).
#[test]
fn the_exceedance_page_names_the_rows_that_do_not_pass() {
    let layout = Layout::embedded().expect("layout");
    let doc = sample_doc(&layout);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let pages = pdftotext(&write_temp("chart-exceedance.pdf", &bytes));
    let page = pages
        .iter()
        .find(|p| first_content_line(p).starts_with("Exceedance against mass"))
        .expect("an exceedance page");
    let flat = page.split_whitespace().collect::<Vec<_>>().join(" ");
    let between = |from: &str, to: &str| -> Vec<usize> {
        let at = flat
            .find(from)
            .unwrap_or_else(|| panic!("no {from:?}: {flat}"))
            + from.len();
        let rest = &flat[at..];
        listed_rows(&rest[..rest.find(to).unwrap_or(rest.len())])
    };
    let of = |v: Verdict| -> Vec<usize> {
        doc.rows
            .iter()
            .filter(|r| r.verdict == v)
            .map(|r| r.row)
            .collect()
    };
    assert_eq!(
        between("FAIL (triangles)", ";"),
        of(Verdict::Fail),
        "{flat}"
    );
    assert_eq!(
        between("UNDECIDED (squares)", "."),
        of(Verdict::Undecided),
        "{flat}"
    );
    assert!(
        flat.contains("logarithmic"),
        "the axes are said to be log: {flat}"
    );
}

/// Wherever a page shows the rig of a row that does not pass — its entry among the
/// reasons — DO NOT RIG stands in the entry's title beside its verdict.
#[test]
fn every_entry_of_a_row_not_to_be_rigged_says_do_not_rig() {
    let layout = Layout::embedded().expect("embedded layout");
    let doc = sample_doc(&layout);
    let bytes = pdf::render(&doc, &layout).expect("render");
    let path = write_temp("do-not-rig.pdf", &bytes);
    // A long title wraps: read the text as one line.
    let text = pdftotext(&path).join(" ").replace('\n', " ");
    let failing: Vec<&ChartRow> = doc
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .collect();
    assert!(!failing.is_empty(), "the sample has rows that do not pass");
    for r in failing {
        let head = format!("Row {} · ", r.row);
        let said = format!("{DO_NOT_RIG} — {}", r.verdict.label());
        // The entries that show the row's rig: up to the next entry, a "Parachutes …"
        // line follows the title (the change page's entries name transitions only).
        let entries: Vec<&str> = text
            .match_indices(&head)
            .map(|(i, _)| {
                let rest = &text[i + head.len()..];
                &rest[..rest.find("Row ").unwrap_or(rest.len())]
            })
            .filter(|e| e.contains("Parachutes "))
            .collect();
        assert!(
            !entries.is_empty(),
            "row {} has an entry with its rig",
            r.row
        );
        for e in entries {
            let title = &e[..e.find("Parachutes ").unwrap_or(e.len())];
            assert!(title.contains(&said), "{title}");
        }
    }
}

/// The embedded layout with one field of `chart-layout.json` set to `value` (a JSON
/// pointer), and notes with `extra` appended to the first chart-page note.
fn mutated_templates(pointer: &str, value: serde_json::Value, extra: &str) -> (String, String) {
    let mut layout: serde_json::Value =
        serde_json::from_str(include_str!("../templates/chart-layout.json")).expect("layout");
    if let Some(slot) = layout.pointer_mut(pointer) {
        *slot = value;
    }
    let marker = "## Chart pages\n- ";
    let notes = include_str!("../templates/notes.md");
    assert!(
        notes.contains(marker),
        "notes.md has no chart-page notes to extend"
    );
    let notes = notes.replacen(marker, &format!("{marker}{extra}"), 1);
    (serde_json::to_string_pretty(&layout).expect("json"), notes)
}

/// Fields of the layout the fuzz sets, each a JSON pointer.
const LAYOUT_FIELDS: &[&str] = &[
    "/page_size",
    "/page_width_mm",
    "/margins_mm/top",
    "/margins_mm/left",
    "/margins_mm/gutter",
    "/font_pt/body",
    "/font_pt/table",
    "/font_pt/title",
    "/rows_per_page",
    "/row_height_mm",
    "/header/left",
    "/footer/right",
    "/columns/0/title",
    "/columns/3/width_mm",
    "/columns/9/align",
    "/plot_dpi",
    "/sections",
];

fn adversarial_value() -> impl Strategy<Value = serde_json::Value> {
    use serde_json::json;
    prop_oneof![
        prop::sample::select(vec![
            json!(-1.0),
            json!(0),
            json!(1e-9),
            json!(4.5),
            json!(9.5),
            json!(60),
            json!(1200),
            json!(5000),
            json!(1e308),
            json!(null),
            json!(true),
            json!(""),
            json!("fill"),
            json!("a4"),
            json!("custom"),
            json!("rigger"),
            json!([]),
        ]),
        "[ -~\u{a0}-\u{17f}\u{2010}-\u{2030}\u{4e00}-\u{4e10}\u{1f4a5}]{0,40}"
            .prop_map(serde_json::Value::from),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Any template set is refused at once, in one line naming its file — or, once
    /// its checks before the Monte Carlo pass (the layout's own, every glyph, the
    /// notes' room), renders a chart: nothing that can be known from the templates
    /// fails late. (A cell too wide for its column depends on the chart's rows, and
    /// is the one late refusal allowed.)
    #[test]
    fn templates_are_refused_at_once_or_render(
        field in prop::sample::select(LAYOUT_FIELDS),
        value in adversarial_value(),
        extra in "[ -~\u{e9}\u{2013}\u{2264}\u{4e00}\u{1f4a5}]{0,30}",
    ) {
        let (layout_text, notes_text) = mutated_templates(field, value, &extra);
        let layout = match Layout::from_sources(
            "chart-layout.json", &layout_text, "notes.md", &notes_text,
        ) {
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.starts_with("chart-layout.json") || m.starts_with("notes.md"), "{m}");
                prop_assert!(!m.contains('\n'), "{m}");
                return Ok(());
            }
            Ok(l) => l,
        };
        if let Err(e) = pdf::check_layout(&layout) {
            let m = e.to_string();
            prop_assert!(m.starts_with("chart-layout.json") || m.starts_with("notes.md"), "{m}");
            prop_assert!(!m.contains('\n'), "{m}");
            return Ok(());
        }
        match pdf::render(&sample_doc(&layout), &layout) {
            Ok(bytes) => prop_assert!(bytes.starts_with(b"%PDF")),
            Err(e @ pdf::RenderError::CellTooWide { .. }) => prop_assert!(!e.to_string().contains('\n')),
            Err(e) => prop_assert!(false, "{field} passed the checks but failed late: {e}"),
        }
    }
}
