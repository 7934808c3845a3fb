//! The text tables of `query`, `status`, `cost` and `compare`: columns separated by two
//! spaces, no borders, no trailing blanks, and where asked a rule of dashes under the
//! header (comfy-table with presets of our own); and [`Columns`], a header with rows that
//! becomes such a table or CSV (the `csv` crate).

use comfy_table::{CellAlignment, ColumnConstraint, ContentArrangement, Table};

/// comfy-table's characters: only the line under the header (`-`), everything else blank.
const RULED: &str = "     -             ";

/// Aligns `rows` under `header`; the columns whose index is in `right` are right-aligned
/// (numbers), the others left-aligned. With `rule`, a line of dashes under the header.
pub fn plain_table(header: &[&str], right: &[usize], rows: &[Vec<String>], rule: bool) -> String {
    let mut t = Table::new();
    t.load_preset(if rule {
        RULED
    } else {
        comfy_table::presets::NOTHING
    })
    .set_content_arrangement(ContentArrangement::Disabled)
    .set_header(header.to_vec());
    for r in rows {
        t.add_row(r.clone());
    }
    let last = header.len().saturating_sub(1);
    for (i, c) in t.column_iter_mut().enumerate() {
        c.set_padding((if i == 0 { 0 } else { 1 }, if i == last { 0 } else { 1 }));
        c.set_constraint(ColumnConstraint::ContentWidth);
        if right.contains(&i) {
            c.set_cell_alignment(CellAlignment::Right);
        }
    }
    let mut s: String = t
        .lines()
        .map(|l| l.trim_end().to_string())
        .collect::<Vec<_>>()
        .join("\n");
    s.push('\n');
    s
}

/// A header and rows of cells, to which columns can be added, written as a text table or
/// as CSV.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Columns {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of cells, as many as the header has names.
    pub rows: Vec<Vec<String>>,
}

impl Columns {
    /// Columns named `header`, no rows yet.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Columns {
        Columns {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a column: its name and one cell per row (missing cells are empty).
    pub fn push_column(&mut self, name: impl Into<String>, cells: Vec<String>) {
        self.header.push(name.into());
        let mut cells = cells.into_iter();
        for r in &mut self.rows {
            r.push(cells.next().unwrap_or_default());
        }
    }

    /// The table (no rule under the header), with the columns whose index is in `right`
    /// right-aligned.
    pub fn table(&self, right: &[usize]) -> String {
        let header: Vec<&str> = self.header.iter().map(String::as_str).collect();
        plain_table(&header, right, &self.rows, false)
    }

    /// The table with every column right-aligned (numbers), as `query` and `cost` print.
    pub fn right_aligned(&self) -> String {
        let all: Vec<usize> = (0..self.header.len()).collect();
        self.table(&all)
    }

    /// CSV with a header line (cells quoted where they need it).
    pub fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        // writing to memory fails only on a record of another length, which Columns
        // never holds
        let rows = std::iter::once(&self.header).chain(&self.rows);
        for r in rows {
            w.write_record(r).expect("a record of the header's length");
        }
        let bytes = w.into_inner().expect("writing to memory");
        String::from_utf8(bytes).expect("cells are text")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_grow_and_write_csv_with_quotes_where_needed() {
        let mut c = Columns::new(["job", "host"]);
        c.rows.push(vec!["a".into(), "node 1, rack \"x\"".into()]);
        c.rows.push(vec!["b".into(), String::new()]);
        c.push_column("z", vec!["6".into()]);
        assert_eq!(c.csv(), "job,host,z\na,\"node 1, rack \"\"x\"\"\",6\nb,,\n");
        let t = c.table(&[2]);
        // "node 1, rack \"x\"" is 16 wide: "host", 12 blanks, then the two between columns
        assert_eq!(t.lines().next(), Some("job  host              z"));
    }

    #[test]
    fn columns_line_up_with_two_spaces_and_a_rule_under_the_header() {
        let rows = vec![
            vec!["0.4".to_string(), "γ_m ≈ 0.4".into(), "12".into()],
            vec!["10".to_string(), "x".into(), "3".into()],
        ];
        let t = plain_table(&["gamma1", "claim", "n"], &[0, 2], &rows, true);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 4, "{t}");
        assert_eq!(lines[0], "gamma1  claim       n");
        assert!(lines[1].chars().all(|c| c == '-'), "{t}");
        assert_eq!(lines[1].chars().count(), lines[0].chars().count());
        // right-aligned numbers, left-aligned text; multi-byte text counts as one column each
        assert_eq!(lines[2], "   0.4  γ_m ≈ 0.4  12");
        assert_eq!(lines[3], "    10  x           3");
        assert!(t.ends_with("3\n"));
        // without the rule
        let bare = plain_table(&["gamma1", "claim", "n"], &[0, 2], &rows, false);
        let lines: Vec<&str> = bare.lines().collect();
        assert_eq!(lines.len(), 3, "{bare}");
        assert_eq!(lines[1], "   0.4  γ_m ≈ 0.4  12");
    }
}
