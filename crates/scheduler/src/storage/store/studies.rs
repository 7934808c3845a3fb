//! Studies and their jobs: storing a study with its job list, looking studies up, and
//! the stored state of jobs.

use std::collections::HashMap;

use rusqlite::{params, Connection, OptionalExtension};

use super::connection::Store;
use super::error::{Ctx, StoreError};
use super::host::now;
use super::lifecycle::JobStatus;
use crate::study::job::JobSpec;
use crate::study::sweep::{Param, Study, Value};

/// The `INSERT` of a job: its id, canonical text and cost, and one column per settable
/// parameter, named as the parameter table names it.
fn insert_sql() -> String {
    let cols: Vec<&str> = Param::SETTABLE.iter().map(|p| p.name()).collect();
    let marks: Vec<String> = (4..4 + cols.len()).map(|k| format!("?{k}")).collect();
    format!(
        "INSERT OR IGNORE INTO jobs (id, canonical, cost, {}) VALUES (?1, ?2, ?3, {})",
        cols.join(", "),
        marks.join(", ")
    )
}

/// A parameter's value as SQL (`NULL` where absent, as `gamma2` of one species).
fn sql_value(v: Option<Value>) -> rusqlite::types::Value {
    use rusqlite::types::Value as Sql;
    match v {
        Some(Value::Int(n)) => Sql::Integer(n as i64),
        Some(Value::Float(x)) => Sql::Real(x),
        Some(Value::Auto) | None => Sql::Null,
    }
}

/// Inserts a job as pending unless the database knows it (a known job keeps its state
/// and results).
pub(crate) fn insert_job(tx: &Connection, j: &JobSpec) -> rusqlite::Result<()> {
    let q = &j.params;
    let mut values: Vec<rusqlite::types::Value> = vec![
        j.id.clone().into(),
        j.canonical.clone().into(),
        q.cost().into(),
    ];
    values.extend(Param::SETTABLE.iter().map(|p| sql_value(q.get(*p))));
    tx.prepare_cached(&insert_sql())?
        .execute(rusqlite::params_from_iter(values))?;
    Ok(())
}

impl Store {
    /// Stores a study and its jobs: the study row is created or updated (by name), jobs
    /// not yet known are inserted as pending (known ones keep their state and results),
    /// and the study's job list becomes exactly `jobs`. Returns the study's id.
    pub fn sync_study(&mut self, study: &Study, jobs: &[JobSpec]) -> Result<i64, StoreError> {
        let p = self.path.clone();
        let doing = format!("storing study `{}`", study.name);
        let tx = self.begin(&doing)?;
        let t = now();
        let keys: Vec<&str> = study.grid_keys().iter().map(|k| k.name()).collect();
        tx.execute(
            "INSERT INTO studies (name, description, origin, source, grid_keys, created_at, updated_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?6)
             ON CONFLICT (name) DO UPDATE SET description = ?2, origin = ?3, source = ?4, grid_keys = ?5, updated_at = ?6",
            params![study.name, study.description, study.origin, study.source, keys.join(","), t],
        )
        .ctx(&p, &doing)?;
        let id: i64 = tx
            .query_row(
                "SELECT id FROM studies WHERE name = ?1",
                [&study.name],
                |r| r.get(0),
            )
            .ctx(&p, &doing)?;
        tx.execute("DELETE FROM study_jobs WHERE study_id = ?1", [id])
            .ctx(&p, &doing)?;
        {
            let mut link = tx.prepare("INSERT OR IGNORE INTO study_jobs (study_id, job_key) SELECT ?1, key FROM jobs WHERE id = ?2").ctx(&p, &doing)?;
            for j in jobs {
                insert_job(&tx, j).ctx(&p, &doing)?;
                link.execute(params![id, j.id]).ctx(&p, &doing)?;
            }
        }
        tx.commit().ctx(&p, &doing)?;
        Ok(id)
    }

    /// The id of a study by name.
    pub fn study_id(&self, name: &str) -> Result<i64, StoreError> {
        let id = self
            .conn
            .query_row("SELECT id FROM studies WHERE name = ?1", [name], |r| {
                r.get(0)
            })
            .optional()
            .ctx(&self.path, "looking up a study")?;
        match id {
            Some(id) => Ok(id),
            None => {
                let known = self.study_names()?.join(", ");
                Err(StoreError::NoStudy {
                    path: self.path.clone(),
                    name: name.into(),
                    known: if known.is_empty() {
                        "none".into()
                    } else {
                        known
                    },
                })
            }
        }
    }

    /// The study a command reads: `asked` if given (it must exist), else `default` if the
    /// database has it, else the database's only study (the second value is then true,
    /// for the caller to say so); otherwise [`StoreError::WhichStudy`] listing the
    /// studies there are.
    pub fn choose_study(
        &self,
        asked: Option<&str>,
        default: &str,
    ) -> Result<(String, bool), StoreError> {
        if let Some(name) = asked {
            self.study_id(name)?;
            return Ok((name.to_string(), false));
        }
        let names = self.study_names()?;
        if names.iter().any(|n| n == default) {
            return Ok((default.to_string(), false));
        }
        let why = match names.as_slice() {
            [only] => return Ok((only.clone(), true)),
            [] => "holds no study yet (fbpack run SWEEP.toml)".to_string(),
            _ => format!(
                "has no study `{default}`; pick one with --study: {}",
                names.join(", ")
            ),
        };
        Err(StoreError::WhichStudy {
            path: self.path.clone(),
            why,
        })
    }

    /// The names of all studies.
    pub fn study_names(&self) -> Result<Vec<String>, StoreError> {
        let mut stmt = self
            .conn
            .prepare("SELECT name FROM studies ORDER BY name")
            .ctx(&self.path, "listing studies")?;
        let names = stmt
            .query_map([], |r| r.get(0))
            .ctx(&self.path, "listing studies")?
            .collect::<Result<_, _>>()
            .ctx(&self.path, "listing studies")?;
        Ok(names)
    }

    /// The parameters a study's grid varies, as stored.
    pub fn grid_keys(&self, study: &str) -> Result<Vec<Param>, StoreError> {
        self.study_id(study)?;
        let keys: String = self
            .conn
            .query_row(
                "SELECT grid_keys FROM studies WHERE name = ?1",
                [study],
                |r| r.get(0),
            )
            .ctx(&self.path, "reading a study")?;
        Ok(keys.split(',').filter_map(Param::from_name).collect())
    }

    /// The state of each of these jobs that the database knows.
    pub fn job_states(&self, ids: &[&str]) -> Result<HashMap<String, JobStatus>, StoreError> {
        let mut stmt = self
            .conn
            .prepare_cached("SELECT status FROM jobs WHERE id = ?1")
            .ctx(&self.path, "reading job states")?;
        let mut out = HashMap::new();
        for id in ids {
            if let Some(s) = stmt
                .query_row([id], |r| r.get::<_, String>(0))
                .optional()
                .ctx(&self.path, "reading job states")?
            {
                out.insert(id.to_string(), JobStatus::parse(&s));
            }
        }
        Ok(out)
    }
}
