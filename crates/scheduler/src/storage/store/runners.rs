//! Runners (one `fbpack run` process each): registering, heartbeats with progress, and
//! requeueing the jobs of runners that are gone.

use rusqlite::{params, Connection};

use super::connection::Store;
use super::error::{Ctx, StoreError};
use super::host::{host_name, now, pid_alive};

impl Store {
    /// Registers a runner (one `fbpack run` process) and returns its id.
    pub fn register_runner(&mut self, host: &str, pid: u32) -> Result<i64, StoreError> {
        let t = now();
        self.conn
            .execute(
                "INSERT INTO runners (host, pid, started_at, heartbeat_at) VALUES (?1, ?2, ?3, ?3)",
                params![host, pid, t],
            )
            .ctx(&self.path, "registering the runner")?;
        Ok(self.conn.last_insert_rowid())
    }

    /// Removes a runner, requeueing any job it still holds.
    pub fn remove_runner(&mut self, runner: i64) -> Result<(), StoreError> {
        let p = self.path.clone();
        let tx = self.begin("removing the runner")?;
        drop_runner(&tx, runner).ctx(&p, "removing the runner")?;
        tx.commit().ctx(&p, "removing the runner")
    }

    /// Refreshes a runner's heartbeat and records the progress of its running jobs
    /// (`(job id, iteration, η_act)`), in one transaction.
    pub fn heartbeat(
        &mut self,
        runner: i64,
        progress: &[(String, u64, f64)],
    ) -> Result<(), StoreError> {
        let p = self.path.clone();
        let t = now();
        let tx = self.begin("recording progress")?;
        tx.execute(
            "UPDATE runners SET heartbeat_at = ?2 WHERE id = ?1",
            params![runner, t],
        )
        .ctx(&p, "recording progress")?;
        {
            let mut stmt = tx
                .prepare_cached(
                    "UPDATE jobs SET progress_iteration = ?3, progress_eta_act = ?4, progress_at = ?5
                     WHERE id = ?1 AND runner_id = ?2 AND status = 'running'",
                )
                .ctx(&p, "recording progress")?;
            for (job, it, eta) in progress {
                stmt.execute(params![job, runner, *it as i64, eta, t])
                    .ctx(&p, "recording progress")?;
            }
        }
        tx.commit().ctx(&p, "recording progress")
    }

    /// Requeues the jobs of runners that are gone: their process is dead (same host), or
    /// their heartbeat is older than `stale_after` seconds; and running jobs of no runner.
    /// Never touches `me`. Returns how many jobs it requeued.
    pub fn reclaim_stale(
        &mut self,
        me: Option<i64>,
        stale_after: f64,
    ) -> Result<usize, StoreError> {
        let p = self.path.clone();
        let doing = "requeueing the jobs of dead runners";
        let host = host_name();
        let t = now();
        let tx = self.begin(doing)?;
        let runners: Vec<(i64, String, u32, f64)> = {
            let mut stmt = tx
                .prepare("SELECT id, host, pid, heartbeat_at FROM runners")
                .ctx(&p, doing)?;
            let rows = stmt
                .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))
                .ctx(&p, doing)?;
            rows.collect::<Result<_, _>>().ctx(&p, doing)?
        };
        let mut requeued = 0;
        for (id, h, pid, beat) in runners {
            if Some(id) == me {
                continue;
            }
            let dead = (h == host && pid_alive(pid) == Some(false)) || t - beat > stale_after;
            if dead {
                requeued += drop_runner(&tx, id).ctx(&p, doing)?;
            }
        }
        requeued += tx
            .execute(
                "UPDATE jobs SET status = 'pending', runner_id = NULL
                 WHERE status = 'running' AND (runner_id IS NULL OR runner_id NOT IN (SELECT id FROM runners))",
                [],
            )
            .ctx(&p, doing)?;
        tx.commit().ctx(&p, doing)?;
        Ok(requeued)
    }
}

/// Requeues the running jobs of runner `runner` and deletes it; returns how many jobs it
/// requeued.
fn drop_runner(tx: &Connection, runner: i64) -> rusqlite::Result<usize> {
    let requeued = tx.execute(
        "UPDATE jobs SET status = 'pending', runner_id = NULL WHERE runner_id = ?1 AND status = 'running'",
        [runner],
    )?;
    tx.execute("DELETE FROM runners WHERE id = ?1", [runner])?;
    Ok(requeued)
}
