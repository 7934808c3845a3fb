//! The data of fbpack's figures: the model ([`model`]), the rows they are drawn from
//! ([`rows`]) and the paper's Figs. 2–5 ([`paper`]). Nothing here draws: the CLI turns a
//! [`Figure`] into SVG or PNG.

pub mod model;
pub mod paper;
pub mod rows;

pub use model::{Figure, Inset, Point, Reference, Series};
pub use paper::{fig2, fig3, fig4, fig5, FigureError, PaperFigure};
pub use rows::{rows_of, Row, FIGURE_BY, POINT_KEYS};
