//! A study's grid-point table as a file: `/study/NAME/query.csv` and `query.json`
//! (`?by=`, `?where=` as on the page), the columns and objects of `fbpack query --format
//! csv` and `--format json` without the stored contact columns (`fbpack query` adds
//! those).

use fbpack_scheduler::storage::json::table_rows;
use fbpack_scheduler::storage::query::query;
use fbpack_scheduler::storage::store::Store;
use fbpack_stats::aggregate::QueryTable;
use fbpack_stats::select::Selection;

use crate::error::Fail;
use crate::params::DOWNLOAD_PARAMS;
use crate::reply::Download;
use crate::state::App;

/// The table of study `name` for the query string `q`.
fn table(app: &App, store: &Store, name: &str, q: Option<&str>) -> Result<QueryTable, Fail> {
    store.study_id(name)?;
    let p = app.params(q, DOWNLOAD_PARAMS)?;
    let sel = Selection {
        study: Some(name.to_string()),
        filters: p.filters,
    };
    Ok(query(store, &sel, p.by.as_deref())?)
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

/// The CSV text of a table: the grouping parameters (integers as integers, empty where
/// a row has none), then count, φ and S mean, sd and se, mean iterations and CPU seconds.
pub fn csv(t: &QueryTable) -> String {
    let mut head: Vec<String> = t.by.iter().map(|p| p.name().to_string()).collect();
    head.extend(
        [
            "count",
            "phi_mean",
            "phi_std",
            "phi_sem",
            "s_mean",
            "s_std",
            "s_sem",
            "iterations_mean",
            "cpu_seconds_mean",
        ]
        .map(String::from),
    );
    let mut out = head.join(",") + "\n";
    for r in &t.rows {
        let mut cells: Vec<String> =
            t.by.iter()
                .zip(&r.key)
                .map(|(p, v)| match v {
                    None => String::new(),
                    Some(x) if p.is_integer() => format!("{}", *x as i64),
                    Some(x) => format!("{x}"),
                })
                .collect();
        cells.push(r.count.to_string());
        cells.extend([format!("{}", r.phi.mean), opt(r.phi.std), opt(r.phi.sem)]);
        let s = r
            .nematic_s
            .map_or([None, None, None], |st| [Some(st.mean), st.std, st.sem]);
        cells.extend(s.map(opt));
        cells.push(format!("{}", r.iterations_mean));
        cells.push(format!("{}", r.cpu_seconds_mean));
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// `/study/NAME/query.csv`.
pub fn query_csv(app: &App, store: &Store, name: &str, q: Option<&str>) -> Result<Download, Fail> {
    let t = table(app, store, name, q)?;
    Ok(Download {
        content_type: "text/csv; charset=utf-8",
        filename: format!("{name}.csv"),
        body: csv(&t),
    })
}

/// `/study/NAME/query.json`.
pub fn query_json(app: &App, store: &Store, name: &str, q: Option<&str>) -> Result<Download, Fail> {
    let t = table(app, store, name, q)?;
    let mut body = serde_json::to_string_pretty(&table_rows(&t)).expect("plain values serialise");
    body.push('\n');
    Ok(Download {
        content_type: "application/json",
        filename: format!("{name}.json"),
        body,
    })
}
