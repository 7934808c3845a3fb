//! The SVG figures: a study's (`/study/NAME/figure.svg?figure=KIND`, drawn by
//! `fbpack_plot` as `fbpack plot` draws it, cached until a job of the study finishes)
//! and a job's convergence history (`/job/ID/history.svg`).

use std::sync::Arc;

use fbpack_plot::study::{default_kind, history_svg, study_svg};
use fbpack_scheduler::storage::store::Store;

use crate::api::status_of;
use crate::error::Fail;
use crate::params::FIGURE_PARAMS;
use crate::reply::Svg;
use crate::state::App;

/// The most figures kept; beyond, the cache starts again.
const CACHED_FIGURES: usize = 64;

/// `/study/NAME/figure.svg`: the study's figure `?figure=` (default: its own).
pub fn study(app: &App, store: &Store, name: &str, q: Option<&str>) -> Result<Svg, Fail> {
    store.study_id(name)?;
    let p = app.params(q, FIGURE_PARAMS)?;
    let kind = match p.figure {
        Some(f) => f,
        None => default_kind(store, name).map_err(|e| Fail::Internal(format!("{e:#}")))?,
    };
    let st = status_of(&store.status()?, name);
    let key = (
        name.to_string(),
        kind.clone(),
        st.done,
        st.cpu_seconds_done.to_bits(),
    );
    if let Some(hit) = app.figure_cache.lock().expect("cache lock").get(&key) {
        return Ok(Svg(hit.clone()));
    }
    let text = study_svg(store, name, &kind)
        .map_err(|e| Fail::NotFound(format!("no figure {kind} of study `{name}`: {e:#}")))?;
    let text = Arc::new(text);
    let mut cache = app.figure_cache.lock().expect("cache lock");
    if cache.len() > CACHED_FIGURES {
        cache.clear();
    }
    cache.insert(key, text.clone());
    Ok(Svg(text))
}

/// `/job/ID/history.svg`: η_nom and η_act against the iteration.
pub fn history(app: &App, store: &Store, prefix: &str, q: Option<&str>) -> Result<Svg, Fail> {
    app.params(q, FIGURE_PARAMS)?;
    let id = store.find_job(prefix)?;
    let history = store.history(&id)?;
    if history.is_empty() {
        return Err(Fail::NotFound(format!(
            "job {id} has no history yet (it is stored when the job finishes)"
        )));
    }
    let text = history_svg(&id, &history)
        .map_err(|e| Fail::Internal(format!("drawing the history of job {id}: {e:#}")))?;
    Ok(Svg(Arc::new(text)))
}
