//! `fbpack cost`: what accuracy costs in time. Per setting (N, N_τ) of each family (γ
//! and the other physics parameters), φ ± standard error, the bias against the family's
//! reference setting, the error of one packing, CPU seconds per packing and whether the
//! setting is on the front; with targets, the cheapest (N, N_τ, replicas) that meets
//! them. The definitions live in `fbpack_stats::accuracy`.

use std::fmt::Write as _;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Args;
use fbpack_paper::figures::cost::{COST_BY as BY, COST_STUDY};
use fbpack_scheduler::storage::query::query;
use fbpack_scheduler::storage::store::Store;
use fbpack_stats::accuracy::{self, CostReport, Family, Targets};

use crate::store_args::{DbArg, StudyArg, WhereArg};
use crate::study::resolve_study;
use crate::text_table::Columns;

/// The study `fbpack cost` and `fbpack plot cost` read by default.
pub const DEFAULT_STUDY: &str = COST_STUDY;

/// Flags of `fbpack cost`.
#[derive(Args, Debug)]
#[command(mut_arg("study", |a| a.help("Study (default: accuracy, or the database's only study)")))]
pub struct CostArgs {
    /// The results database (`--db`).
    #[command(flatten)]
    pub db: DbArg,
    /// The study (`--study`).
    #[command(flatten)]
    pub study: StudyArg,
    /// Conditions on parameters (`--where`).
    #[command(flatten)]
    pub filter: WhereArg,
    /// Wanted standard error of the mean φ: recommend the cheapest setting (with
    /// --target-bias).
    #[arg(long, value_name = "SE", requires = "target_bias")]
    pub target_se: Option<f64>,
    /// Largest acceptable |bias| against the reference setting (with --target-se).
    #[arg(long, value_name = "BIAS", requires = "target_se")]
    pub target_bias: Option<f64>,
}

/// The costed rows of `study` (selected further by `conditions`).
pub fn report(store: &Store, study: &str, conditions: &[String]) -> Result<CostReport> {
    let sel = crate::query::selection(&Some(study.to_string()), conditions)?;
    let table = query(store, &sel, Some(&BY))?;
    accuracy::assess(&table).with_context(|| format!("costing study `{study}`"))
}

/// Runs `fbpack cost`.
pub fn run(a: CostArgs) -> Result<ExitCode> {
    let targets = match (a.target_se, a.target_bias) {
        (Some(se), Some(bias)) => {
            if !(se.is_finite() && se > 0.0 && bias.is_finite() && bias >= 0.0) {
                bail!("--target-se must be positive and --target-bias not negative");
            }
            Some(Targets { se, bias })
        }
        _ => None,
    };
    let store = Store::open_existing(&a.db.path)?;
    let study = resolve_study(&store, a.study.name(), DEFAULT_STUDY)?;
    let rep = report(&store, &study, &a.filter.conditions)?;
    print!("{}", render(&rep, targets));
    Ok(ExitCode::SUCCESS)
}

/// The family's fixed parameters as text, NULLs left out: `gamma1 = 0.4, eps = 0.1`.
pub fn family_label(f: &Family) -> String {
    let parts: Vec<String> = f
        .key
        .iter()
        .filter_map(|(p, v)| v.map(|x| format!("{} = {x}", p.name())))
        .collect();
    parts.join(", ")
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// The report as text: one table per family, then the recommendation if asked.
pub fn render(rep: &CostReport, targets: Option<Targets>) -> String {
    let mut s = String::from(
        "bias = mean phi of the setting - mean phi of the family's reference (the largest N,\n\
         with its largest n_tau), se of bias = sqrt(se^2 + se_ref^2); error = sqrt(bias^2 + sd^2),\n\
         the rms error of one packing's phi; front: no other setting is as cheap and as accurate.\n",
    );
    for f in &rep.families {
        let _ = writeln!(
            s,
            "\n{}: reference N = {}, n_tau = {}",
            family_label(f),
            f.reference.0,
            f.reference.1
        );
        let mut t = Columns::new([
            "N",
            "n_tau",
            "count",
            "phi (mean ± se)",
            "sd",
            "bias ± se",
            "error",
            "cpu s/packing",
            "iterations",
            "front",
        ]);
        for st in &f.settings {
            t.rows.push(vec![
                st.n.to_string(),
                format!("{}", st.n_tau),
                st.count.to_string(),
                match st.phi_se {
                    Some(e) => format!("{:.5} ± {e:.5}", st.phi_mean),
                    None => format!("{:.5}", st.phi_mean),
                },
                opt(st.phi_sd, 5),
                if st.is_reference {
                    "(reference)".into()
                } else {
                    match st.bias_se {
                        Some(e) => format!("{:+.5} ± {e:.5}", st.bias),
                        None => format!("{:+.5}", st.bias),
                    }
                },
                opt(st.error, 5),
                format!("{:.3}", st.cpu_seconds),
                format!("{:.0}", st.iterations),
                if st.on_front {
                    "*".into()
                } else {
                    String::new()
                },
            ]);
        }
        s.push_str(&t.right_aligned());
        if let Some(t) = targets {
            match accuracy::recommend(f, t) {
                Some(r) => {
                    let per = f.settings[r.setting].cpu_seconds;
                    let _ = writeln!(
                        s,
                        "targets se {} and |bias| <= {}: N = {}, n_tau = {}, {} replicas, \
                         {:.1} CPU s in all ({:.3} s per packing)",
                        t.se, t.bias, r.n, r.n_tau, r.replicas, r.total_cpu_seconds, per
                    );
                }
                None => {
                    let _ = writeln!(
                        s,
                        "targets se {} and |bias| <= {}: no measured setting (with 2+ replicas) \
                         meets the bias target",
                        t.se, t.bias
                    );
                }
            }
        }
    }
    s
}
