//! `fbpack plot contacts`: the two contact figures of the stored analyses (⟨z⟩ against
//! γ; φ·γ against ⟨c⟩/2 for long rods, beside the random contact equation).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Result};
use fbpack_paper::figures::rows::one_schedule_per_point;
use fbpack_paper::figures::{Figure, Point, Reference, Series, FIGURE_BY};
use fbpack_scheduler::analysis::{query_contacts, ContactGroup};
use fbpack_scheduler::query::{query, Selection, Stats};
use fbpack_scheduler::Store;

use super::args::PlotArgs;
use super::draw::draw;
use crate::analyze::gap_text;
use crate::contacts::{same_key, table_gaps};
use crate::study::resolve_study;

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
    let (kept, _) = one_schedule_per_point(&table);
    let mut out = Vec::new();
    for r in kept {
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

/// `fbpack plot contacts`: ⟨z⟩ against γ into `--out`, and φ·γ against ⟨c⟩/2 beside it
/// where the study has long rods.
pub fn plot(a: &PlotArgs) -> Result<ExitCode> {
    let Some(db) = &a.db else {
        bail!("plot contacts reads a database: --db FILE");
    };
    let store = Store::open_existing(db)?;
    let study = resolve_study(&store, a.study.name(), "fig3")?;
    let pts = points(&store, &study)?;
    let gaps = if a.gaps.is_empty() {
        vec![1e-3, 1e-2, 3e-2, 1e-1]
    } else {
        table_gaps(&a.gaps)?
    };
    let mut done = Vec::new();
    let mut fig = z_figure(&pts, &gaps)?;
    a.style(&mut fig, true);
    draw(&fig, &a.out)?;
    done.push(a.out.clone());
    if let Some(mut f) = rce_figure(&pts, &gaps)? {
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
