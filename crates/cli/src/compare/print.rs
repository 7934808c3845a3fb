//! The comparison as text: an aligned table for a terminal (comfy-table), or a GitHub
//! table (docs/REPRODUCTION.md embeds it), each with the notes below it.

use crate::text_table::plain_table;
use fbpack_paper::claims::{Report, Row};

/// How [`render`] lays out the rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Aligned columns for a terminal.
    Table,
    /// A GitHub table (for docs/REPRODUCTION.md).
    Markdown,
}

const HEADER: [&str; 7] = [
    "#",
    "claim",
    "paper",
    "fbpack (mean ± se)",
    "difference",
    "verdict",
    "data",
];

fn cells(r: &Row) -> [String; 7] {
    [
        r.claim.to_string(),
        r.what.clone(),
        r.paper.clone(),
        r.fbpack.clone(),
        r.difference.clone(),
        r.verdict.clone(),
        r.data.clone(),
    ]
}

/// The report as text: the table, then the notes.
pub fn render(rep: &Report, style: Style) -> String {
    let mut s = String::new();
    match style {
        Style::Table => {
            let rows: Vec<Vec<String>> = rep.rows.iter().map(|r| cells(r).to_vec()).collect();
            s.push_str(&plain_table(&HEADER, &[], &rows, true));
            s.push('\n');
            for (i, n) in rep.notes.iter().enumerate() {
                s.push_str(&format!("({}) {n}\n", i + 1));
            }
        }
        Style::Markdown => {
            let esc = |c: &str| c.replace('|', "\\|");
            let line = |r: &[String]| {
                let cols: Vec<String> = r.iter().map(|c| esc(c)).collect();
                format!("| {} |\n", cols.join(" | "))
            };
            s.push_str(&line(&HEADER.map(String::from)));
            s.push_str(&format!("|{}\n", "---|".repeat(HEADER.len())));
            for r in &rep.rows {
                s.push_str(&line(&cells(r)));
            }
            s.push('\n');
            for (i, n) in rep.notes.iter().enumerate() {
                s.push_str(&format!("{}. {}\n", i + 1, esc(n)));
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_writes_every_row_and_the_notes() {
        let rep = Report {
            rows: vec![Row {
                claim: 2,
                what: "a | b".into(),
                paper: "0.705".into(),
                fbpack: "0.7000 ± 0.0010".into(),
                difference: "-0.0050 ± 0.0010".into(),
                verdict: "outside (5.0 se)".into(),
                data: "study fig3".into(),
                value: None,
                diff: None,
            }],
            notes: vec!["without error bars".into()],
        };
        let md = render(&rep, Style::Markdown);
        let lines: Vec<&str> = md.lines().collect();
        assert_eq!(
            lines[0],
            "| # | claim | paper | fbpack (mean ± se) | difference | verdict | data |"
        );
        assert_eq!(lines[1], "|---|---|---|---|---|---|---|");
        assert_eq!(lines[2], "| 2 | a \\| b | 0.705 | 0.7000 ± 0.0010 | -0.0050 ± 0.0010 | outside (5.0 se) | study fig3 |");
        assert_eq!(lines[4], "1. without error bars");
        let t = render(&rep, Style::Table);
        let lines: Vec<&str> = t.lines().collect();
        // columns start where the header's do: "claim" after "#" and its two spaces
        assert_eq!(lines[0].find("claim"), Some(3), "{t}");
        assert_eq!(lines[2].find("a | b"), Some(3), "{t}");
        assert!(lines[0].starts_with("#  claim"), "{t}");
        assert!(lines[1].chars().all(|c| c == '-' || c == ' '), "{t}");
        assert!(lines[2].starts_with("2  a | b"), "{t}");
        assert!(lines.iter().all(|l| !l.ends_with(' ')), "{t}");
        assert_eq!(lines[4], "(1) without error bars");
    }
}
