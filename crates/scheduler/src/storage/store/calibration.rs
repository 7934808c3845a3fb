//! Calibrating the cost estimate on the finished jobs: CPU seconds per unit of cost, and
//! per setting (replicas folded).

use std::collections::HashMap;

use super::connection::Store;
use super::error::{Ctx, StoreError};
use crate::study::job::{setting_key, JobParams};

impl Store {
    /// CPU seconds per unit of [`JobParams::cost`] over the finished jobs, if any.
    pub fn seconds_per_cost(&self) -> Result<Option<f64>, StoreError> {
        let (cpu, cost): (Option<f64>, Option<f64>) = self
            .conn
            .query_row("SELECT sum(r.cpu_seconds), sum(j.cost) FROM results r JOIN jobs j ON j.key = r.job_key", [], |r| Ok((r.get(0)?, r.get(1)?)))
            .ctx(&self.path, "calibrating the cost estimate")?;
        Ok(match (cpu, cost) {
            (Some(c), Some(k)) if k > 0.0 && c > 0.0 => Some(c / k),
            _ => None,
        })
    }

    /// Mean CPU seconds of the finished jobs per setting: keyed by the canonical text of
    /// their parameters with the seed set to 0 ([`setting_key`]), with the number of jobs.
    /// Replicas of one setting cost about the same, so this predicts a pending seed better
    /// than [`Store::seconds_per_cost`] does.
    pub fn cpu_by_setting(&self) -> Result<HashMap<String, (f64, u64)>, StoreError> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT j.canonical, r.cpu_seconds FROM results r JOIN jobs j ON j.key = r.job_key",
            )
            .ctx(&self.path, "reading CPU seconds")?;
        let rows = stmt
            .query_map([], |r| Ok((r.get::<_, String>(0)?, r.get::<_, f64>(1)?)))
            .ctx(&self.path, "reading CPU seconds")?;
        let mut sums: HashMap<String, (f64, u64)> = HashMap::new();
        for row in rows {
            let (canonical, cpu) = row.ctx(&self.path, "reading CPU seconds")?;
            // a job of an older canonical format has no setting to match: skip it
            let Ok(p) = JobParams::from_canonical(&canonical) else {
                continue;
            };
            let e = sums.entry(setting_key(&p)).or_insert((0.0, 0));
            e.0 += cpu;
            e.1 += 1;
        }
        Ok(sums
            .into_iter()
            .map(|(k, (sum, n))| (k, (sum / n as f64, n)))
            .collect())
    }
}
