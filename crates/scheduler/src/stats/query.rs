//! Per-grid-point aggregates of finished jobs: seeds folded, mean, standard deviation and
//! standard error of φ and S, mean iterations and CPU seconds.
//!
//! ```no_run
//! use fbpack_scheduler::stats::query::{query, Selection};
//! use fbpack_scheduler::storage::store::Store;
//! use fbpack_scheduler::study::sweep::Param;
//! let store = Store::open_existing("fbpack.sqlite".as_ref()).unwrap();
//! let sel = Selection { study: Some("fig3".into()), filters: vec!["eps_r=0.02".parse().unwrap()] };
//! let table = query(&store, &sel, Some(&[Param::Gamma1])).unwrap();
//! for row in &table.rows {
//!     println!("{:?} {} ± {:?}", row.key, row.phi.mean, row.phi.sem);
//! }
//! ```
//!
//! The statistics are computed in Rust (two passes; the bundled SQLite has no `sqrt`).

use std::fmt;
use std::str::FromStr;

use rusqlite::types::Value as SqlValue;
use thiserror::Error;

use crate::storage::store::{ResultRow, Store, StoreError, JOB_COLUMNS, RESULT_COLUMNS};
use crate::study::job::JobParams;
use crate::study::sweep::Param;

/// A comparison operator of a filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `=` (or `==`)
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
}

impl Op {
    fn sql(self) -> &'static str {
        match self {
            Op::Eq => "=",
            Op::Ne => "!=",
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Ge => ">=",
        }
    }
}

/// A condition on a parameter: `eps_r=0.02`, `gamma1>=1`, `gamma2=null`.
#[derive(Clone, Debug, PartialEq)]
pub struct Filter {
    /// The parameter.
    pub param: Param,
    /// The comparison.
    pub op: Op,
    /// The value (`None`: SQL NULL, for `gamma2`/`x1` of one-species jobs).
    pub value: Option<f64>,
}

/// A filter that does not parse.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("bad condition `{text}`: {why}")]
pub struct FilterError {
    /// The text.
    pub text: String,
    /// What is wrong.
    pub why: String,
}

impl FromStr for Filter {
    type Err = FilterError;
    fn from_str(text: &str) -> Result<Filter, FilterError> {
        let err = |why: String| FilterError {
            text: text.to_string(),
            why,
        };
        let pos = text
            .find(['=', '!', '<', '>'])
            .ok_or_else(|| err("expected KEY=VALUE (or !=, <, <=, >, >=)".into()))?;
        let (key, rest) = text.split_at(pos);
        let (op, value) = [
            ("==", Op::Eq),
            ("!=", Op::Ne),
            ("<=", Op::Le),
            (">=", Op::Ge),
            ("=", Op::Eq),
            ("<", Op::Lt),
            (">", Op::Gt),
        ]
        .iter()
        .find_map(|(s, op)| rest.strip_prefix(s).map(|v| (*op, v)))
        .ok_or_else(|| err("expected one of = != < <= > >=".into()))?;
        let key = key.trim();
        let param = Param::from_name(key).ok_or_else(|| {
            err(format!(
                "unknown parameter `{key}`: the parameters are {}",
                Param::SETTABLE
                    .iter()
                    .map(|p| p.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        let value = value.trim();
        let value = if value.eq_ignore_ascii_case("null") {
            if !matches!(op, Op::Eq | Op::Ne) {
                return Err(err("null compares with = or != only".into()));
            }
            None
        } else {
            Some(
                value
                    .parse::<f64>()
                    .map_err(|_| err(format!("`{value}` is not a number")))?,
            )
        };
        Ok(Filter { param, op, value })
    }
}

impl fmt::Display for Filter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value {
            Some(v) => write!(f, "{}{}{v}", self.param, self.op.sql()),
            None => write!(f, "{}{}null", self.param, self.op.sql()),
        }
    }
}

/// Which finished jobs: of one study (or all), meeting every filter.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Selection {
    /// Study name.
    pub study: Option<String>,
    /// Conditions, all of which must hold.
    pub filters: Vec<Filter>,
}

impl Selection {
    /// The SQL condition on `jobs j` and its arguments.
    pub(crate) fn sql(&self, store: &Store) -> Result<(String, Vec<SqlValue>), StoreError> {
        let mut clause = vec!["1".to_string()];
        let mut args = Vec::new();
        if let Some(name) = &self.study {
            let id = store.study_id(name)?;
            clause.push(
                "EXISTS (SELECT 1 FROM study_jobs s WHERE s.study_id = ? AND s.job_key = j.key)"
                    .into(),
            );
            args.push(SqlValue::Integer(id));
        }
        for f in &self.filters {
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
}

impl Store {
    /// Finished jobs, filtered like [`query`] (study and conditions), in id order.
    pub fn results(&self, sel: &Selection) -> Result<Vec<ResultRow>, StoreError> {
        let e = self.sql_err("reading results");
        let (clause, args) = sel.sql(self)?;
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

/// Mean, sample standard deviation and standard error of the mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// Number of values.
    pub count: u64,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (`n − 1`); `None` for a single value.
    pub std: Option<f64>,
    /// Standard error of the mean, `std / √n`; `None` for a single value.
    pub sem: Option<f64>,
}

impl Stats {
    /// Statistics of the values (`None` if there are none).
    pub fn of(values: &[f64]) -> Option<Stats> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let (std, sem) = if values.len() > 1 {
            let var = values.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0);
            let std = var.sqrt();
            (Some(std), Some(std / n.sqrt()))
        } else {
            (None, None)
        };
        Some(Stats {
            count: values.len() as u64,
            mean,
            std,
            sem,
        })
    }
}

/// The aggregates of one grid point (seeds folded).
#[derive(Clone, Debug, PartialEq)]
pub struct GroupRow {
    /// The values of the grouping parameters, in the order of [`QueryTable::by`]
    /// (`None`: NULL, e.g. `gamma2` of a one-species job).
    pub key: Vec<Option<f64>>,
    /// Number of finished jobs (seeds) folded.
    pub count: u64,
    /// Packing fraction φ.
    pub phi: Stats,
    /// Nematic order S, over the jobs that have one (rods).
    pub nematic_s: Option<Stats>,
    /// Mean iterations.
    pub iterations_mean: f64,
    /// Mean CPU seconds.
    pub cpu_seconds_mean: f64,
}

/// The result of [`query`].
#[derive(Clone, Debug, PartialEq)]
pub struct QueryTable {
    /// The grouping parameters.
    pub by: Vec<Param>,
    /// One row per distinct value of `by`, in ascending order.
    pub rows: Vec<GroupRow>,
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
    let (clause, args) = sel.sql(store)?;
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
    let mut group: Option<Group> = None;
    while let Some(r) = rows.next().map_err(ctx)? {
        let key: Vec<Option<f64>> = (0..k)
            .map(|i| r.get::<_, Option<f64>>(i))
            .collect::<Result<_, _>>()
            .map_err(ctx)?;
        let phi: f64 = r.get(k).map_err(ctx)?;
        let s: Option<f64> = r.get(k + 1).map_err(ctx)?;
        let it: i64 = r.get(k + 2).map_err(ctx)?;
        let cpu: f64 = r.get(k + 3).map_err(ctx)?;
        if !group.as_ref().is_some_and(|g| same_key(&g.key, &key)) {
            if let Some(g) = group.take() {
                out.push(g.row());
            }
            group = Some(Group {
                key,
                phi: Vec::new(),
                s: Vec::new(),
                iterations: 0.0,
                cpu: 0.0,
            });
        }
        let g = group.as_mut().expect("set above");
        g.phi.push(phi);
        g.s.extend(s);
        g.iterations += it as f64;
        g.cpu += cpu;
    }
    if let Some(g) = group.take() {
        out.push(g.row());
    }
    Ok(QueryTable { by, rows: out })
}

/// The rows of one grid point while they are read.
struct Group {
    key: Vec<Option<f64>>,
    phi: Vec<f64>,
    s: Vec<f64>,
    iterations: f64,
    cpu: f64,
}

impl Group {
    fn row(self) -> GroupRow {
        let n = self.phi.len() as f64;
        GroupRow {
            count: self.phi.len() as u64,
            phi: Stats::of(&self.phi).expect("a group has a row"),
            nematic_s: Stats::of(&self.s),
            iterations_mean: self.iterations / n,
            cpu_seconds_mean: self.cpu / n,
            key: self.key,
        }
    }
}

fn same_key(a: &[Option<f64>], b: &[Option<f64>]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| x.map(f64::to_bits) == y.map(f64::to_bits))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filters_parse() {
        let f: Filter = "eps_r=0.02".parse().unwrap();
        assert_eq!(
            f,
            Filter {
                param: Param::EpsR,
                op: Op::Eq,
                value: Some(0.02)
            }
        );
        let f: Filter = " gamma1 >= 1 ".parse().unwrap();
        assert_eq!((f.param, f.op, f.value), (Param::Gamma1, Op::Ge, Some(1.0)));
        let f: Filter = "gamma2!=null".parse().unwrap();
        assert_eq!((f.op, f.value), (Op::Ne, None));
        for (bad, why) in [
            ("eps", "expected KEY=VALUE"),
            ("temp=3", "unknown parameter `temp`"),
            ("eps=x", "not a number"),
            ("gamma2<null", "null"),
        ] {
            let e = bad.parse::<Filter>().unwrap_err().to_string();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }

    #[test]
    fn stats_match_the_textbook() {
        let s = Stats::of(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(s.mean, 2.5);
        let var: f64 = (2.25 + 0.25 + 0.25 + 2.25) / 3.0;
        assert!((s.std.unwrap() - var.sqrt()).abs() < 1e-15);
        assert!((s.sem.unwrap() - var.sqrt() / 2.0).abs() < 1e-15);
        let one = Stats::of(&[0.6]).unwrap();
        assert_eq!((one.mean, one.std, one.sem), (0.6, None, None));
        assert!(Stats::of(&[]).is_none());
    }
}
