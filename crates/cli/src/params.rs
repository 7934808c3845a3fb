//! `fbpack params`: the parameter table, printed from the kernel's one description (the
//! rows of `fbpack pack`'s flags, sweep keys, database and export columns).

use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, ValueEnum};
use fbpack_kernel::param::SPECS;

use crate::text_table::plain_table;

/// How `fbpack params` prints the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ParamsFormat {
    /// Aligned text: name, flag, default, domain.
    Table,
    /// The Markdown table of docs/PARAMETERS.md: name, domain, flag, why.
    Markdown,
}

/// Flags of `fbpack params`.
#[derive(Args, Debug)]
pub struct ParamsArgs {
    /// Output format: table (name, flag, default, domain) or markdown (the table of
    /// docs/PARAMETERS.md, with why each domain is what it is).
    #[arg(long, value_enum, default_value_t = ParamsFormat::Table)]
    pub format: ParamsFormat,
}

/// The Markdown table of every parameter, as docs/PARAMETERS.md prints it.
pub fn markdown() -> String {
    let mut s = String::from("| parameter | domain | `pack` flag | why |\n|---|---|---|---|\n");
    for d in SPECS {
        let flag = d.flag.map_or("–".to_string(), |f| format!("--{f}"));
        s.push_str(&format!(
            "| `{}` | {} | {flag} | {} |\n",
            d.name, d.text, d.why
        ));
    }
    s
}

/// Runs `fbpack params`.
pub fn run(a: ParamsArgs) -> Result<ExitCode> {
    match a.format {
        ParamsFormat::Markdown => print!("{}", markdown()),
        ParamsFormat::Table => {
            let rows: Vec<Vec<String>> = SPECS
                .iter()
                .map(|d| {
                    vec![
                        d.name.to_string(),
                        d.flag.map_or("(fixed)".to_string(), |f| format!("--{f}")),
                        d.default_text(),
                        d.text.to_string(),
                    ]
                })
                .collect();
            print!(
                "{}",
                plain_table(
                    &["parameter", "flag", "default", "domain"],
                    &[],
                    &rows,
                    true
                )
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
