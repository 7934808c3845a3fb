//! The flags that name a results database and a selection in it, shared by the commands
//! (`#[command(flatten)]`): `--db`, `--study` and `--where`. A command whose help says
//! more than the words here sets its own with `#[command(mut_arg("db", |a| a.help(..)))]`
//! (the ids are `db`, `study` and `where`).

use std::path::PathBuf;

use clap::Args;

/// `--db`: the results database.
#[derive(Args, Clone, Debug, PartialEq, Eq)]
pub struct DbArg {
    /// Database file.
    #[arg(
        id = "db",
        long = "db",
        value_name = "DB",
        default_value = "fbpack.sqlite"
    )]
    pub path: PathBuf,
}

/// `--study`: one study of the database.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct StudyArg {
    /// Only the jobs of this study.
    #[arg(id = "study", long = "study", value_name = "STUDY")]
    pub name: Option<String>,
}

impl StudyArg {
    /// The study's name, if one was given.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
}

/// `--where`: conditions on parameters, repeatable.
#[derive(Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct WhereArg {
    /// Conditions on parameters, as for `fbpack query` (e.g. 'gamma1=0.4').
    #[arg(id = "where", long = "where", value_name = "COND")]
    pub conditions: Vec<String>,
}
