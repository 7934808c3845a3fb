//! Which study a command reads when `--study` is not given.

use anyhow::{bail, Result};
use fbpack_scheduler::Store;

/// The study to read: `asked` if given (it must exist), else `default` if the database
/// has it, else the database's only study (said on standard error); otherwise an error
/// that lists the studies there are.
pub fn resolve_study(store: &Store, asked: Option<&str>, default: &str) -> Result<String> {
    if let Some(name) = asked {
        store.study_id(name)?;
        return Ok(name.to_string());
    }
    let names = store.study_names()?;
    if names.iter().any(|n| n == default) {
        return Ok(default.to_string());
    }
    match names.as_slice() {
        [only] => {
            eprintln!(
                "{} has no study `{default}`: using its only study, `{only}`",
                store.path()
            );
            Ok(only.clone())
        }
        [] => bail!(
            "{} holds no study yet (fbpack run SWEEP.toml)",
            store.path()
        ),
        _ => bail!(
            "{} has no study `{default}`; pick one with --study: {}",
            store.path(),
            names.join(", ")
        ),
    }
}
