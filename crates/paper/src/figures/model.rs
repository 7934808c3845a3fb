//! The data of a figure, independent of how it is drawn: series of points with error
//! bars, reference curves, an optional inset, labels and size, and why a figure cannot
//! be made. The crate `fbpack-plot` draws a [`Figure`] with plotters (`fbpack plot`,
//! `fbpack serve`).

use thiserror::Error;

/// A figure that cannot be made from the data given.
#[derive(Debug, Error, PartialEq)]
pub enum FigureError {
    /// No row is of the kind the figure draws.
    #[error("no rows for {0}")]
    NoRows(String),
    /// The data hold nothing to draw: says why.
    #[error("{0}")]
    Empty(String),
}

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
