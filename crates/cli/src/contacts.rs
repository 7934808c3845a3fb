//! The stored contacts in `query`, `export` and `plot contacts`: the columns they add,
//! and the two contact figures (⟨z⟩ against γ; φ·γ against ⟨c⟩/2 for long rods).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Result};
use fbpack_analysis::DEFAULT_GAPS;
use fbpack_scheduler::analysis::{query_contacts, ContactGroup, StoredAnalysis};
use fbpack_scheduler::compare::most_seeds_per_point;
use fbpack_scheduler::query::{query, QueryTable, Selection, Stats};
use fbpack_scheduler::store::ResultRow;
use fbpack_scheduler::{Param, Store};
use serde_json::{json, Value};

use crate::analyze::gap_text;
use crate::figure::{self, Figure, Point, Reference, Series};
use crate::query::Format;

/// The δ of the `⟨z⟩` columns of a query table: the ones asked for (each must be a
/// stored δ), or 10⁻².
pub fn table_gaps(asked: &[f64]) -> Result<Vec<f64>> {
    if asked.is_empty() {
        return Ok(vec![1e-2]);
    }
    for &g in asked {
        if !DEFAULT_GAPS.contains(&g) {
            bail!(
                "--gap {g}: the stored gap tolerances are {} (fbpack analyze FILE|JOB --gap {g} \
                 computes any other)",
                stored_list()
            );
        }
    }
    Ok(asked.to_vec())
}

fn stored_list() -> String {
    DEFAULT_GAPS
        .iter()
        .map(|&g| gap_text(g))
        .collect::<Vec<_>>()
        .join(", ")
}

fn same_key(a: &[Option<f64>], b: &[Option<f64>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.map(f64::to_bits) == y.map(f64::to_bits))
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

fn stats_json(st: Option<&Stats>) -> Value {
    st.map_or(
        Value::Null,
        |st| json!({"mean": st.mean, "std": st.std, "sem": st.sem, "count": st.count}),
    )
}

fn pm(st: Option<&Stats>) -> String {
    match st {
        None => "-".into(),
        Some(st) => match st.sem {
            Some(e) => format!("{:.3} ± {:.3}", st.mean, e),
            None => format!("{:.3}", st.mean),
        },
    }
}

/// `fbpack query`'s output with the stored contacts of each grid point: in the table a
/// `⟨z⟩` column per δ of `gaps` (only when some point has stored analyses, so a database
/// without them prints what it printed before); in CSV and JSON every stored δ, always.
pub fn render_query(
    t: &QueryTable,
    contacts: &[ContactGroup],
    gaps: &[f64],
    format: Format,
    hide_constant: bool,
) -> String {
    let base = crate::query::render(t, format, hide_constant);
    let find = |key: &[Option<f64>]| contacts.iter().find(|c| same_key(&c.key, key));
    match format {
        Format::Table => {
            if t.rows.is_empty() || contacts.is_empty() {
                return base;
            }
            let mut cols: Vec<Vec<String>> = Vec::new();
            for &g in gaps {
                let mut col = vec![format!("<z> d={}", gap_text(g))];
                for r in &t.rows {
                    col.push(pm(find(&r.key).and_then(|c| c.z_at(g))));
                }
                cols.push(col);
            }
            let mut col = vec!["analysed".to_string()];
            for r in &t.rows {
                col.push(find(&r.key).map_or("0".into(), |c| c.count.to_string()));
            }
            cols.push(col);
            append_columns(&base, &cols)
        }
        Format::Csv => {
            let mut lines = base.lines();
            let mut s = String::new();
            let Some(head) = lines.next() else {
                return base;
            };
            s.push_str(head);
            s.push_str(",analysed");
            for &g in &DEFAULT_GAPS {
                let d = gap_text(g);
                s.push_str(&format!(
                    ",z_{d}_mean,z_{d}_sem,z_backbone_{d}_mean,rattlers_{d}_mean,side_side_{d}_mean"
                ));
            }
            s.push_str(",crystal_mean,crystal_sem\n");
            for (line, r) in lines.zip(&t.rows) {
                s.push_str(line);
                let c = find(&r.key);
                s.push_str(&format!(",{}", c.map_or(0, |c| c.count)));
                for &g in &DEFAULT_GAPS {
                    let z = c.and_then(|c| c.z_at(g));
                    let at = |v: &[(f64, Option<Stats>)]| {
                        v.iter()
                            .find(|(x, _)| *x == g)
                            .and_then(|(_, s)| s.map(|s| s.mean))
                    };
                    let rat = c.and_then(|c| {
                        c.rattlers
                            .iter()
                            .find(|(x, _)| *x == g)
                            .map(|(_, s)| s.mean)
                    });
                    s.push_str(&format!(
                        ",{},{},{},{},{}",
                        opt(z.map(|z| z.mean)),
                        opt(z.and_then(|z| z.sem)),
                        opt(c.and_then(|c| at(&c.z_backbone))),
                        opt(rat),
                        opt(c.and_then(|c| at(&c.side_side))),
                    ));
                }
                let cr = c.and_then(|c| c.crystal_share);
                s.push_str(&format!(
                    ",{},{}\n",
                    opt(cr.map(|x| x.mean)),
                    opt(cr.and_then(|x| x.sem))
                ));
            }
            s
        }
        Format::Json => {
            let Ok(Value::Array(mut rows)) = serde_json::from_str::<Value>(&base) else {
                return base;
            };
            for (v, r) in rows.iter_mut().zip(&t.rows) {
                v["contacts"] = find(&r.key).map_or(Value::Null, group_json);
            }
            let mut s = serde_json::to_string_pretty(&rows).expect("plain values serialise");
            s.push('\n');
            s
        }
    }
}

fn group_json(c: &ContactGroup) -> Value {
    let per_gap: Vec<Value> = c
        .z
        .iter()
        .map(|(g, z)| {
            let find =
                |v: &[(f64, Option<Stats>)]| v.iter().find(|(x, _)| x == g).and_then(|(_, s)| *s);
            json!({
                "gap": g,
                "z": stats_json(Some(z)),
                "z_backbone": stats_json(find(&c.z_backbone).as_ref()),
                "rattlers": stats_json(c.rattlers.iter().find(|(x, _)| x == g).map(|(_, s)| s)),
                "side_side": stats_json(find(&c.side_side).as_ref()),
            })
        })
        .collect();
    json!({
        "analysed": c.count,
        "gaps": per_gap,
        "crystal_share": stats_json(c.crystal_share.as_ref()),
    })
}

/// Appends right-aligned columns to an aligned table (one text line per row, the header
/// first).
fn append_columns(table: &str, cols: &[Vec<String>]) -> String {
    let lines: Vec<&str> = table.lines().collect();
    let width = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    let widths: Vec<usize> = cols
        .iter()
        .map(|c| c.iter().map(|x| x.chars().count()).max().unwrap_or(0))
        .collect();
    let mut s = String::new();
    for (i, l) in lines.iter().enumerate() {
        let pad = width - l.chars().count();
        s.push_str(l);
        s.push_str(&" ".repeat(pad));
        for (c, w) in cols.iter().zip(&widths) {
            let cell = c.get(i).map_or("", String::as_str);
            s.push_str(&format!("  {cell:>w$}"));
        }
        let trimmed = s.trim_end().len();
        s.truncate(trimmed);
        s.push('\n');
    }
    s
}

/// The columns `fbpack export` adds per job: for each stored δ the contacts, then the
/// crystallinity and the analysis's CPU seconds (empty where a job has no analysis).
pub fn export_csv(
    base: String,
    rows: &[ResultRow],
    an: &HashMap<String, StoredAnalysis>,
) -> String {
    let mut lines = base.lines();
    let mut s = String::new();
    let Some(head) = lines.next() else {
        return base;
    };
    s.push_str(head);
    for &g in &DEFAULT_GAPS {
        let d = gap_text(g);
        s.push_str(&format!(
            ",z_{d},z_backbone_{d},rattlers_{d},cap_cap_{d},cap_side_{d},side_side_{d}"
        ));
    }
    s.push_str(",crystal_share,q6_mean,analysis_cpu_seconds\n");
    for (line, r) in lines.zip(rows) {
        s.push_str(line);
        let a = an.get(&r.id);
        for &g in &DEFAULT_GAPS {
            let c = a.and_then(|a| a.at(g));
            let k = c.and_then(|c| c.kinds);
            s.push_str(&format!(
                ",{},{},{},{},{},{}",
                opt(c.map(|c| c.z_mean)),
                opt(c.and_then(|c| c.z_backbone)),
                opt(c.map(|c| c.rattlers)),
                opt(k.map(|k| k[0])),
                opt(k.map(|k| k[1])),
                opt(k.map(|k| k[2])),
            ));
        }
        s.push_str(&format!(
            ",{},{},{}\n",
            opt(a.and_then(|a| a.crystal_share)),
            opt(a.and_then(|a| a.q6_mean)),
            opt(a.map(|a| a.cpu_seconds))
        ));
    }
    s
}

/// A job's export JSON with its stored analysis under `"analysis"` (null without one).
pub fn export_json(mut v: Value, a: Option<&StoredAnalysis>) -> Value {
    v["analysis"] = a.map_or(Value::Null, |a| {
        json!({
            "analysis_version": a.version,
            "crystal_share": a.crystal_share,
            "q6_mean": a.q6_mean,
            "cpu_seconds": a.cpu_seconds,
            "contacts": a.contacts.iter().map(|c| json!({
                "gap": c.gap,
                "z_mean": c.z_mean,
                "z_backbone": c.z_backbone,
                "rattlers": c.rattlers,
                "cap_cap": c.kinds.map(|k| k[0]),
                "cap_side": c.kinds.map(|k| k[1]),
                "side_side": c.kinds.map(|k| k[2]),
            })).collect::<Vec<_>>(),
        })
    });
    v
}

/// The grouping of the contact figures (as the paper figures'): the point, then the
/// schedule and start, of which the one with the most seeds is drawn.
const FIGURE_BY: [Param; 8] = [
    Param::Gamma1,
    Param::Gamma2,
    Param::X1,
    Param::Eps,
    Param::EpsR,
    Param::N,
    Param::NTau,
    Param::Eta0,
];

/// Aspect ratios from which rods count as long in the φ·γ figure.
pub const LONG_RODS: f64 = 5.0;

/// One drawn point: its key values, φ, and its stored contacts.
pub struct PlotPoint {
    /// γ.
    pub gamma: f64,
    /// ε.
    pub eps: f64,
    /// ε_r.
    pub eps_r: f64,
    /// φ over seeds.
    pub phi: Stats,
    /// The contacts over seeds.
    pub contacts: ContactGroup,
}

/// The monodisperse points of a study with stored contacts, one schedule per point.
pub fn points(store: &Store, study: &str) -> Result<Vec<PlotPoint>> {
    let sel = Selection {
        study: Some(study.into()),
        filters: vec![],
    };
    let table = query(store, &sel, Some(&FIGURE_BY))?;
    let contacts = query_contacts(store, &sel, &FIGURE_BY)?;
    let kept = most_seeds_per_point(&table, &FIGURE_BY[..6]);
    let mut out = Vec::new();
    for (r, _) in kept {
        if r.key[1].is_some() {
            continue; // mixtures
        }
        let Some(c) = contacts.iter().find(|c| same_key(&c.key, &r.key)) else {
            continue;
        };
        out.push(PlotPoint {
            gamma: r.key[0].unwrap_or(0.0),
            eps: r.key[3].unwrap_or(0.0),
            eps_r: r.key[4].unwrap_or(0.0),
            phi: r.phi,
            contacts: c.clone(),
        });
    }
    if out.is_empty() {
        bail!(
            "study `{study}` in {} has no finished monodisperse jobs with a stored analysis \
             (fbpack analyze --db {} --study {study} stores them)",
            store.path(),
            store.path()
        );
    }
    Ok(out)
}

fn label(p: &PlotPoint, gap: f64, with_eps: bool) -> String {
    if with_eps {
        format!("δ = {}, ε = {}, ε_r = {}", gap_text(gap), p.eps, p.eps_r)
    } else {
        format!("δ = {}", gap_text(gap))
    }
}

fn series(
    pts: &[&PlotPoint],
    gaps: &[f64],
    xy: impl Fn(&PlotPoint, f64) -> Option<Point>,
) -> Vec<Series> {
    let with_eps = {
        let owned: Vec<(f64, f64)> = pts.iter().map(|p| (p.eps, p.eps_r)).collect();
        owned.iter().any(|e| *e != owned[0])
    };
    let mut out: Vec<Series> = Vec::new();
    for &g in gaps {
        let mut keys: Vec<(u64, u64)> = pts
            .iter()
            .map(|p| (p.eps.to_bits(), p.eps_r.to_bits()))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        for (e, er) in keys {
            let mine: Vec<&&PlotPoint> = pts
                .iter()
                .filter(|p| (p.eps.to_bits(), p.eps_r.to_bits()) == (e, er))
                .collect();
            let mut points: Vec<Point> = mine.iter().filter_map(|p| xy(p, g)).collect();
            if points.is_empty() {
                continue;
            }
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            out.push(Series {
                label: label(mine[0], g, with_eps),
                points,
            });
        }
    }
    out
}

/// ⟨z⟩ against γ, one series per δ (and (ε, ε_r) where the study has several), with the
/// isostatic counts 2f (6 for spheres, 10 for rods) as references.
pub fn z_figure(pts: &[PlotPoint], gaps: &[f64]) -> Result<Figure> {
    let refs: Vec<&PlotPoint> = pts.iter().collect();
    let mut fig = Figure::new(
        "Mean contact number against aspect ratio",
        "aspect ratio γ",
        "mean contact number ⟨z⟩ (dist/σ ≤ 1 + δ)",
    );
    fig.series = series(&refs, gaps, |p, g| {
        p.contacts.z_at(g).map(|z| Point {
            x: p.gamma,
            y: z.mean,
            y_err: z.sem.unwrap_or(0.0),
        })
    });
    if fig.series.is_empty() {
        bail!("no point has <z> at the gaps asked for");
    }
    let g_max = pts.iter().map(|p| p.gamma).fold(0.0, f64::max).max(1.0) * 1.02;
    // show the rods' isostatic count even when every point lies below it
    let y_hi = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.y + p.y_err))
        .fold(10.5, f64::max);
    fig.y_range = Some((0.0, y_hi * 1.03));
    for (label, z) in [
        ("isostatic spheres, 2f = 6", 6.0),
        ("isostatic rods, 2f = 10", 10.0),
    ] {
        fig.references.push(Reference {
            label: label.into(),
            points: vec![(0.0, z), (g_max, z)],
        });
    }
    Ok(fig)
}

/// φ·γ against ⟨c⟩/2 for the rods with γ ≥ [`LONG_RODS`]: per γ one row of points at
/// the measured ⟨z⟩/2 for each δ (all at the point's φ·γ), and where the finite-γ random
/// contact equation puts the measured φ (⟨c⟩/2 from `φ (16 + 24γ + 6γ²)/(2 + 3γ)`);
/// the diagonal φ·γ = ⟨c⟩/2 is the thin-rod form. Where a γ's row crosses the diagonal
/// is the δ at which the thin-rod equation holds.
pub fn rce_figure(pts: &[PlotPoint], gaps: &[f64]) -> Result<Option<Figure>> {
    let long: Vec<&PlotPoint> = pts.iter().filter(|p| p.gamma >= LONG_RODS).collect();
    if long.is_empty() {
        return Ok(None);
    }
    let gap_list: Vec<String> = gaps.iter().map(|&g| gap_text(g)).collect();
    let mut fig = Figure::new(
        &format!(
            "Random contact equation, rods with γ ≥ {LONG_RODS} (⟨z⟩ at δ = {})",
            gap_list.join(", ")
        ),
        "⟨c⟩ / 2",
        "φ · γ",
    );
    let with_eps = long
        .iter()
        .any(|p| (p.eps, p.eps_r) != (long[0].eps, long[0].eps_r));
    for p in &long {
        let y = p.phi.mean * p.gamma;
        let y_err = p.phi.sem.unwrap_or(0.0) * p.gamma;
        let mut points: Vec<Point> = gaps
            .iter()
            .filter_map(|&g| p.contacts.z_at(g))
            .map(|z| Point {
                x: z.mean / 2.0,
                y,
                y_err,
            })
            .collect();
        if points.is_empty() {
            continue;
        }
        points.sort_by(|a, b| a.x.total_cmp(&b.x));
        let label = if with_eps {
            format!("γ = {}, ε = {}, ε_r = {}", p.gamma, p.eps, p.eps_r)
        } else {
            format!("γ = {}", p.gamma)
        };
        fig.series.push(Series { label, points });
    }
    let mut rce: Vec<Point> = long
        .iter()
        .map(|p| Point {
            x: fbpack_analysis::rce::isotropic_contacts(p.phi.mean, p.gamma) / 2.0,
            y: p.phi.mean * p.gamma,
            y_err: p.phi.sem.unwrap_or(0.0) * p.gamma,
        })
        .collect();
    rce.sort_by(|a, b| a.x.total_cmp(&b.x));
    fig.series.push(Series {
        label: "finite-γ random contact equation (isotropic)".into(),
        points: rce,
    });
    let hi = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.x.max(p.y + p.y_err)))
        .fold(0.0, f64::max)
        * 1.08;
    fig.y_range = Some((0.0, hi));
    fig.references.push(Reference::sample(
        "thin rods: φ·γ = ⟨c⟩/2",
        0.0,
        hi,
        200,
        |x| x,
    ));
    Ok(Some(fig))
}

/// `<stem>-rce.<ext>` beside `out`.
pub fn rce_path(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("contacts");
    let ext = out.extension().and_then(|s| s.to_str()).unwrap_or("svg");
    out.with_file_name(format!("{stem}-rce.{ext}"))
}

/// `fbpack plot contacts`.
pub fn plot(a: &crate::plot::PlotArgs) -> Result<ExitCode> {
    let Some(db) = &a.db else {
        bail!("plot contacts reads a database: --db FILE");
    };
    let store = Store::open_existing(db)?;
    let study = crate::plot::resolve_study(&store, a.study.as_deref(), "fig3")?;
    let pts = points(&store, &study)?;
    let gaps = if a.gaps.is_empty() {
        vec![1e-3, 1e-2, 3e-2, 1e-1]
    } else {
        table_gaps(&a.gaps)?
    };
    let mut done = Vec::new();
    let mut fig = z_figure(&pts, &gaps)?;
    fig.log_x |= a.log_x;
    fig.size = a.size;
    if let Some(t) = &a.title {
        fig.title = t.clone();
    }
    figure::draw(&fig, &a.out)?;
    done.push(a.out.clone());
    if let Some(mut f) = rce_figure(&pts, &gaps)? {
        f.size = a.size;
        let p = rce_path(&a.out);
        figure::draw(&f, &p)?;
        done.push(p);
    } else {
        eprintln!("study `{study}` has no rods with gamma >= {LONG_RODS}: no phi*gamma figure");
    }
    let names: Vec<String> = done.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {}", names.join(" and "));
    Ok(ExitCode::SUCCESS)
}
