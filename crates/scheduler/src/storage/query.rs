//! The reads behind the statistics: a [`Selection`] as an SQL condition, the finished
//! jobs' result rows ([`Store::results`]), their observations in key order (read by the
//! database's `RowSource`, [`crate::storage::analyses`]) and [`query`], which folds them into a [`QueryTable`].
//!
//! ```no_run
//! use fbpack_stats::select::Selection;
//! use fbpack_scheduler::storage::query::query;
//! use fbpack_scheduler::storage::store::Store;
//! use fbpack_scheduler::study::sweep::Param;
//! let store = Store::open_existing("fbpack.sqlite".as_ref()).unwrap();
//! let sel = Selection { study: Some("fig3".into()), filters: vec!["eps_r=0.02".parse().unwrap()] };
//! let table = query(&store, &sel, Some(&[Param::Gamma1])).unwrap();
//! for row in &table.rows {
//!     println!("{:?} {} ± {:?}", row.key, row.phi.mean, row.phi.sem);
//! }
//! ```

use rusqlite::types::Value as SqlValue;

use crate::storage::store::{ResultRow, Store, StoreError, JOB_COLUMNS, RESULT_COLUMNS};
use crate::study::job::JobParams;
use crate::study::sweep::Param;
use fbpack_stats::aggregate::{fold, Observation, QueryTable};
use fbpack_stats::select::{Op, Selection};

/// The SQL condition of a selection on `jobs j` and its arguments.
pub(crate) fn selection_sql(
    sel: &Selection,
    store: &Store,
) -> Result<(String, Vec<SqlValue>), StoreError> {
    let mut clause = vec!["1".to_string()];
    let mut args = Vec::new();
    if let Some(name) = &sel.study {
        let id = store.study_id(name)?;
        clause.push(
            "EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ? AND s.job_key = j.key)".into(),
        );
        args.push(SqlValue::Integer(id));
    }
    for f in &sel.filters {
        // the column name comes from Param::name (a fixed list), never from the user
        let col = f.param.name();
        match (f.value, f.op) {
            (None, Op::Eq) => clause.push(format!("j.{col} IS NULL")),
            (None, _) => clause.push(format!("j.{col} IS NOT NULL")),
            (Some(v), op) => {
                clause.push(format!("j.{col} {} ?", op.sql()));
                args.push(SqlValue::Real(v));
            }
        }
    }
    Ok((clause.join(" AND "), args))
}

impl Store {
    /// Finished jobs, filtered like [`query`] (study and conditions), in id order.
    pub fn results(&self, sel: &Selection) -> Result<Vec<ResultRow>, StoreError> {
        let e = self.sql_err("reading results");
        let (clause, args) = selection_sql(sel, self)?;
        let sql = format!(
            "SELECT {JOB_COLUMNS}, {RESULT_COLUMNS}
             FROM results r JOIN jobs j ON j.key = r.job_key WHERE {clause} ORDER BY j.id"
        );
        let mut stmt = self.conn().prepare(&sql).map_err(&e)?;
        let rows = stmt
            .query_map(rusqlite::params_from_iter(args.iter()), |r| {
                let id: String = r.get(0)?;
                let canonical: String = r.get(1)?;
                let params = JobParams::from_canonical(&canonical).map_err(|e| {
                    rusqlite::Error::FromSqlConversionFailure(
                        1,
                        rusqlite::types::Type::Text,
                        Box::new(e),
                    )
                })?;
                ResultRow::from_row(id, params, r, 2)
            })
            .map_err(&e)?;
        rows.collect::<Result<Vec<_>, _>>().map_err(&e)
    }
}

/// The parameters to group by when none are given: the study's grid keys, or every
/// parameter but the seed.
pub fn default_by(store: &Store, sel: &Selection) -> Result<Vec<Param>, StoreError> {
    match &sel.study {
        Some(s) => store.grid_keys(s),
        None => Ok(Param::SETTABLE
            .into_iter()
            .filter(|p| *p != Param::Seed)
            .collect()),
    }
}

/// Aggregates the selected finished jobs per distinct value of `by` (default:
/// [`default_by`]).
pub fn query(
    store: &Store,
    sel: &Selection,
    by: Option<&[Param]>,
) -> Result<QueryTable, StoreError> {
    let by: Vec<Param> = match by {
        Some(b) => b.to_vec(),
        None => default_by(store, sel)?,
    };
    let observations = observations(store, sel, &by)?;
    Ok(fold(by, observations))
}

/// The selected finished jobs, keyed by the columns of `by`, in key order.
pub(crate) fn observations(
    store: &Store,
    sel: &Selection,
    by: &[Param],
) -> Result<Vec<Observation>, StoreError> {
    let (clause, args) = selection_sql(sel, store)?;
    let cols: Vec<String> = by.iter().map(|p| format!("j.{}", p.name())).collect();
    let select = cols.iter().map(|c| format!("{c}, ")).collect::<String>();
    let order = if cols.is_empty() {
        String::new()
    } else {
        format!("ORDER BY {}", cols.join(", "))
    };
    let sql = format!(
        "SELECT {select}r.phi, r.nematic_s, r.iterations, r.cpu_seconds
         FROM results r JOIN jobs j ON j.key = r.job_key WHERE {clause} {order}"
    );
    let ctx = &store.sql_err("querying results");
    let mut stmt = store.conn().prepare(&sql).map_err(ctx)?;
    let k = by.len();
    let mut rows = stmt
        .query(rusqlite::params_from_iter(args.iter()))
        .map_err(ctx)?;
    let mut out = Vec::new();
    while let Some(r) = rows.next().map_err(ctx)? {
        let key: Vec<Option<f64>> = (0..k)
            .map(|i| r.get::<_, Option<f64>>(i))
            .collect::<Result<_, _>>()
            .map_err(ctx)?;
        let iterations: i64 = r.get(k + 2).map_err(ctx)?;
        out.push(Observation {
            key,
            phi: r.get(k).map_err(ctx)?,
            nematic_s: r.get(k + 1).map_err(ctx)?,
            iterations: iterations as u64,
            cpu_seconds: r.get(k + 3).map_err(ctx)?,
        });
    }
    Ok(out)
}
