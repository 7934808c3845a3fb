//! Figures from plain data: a [`Figure`] (series of points with error bars, reference
//! curves, an optional inset) and [`draw`], which writes it as SVG or PNG with plotters.
//! The builders [`fig2`] … [`fig5`] turn aggregated rows ([`Row`], one per grid point)
//! into the paper's Figs. 2–5. Nothing here knows about the database: the caller brings
//! the rows.
//!
//! Text is drawn with DejaVu Sans embedded in the binary (the `dejavu` crate) through
//! plotters' `ab_glyph` feature, so no system font library or font file is needed.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One point of a series: `y ± y_err` at `x` (`y_err` is drawn as an error bar; 0 draws none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate (a mean).
    pub y: f64,
    /// Half-height of the error bar (a standard error).
    pub y_err: f64,
}

/// A labelled set of measured points, drawn as markers joined by a line, with error bars.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points, drawn in order of `x`.
    pub points: Vec<Point>,
}

/// A reference curve (theory, a published value): a solid black line through its sample
/// points, clipped to the plotted range.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Legend text.
    pub label: String,
    /// `(x, y)` samples, in order of `x`.
    pub points: Vec<(f64, f64)>,
}

impl Reference {
    /// Samples `f` at `samples` points evenly spread over `[x0, x1]`.
    pub fn sample(
        label: &str,
        x0: f64,
        x1: f64,
        samples: usize,
        f: impl Fn(f64) -> f64,
    ) -> Reference {
        let samples = samples.max(2);
        let points = (0..samples)
            .map(|k| {
                let x = x0 + (x1 - x0) * k as f64 / (samples - 1) as f64;
                (x, f(x))
            })
            .collect();
        Reference {
            label: label.to_string(),
            points,
        }
    }
}

/// A blow-up of part of the figure, drawn in its upper right corner with the same series.
#[derive(Clone, Debug, PartialEq)]
pub struct Inset {
    /// The abscissa range shown.
    pub x_range: (f64, f64),
    /// The ordinate range shown; `None` fits the points that fall inside `x_range`.
    pub y_range: Option<(f64, f64)>,
}

/// Everything needed to draw one figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Caption above the plot.
    pub title: String,
    /// Abscissa label.
    pub x_label: String,
    /// Ordinate label.
    pub y_label: String,
    /// Logarithmic abscissa (points with `x <= 0` are then left out).
    pub log_x: bool,
    /// Fixed ordinate range; `None` fits the data (error bars included) with a margin.
    pub y_range: Option<(f64, f64)>,
    /// Measured series.
    pub series: Vec<Series>,
    /// Reference curves.
    pub references: Vec<Reference>,
    /// Optional inset.
    pub inset: Option<Inset>,
    /// Image size in pixels (width, height).
    pub size: (u32, u32),
}

impl Figure {
    /// An empty figure with the given labels, linear axes and the default size.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Figure {
        Figure {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            log_x: false,
            y_range: None,
            series: Vec::new(),
            references: Vec::new(),
            inset: None,
            size: (900, 650),
        }
    }
}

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
            .label_style((FONT, px(15.0)))
            .axis_desc_style((FONT, px(18.0)));
        if main {
            mesh.x_desc(fig.x_label.as_str())
                .y_desc(fig.y_label.as_str());
        }
        mesh.draw().map_err(|e| anyhow!("{e}"))?;
    }
    let in_y = |v: f64| v >= y_lo && v <= y_hi;
    for r in &fig.references {
        // one line per run of points inside the plotted ordinate range
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(x, v) in &r.points {
            if keep(x) && in_y(v) && v.is_finite() {
                runs.last_mut().expect("runs is never empty").push((x, v));
            } else if !runs.last().expect("runs is never empty").is_empty() {
                runs.push(Vec::new());
            }
        }
        let mut first = true;
        for run in runs.into_iter().filter(|r| r.len() >= 2) {
            let drawn = ch
                .draw_series(LineSeries::new(run, BLACK.stroke_width(px(2.0).max(1))))
                .map_err(|e| anyhow!("{e}"))?;
            if main && first {
                drawn.label(r.label.as_str()).legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], BLACK.stroke_width(2))
                });
            }
            first = false;
        }
    }
    for (k, s) in fig.series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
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
                    + Circle::new((11, 0), 4, color.filled())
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
        ch.draw_series(
            pts.iter()
                .map(|p| Circle::new((p.x, p.y), px(4.0).max(2), color.filled())),
        )
        .map_err(|e| anyhow!("{e}"))?;
    }
    if main && (fig.series.len() + fig.references.len()) > 0 {
        ch.configure_series_labels()
            .label_font((FONT, 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(legend_corner(fig, (x_lo, x_hi), (y_lo, y_hi), keep))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }
    Ok(())
}

/// The corner of the plot area with the fewest drawn points and curve samples near it
/// (the upper right one is kept free for an inset).
fn legend_corner(
    fig: &Figure,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
    keep: &dyn Fn(f64) -> bool,
) -> SeriesLabelPosition {
    let fx = |x: f64| {
        if fig.log_x {
            (x.ln() - x_lo.ln()) / (x_hi.ln() - x_lo.ln())
        } else {
            (x - x_lo) / (x_hi - x_lo)
        }
    };
    let fy = |y: f64| (y - y_lo) / (y_hi - y_lo);
    let mut pts: Vec<(f64, f64)> = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| (p.x, p.y)))
        .collect();
    for r in &fig.references {
        // dense samples along the line, so that a line counts like a row of points
        pts.extend(r.points.windows(2).flat_map(|w| {
            (0..4).map(move |k| {
                let t = k as f64 / 4.0;
                (
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                )
            })
        }));
    }
    let pts: Vec<(f64, f64)> = pts
        .into_iter()
        .filter(|&(x, y)| keep(x) && y.is_finite())
        .map(|(x, y)| (fx(x), fy(y)))
        .collect();
    let count = |right: bool, upper: bool| {
        pts.iter()
            .filter(|&&(x, y)| {
                let in_x = if right { x > 0.55 } else { x < 0.45 };
                let in_y = if upper { y > 0.6 } else { y < 0.4 };
                in_x && in_y && (0.0..=1.0).contains(&y)
            })
            .count()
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

// ---------------------------------------------------------------------------------------
// Rows and the paper's figures.

/// One aggregated grid point: the parameters that tell the figures' curves apart, and the
/// mean and standard error of φ and S over the `count` converged replicas.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Aspect ratio of species 1 (the only species of a monodisperse packing).
    pub gamma1: f64,
    /// Aspect ratio of species 2 of a bidisperse mixture; `None` when monodisperse.
    #[serde(default)]
    pub gamma2: Option<f64>,
    /// Number fraction of species 1 in a mixture; `None` when monodisperse or not recorded.
    #[serde(default)]
    pub x1: Option<f64>,
    /// Translation factor ε.
    pub eps: f64,
    /// Rotation factor ε_r.
    pub eps_r: f64,
    /// Number of particles.
    pub n: u64,
    /// Mean packing fraction.
    pub phi_mean: f64,
    /// Standard error of the mean packing fraction.
    pub phi_stderr: f64,
    /// Mean nematic order parameter (`None` for spheres, which have no axis).
    #[serde(default)]
    pub s_mean: Option<f64>,
    /// Standard error of the mean S.
    #[serde(default)]
    pub s_stderr: Option<f64>,
    /// Number of replicas averaged.
    pub count: u64,
}

/// Reads rows from a JSON array of [`Row`] objects, or from CSV with a header line naming
/// the fields (any order; an empty cell is `None` for the optional fields). The format is
/// chosen by the extension: `.csv` is CSV, anything else JSON.
///
/// The output of `fbpack query --by gamma1,gamma2,x1,eps,eps_r,n --format json|csv` is
/// read as well: its nested `"phi": {"mean", "sem"}` / `"s": {...}` objects and its
/// `phi_sem` / `s_sem` columns map onto the `*_mean` / `*_stderr` fields, and its other
/// columns are ignored.
pub fn read_rows(path: &Path) -> Result<Vec<Row>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let is_csv = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let hint = "(rows from `fbpack query` need --by gamma1,gamma2,x1,eps,eps_r,n)";
    if is_csv {
        parse_rows_csv(&text)
            .with_context(|| format!("reading CSV rows from {} {hint}", path.display()))
    } else {
        parse_rows_json(&text)
            .with_context(|| format!("reading JSON rows from {} {hint}", path.display()))
    }
}

/// Parses the JSON form of [`read_rows`].
pub fn parse_rows_json(text: &str) -> Result<Vec<Row>> {
    let values: Vec<serde_json::Value> = serde_json::from_str(text)?;
    values
        .into_iter()
        .enumerate()
        .map(|(i, mut v)| {
            if let Some(o) = v.as_object_mut() {
                for (nested, prefix) in [("phi", "phi"), ("s", "s")] {
                    match o.remove(nested) {
                        Some(serde_json::Value::Object(st)) => {
                            let get =
                                |k: &str| st.get(k).cloned().unwrap_or(serde_json::Value::Null);
                            o.insert(format!("{prefix}_mean"), get("mean"));
                            // one replica has no standard error: no error bar
                            let sem = match get("sem") {
                                serde_json::Value::Null => serde_json::Value::from(0.0),
                                v => v,
                            };
                            o.insert(format!("{prefix}_stderr"), sem);
                        }
                        Some(serde_json::Value::Null) | None => {}
                        Some(other) => {
                            o.insert(nested.to_string(), other);
                        }
                    }
                }
            }
            serde_json::from_value(v).with_context(|| format!("row {i}"))
        })
        .collect()
}

/// The fields of [`Row`] (other CSV columns are ignored).
const ROW_FIELDS: [&str; 11] = [
    "gamma1",
    "gamma2",
    "x1",
    "eps",
    "eps_r",
    "n",
    "phi_mean",
    "phi_stderr",
    "s_mean",
    "s_stderr",
    "count",
];

/// Parses the CSV form of [`read_rows`] (plain comma-separated numbers, no quoting).
pub fn parse_rows_csv(text: &str) -> Result<Vec<Row>> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| anyhow!("no header line"))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut rows = Vec::new();
    for (no, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            bail!(
                "line {}: {} cells, the header names {}",
                no + 1,
                cells.len(),
                names.len()
            );
        }
        // Build a JSON object and let serde check names, types and required fields.
        let mut obj = serde_json::Map::new();
        for (name, cell) in names.iter().zip(&cells) {
            let name = match *name {
                "phi_sem" => "phi_stderr",
                "s_sem" => "s_stderr",
                n => n,
            };
            if cell.is_empty() || !ROW_FIELDS.contains(&name) {
                continue;
            }
            let v: f64 = cell
                .parse()
                .with_context(|| format!("line {}: {name} = {cell:?} is not a number", no + 1))?;
            let value = if matches!(name, "n" | "count") && v.fract() == 0.0 && v >= 0.0 {
                serde_json::Value::from(v as u64)
            } else {
                serde_json::Value::from(v)
            };
            obj.insert(name.to_string(), value);
        }
        let row: Row = serde_json::from_value(serde_json::Value::Object(obj))
            .with_context(|| format!("line {}", no + 1))?;
        rows.push(row);
    }
    Ok(rows)
}

/// Which of the paper's figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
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
    pub fn build(self, rows: &[Row]) -> Result<Figure> {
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

fn need(rows: &[&Row], what: &str) -> Result<()> {
    if rows.is_empty() {
        bail!("no rows for {what}");
    }
    Ok(())
}

/// Fig. 2: φ against γ, one curve per (ε, ε_r), from the monodisperse rows.
pub fn fig2(rows: &[Row]) -> Result<Figure> {
    let rows = mono(rows);
    need(&rows, "Fig. 2 (monodisperse rows)")?;
    let mut fig = Figure::new(
        &format!("Packing density against aspect ratio ({})", n_label(&rows)),
        "aspect ratio γ",
        "packing density φ",
    );
    fig.series = group(
        &rows,
        |r| (Key(r.eps), Key(r.eps_r)),
        |(e, er)| eps_label(e.0, er.0),
        phi_point,
    );
    Ok(fig)
}

/// Fig. 3: φ against γ over the whole range, the line φ = 4.5/γ of the long-rod limit, and
/// an inset that blows up γ ≤ 3 (the density maximum near γ ≈ 0.4).
pub fn fig3(rows: &[Row]) -> Result<Figure> {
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
    fig.series = group(
        &rows,
        |r| (Key(r.eps), Key(r.eps_r)),
        |(e, er)| eps_label(e.0, er.0),
        phi_point,
    );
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
/// have no S, left out), and for each N the mean S of N random orientations — the finite-N
/// baseline that an isotropic packing is to be compared with.
pub fn fig4(rows: &[Row]) -> Result<Figure> {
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
    fig.series = group(
        &rows,
        |r| (Key(r.eps), Key(r.eps_r)),
        |(e, er)| eps_label(e.0, er.0),
        |r| {
            Some(Point {
                x: r.gamma1,
                y: r.s_mean?,
                y_err: r.s_stderr.unwrap_or(0.0),
            })
        },
    );
    let (g0, g1) = rows.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
        (lo.min(r.gamma1), hi.max(r.gamma1))
    });
    let mut ns: Vec<u64> = rows.iter().map(|r| r.n).collect();
    ns.sort_unstable();
    ns.dedup();
    for n in ns {
        let s = random_orientation_s(n as usize, 200);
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
pub fn fig5(rows: &[Row]) -> Result<Figure> {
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

/// What accuracy costs: the error of one packing's φ (√(bias² + sd²), see
/// `fbpack_scheduler::cost`) on a log₁₀ ordinate against its CPU seconds (meant for a
/// logarithmic abscissa), one series per family and N (its points are the N_τ values),
/// and per family a black line through the front. Families are labelled by the
/// parameters that tell them apart. The error bars carry the bias's standard error into
/// the error (|bias| · se(bias) / error, then to log₁₀); the uncertainty of sd itself is
/// left out. Settings with one packing (no sd) are left out.
pub fn cost_figure(rep: &fbpack_scheduler::cost::CostReport) -> Result<Figure> {
    let mut fig = Figure::new(
        "What accuracy costs: error of one packing against its CPU time",
        "CPU seconds per packing",
        "log₁₀ of the error of one packing's φ, √(bias² + sd²)",
    );
    // label families by the key values that differ between them
    let differs = |i: usize| {
        rep.families
            .iter()
            .any(|f| f.key[i].1.map(f64::to_bits) != rep.families[0].key[i].1.map(f64::to_bits))
    };
    let varying: Vec<usize> = match rep.families.first() {
        Some(f) => (0..f.key.len()).filter(|&i| differs(i)).collect(),
        None => Vec::new(),
    };
    for f in &rep.families {
        let fam: Vec<String> = varying
            .iter()
            .map(|&i| {
                let (p, v) = f.key[i];
                let name = match p.name() {
                    "gamma1" => "γ",
                    other => other,
                };
                v.map_or(format!("{name} = -"), |x| format!("{name} = {}", num(x)))
            })
            .collect();
        let fam = fam.join(", ");
        let mut by_n: BTreeMap<u64, Vec<Point>> = BTreeMap::new();
        let mut front: Vec<(f64, f64)> = Vec::new();
        for s in &f.settings {
            let Some(err) = s.error.filter(|e| *e > 0.0) else {
                continue;
            };
            let y_err = match s.bias_se {
                Some(se) => s.bias.abs() * se / err / err / std::f64::consts::LN_10,
                None => 0.0,
            };
            by_n.entry(s.n).or_default().push(Point {
                x: s.cpu_seconds,
                y: err.log10(),
                y_err,
            });
            if s.on_front {
                front.push((s.cpu_seconds, err.log10()));
            }
        }
        let sep = if fam.is_empty() { "" } else { ", " };
        for (n, mut points) in by_n {
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            fig.series.push(Series {
                label: format!("{fam}{sep}N = {n}"),
                points,
            });
        }
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        if front.len() >= 2 {
            fig.references.push(Reference {
                label: if fam.is_empty() {
                    "front".into()
                } else {
                    format!("front ({fam})")
                },
                points: front,
            });
        }
    }
    if fig.series.is_empty() {
        bail!("no setting has two or more packings: nothing to draw");
    }
    Ok(fig)
}

/// Mean nematic order parameter of `n` independent uniformly random axes, over `samples`
/// draws from a fixed seed: what an orientationally random packing of `n` rods gives.
pub fn random_orientation_s(n: usize, samples: usize) -> f64 {
    if n == 0 || samples == 0 {
        return 0.0;
    }
    let mut rng = fbpack_kernel::rng::PortableRng::new(0x5eed);
    let mut axes = vec![[0.0; 3]; n];
    let mut sum = 0.0;
    for _ in 0..samples {
        for a in axes.iter_mut() {
            *a = rng.unit_vector().into();
        }
        sum += fbpack_kernel::order::nematic_order(&axes);
    }
    sum / samples as f64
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
        // E[S] of N random axes is of order 1/sqrt(N): 0.0181 for N = 2000 (measured by this
        // function); 0.01..0.04 brackets it loosely.
        assert!(base > 0.01 && base < 0.04, "{base}");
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

    #[test]
    fn csv_rows_parse_with_empty_optional_cells_and_bad_ones_are_refused() {
        let text = "gamma1,gamma2,eps,eps_r,n,phi_mean,phi_stderr,s_mean,s_stderr,count\n0,,0.1,0.02,2000,0.64,0.001,,,10\n0.4,2,0.1,0.02,2000,0.66,0.002,0.03,0.001,9\n";
        let rows = parse_rows_csv(text).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].gamma2, None);
        assert_eq!(rows[0].s_mean, None);
        assert_eq!(rows[1].gamma2, Some(2.0));
        assert_eq!(rows[1].count, 9);
        assert!(parse_rows_csv("gamma1,eps\n0.4,x\n").is_err());
        assert!(parse_rows_csv("gamma1,eps\n0.4\n").is_err());
        // a required field (phi_mean) is missing
        assert!(
            parse_rows_csv("gamma1,eps,eps_r,n,phi_stderr,count\n0.4,0.1,0.02,2000,0.1,3\n")
                .is_err()
        );
    }

    #[test]
    fn rows_in_the_form_fbpack_query_writes_are_read() {
        let json = r#"[{"count": 3, "cpu_seconds_mean": 0.02, "eps": 0.1, "eps_r": 0.0,
            "gamma1": 0.4, "gamma2": null, "iterations_mean": 431.6, "n": 400,
            "phi": {"count": 3, "mean": 0.61, "sem": 0.0017, "std": 0.0029},
            "s": {"count": 3, "mean": 0.05, "sem": 0.004, "std": 0.007}, "x1": null},
            {"count": 1, "eps": 0.1, "eps_r": 0.0, "gamma1": 0.0, "n": 400,
            "phi": {"count": 1, "mean": 0.6, "sem": null, "std": null}, "s": null}]"#;
        let rows = parse_rows_json(json).unwrap();
        assert_eq!((rows[0].phi_mean, rows[0].phi_stderr), (0.61, 0.0017));
        assert_eq!(
            (rows[0].s_mean, rows[0].s_stderr),
            (Some(0.05), Some(0.004))
        );
        // one replica: no standard error, drawn without an error bar
        assert_eq!(
            (rows[1].phi_mean, rows[1].phi_stderr, rows[1].s_mean),
            (0.6, 0.0, None)
        );
        assert!(parse_rows_json(r#"[{"gamma1": 0.4, "phi": {"mean": 0.6}}]"#).is_err());
        let csv = "gamma1,gamma2,x1,eps,eps_r,n,count,phi_mean,phi_std,phi_sem,s_mean,s_std,s_sem,iterations_mean,cpu_seconds_mean\n\
                   0.4,2,0.5,0.1,0.02,400,3,0.6,0.003,0.0017,0.04,0.007,0.004,411,0.08\n";
        let rows = parse_rows_csv(csv).unwrap();
        assert_eq!(rows[0].phi_stderr, 0.0017);
        assert_eq!(rows[0].s_stderr, Some(0.004));
        assert_eq!(rows[0].x1, Some(0.5));
    }

    #[test]
    fn draw_refuses_other_extensions_and_empty_figures() {
        let dir = std::env::temp_dir().join(format!("fbpack-figure-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fig = fig2(&[row(0.4, None, 0.1, 0.02, 2000, 0.7)]).unwrap();
        assert!(draw(&fig, &dir.join("x.pdf")).is_err());
        let empty = Figure::new("t", "x", "y");
        assert!(draw(&empty, &dir.join("x.svg")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
