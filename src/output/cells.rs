//! Every CSV this tool writes goes through [`write_record`]: a text field a spreadsheet
//! would run as a formula (one starting with `=`, `+`, `-`, `@`, a tab or a carriage
//! return, as OWASP's advice on CSV injection lists them) is written with a leading
//! apostrophe, so it opens as the text it is; a number (`-3.5`) is left a number; and
//! no field is an infinity or NaN. [`read_cell`] undoes the apostrophe where a CSV this
//! tool wrote is read back.

use std::borrow::Cow;
use std::io;

/// The characters a spreadsheet takes as the start of a formula.
const FORMULA_START: [char; 6] = ['=', '+', '-', '@', '\t', '\r'];

/// Whether `s` reads as a finite number.
fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok_and(f64::is_finite)
}

/// Whether `s` (its own leading apostrophes aside) would run as a formula.
fn needs_guard(s: &str) -> bool {
    let core = s.trim_start_matches('\'');
    core.starts_with(FORMULA_START) && !is_number(core)
}

/// `s` as it is safe to write into a CSV cell: with a leading apostrophe where it
/// would run as a formula (a text that already starts with apostrophes before such a
/// character gets one more, so [`read_cell`] gives it back exactly).
pub fn safe_cell(s: &str) -> Cow<'_, str> {
    if needs_guard(s) {
        Cow::Owned(format!("'{s}"))
    } else {
        Cow::Borrowed(s)
    }
}

/// A cell of a CSV this tool wrote, as it was before [`safe_cell`].
pub fn read_cell(s: &str) -> &str {
    match s.strip_prefix('\'') {
        Some(rest) if needs_guard(rest) => rest,
        _ => s,
    }
}

/// Whether `s` is an infinity or NaN as Rust prints one (`inf`, `-inf`, `NaN`).
fn not_finite(s: &str) -> bool {
    s.parse::<f64>().is_ok_and(|x| !x.is_finite())
}

/// Write one record of `fields`, each through [`safe_cell`].
///
/// # Errors
/// The writer's, or `InvalidData` naming the field when one is an infinity or NaN
/// (no output of this tool holds one).
pub fn write_record<W: io::Write, I, S>(w: &mut csv::Writer<W>, fields: I) -> csv::Result<()>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    let cells: Vec<S> = fields.into_iter().collect();
    if let Some(bad) = cells.iter().position(|c| not_finite(c.as_ref())) {
        return Err(csv::Error::from(io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "field {} is `{}`, not a finite number",
                bad + 1,
                cells[bad].as_ref()
            ),
        )));
    }
    w.write_record(cells.iter().map(|c| safe_cell(c.as_ref()).into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_formula_is_neutralised_a_number_is_not_and_both_read_back() {
        for (raw, written) in [
            ("=HYPERLINK(\"x\")", "'=HYPERLINK(\"x\")"),
            ("+1+2", "'+1+2"),
            ("-", "'-"),
            ("@SUM(A1)", "'@SUM(A1)"),
            ("\tx", "'\tx"),
            ("\rx", "'\rx"),
            ("'=x", "''=x"),
            ("-3.5", "-3.5"),
            ("+2", "+2"),
            ("-1e5", "-1e5"),
            ("'x", "'x"),
            ("A1", "A1"),
            ("", ""),
            ("4 × 9.8 m", "4 × 9.8 m"),
        ] {
            assert_eq!(safe_cell(raw), written, "{raw:?}");
            assert_eq!(read_cell(written), raw, "{written:?}");
        }
    }

    #[test]
    fn an_infinity_or_nan_is_refused() {
        for bad in ["inf", "-inf", "NaN"] {
            let mut w = csv::Writer::from_writer(Vec::new());
            let e = write_record(&mut w, ["1", bad]).expect_err(bad);
            assert!(e.to_string().contains("field 2"), "{e}");
        }
        let mut w = csv::Writer::from_writer(Vec::new());
        write_record(&mut w, ["=1", "-2"]).expect("written");
        let bytes = w.into_inner().expect("flushed");
        assert_eq!(String::from_utf8(bytes).expect("utf-8"), "'=1,-2\n");
    }
}
