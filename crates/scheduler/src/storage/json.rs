//! The JSON forms of query tables and result rows, one for every reader: `fbpack query
//! --format json`, `fbpack export --format json` and the API of `fbpack serve` give the
//! same objects with the same keys.

use serde_json::{json, Map, Value};

use crate::storage::store::ResultRow;
use fbpack_stats::aggregate::{QueryTable, Stats};

/// `{"mean", "std", "sem", "count"}`, or `null`.
pub fn stats(st: Option<&Stats>) -> Value {
    st.map_or(
        Value::Null,
        |st| json!({"mean": st.mean, "std": st.std, "sem": st.sem, "count": st.count}),
    )
}

/// One object per row of a query table: the grouping parameters by name (integers as
/// integers, `null` where a row has none), `count`, `phi` and `s` statistics, and the
/// mean iterations and CPU seconds.
pub fn table_rows(t: &QueryTable) -> Vec<Value> {
    t.rows
        .iter()
        .map(|r| {
            let mut o = Map::new();
            for (p, v) in t.by.iter().zip(&r.key) {
                let val = match v {
                    None => Value::Null,
                    Some(x) if p.is_integer() => json!(*x as i64),
                    Some(x) => json!(x),
                };
                o.insert(p.name().to_string(), val);
            }
            o.insert("count".into(), json!(r.count));
            o.insert("phi".into(), stats(Some(&r.phi)));
            o.insert("s".into(), stats(r.nematic_s.as_ref()));
            o.insert("iterations_mean".into(), json!(r.iterations_mean));
            o.insert("cpu_seconds_mean".into(), json!(r.cpu_seconds_mean));
            Value::Object(o)
        })
        .collect()
}

/// A finished job's result: its id and parameters, φ, S, iterations, convergence, CPU
/// and wall seconds, attempts, and where, when and by which build it was computed.
pub fn result(r: &ResultRow) -> Value {
    json!({
        "job": r.id,
        "params": r.params,
        "phi": r.phi,
        "nematic_s": r.nematic_s,
        "iterations": r.iterations,
        "contraction_iterations": r.contraction_iterations,
        "phi_contraction": r.phi_contraction,
        "converged": r.converged,
        "cpu_seconds": r.cpu_seconds,
        "wall_seconds": r.wall_seconds,
        "attempts": r.attempts,
        "fbpack_version": r.fbpack_version,
        "fbpack_commit": r.fbpack_commit,
        "host": r.host,
        "started_at": r.started_at,
        "finished_at": r.finished_at,
    })
}
