//! The two contact figures of the stored analyses: ⟨z⟩ against γ, and φ·γ against
//! ⟨c⟩/2 for long rods beside the random contact equation. Made from the query rows of
//! a study grouped by [`super::rows::FIGURE_BY`] and its stored contacts.

use fbpack_analysis::rce::isotropic_contacts;
use fbpack_stats::aggregate::{QueryTable, Stats};
use fbpack_stats::contacts::ContactGroup;

use super::model::{Figure, FigureError, Point, Reference, Series};
use super::rows::one_schedule_per_point;

/// Aspect ratios from which rods count as long in the φ·γ figure.
pub const LONG_RODS: f64 = 5.0;

/// The gap tolerances δ drawn when none are asked for.
pub const DEFAULT_FIGURE_GAPS: [f64; 4] = [1e-3, 1e-2, 3e-2, 1e-1];

/// One drawn point: its key values, φ, and its stored contacts.
pub struct ContactPoint {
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

/// Short text of a gap tolerance: `1e-3`, `3e-2`, `1`.
pub fn gap_text(d: f64) -> String {
    if d == 0.0 {
        "0".into()
    } else {
        let e = d.log10().floor();
        let m = d / 10f64.powf(e);
        if (m - m.round()).abs() < 1e-9 && e == 0.0 {
            format!("{}", m.round())
        } else if (m - m.round()).abs() < 1e-9 {
            format!("{}e{}", m.round(), e)
        } else {
            format!("{d}")
        }
    }
}

/// The monodisperse points of `table` (grouped by [`super::rows::FIGURE_BY`]) that have
/// stored `contacts` (grouped the same way), one schedule per point.
pub fn contact_points(table: &QueryTable, contacts: &[ContactGroup]) -> Vec<ContactPoint> {
    let same = |a: &[Option<f64>], b: &[Option<f64>]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x.map(f64::to_bits) == y.map(f64::to_bits))
    };
    let (kept, _) = one_schedule_per_point(table);
    let mut out = Vec::new();
    for r in kept {
        if r.key[1].is_some() {
            continue; // mixtures
        }
        let Some(c) = contacts.iter().find(|c| same(&c.key, &r.key)) else {
            continue;
        };
        out.push(ContactPoint {
            gamma: r.key[0].unwrap_or(0.0),
            eps: r.key[3].unwrap_or(0.0),
            eps_r: r.key[4].unwrap_or(0.0),
            phi: r.phi,
            contacts: c.clone(),
        });
    }
    out
}

fn label(p: &ContactPoint, gap: f64, with_eps: bool) -> String {
    if with_eps {
        format!("δ = {}, ε = {}, ε_r = {}", gap_text(gap), p.eps, p.eps_r)
    } else {
        format!("δ = {}", gap_text(gap))
    }
}

fn series(
    pts: &[&ContactPoint],
    gaps: &[f64],
    xy: impl Fn(&ContactPoint, f64) -> Option<Point>,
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
            let mine: Vec<&&ContactPoint> = pts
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
pub fn z_figure(pts: &[ContactPoint], gaps: &[f64]) -> Result<Figure, FigureError> {
    let refs: Vec<&ContactPoint> = pts.iter().collect();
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
        return Err(FigureError::Empty(
            "no point has <z> at the gaps asked for".into(),
        ));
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
/// is the δ at which the thin-rod equation holds. `None` without long rods.
pub fn rce_figure(pts: &[ContactPoint], gaps: &[f64]) -> Option<Figure> {
    let long: Vec<&ContactPoint> = pts.iter().filter(|p| p.gamma >= LONG_RODS).collect();
    if long.is_empty() {
        return None;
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
            x: isotropic_contacts(p.phi.mean, p.gamma) / 2.0,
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
    Some(fig)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gap_tolerances_print_short() {
        assert_eq!(gap_text(0.0), "0");
        assert_eq!(gap_text(1e-3), "1e-3");
        assert_eq!(gap_text(3e-2), "3e-2");
        assert_eq!(gap_text(1.0), "1");
        assert_eq!(gap_text(0.25), "0.25");
    }
}
