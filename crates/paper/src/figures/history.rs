//! A job's convergence history as a figure: η_nom and η_act against the iteration.

use fbpack_kernel::HistoryPoint;

use super::model::{Figure, Point, Series};

/// The most points of a history drawn (evenly thinned beyond, the last one always kept).
pub const HISTORY_POINTS: usize = 400;

/// Job `job`'s convergence history, η_nom and η_act against the iteration, at most
/// [`HISTORY_POINTS`] points of each (the caption says when it is thinned).
pub fn history_figure(job: &str, history: &[HistoryPoint]) -> Figure {
    let step = history.len().div_ceil(HISTORY_POINTS).max(1);
    let mut kept: Vec<&HistoryPoint> = history.iter().step_by(step).collect();
    if let (Some(last), Some(&kept_last)) = (history.last(), kept.last()) {
        if !std::ptr::eq(kept_last, last) {
            kept.push(last);
        }
    }
    let note = if step > 1 {
        format!(", every {step}th of {} points", history.len())
    } else {
        String::new()
    };
    let mut fig = Figure::new(
        &format!("Convergence of job {}{note}", &job[..job.len().min(12)]),
        "iteration",
        "density η",
    );
    let series = |label: &str, f: fn(&HistoryPoint) -> f64| Series {
        label: label.into(),
        points: kept
            .iter()
            .map(|h| Point {
                x: h.iteration as f64,
                y: f(h),
                y_err: 0.0,
            })
            .collect(),
    };
    fig.series = vec![
        series("η_nom (outer diameters)", |h| h.eta_nom),
        series("η_act (inner diameters, overlap-free)", |h| h.eta_act),
    ];
    fig.size = (760, 420);
    fig
}
