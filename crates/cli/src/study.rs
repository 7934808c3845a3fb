//! Which study a command reads when `--study` is not given (the choice is the scheduler's,
//! `Store::choose_study`; this says it on standard error when it fell back).

use anyhow::Result;
use fbpack_scheduler::storage::store::Store;

/// The study to read: `asked` if given (it must exist), else `default` if the database
/// has it, else the database's only study (said on standard error); otherwise an error
/// that lists the studies there are.
pub fn resolve_study(store: &Store, asked: Option<&str>, default: &str) -> Result<String> {
    let (name, fell_back) = store.choose_study(asked, default)?;
    if fell_back {
        eprintln!(
            "{} has no study `{default}`: using its only study, `{name}`",
            store.path()
        );
    }
    Ok(name)
}
