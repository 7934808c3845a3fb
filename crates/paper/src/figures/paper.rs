//! The paper's Figs. 2–5 from aggregated rows ([`Row`], one per grid point).

use std::collections::BTreeMap;

use fbpack_kernel::order::random_axes_s;

use super::model::{Figure, FigureError, Inset, Point, Reference, Series};
use super::rows::Row;

/// Which of the paper's figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaperFigure {
    /// φ against γ for several (ε, ε_r).
    Fig2,
    /// φ against γ up to γ = 80, with φ = 4.5/γ and an inset for small γ.
    Fig3,
    /// S against γ for several (ε, ε_r).
    Fig4,
    /// Bidisperse equal-volume mixtures: φ against γ1, one curve per γ2.
    Fig5,
}

impl PaperFigure {
    /// The study (sweep name) the figure is drawn from by default.
    pub fn study(self) -> &'static str {
        match self {
            PaperFigure::Fig2 => "fig2",
            PaperFigure::Fig3 => "fig3",
            PaperFigure::Fig4 => "fig4",
            PaperFigure::Fig5 => "fig5",
        }
    }

    /// Builds the figure from aggregated rows.
    pub fn build(self, rows: &[Row]) -> Result<Figure, FigureError> {
        match self {
            PaperFigure::Fig2 => fig2(rows),
            PaperFigure::Fig3 => fig3(rows),
            PaperFigure::Fig4 => fig4(rows),
            PaperFigure::Fig5 => fig5(rows),
        }
    }
}

/// Shortest decimal text of a parameter value (`0.1`, `2`, `0.02`).
fn num(v: f64) -> String {
    format!("{v}")
}

fn eps_label(eps: f64, eps_r: f64) -> String {
    format!("ε = {}, ε_r = {}", num(eps), num(eps_r))
}

/// The distinct particle counts, as "N = 2000" or "N = 2000/6000/15000".
fn n_label(rows: &[&Row]) -> String {
    let mut ns: Vec<u64> = rows.iter().map(|r| r.n).collect();
    ns.sort_unstable();
    ns.dedup();
    let list: Vec<String> = ns.iter().map(u64::to_string).collect();
    format!("N = {}", list.join("/"))
}

/// Groups rows by a key (in key order) into series of `(x, y, y_err)` points.
fn group<K: Ord>(
    rows: &[&Row],
    key: impl Fn(&Row) -> K,
    label: impl Fn(&K) -> String,
    pt: impl Fn(&Row) -> Option<Point>,
) -> Vec<Series> {
    let mut map: BTreeMap<K, Vec<Point>> = BTreeMap::new();
    for r in rows {
        if let Some(p) = pt(r) {
            map.entry(key(r)).or_default().push(p);
        }
    }
    map.into_iter()
        .map(|(k, mut points)| {
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            Series {
                label: label(&k),
                points,
            }
        })
        .collect()
}

/// A total order on f64 keys (parameters are finite).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key(f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

fn mono(rows: &[Row]) -> Vec<&Row> {
    rows.iter().filter(|r| r.gamma2.is_none()).collect()
}

fn phi_point(r: &Row) -> Option<Point> {
    Some(Point {
        x: r.gamma1,
        y: r.phi_mean,
        y_err: r.phi_stderr,
    })
}

fn need(rows: &[&Row], what: &str) -> Result<(), FigureError> {
    if rows.is_empty() {
        return Err(FigureError::NoRows(what.to_string()));
    }
    Ok(())
}

/// One curve per (ε, ε_r), labelled by both, of the points `point` makes of the rows.
fn by_eps(rows: &[&Row], point: impl Fn(&Row) -> Option<Point>) -> Vec<Series> {
    group(
        rows,
        |r| (Key(r.eps), Key(r.eps_r)),
        |(e, er)| eps_label(e.0, er.0),
        point,
    )
}

/// Fig. 2: φ against γ, one curve per (ε, ε_r), from the monodisperse rows.
pub fn fig2(rows: &[Row]) -> Result<Figure, FigureError> {
    let rows = mono(rows);
    need(&rows, "Fig. 2 (monodisperse rows)")?;
    let mut fig = Figure::new(
        &format!("Packing density against aspect ratio ({})", n_label(&rows)),
        "aspect ratio γ",
        "packing density φ",
    );
    fig.series = by_eps(&rows, phi_point);
    Ok(fig)
}

/// Fig. 3: φ against γ over the whole range, the line φ = 4.5/γ of the long-rod limit, and
/// an inset that blows up γ ≤ 3 (the density maximum near γ ≈ 0.4).
pub fn fig3(rows: &[Row]) -> Result<Figure, FigureError> {
    let rows = mono(rows);
    need(&rows, "Fig. 3 (monodisperse rows)")?;
    let mut fig = Figure::new(
        &format!(
            "Packing density over a wide range of γ ({})",
            n_label(&rows)
        ),
        "aspect ratio γ",
        "packing density φ",
    );
    fig.series = by_eps(&rows, phi_point);
    let g_max = rows.iter().map(|r| r.gamma1).fold(0.0, f64::max);
    if g_max > 5.0 {
        fig.references.push(Reference::sample(
            "φ = 4.5/γ",
            5.0,
            g_max * 1.02,
            200,
            |g| 4.5 / g,
        ));
        fig.inset = Some(Inset {
            x_range: (0.0, 3.0),
            y_range: None,
        });
    }
    Ok(fig)
}

/// Fig. 4: the nematic order parameter S against γ, one curve per (ε, ε_r) (spheres, which
/// have no S, left out), and for each N the mean S of N random axes — the finite-N
/// baseline that an isotropic packing is to be compared with, the one `compare` prints
/// ([`fbpack_kernel::order::random_axes_s`]).
pub fn fig4(rows: &[Row]) -> Result<Figure, FigureError> {
    let rows: Vec<&Row> = mono(rows)
        .into_iter()
        .filter(|r| r.s_mean.is_some() && r.gamma1 > 0.0)
        .collect();
    need(&rows, "Fig. 4 (monodisperse rows with S)")?;
    let mut fig = Figure::new(
        &format!("Nematic order against aspect ratio ({})", n_label(&rows)),
        "aspect ratio γ",
        "nematic order parameter S",
    );
    fig.series = by_eps(&rows, |r| {
        Some(Point {
            x: r.gamma1,
            y: r.s_mean?,
            y_err: r.s_stderr.unwrap_or(0.0),
        })
    });
    let (g0, g1) = rows.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
        (lo.min(r.gamma1), hi.max(r.gamma1))
    });
    let mut ns: Vec<u64> = rows.iter().map(|r| r.n).collect();
    ns.sort_unstable();
    ns.dedup();
    for n in ns {
        let s = random_axes_s(n as usize).mean;
        fig.references.push(Reference {
            label: format!("random axes, N = {n} (S = {s:.4})"),
            points: vec![(g0, s), (g1, s)],
        });
    }
    // S from 0 up, so that the baselines show with the data.
    let top = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.y + p.y_err.max(0.0)))
        .chain(
            fig.references
                .iter()
                .flat_map(|r| r.points.iter().map(|p| p.1)),
        )
        .fold(0.0, f64::max);
    fig.y_range = Some((0.0, if top > 0.0 { top } else { 0.1 }));
    Ok(fig)
}

/// Fig. 5: bidisperse equal-volume mixtures, φ against γ1, one curve per γ2 (and per x1
/// when the rows hold more than one x1).
pub fn fig5(rows: &[Row]) -> Result<Figure, FigureError> {
    let rows: Vec<&Row> = rows.iter().filter(|r| r.gamma2.is_some()).collect();
    need(&rows, "Fig. 5 (bidisperse rows, with gamma2)")?;
    let mut x1s: Vec<Option<Key>> = rows.iter().map(|r| r.x1.map(Key)).collect();
    x1s.sort();
    x1s.dedup();
    let several_x1 = x1s.len() > 1;
    let x1_note = match x1s.as_slice() {
        [Some(x)] => format!(", x1 = {}", num(x.0)),
        _ => String::new(),
    };
    let mut fig = Figure::new(
        &format!(
            "Bidisperse mixtures, equal particle volumes ({}{x1_note})",
            n_label(&rows)
        ),
        "aspect ratio γ1 of species 1",
        "packing density φ",
    );
    fig.series = group(
        &rows,
        |r| (Key(r.gamma2.unwrap_or(f64::NAN)), r.x1.map(Key)),
        |(g2, x1)| match (several_x1, x1) {
            (true, Some(x)) => format!("γ2 = {}, x1 = {}", num(g2.0), num(x.0)),
            _ => format!("γ2 = {}", num(g2.0)),
        },
        phi_point,
    );
    Ok(fig)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(gamma1: f64, gamma2: Option<f64>, eps: f64, eps_r: f64, n: u64, phi: f64) -> Row {
        Row {
            gamma1,
            gamma2,
            x1: gamma2.map(|_| 0.5),
            eps,
            eps_r,
            n,
            phi_mean: phi,
            phi_stderr: 0.002,
            s_mean: (gamma1 > 0.0).then_some(0.03),
            s_stderr: (gamma1 > 0.0).then_some(0.001),
            count: 10,
        }
    }

    #[test]
    fn fig2_has_one_series_per_eps_pair_sorted_by_gamma() {
        let mut rows = Vec::new();
        for (e, er) in [(0.1, 0.0), (0.1, 0.02), (0.4, 0.02)] {
            for g in [2.0, 0.0, 0.4] {
                rows.push(row(g, None, e, er, 2000, 0.65));
            }
        }
        rows.push(row(0.4, Some(2.0), 0.1, 0.02, 2000, 0.6)); // a mixture: not in Fig. 2
        let fig = fig2(&rows).unwrap();
        let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "ε = 0.1, ε_r = 0",
                "ε = 0.1, ε_r = 0.02",
                "ε = 0.4, ε_r = 0.02"
            ]
        );
        for s in &fig.series {
            let xs: Vec<f64> = s.points.iter().map(|p| p.x).collect();
            assert_eq!(xs, [0.0, 0.4, 2.0]);
        }
    }

    #[test]
    fn fig3_adds_the_long_rod_line_and_an_inset_and_names_every_n() {
        let rows = vec![
            row(0.4, None, 0.1, 0.02, 2000, 0.7),
            row(20.0, None, 0.1, 0.02, 2000, 0.22),
            row(80.0, None, 0.1, 0.02, 15000, 0.056),
        ];
        let fig = fig3(&rows).unwrap();
        assert_eq!(fig.references.len(), 1);
        let r = &fig.references[0];
        assert!(r.points.iter().all(|&(g, p)| (p * g - 4.5).abs() < 1e-12));
        assert!(fig.inset.is_some());
        assert!(fig.title.contains("N = 2000/15000"), "{}", fig.title);
    }

    #[test]
    fn fig4_leaves_out_spheres_and_adds_the_random_baseline() {
        let rows = vec![
            row(0.0, None, 0.1, 0.0, 2000, 0.64),
            row(1.0, None, 0.1, 0.0, 2000, 0.68),
        ];
        let fig = fig4(&rows).unwrap();
        assert_eq!(fig.series.len(), 1);
        assert_eq!(fig.series[0].points.len(), 1);
        let base = fig.references[0].points[0].1;
        // E[S] of N random axes is of order 1/sqrt(N); 0.01..0.04 brackets it loosely, and
        // it is the kernel's baseline, the number `compare` prints
        assert!(base > 0.01 && base < 0.04, "{base}");
        assert_eq!(base, random_axes_s(2000).mean);
        assert!(fig.references[0].label.contains(&format!("S = {base:.4}")));
    }

    #[test]
    fn fig5_has_one_series_per_gamma2() {
        let mut rows = Vec::new();
        for g2 in [0.0, 0.4, 2.0] {
            for g1 in [0.0, 0.4, 1.0] {
                rows.push(row(g1, Some(g2), 0.1, 0.02, 2000, 0.66));
            }
        }
        let fig = fig5(&rows).unwrap();
        let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["γ2 = 0", "γ2 = 0.4", "γ2 = 2"]);
        assert!(fig.title.contains("x1 = 0.5"));
        assert!(fig5(&[row(0.4, None, 0.1, 0.02, 2000, 0.7)]).is_err());
    }
}
