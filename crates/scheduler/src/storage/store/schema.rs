//! The schema: the append-only list of migrations, and applying them under SQLite's
//! exclusive lock so that runners starting together never both migrate.

use rusqlite::TransactionBehavior;

use super::connection::Store;
use super::error::{Ctx, StoreError};

/// The schema migrations, in order. Never remove or edit an entry: append.
///
/// They are applied by [`Store::migrate`], not by the `rusqlite_migration` crate: several
/// runners open one database at once, so the migration takes SQLite's exclusive lock
/// *before* it reads `user_version`, and applies every missing step inside that one
/// transaction. The crate opens its own transaction inside `to_latest`, which cannot be
/// nested in ours, so two runners starting together could both read the old version.
/// The hand-rolled loop is 40 lines and keeps the crate's `user_version` convention.
pub const MIGRATIONS: &[(&str, &str)] = &[
    (
        "0001_init",
        include_str!("../../../../../migrations/0001_init.sql"),
    ),
    (
        "0002_analysis",
        include_str!("../../../../../migrations/0002_analysis.sql"),
    ),
    (
        "0003_provenance",
        include_str!("../../../../../migrations/0003_provenance.sql"),
    ),
];

/// The schema version this build writes (`PRAGMA user_version`).
pub const SCHEMA_VERSION: u32 = MIGRATIONS.len() as u32;

impl Store {
    /// The database's schema version (`PRAGMA user_version`).
    pub fn schema_version(&self) -> Result<u32, StoreError> {
        self.conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .ctx(&self.path, "reading the schema version")
    }

    /// Applies the migrations the database lacks, in one exclusive transaction; returns
    /// how many it applied. Refuses a database newer than [`SCHEMA_VERSION`].
    pub fn migrate(&mut self) -> Result<usize, StoreError> {
        let p = self.path.clone();
        let found = self.schema_version()?;
        if found > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: p,
                found,
                supported: SCHEMA_VERSION,
            });
        }
        if found == SCHEMA_VERSION {
            return Ok(0);
        }
        let tx = self
            .conn
            .transaction_with_behavior(TransactionBehavior::Exclusive)
            .ctx(&p, "starting the migration")?;
        // another process may have migrated while we waited for the lock
        let found: u32 = tx
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .ctx(&p, "reading the schema version")?;
        if found > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: p,
                found,
                supported: SCHEMA_VERSION,
            });
        }
        let mut applied = 0;
        for (name, sql) in &MIGRATIONS[found as usize..] {
            tx.execute_batch(sql)
                .ctx(&p, &format!("applying migration {name}"))?;
            applied += 1;
        }
        tx.pragma_update(None, "user_version", SCHEMA_VERSION)
            .ctx(&p, "setting the schema version")?;
        tx.commit().ctx(&p, "committing the migration")?;
        Ok(applied)
    }

    /// `PRAGMA integrity_check`: `"ok"` for a sound database.
    pub fn integrity_check(&self) -> Result<String, StoreError> {
        let mut stmt = self
            .conn
            .prepare("PRAGMA integrity_check")
            .ctx(&self.path, "checking integrity")?;
        let rows: Vec<String> = stmt
            .query_map([], |r| r.get(0))
            .ctx(&self.path, "checking integrity")?
            .collect::<Result<_, _>>()
            .ctx(&self.path, "checking integrity")?;
        Ok(rows.join("\n"))
    }
}
