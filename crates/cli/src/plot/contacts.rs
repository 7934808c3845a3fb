//! `fbpack plot contacts`: the two contact figures of the stored analyses (⟨z⟩ against
//! γ; φ·γ against ⟨c⟩/2 for long rods, beside the random contact equation), whose data
//! `fbpack_paper::figures::contacts` makes.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Result};
use fbpack_paper::figures::contacts::{rce_figure, z_figure, DEFAULT_FIGURE_GAPS, LONG_RODS};
use fbpack_plot::draw;
use fbpack_plot::study::contacts_from_store;
use fbpack_scheduler::storage::store::Store;

use super::args::PlotArgs;
use crate::contacts::table_gaps;
use crate::study::resolve_study;

/// `<stem>-rce.<ext>` beside `out`.
pub fn rce_path(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("contacts");
    let ext = out.extension().and_then(|s| s.to_str()).unwrap_or("svg");
    out.with_file_name(format!("{stem}-rce.{ext}"))
}

/// `fbpack plot contacts`: ⟨z⟩ against γ into `--out`, and φ·γ against ⟨c⟩/2 beside it
/// where the study has long rods.
pub fn plot(a: &PlotArgs) -> Result<ExitCode> {
    let Some(db) = &a.db else {
        bail!("plot contacts reads a database: --db FILE");
    };
    let store = Store::open_existing(db)?;
    let study = resolve_study(&store, a.study.name(), "fig3")?;
    let pts = contacts_from_store(&store, &study)?;
    let gaps = if a.gaps.is_empty() {
        DEFAULT_FIGURE_GAPS.to_vec()
    } else {
        table_gaps(&a.gaps)?
    };
    let mut done = Vec::new();
    let mut fig = z_figure(&pts, &gaps)?;
    a.style(&mut fig, true);
    draw(&fig, &a.out)?;
    done.push(a.out.clone());
    if let Some(mut f) = rce_figure(&pts, &gaps) {
        a.style(&mut f, false);
        let p = rce_path(&a.out);
        draw(&f, &p)?;
        done.push(p);
    } else {
        eprintln!("study `{study}` has no rods with gamma >= {LONG_RODS}: no phi*gamma figure");
    }
    let names: Vec<String> = done.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {}", names.join(" and "));
    Ok(ExitCode::SUCCESS)
}
