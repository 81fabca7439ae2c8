//! The solver's tables for people and for programs: [`tables_text`] writes them as
//! aligned text tables ([`crate::output::table::Table`]), [`write_tables_csv`] as one CSV in
//! long form through `csv::Writer`. Masses, thrusts, packs and clusters are in the
//! words of [`crate::output::wording`], the same as the chart's and `lookup`'s.

use std::io::Write;

use serde::Serialize;

use super::{row_number, PackRig, Tables, ThrustClass};
use crate::output::cells::safe_cell;
use crate::output::table::{Column, Table};
use crate::output::wording;

/// A ratio or velocity of the tables: two decimals.
fn two(x: f64) -> String {
    format!("{x:.2}")
}

/// The tables as readable text with the report's columns.
pub fn tables_text(t: &Tables) -> String {
    let [lo, hi] = t.v0_band_mps;
    let mut s = format!(
        "Parachute classes (Table 4): standard-atmosphere V0, target {} m/s, band {lo:.1}–{hi:.1} m/s judged at {} m/s\n",
        t.target_v0_mps, t.v0_band_resolution_mps
    );
    let mut chutes = Table::with_columns(vec![
        Column::right("from kg"),
        Column::right("to kg"),
        Column::left("parachutes"),
        Column::right("V0 from"),
        Column::right("V0 to"),
        Column::left("band"),
    ]);
    for c in &t.parachute_classes {
        chutes.push(vec![
            wording::mass(c.from_kg),
            wording::mass(c.to_kg),
            c.rig.words(),
            two(c.v0_from_mps),
            two(c.v0_to_mps),
            if c.in_band { "ok" } else { "OUT" }.to_string(),
        ]);
    }
    s += &chutes.text();
    s += &thrust_table_text(
        "Primary rocket classes (Table 8)",
        t.primary_target_ratio_g,
        &t.primary_classes,
        &t.skipped_levels.primary_kn,
    );
    s += &thrust_table_text(
        "Sustainer rocket classes (Table 9)",
        t.sustainer_target_ratio_g,
        &t.sustainer_classes,
        &t.skipped_levels.sustainer_kn,
    );
    let (p, q) = (
        t.thrust_ratio_summary.primary,
        t.thrust_ratio_summary.sustainer,
    );
    s += &format!(
        "\nThrust/mass ratio over all classes from {} (σ = (max − min)/7):\n  primary   {:.2}–{:.2} G, σ {:.3} G\n  sustainer {:.2}–{:.2} G, σ {:.3} G\n",
        wording::kg(t.min_mass_kg), p.min_g, p.max_g, p.sigma_g, q.min_g, q.max_g, q.sigma_g
    );
    s += "\nRigging chart (a load on a boundary takes the heavier row)\n";
    let mut rig = Table::with_columns(vec![
        Column::right("row"),
        Column::right("from kg"),
        Column::right("to kg"),
        Column::right("from lb"),
        Column::right("to lb"),
        Column::left("parachutes"),
        Column::right("primary kN"),
        Column::left("primary motors"),
        Column::right("sustainer kN"),
        Column::left("sustainer motors"),
        Column::right("probe m"),
        Column::right("delay s"),
    ]);
    for (i, r) in t.rigging_rows.iter().enumerate() {
        let range = t.row_range(i).unwrap_or_else(|| r.mass_range());
        rig.push(vec![
            row_number(i).to_string(),
            wording::mass(range.from_kg),
            wording::mass(range.to_kg),
            wording::mass(range.from_lb),
            wording::mass(range.to_lb),
            r.parachutes.words(),
            wording::quantity(r.primary.thrust_kn, 3),
            r.primary.words(),
            wording::quantity(r.sustainer.thrust_kn, 3),
            r.sustainer.words(),
            wording::quantity(r.probe_length_m, 3),
            wording::quantity(r.delay_s, 3),
        ]);
    }
    s += &rig.text();
    s
}

fn thrust_table_text(
    title: &str,
    target_g: f64,
    classes: &[ThrustClass],
    skipped: &[f64],
) -> String {
    let mut s = format!("\n{title}: target thrust/mass {target_g} G\n");
    let mut table = Table::with_columns(vec![
        Column::right("thrust kN"),
        Column::right("from kg"),
        Column::right("to kg"),
        Column::right("R/M from G"),
        Column::right("R/M to G"),
        Column::left("motors"),
    ]);
    for c in classes {
        table.push(vec![
            wording::quantity(c.pack.thrust_kn, 3),
            wording::mass(c.from_kg),
            wording::mass(c.to_kg),
            two(c.tmr_from_g),
            two(c.tmr_to_g),
            c.pack.words(),
        ]);
    }
    s += &table.text();
    if !skipped.is_empty() {
        let list: Vec<String> = skipped.iter().map(|&kn| wording::quantity(kn, 3)).collect();
        s += &format!(
            "  skipped levels (no motor combination): {} kN\n",
            list.join(", ")
        );
    }
    s
}

/// One line of [`write_tables_csv`]: the columns that do not apply to a table are
/// empty. Numbers are written as Rust prints them (shortest exact form, `900`, `6.8`).
#[derive(Debug, Default, Serialize)]
struct CsvRecord {
    table: &'static str,
    /// The rigging row's chart number ([`row_number`]); empty in the class tables.
    row: String,
    from_kg: String,
    to_kg: String,
    parachute_count: String,
    parachute_diameter_m: String,
    v0_from_mps: String,
    v0_to_mps: String,
    primary_thrust_kn: String,
    primary_motors: String,
    sustainer_thrust_kn: String,
    sustainer_motors: String,
    tmr_from_g: String,
    tmr_to_g: String,
    probe_length_m: String,
    delay_s: String,
}

fn num(v: f64) -> String {
    v.to_string()
}

/// The thrust class's columns of `pack`: its thrust and its motors.
fn pack_columns(p: &PackRig) -> (String, String) {
    (num(p.thrust_kn), safe_cell(&p.words()).into_owned())
}

/// Writes all tables as one CSV in long form: the `table` column is `parachute`,
/// `primary`, `sustainer` or `rig`, and each row fills the columns that apply to it
/// (the others are empty). Motors are in the chart's words, `2 × 100 kN + 2 × 50 kN`.
///
/// # Errors
/// Any error of the writer.
pub fn write_tables_csv(t: &Tables, out: impl Write) -> csv::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    for c in &t.parachute_classes {
        w.serialize(CsvRecord {
            table: "parachute",
            from_kg: num(c.from_kg),
            to_kg: num(c.to_kg),
            parachute_count: c.rig.count.to_string(),
            parachute_diameter_m: num(c.rig.diameter_m),
            v0_from_mps: num(c.v0_from_mps),
            v0_to_mps: num(c.v0_to_mps),
            ..CsvRecord::default()
        })?;
    }
    for (table, classes) in [
        ("primary", &t.primary_classes),
        ("sustainer", &t.sustainer_classes),
    ] {
        for c in classes {
            let (thrust, motors) = pack_columns(&c.pack);
            let mut record = CsvRecord {
                table,
                from_kg: num(c.from_kg),
                to_kg: num(c.to_kg),
                tmr_from_g: num(c.tmr_from_g),
                tmr_to_g: num(c.tmr_to_g),
                ..CsvRecord::default()
            };
            if table == "primary" {
                (record.primary_thrust_kn, record.primary_motors) = (thrust, motors);
            } else {
                (record.sustainer_thrust_kn, record.sustainer_motors) = (thrust, motors);
            }
            w.serialize(record)?;
        }
    }
    for (i, r) in t.rigging_rows.iter().enumerate() {
        let (primary_thrust_kn, primary_motors) = pack_columns(&r.primary);
        let (sustainer_thrust_kn, sustainer_motors) = pack_columns(&r.sustainer);
        w.serialize(CsvRecord {
            table: "rig",
            row: row_number(i).to_string(),
            from_kg: num(r.from_kg),
            to_kg: num(r.to_kg),
            parachute_count: r.parachutes.count.to_string(),
            parachute_diameter_m: num(r.parachutes.diameter_m),
            primary_thrust_kn,
            primary_motors,
            sustainer_thrust_kn,
            sustainer_motors,
            probe_length_m: num(r.probe_length_m),
            delay_s: num(r.delay_s),
            ..CsvRecord::default()
        })?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::tests::tables;

    #[test]
    fn csv_has_one_header_and_every_row() {
        let t = tables();
        let mut out = Vec::new();
        write_tables_csv(&t, &mut out).expect("write to memory");
        let mut reader = csv::Reader::from_reader(out.as_slice());
        let header = reader.headers().expect("a header").clone();
        assert_eq!(header.len(), 16);
        assert_eq!((&header[0], &header[1]), ("table", "row"));
        let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
        let expected = t.parachute_classes.len()
            + t.primary_classes.len()
            + t.sustainer_classes.len()
            + t.rigging_rows.len();
        assert_eq!(rows.len(), expected);
        // The first primary class of the embedded data: 60 kN as 6 × 10 kN, in the
        // primary columns only.
        let first = rows
            .iter()
            .find(|r| &r[0] == "primary")
            .expect("a primary class");
        assert_eq!((&first[8], &first[9]), ("60", "6 × 10 kN"));
        assert_eq!((&first[10], &first[11]), ("", ""));
        assert_eq!(&first[1], "", "a class has no chart row number");
        // The rigging rows carry the chart's numbers, 1 to n.
        let numbers: Vec<&str> = rows
            .iter()
            .filter(|r| &r[0] == "rig")
            .map(|r| r.get(1).unwrap_or(""))
            .collect();
        let want: Vec<String> = (1..=t.rigging_rows.len()).map(|n| n.to_string()).collect();
        assert_eq!(numbers, want);
    }

    #[test]
    fn the_last_row_ends_at_a_weight_the_chart_holds() {
        // 25,000 kg is 55,115.6 lb: the last line ends at 55,115 lb, not 55,116.
        let t = tables();
        let s = tables_text(&t);
        let last = s.lines().last().expect("a last line");
        assert!(last.contains(" 55,115 "), "{last}");
        assert!(!last.contains("55,116"), "{last}");
    }

    #[test]
    fn json_numbers_the_rigging_rows_as_the_chart() {
        let t = tables();
        let v = serde_json::to_value(&t).expect("serialises");
        let rows = v["rigging_rows"].as_array().expect("rows");
        assert_eq!(rows.len(), t.rigging_rows.len());
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(r["row"], serde_json::json!(row_number(i)), "{r}");
            assert_eq!(r["from_kg"], serde_json::json!(t.rigging_rows[i].from_kg));
        }
    }

    #[test]
    fn text_names_every_table() {
        let s = tables_text(&tables());
        for title in ["Table 4", "Table 8", "Table 9", "Rigging chart", "σ"] {
            assert!(s.contains(title), "{title}");
        }
    }

    #[test]
    fn text_rows_state_masses_as_the_chart_does() {
        // Every line of the rigging table opens with the row's kilograms and the
        // chart's whole-pound bounds, grouped, in the rows' order.
        let t = tables();
        let s = tables_text(&t);
        let rigging = s.split("Rigging chart").nth(1).expect("the rigging table");
        // The rest of the title line, the header, then one line per row.
        let lines: Vec<&str> = rigging.lines().skip(2).collect();
        assert_eq!(lines.len(), t.rigging_rows.len());
        for (i, (line, r)) in lines.iter().zip(&t.rigging_rows).enumerate() {
            let range = t.row_range(i).expect("a row");
            let first: Vec<&str> = line.split_whitespace().take(5).collect();
            let mut want = vec![row_number(i).to_string()];
            want.extend(
                [range.from_kg, range.to_kg, range.from_lb, range.to_lb].map(wording::mass),
            );
            assert_eq!(first, want, "{line}");
            assert!(line.contains(&r.primary.words()), "{line}");
        }
    }
}
