//! Tables of text for the terminal, and the same cells as CSV: columns with a header
//! and an alignment, rows of cells already in words (see [`crate::output::wording`]).
//!
//! The text form pads every column to its widest cell (header included), puts two
//! spaces between columns and trims the end of each line; numbers are right-aligned,
//! words left-aligned. The CSV form writes the header and the cells through
//! `csv::Writer`. The solver's tables, the studies' tables and `lookup`'s rig are
//! written with it.

use std::io;

/// How a column's cells sit in its width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Flush left (words).
    Left,
    /// Flush right (numbers).
    Right,
}

/// One column: its header and alignment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// Header text; a table whose headers are all empty prints no header line.
    pub header: String,
    /// Alignment of the header and the cells.
    pub align: Align,
}

impl Column {
    /// A right-aligned column (numbers).
    pub fn right(header: impl Into<String>) -> Column {
        Column {
            header: header.into(),
            align: Align::Right,
        }
    }

    /// A left-aligned column (words).
    pub fn left(header: impl Into<String>) -> Column {
        Column {
            header: header.into(),
            align: Align::Left,
        }
    }
}

/// A table: columns and rows of formatted cells.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Table {
    /// The columns, in print order.
    pub columns: Vec<Column>,
    /// Rows, each one cell per column.
    pub rows: Vec<Vec<String>>,
    /// Spaces before every line of the text form.
    pub indent: usize,
}

impl Table {
    /// A table of right-aligned columns with these headers and no rows.
    pub fn new(header: &[&str]) -> Table {
        Table::with_columns(header.iter().map(|h| Column::right(*h)).collect())
    }

    /// A table with these columns and no rows.
    pub(crate) fn with_columns(columns: Vec<Column>) -> Table {
        Table {
            columns,
            rows: Vec::new(),
            indent: 0,
        }
    }

    /// The same table with every text line indented by `spaces`.
    pub(crate) fn indented(mut self, spaces: usize) -> Table {
        self.indent = spaces;
        self
    }

    /// Add a row (one cell per column).
    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(row.len(), self.columns.len(), "one cell per column");
        self.rows.push(row);
    }

    /// The headers in order.
    pub fn header(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|c| c.header.as_str())
    }

    /// The aligned text, one line per row after the header line.
    pub fn text(&self) -> String {
        let mut widths: Vec<usize> = self.header().map(|h| h.chars().count()).collect();
        for row in &self.rows {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let line = |cells: &mut dyn Iterator<Item = &str>| {
            let padded: Vec<String> = cells
                .zip(self.columns.iter().zip(&widths))
                .map(|(cell, (col, &w))| match col.align {
                    Align::Left => format!("{cell:<w$}"),
                    Align::Right => format!("{cell:>w$}"),
                })
                .collect();
            let text = padded.join("  ");
            format!("{:indent$}{}\n", "", text.trim_end(), indent = self.indent)
        };
        let mut s = String::new();
        if self.header().any(|h| !h.is_empty()) {
            s += &line(&mut self.header());
        }
        for row in &self.rows {
            s += &line(&mut row.iter().map(String::as_str));
        }
        s
    }

    /// The header and the rows as CSV.
    ///
    /// # Errors
    /// Any error of the writer.
    pub fn write_csv(&self, out: impl io::Write) -> csv::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        super::cells::write_record(&mut w, self.header())?;
        for row in &self.rows {
            super::cells::write_record(&mut w, row)?;
        }
        w.flush()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut t = Table::with_columns(vec![
            Column::right("kg"),
            Column::left("motors"),
            Column::right("G"),
        ]);
        t.push(vec!["900".into(), "6 × 10 kN".into(), "6.80".into()]);
        t.push(vec!["1,020".into(), "8 × 10 kN".into(), "8.00".into()]);
        t
    }

    #[test]
    fn columns_are_padded_to_the_widest_cell_and_aligned() {
        assert_eq!(
            sample().text(),
            "   kg  motors        G\n  900  6 × 10 kN  6.80\n1,020  8 × 10 kN  8.00\n"
        );
    }

    #[test]
    fn a_last_left_column_leaves_no_trailing_spaces() {
        let mut t = Table::with_columns(vec![Column::left("a"), Column::left("b")]);
        t.push(vec!["x".into(), "long".into()]);
        t.push(vec!["y".into(), "s".into()]);
        assert_eq!(t.text(), "a  b\nx  long\ny  s\n");
    }

    #[test]
    fn empty_headers_print_no_header_line_and_indent_applies() {
        let mut t = Table::with_columns(vec![Column::left(""), Column::left("")]).indented(2);
        t.push(vec!["Probe:".into(), "3.42 m".into()]);
        t.push(vec!["Parachutes:".into(), "4 × 9.8 m".into()]);
        assert_eq!(
            t.text(),
            "  Probe:       3.42 m\n  Parachutes:  4 × 9.8 m\n"
        );
    }

    #[test]
    fn csv_has_the_header_and_the_same_cells() {
        let mut out = Vec::new();
        sample().write_csv(&mut out).expect("write to memory");
        assert_eq!(
            String::from_utf8(out).expect("utf-8"),
            "kg,motors,G\n900,6 × 10 kN,6.80\n\"1,020\",8 × 10 kN,8.00\n"
        );
    }
}
