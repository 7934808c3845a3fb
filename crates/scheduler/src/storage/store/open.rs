//! Opening a connection: for writing (created and migrated, WAL mode), read-only beside
//! the writers, and the files one database is made of.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rusqlite::{Connection, OpenFlags};

use super::connection::Store;
use super::error::{Ctx, StoreError};
use super::schema::SCHEMA_VERSION;

/// How long a connection waits for another writer before giving up.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(60);

impl Store {
    /// Opens (creating it if needed) and migrates a database.
    pub fn open(path: &Path) -> Result<Store, StoreError> {
        let p = path.display().to_string();
        let conn = Connection::open(path).ctx(&p, "opening the database")?;
        let mut store = Store { conn, path: p };
        store.configure()?;
        store.migrate()?;
        Ok(store)
    }

    /// Opens an existing database (refusing a missing file) and migrates it.
    pub fn open_existing(path: &Path) -> Result<Store, StoreError> {
        if !path.exists() {
            return Err(StoreError::Missing {
                path: path.display().to_string(),
            });
        }
        Store::open(path)
    }

    /// Opens an existing database read-only, without migrating (`None` if the file does
    /// not exist or has another schema version).
    pub fn open_read_only(path: &Path) -> Result<Option<Store>, StoreError> {
        if !path.exists() {
            return Ok(None);
        }
        let p = path.display().to_string();
        let conn = read_only(path, &p)?;
        let store = Store { conn, path: p };
        if store.schema_version()? != SCHEMA_VERSION {
            return Ok(None);
        }
        Ok(Some(store))
    }

    /// Opens an existing database read-only for a reader beside running writers (`fbpack
    /// serve`), never migrating or writing it (`query_only`). Refuses, each with its own
    /// error, a missing file, a file that is not an fbpack database, and a schema version
    /// other than [`SCHEMA_VERSION`].
    pub fn open_reader(path: &Path) -> Result<Store, StoreError> {
        let p = path.display().to_string();
        if !path.exists() {
            return Err(StoreError::Missing { path: p });
        }
        let not_fbpack = |why: String| StoreError::NotFbpack {
            path: p.clone(),
            why,
        };
        if !path.is_file() {
            return Err(not_fbpack("it is not a file".into()));
        }
        let conn = read_only(path, &p)?;
        conn.pragma_update(None, "query_only", true)
            .ctx(&p, "making the connection read-only")?;
        let found: u32 = match conn.query_row("PRAGMA user_version", [], |r| r.get(0)) {
            Ok(v) => v,
            Err(rusqlite::Error::SqliteFailure(e, _))
                if e.code == rusqlite::ErrorCode::NotADatabase =>
            {
                return Err(not_fbpack("the file is not an SQLite database".into()));
            }
            Err(e) => return Err(e).ctx(&p, "reading the schema version"),
        };
        if found > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: p,
                found,
                supported: SCHEMA_VERSION,
            });
        }
        let tables: i64 = conn
            .query_row(
                "SELECT count(*) FROM sqlite_master WHERE type = 'table'
                 AND name IN ('studies', 'jobs', 'study_jobs', 'results', 'packings', 'histories')",
                [],
                |r| r.get(0),
            )
            .ctx(&p, "reading the tables")?;
        if found == 0 || tables < 6 {
            return Err(not_fbpack(format!(
                "an SQLite database without fbpack's tables (schema version {found}, {tables} \
                 of fbpack's 6 tables)"
            )));
        }
        if found < SCHEMA_VERSION {
            return Err(not_fbpack(format!(
                "schema version {found}, older than this fbpack's {SCHEMA_VERSION}: \
                 `fbpack status --db {p}` migrates it"
            )));
        }
        Ok(Store { conn, path: p })
    }

    fn configure(&self) -> Result<(), StoreError> {
        let p = &self.path;
        self.conn
            .busy_timeout(BUSY_TIMEOUT)
            .ctx(p, "setting the busy timeout")?;
        // Switching a new database to WAL needs an exclusive lock. When two processes
        // open the same new file at once, SQLite can answer SQLITE_BUSY at once, without
        // waiting in the busy handler (it would deadlock otherwise), so retry here, with
        // the same overall patience as the busy timeout.
        let start = std::time::Instant::now();
        let mut pause = Duration::from_millis(5);
        let mode: String = loop {
            match self
                .conn
                .query_row("PRAGMA journal_mode = WAL", [], |r| r.get(0))
            {
                Ok(m) => break m,
                Err(rusqlite::Error::SqliteFailure(e, _))
                    if e.code == rusqlite::ErrorCode::DatabaseBusy
                        && start.elapsed() < BUSY_TIMEOUT =>
                {
                    std::thread::sleep(pause);
                    pause = (pause * 2).min(Duration::from_millis(200));
                }
                Err(e) => return Err(e).ctx(p, "enabling WAL mode"),
            }
        };
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(StoreError::Corrupt {
                path: p.clone(),
                job: "-".into(),
                what: format!("cannot enable WAL mode (journal_mode is {mode})"),
            });
        }
        // NORMAL in WAL mode: a crash of the process loses nothing committed; a power
        // loss may lose the last commits but never corrupts the database.
        self.conn
            .execute_batch("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;")
            .ctx(p, "setting pragmas")?;
        Ok(())
    }
}

/// A read-only connection to the database at `path` (shown as `p`), with the busy
/// timeout.
fn read_only(path: &Path, p: &str) -> Result<Connection, StoreError> {
    let conn = Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .ctx(p, "opening the database")?;
    conn.busy_timeout(BUSY_TIMEOUT)
        .ctx(p, "setting the busy timeout")?;
    Ok(conn)
}

/// The database file and its WAL companions.
pub fn database_files(path: &Path) -> Vec<PathBuf> {
    let s = path.as_os_str().to_owned();
    let mut wal = s.clone();
    wal.push("-wal");
    let mut shm = s;
    shm.push("-shm");
    vec![path.to_path_buf(), PathBuf::from(wal), PathBuf::from(shm)]
}
