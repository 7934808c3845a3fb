//! The rows of `fbpack plot --rows FILE`: a JSON array of `fbpack_paper::figures::Row`
//! objects, or CSV with a header line (the `csv` crate), in the form `fbpack query`
//! writes as well.

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use fbpack_paper::figures::Row;

/// Reads rows from a JSON array of [`Row`] objects, or from CSV with a header line naming
/// the fields (any order; an empty cell is `None` for the optional fields). The format is
/// chosen by the extension: `.csv` is CSV, anything else JSON.
///
/// The output of `fbpack query --by gamma1,gamma2,x1,eps,eps_r,n --format json|csv` is
/// read as well: its nested `"phi": {"mean", "sem"}` / `"s": {...}` objects and its
/// `phi_sem` / `s_sem` columns map onto the `*_mean` / `*_stderr` fields, and its other
/// columns are ignored.
pub fn read_rows(path: &Path) -> Result<Vec<Row>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let is_csv = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let hint = "(rows from `fbpack query` need --by gamma1,gamma2,x1,eps,eps_r,n)";
    if is_csv {
        parse_rows_csv(&text)
            .with_context(|| format!("reading CSV rows from {} {hint}", path.display()))
    } else {
        parse_rows_json(&text)
            .with_context(|| format!("reading JSON rows from {} {hint}", path.display()))
    }
}

/// Parses the JSON form of [`read_rows`].
pub fn parse_rows_json(text: &str) -> Result<Vec<Row>> {
    let values: Vec<serde_json::Value> = serde_json::from_str(text)?;
    values
        .into_iter()
        .enumerate()
        .map(|(i, mut v)| {
            if let Some(o) = v.as_object_mut() {
                for (nested, prefix) in [("phi", "phi"), ("s", "s")] {
                    match o.remove(nested) {
                        Some(serde_json::Value::Object(st)) => {
                            let get =
                                |k: &str| st.get(k).cloned().unwrap_or(serde_json::Value::Null);
                            o.insert(format!("{prefix}_mean"), get("mean"));
                            // one replica has no standard error: no error bar
                            let sem = match get("sem") {
                                serde_json::Value::Null => serde_json::Value::from(0.0),
                                v => v,
                            };
                            o.insert(format!("{prefix}_stderr"), sem);
                        }
                        Some(serde_json::Value::Null) | None => {}
                        Some(other) => {
                            o.insert(nested.to_string(), other);
                        }
                    }
                }
            }
            serde_json::from_value(v).with_context(|| format!("row {i}"))
        })
        .collect()
}

/// The fields of [`Row`] (other CSV columns are ignored).
const ROW_FIELDS: [&str; 11] = [
    "gamma1",
    "gamma2",
    "x1",
    "eps",
    "eps_r",
    "n",
    "phi_mean",
    "phi_stderr",
    "s_mean",
    "s_stderr",
    "count",
];

/// Parses the CSV form of [`read_rows`]: a header naming the columns (any order, other
/// columns ignored), numbers in the cells, an empty cell for a missing optional field;
/// blank lines and lines starting with `#` are skipped.
pub fn parse_rows_csv(text: &str) -> Result<Vec<Row>> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let names: Vec<String> = reader
        .headers()
        .context("reading the header line")?
        .iter()
        .map(|n| match n {
            "phi_sem" => "phi_stderr".to_string(),
            "s_sem" => "s_stderr".to_string(),
            n => n.to_string(),
        })
        .collect();
    if names.iter().all(|n| n.is_empty()) {
        return Err(anyhow!("no header line"));
    }
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record?;
        let line = record.position().map_or(0, |p| p.line());
        // Build a JSON object and let serde check names, types and required fields.
        let mut obj = serde_json::Map::new();
        for (name, cell) in names.iter().zip(record.iter()) {
            if cell.is_empty() || !ROW_FIELDS.contains(&name.as_str()) {
                continue;
            }
            let v: f64 = cell
                .parse()
                .with_context(|| format!("line {line}: {name} = {cell:?} is not a number"))?;
            let value = if matches!(name.as_str(), "n" | "count") && v.fract() == 0.0 && v >= 0.0 {
                serde_json::Value::from(v as u64)
            } else {
                serde_json::Value::from(v)
            };
            obj.insert(name.clone(), value);
        }
        let row: Row = serde_json::from_value(serde_json::Value::Object(obj))
            .with_context(|| format!("line {line}"))?;
        rows.push(row);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_parse_with_empty_optional_cells_and_bad_ones_are_refused() {
        let text = "gamma1,gamma2,eps,eps_r,n,phi_mean,phi_stderr,s_mean,s_stderr,count\n0,,0.1,0.02,2000,0.64,0.001,,,10\n0.4,2,0.1,0.02,2000,0.66,0.002,0.03,0.001,9\n";
        let rows = parse_rows_csv(text).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].gamma2, None);
        assert_eq!(rows[0].s_mean, None);
        assert_eq!(rows[1].gamma2, Some(2.0));
        assert_eq!(rows[1].count, 9);
        assert!(parse_rows_csv("gamma1,eps\n0.4,x\n").is_err());
        assert!(parse_rows_csv("gamma1,eps\n0.4\n").is_err());
        // a required field (phi_mean) is missing
        assert!(
            parse_rows_csv("gamma1,eps,eps_r,n,phi_stderr,count\n0.4,0.1,0.02,2000,0.1,3\n")
                .is_err()
        );
    }

    #[test]
    fn rows_in_the_form_fbpack_query_writes_are_read() {
        let json = r#"[{"count": 3, "cpu_seconds_mean": 0.02, "eps": 0.1, "eps_r": 0.0,
            "gamma1": 0.4, "gamma2": null, "iterations_mean": 431.6, "n": 400,
            "phi": {"count": 3, "mean": 0.61, "sem": 0.0017, "std": 0.0029},
            "s": {"count": 3, "mean": 0.05, "sem": 0.004, "std": 0.007}, "x1": null},
            {"count": 1, "eps": 0.1, "eps_r": 0.0, "gamma1": 0.0, "n": 400,
            "phi": {"count": 1, "mean": 0.6, "sem": null, "std": null}, "s": null}]"#;
        let rows = parse_rows_json(json).unwrap();
        assert_eq!((rows[0].phi_mean, rows[0].phi_stderr), (0.61, 0.0017));
        assert_eq!(
            (rows[0].s_mean, rows[0].s_stderr),
            (Some(0.05), Some(0.004))
        );
        // one replica: no standard error, drawn without an error bar
        assert_eq!(
            (rows[1].phi_mean, rows[1].phi_stderr, rows[1].s_mean),
            (0.6, 0.0, None)
        );
        assert!(parse_rows_json(r#"[{"gamma1": 0.4, "phi": {"mean": 0.6}}]"#).is_err());
        let csv = "gamma1,gamma2,x1,eps,eps_r,n,count,phi_mean,phi_std,phi_sem,s_mean,s_std,s_sem,iterations_mean,cpu_seconds_mean\n\
                   0.4,2,0.5,0.1,0.02,400,3,0.6,0.003,0.0017,0.04,0.007,0.004,411,0.08\n";
        let rows = parse_rows_csv(csv).unwrap();
        assert_eq!(rows[0].phi_stderr, 0.0017);
        assert_eq!(rows[0].s_stderr, Some(0.004));
        assert_eq!(rows[0].x1, Some(0.5));
    }

    #[test]
    fn csv_rows_may_be_quoted_commented_and_spaced() {
        let text = "# rows\n\"gamma1\", eps ,eps_r,n,phi_mean,phi_stderr,count,note\n\n0.4, 0.1,0.02,2000,0.7,0.001,3,\"a, b\"\n";
        let rows = parse_rows_csv(text).unwrap();
        assert_eq!(rows.len(), 1);
        assert_eq!((rows[0].gamma1, rows[0].eps, rows[0].count), (0.4, 0.1, 3));
        // a count that is no whole number is refused
        let half =
            "gamma1,eps,eps_r,n,phi_mean,phi_stderr,count\n0.4,0.1,0.02,2000,0.7,0.001,2.5\n";
        assert!(parse_rows_csv(half).is_err());
        assert!(parse_rows_csv("").is_err());
    }
}
