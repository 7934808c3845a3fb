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

/// The CSV text of a table (the cells of `fbpack query --format csv`, from the stats
/// crate; none of them holds a comma or a quote).
pub fn csv(t: &QueryTable) -> String {
    let mut out = t.csv_header().join(",") + "\n";
    for cells in t.csv_cells() {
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
