//! The plotting engine: [`draw`] writes a [`Figure`] (the data of `fbpack_paper::figures`)
//! as SVG or PNG with plotters, [`svg`] as SVG text (`fbpack serve`). Series are markers
//! joined by lines with error bars, reference curves are black lines, an inset blows up
//! part of the abscissa, and the legend goes to the emptiest corner.
//!
//! Text is drawn with DejaVu Sans embedded in the binary (the `dejavu` crate) through
//! plotters' `ab_glyph` feature, so no system font library or font file is needed.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};
use fbpack_paper::figures::{Figure, Point};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, Drawable, IntoDynElement, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

/// Colour-blind-safe palette (Okabe & Ito), then black.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    // not black: black is the reference curves' colour
    RGBColor(110, 110, 110),
];

const FONT: &str = "sans-serif";

/// Registers the embedded DejaVu Sans as plotters' "sans-serif" family (once per process).
fn register_fonts() -> Result<()> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let faces: [(FontStyle, &'static [u8]); 4] = [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Oblique, dejavu::sans::oblique()),
            (FontStyle::Italic, dejavu::sans::oblique()),
        ];
        for (style, bytes) in faces {
            plotters::style::register_font(FONT, style, bytes)
                .map_err(|_| format!("the embedded font ({}) does not parse", style.as_str()))?;
        }
        Ok(())
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

/// Draws `fig` to `out`: SVG for a `.svg` path, PNG for `.png` (by the extension, any case).
pub fn draw(fig: &Figure, out: &Path) -> Result<()> {
    register_fonts()?;
    if fig.series.iter().all(|s| s.points.is_empty()) {
        bail!("figure \"{}\" has no points to draw", fig.title);
    }
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => {
            let root = SVGBackend::new(out, fig.size).into_drawing_area();
            draw_on(&root, fig)?;
            root.present()
                .map_err(|e| anyhow!("{e}"))
                .with_context(|| format!("writing {}", out.display()))
        }
        Some("png") => {
            let root = BitMapBackend::new(out, fig.size).into_drawing_area();
            draw_on(&root, fig)?;
            root.present()
                .map_err(|e| anyhow!("{e}"))
                .with_context(|| format!("writing {}", out.display()))
        }
        _ => bail!(
            "{}: the figure's file name must end in .svg or .png",
            out.display()
        ),
    }
}

/// Draws `fig` as SVG text: what [`draw`] writes to a `.svg` file (`fbpack serve`).
pub fn svg(fig: &Figure) -> Result<String> {
    register_fonts()?;
    if fig.series.iter().all(|s| s.points.is_empty()) {
        bail!("figure \"{}\" has no points to draw", fig.title);
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, fig.size).into_drawing_area();
        draw_on(&root, fig)?;
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    Ok(out)
}

fn draw_on<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()> {
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let keep = |x: f64| !fig.log_x || x > 0.0;
    let (x0, x1) = x_extent(fig, &keep).ok_or_else(|| {
        anyhow!(
            "figure \"{}\": no point with x > 0 on a log axis",
            fig.title
        )
    })?;
    let (y0, y1) = match fig.y_range {
        Some(r) => r,
        None => y_extent(fig, x0, x1, &keep).unwrap_or((0.0, 1.0)),
    };
    let yr = padded(y0, y1);
    if fig.log_x {
        let lo = x0 / 1.25;
        let hi = x1 * 1.25;
        let panel = Panel {
            x: (lo, hi),
            y: yr,
            keep: &keep,
            main: true,
            scale: 1.0,
        };
        chart(root, fig, (lo..hi).log_scale(), panel)?;
    } else {
        let xr = padded(x0, x1);
        let panel = Panel {
            x: (xr.start, xr.end),
            y: yr,
            keep: &keep,
            main: true,
            scale: 1.0,
        };
        chart(root, fig, xr, panel)?;
    }
    if let Some(inset) = &fig.inset {
        let (w, h) = root.dim_in_pixel();
        let (iw, ih) = ((w as f64 * 0.42) as u32, (h as f64 * 0.40) as u32);
        let area = root.clone().shrink((w - iw - 25, 55), (iw, ih));
        area.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let (ix0, ix1) = inset.x_range;
        let inside = |x: f64| x >= ix0 && x <= ix1;
        let (iy0, iy1) = match inset.y_range {
            Some(r) => r,
            None => y_extent(fig, ix0, ix1, &inside).unwrap_or((y0, y1)),
        };
        let xr = padded(ix0, ix1);
        let panel = Panel {
            x: (xr.start, xr.end),
            y: padded(iy0, iy1),
            keep: &inside,
            main: false,
            scale: 0.75,
        };
        chart(&area, fig, xr, panel)?;
        let (aw, ah) = area.dim_in_pixel();
        area.draw(&Rectangle::new(
            [(0, 0), (aw as i32 - 1, ah as i32 - 1)],
            BLACK.stroke_width(1),
        ))
        .map_err(|e| anyhow!("{e}"))?;
    }
    Ok(())
}

/// One plot panel: the main chart or the inset.
struct Panel<'a> {
    /// Abscissa range as plotted.
    x: (f64, f64),
    /// Ordinate range as plotted.
    y: Range<f64>,
    /// Which abscissae to draw.
    keep: &'a dyn Fn(f64) -> bool,
    /// The main chart: caption, axis labels and legend.
    main: bool,
    /// Scale of text and markers (below 1 for the inset).
    scale: f64,
}

/// Draws the axes, series and references of `fig` into `area`; `x_spec` is the abscissa
/// coordinate (linear or logarithmic) over `panel.x`.
fn chart<DB: DrawingBackend, X>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    x_spec: X,
    panel: Panel<'_>,
) -> Result<()>
where
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
{
    let Panel {
        x: (x_lo, x_hi),
        y,
        keep,
        main,
        scale,
    } = panel;
    let px = |v: f64| (v * scale).round() as u32;
    let (y_lo, y_hi) = (y.start, y.end);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(px(12.0))
        .x_label_area_size(px(if main { 55.0 } else { 32.0 }))
        .y_label_area_size(px(if main { 75.0 } else { 50.0 }));
    if main {
        builder.caption(&fig.title, (FONT, 22));
    }
    let mut ch = builder
        .build_cartesian_2d(x_spec, y)
        .map_err(|e| anyhow!("{e}"))?;
    {
        let mut mesh = ch.configure_mesh();
        mesh.light_line_style(RGBColor(235, 235, 235))
            .label_style((FONT, px(17.0)))
            .axis_desc_style((FONT, px(18.0)));
        if integer_x(fig) {
            mesh.x_label_formatter(&integer_tick);
        }
        if main {
            mesh.x_desc(fig.x_label.as_str())
                .y_desc(fig.y_label.as_str());
        }
        mesh.draw().map_err(|e| anyhow!("{e}"))?;
    }
    let in_y = |v: f64| v >= y_lo && v <= y_hi;
    for (ri, r) in fig.references.iter().enumerate() {
        // one line per run of points inside the plotted ordinate range
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, v) in &r.points {
            if keep(x) && in_y(v) && v.is_finite() {
                runs.last_mut().expect("runs is never empty").push((x, v));
            } else if !runs.last().expect("runs is never empty").is_empty() {
                runs.push(Vec::new());
            }
        }
        // the first reference solid, the second dashed, any further one grey
        let colour = if ri < 2 {
            BLACK
        } else {
            RGBColor(120, 120, 120)
        };
        let style = colour.stroke_width(px(2.0).max(1));
        let dashed = ri == 1;
        let mut first = true;
        for run in runs.into_iter().filter(|r| r.len() >= 2) {
            let drawn = if dashed {
                ch.draw_series(DashedLineSeries::new(
                    run,
                    px(9.0) as i32,
                    px(5.0) as i32,
                    style,
                ))
            } else {
                ch.draw_series(LineSeries::new(run, style))
            }
            .map_err(|e| anyhow!("{e}"))?;
            if main && first {
                drawn.label(r.label.as_str()).legend(move |(x, y)| {
                    let path = vec![(x, y), (x + 22, y)];
                    if dashed {
                        DashedPathElement::new(path, 7, 4, colour.stroke_width(2)).into_dyn()
                    } else {
                        PathElement::new(path, colour.stroke_width(2)).into_dyn()
                    }
                });
            }
            first = false;
        }
    }
    for (k, s) in fig.series.iter().enumerate() {
        let (color, shape) = series_style(k);
        let mut pts: Vec<Point> = s
            .points
            .iter()
            .copied()
            .filter(|p| keep(p.x) && p.y.is_finite())
            .collect();
        pts.sort_by(|a, b| a.x.total_cmp(&b.x));
        if pts.is_empty() {
            continue;
        }
        let line = ch
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (p.x, p.y)),
                color.stroke_width(px(2.0).max(1)),
            ))
            .map_err(|e| anyhow!("{e}"))?;
        if main {
            line.label(s.label.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (22, 0)], color.stroke_width(2))
                    + Marker {
                        at: (11, 0),
                        shape,
                        r: 4,
                        color,
                    }
            });
        }
        let bars = pts
            .iter()
            .filter(|p| p.y_err > 0.0 && p.y_err.is_finite())
            .map(|p| {
                ErrorBar::new_vertical(
                    p.x,
                    (p.y - p.y_err).max(y_lo),
                    p.y,
                    (p.y + p.y_err).min(y_hi),
                    color.stroke_width(px(1.5).max(1)),
                    px(8.0),
                )
            });
        ch.draw_series(bars).map_err(|e| anyhow!("{e}"))?;
        let size = px(4.0).max(2) as i32;
        ch.draw_series(pts.iter().map(|p| Marker {
            at: (p.x, p.y),
            shape,
            r: size,
            color,
        }))
        .map_err(|e| anyhow!("{e}"))?;
    }
    if main && (fig.series.len() + fig.references.len()) > 0 {
        let plot_px = ch.plotting_area().dim_in_pixel();
        ch.configure_series_labels()
            .label_font((FONT, 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(legend_corner(
                fig,
                (x_lo, x_hi),
                (y_lo, y_hi),
                keep,
                plot_px,
            ))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }
    Ok(())
}

/// The colour and marker shape of series `k`: a colour each, and past the palette's
/// length the next marker shape, so that 32 series differ in one or the other.
fn series_style(k: usize) -> (RGBColor, usize) {
    (PALETTE[k % PALETTE.len()], (k / PALETTE.len()) % 4)
}

/// A series' marker at `at`, `r` pixels in radius: a filled circle, triangle, square
/// or a cross (`shape` 0 to 3).
struct Marker<C> {
    at: C,
    shape: usize,
    r: i32,
    color: RGBColor,
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a Marker<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Marker<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let r = self.r;
        let fill = self.color.filled();
        match self.shape {
            0 => backend.draw_circle((x, y), r as u32, &fill, true),
            1 => {
                let h = r + 1;
                backend.fill_polygon(vec![(x, y - h), (x - h, y + h), (x + h, y + h)], &fill)
            }
            2 => backend.draw_rect((x - r, y - r), (x + r, y + r), &fill, true),
            _ => {
                let line = self.color.stroke_width(2);
                backend.draw_line((x - r, y - r), (x + r, y + r), &line)?;
                backend.draw_line((x - r, y + r), (x + r, y - r), &line)
            }
        }
    }
}

/// The corner of the plot area where the legend's box (its size estimated from its
/// entries and the plot's `size` in pixels) covers the least: a data point counts ten
/// times a sample of a reference curve (the upper right corner is kept free for an
/// inset).
fn legend_corner(
    fig: &Figure,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
    keep: &dyn Fn(f64) -> bool,
    size: (u32, u32),
) -> SeriesLabelPosition {
    let fx = |x: f64| {
        if fig.log_x {
            (x.ln() - x_lo.ln()) / (x_hi.ln() - x_lo.ln())
        } else {
            (x - x_lo) / (x_hi - x_lo)
        }
    };
    let fy = |y: f64| (y - y_lo) / (y_hi - y_lo);
    let mut pts: Vec<(f64, f64, usize)> = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| (p.x, p.y, 10)))
        .collect();
    for r in &fig.references {
        // dense samples along the line, so that a line counts like a row of points
        pts.extend(r.points.windows(2).flat_map(|w| {
            (0..4).map(move |k| {
                let t = k as f64 / 4.0;
                (
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                    1,
                )
            })
        }));
    }
    let pts: Vec<(f64, f64, usize)> = pts
        .into_iter()
        .filter(|&(x, y, _)| keep(x) && y.is_finite())
        .map(|(x, y, w)| (fx(x), fy(y), w))
        .collect();
    // the legend's box: 16 px text (about 9 px a character), an entry 21 px high
    let labels = fig
        .series
        .iter()
        .map(|s| &s.label)
        .chain(fig.references.iter().map(|r| &r.label));
    let chars = labels.clone().map(|l| l.chars().count()).max().unwrap_or(0);
    let entries = labels.count();
    let bw = ((chars * 9 + 55) as f64 / size.0.max(1) as f64).min(1.0);
    let bh = ((entries * 21 + 20) as f64 / size.1.max(1) as f64).min(1.0);
    let count = |right: bool, upper: bool| -> usize {
        pts.iter()
            .filter(|&&(x, y, _)| {
                let in_x = if right { x > 1.0 - bw } else { x < bw };
                let in_y = if upper { y > 1.0 - bh } else { y < bh };
                in_x && in_y && (0.0..=1.0).contains(&y)
            })
            .map(|p| p.2)
            .sum()
    };
    let mut corners = vec![
        (SeriesLabelPosition::UpperRight, count(true, true)),
        (SeriesLabelPosition::UpperLeft, count(false, true)),
        (SeriesLabelPosition::LowerRight, count(true, false)),
        (SeriesLabelPosition::LowerLeft, count(false, false)),
    ];
    if fig.inset.is_some() {
        corners.remove(0);
    }
    corners
        .into_iter()
        .min_by_key(|c| c.1)
        .map(|c| c.0)
        .unwrap_or(SeriesLabelPosition::UpperRight)
}

/// Whether every abscissa of the series is a whole number and they span at least 10
/// (iterations): the ticks are then written as integers.
fn integer_x(fig: &Figure) -> bool {
    let xs = || fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.x));
    let (lo, hi) = xs().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    !fig.log_x && hi - lo >= 10.0 && xs().all(|x| x.is_finite() && x.fract() == 0.0)
}

/// A tick value of an integer axis: `2000`, not `2000.0`.
fn integer_tick(v: &f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", *v as i64)
    } else {
        format!("{v}")
    }
}

fn x_extent(fig: &Figure, keep: &dyn Fn(f64) -> bool) -> Option<(f64, f64)> {
    let xs = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.x))
        .filter(|&x| x.is_finite() && keep(x));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    (lo <= hi).then_some((lo, hi))
}

fn y_extent(fig: &Figure, x0: f64, x1: f64, keep: &dyn Fn(f64) -> bool) -> Option<(f64, f64)> {
    let ys = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.x >= x0 && p.x <= x1 && keep(p.x) && p.y.is_finite())
        .flat_map(|p| {
            let e = if p.y_err.is_finite() {
                p.y_err.max(0.0)
            } else {
                0.0
            };
            [p.y - e, p.y + e]
        });
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    (lo <= hi).then_some((lo, hi))
}

/// `[lo, hi]` widened by 6 % on each side (or by a fixed amount when it is a single value).
fn padded(lo: f64, hi: f64) -> Range<f64> {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.06 * span
    } else {
        0.05 * lo.abs().max(1e-3)
    };
    (lo - pad)..(hi + pad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_paper::figures::Series;

    #[test]
    fn draw_refuses_other_extensions_and_empty_figures() {
        let dir = std::env::temp_dir().join(format!("fbpack-figure-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut fig = Figure::new("t", "x", "y");
        fig.series.push(Series {
            label: "s".into(),
            points: vec![Point {
                x: 0.4,
                y: 0.7,
                y_err: 0.002,
            }],
        });
        assert!(svg(&fig).unwrap().contains("<svg"));
        assert!(draw(&fig, &dir.join("x.pdf")).is_err());
        let empty = Figure::new("t", "x", "y");
        assert!(draw(&empty, &dir.join("x.svg")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }

    fn series(label: &str, pts: &[(f64, f64)]) -> Series {
        Series {
            label: label.into(),
            points: pts
                .iter()
                .map(|&(x, y)| Point { x, y, y_err: 0.0 })
                .collect(),
        }
    }

    #[test]
    fn every_series_of_a_large_figure_has_its_own_colour_and_marker() {
        let styles: Vec<((u8, u8, u8), usize)> = (0..32)
            .map(|k| {
                let (c, m) = series_style(k);
                ((c.0, c.1, c.2), m)
            })
            .collect();
        for (i, a) in styles.iter().enumerate() {
            assert!(!styles[i + 1..].contains(a), "series {i} shares {a:?}");
        }
    }

    #[test]
    fn an_axis_of_whole_numbers_is_labelled_with_whole_numbers() {
        let mut fig = Figure::new("h", "iteration", "η");
        fig.series
            .push(series("η", &[(0.0, 0.5), (1000.0, 0.6), (2500.0, 0.65)]));
        let text = svg(&fig).unwrap();
        let ticks: Vec<&str> = text.lines().collect();
        assert!(ticks.contains(&"2000"), "no tick 2000");
        assert!(!ticks.contains(&"2000.0"), "a tick 2000.0");
        // fractional abscissae keep the default ticks
        let mut fig = Figure::new("g", "γ", "φ");
        fig.series.push(series("φ", &[(0.0, 0.6), (0.5, 0.7)]));
        assert!(svg(&fig)
            .unwrap()
            .lines()
            .any(|l| l == "0.50" || l == "0.5"));
    }

    #[test]
    fn the_legend_goes_where_it_covers_no_point() {
        // a peak high on the left (as fig3), a tail low on the right, and a reference
        // curve that falls from the upper left to the lower right
        let mut fig = Figure::new("t", "γ", "φ");
        let peak: Vec<(f64, f64)> = (0..10)
            .map(|i| (i as f64 * 0.3, 0.64 + 0.005 * i as f64))
            .collect();
        let tail = [(10.0, 0.38), (20.0, 0.19), (40.0, 0.1), (80.0, 0.065)];
        fig.series.push(series(
            "ε = 0.1, ε_r = 0.02",
            &[peak, tail.to_vec()].concat(),
        ));
        fig.references.push(fbpack_paper::figures::Reference {
            label: "φ = 4.5/γ".into(),
            points: (7..=80).map(|g| (g as f64, 4.5 / g as f64)).collect(),
        });
        // as in fig3, an inset keeps the upper right corner
        fig.inset = Some(fbpack_paper::figures::Inset {
            x_range: (0.0, 3.0),
            y_range: None,
        });
        let keep = |_: f64| true;
        let at = legend_corner(&fig, (-4.0, 84.0), (0.03, 0.73), &keep, (780, 520));
        assert!(
            matches!(at, SeriesLabelPosition::LowerLeft),
            "the legend goes to {at:?}"
        );
    }
}
