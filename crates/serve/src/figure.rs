//! The SVG figures: a study's (`/study/NAME/figure.svg?figure=KIND`, drawn by
//! `fbpack_plot` as `fbpack plot` draws it, from the jobs meeting `?where=` where given,
//! cached until a job of the study finishes), the figures a study can be drawn as, and
//! a job's convergence history (`/job/ID/history.svg`).

use std::sync::Arc;

use fbpack_plot::study::{default_kind, drawable_kinds, history_svg, study_figure_where};
use fbpack_scheduler::storage::store::Store;
use fbpack_stats::select::Filter;

use crate::api::status_of;
use crate::error::Fail;
use crate::params::{where_text, FIGURE_PARAMS, HISTORY_PARAMS};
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
        format!("{kind}?{}", where_text(&p.filters)),
        st.done,
        st.cpu_seconds_done.to_bits(),
    );
    if let Some(hit) = app.figure_cache.lock().expect("cache lock").get(&key) {
        return Ok(Svg(hit.clone()));
    }
    let text = study_figure_where(store, name, &kind, &p.filters)
        .and_then(|f| fbpack_plot::svg(&f))
        .map_err(|e| Fail::NotFound(format!("no figure {kind} of study `{name}`: {e:#}")))?;
    let text = Arc::new(text);
    let mut cache = app.figure_cache.lock().expect("cache lock");
    if cache.len() > CACHED_FIGURES {
        cache.clear();
    }
    cache.insert(key, text.clone());
    Ok(Svg(text))
}

/// The figures study `name` (its jobs meeting `filters`) can be drawn as, kept until a
/// job of the study finishes.
pub fn kinds(
    app: &App,
    store: &Store,
    name: &str,
    filters: &[Filter],
) -> Result<Arc<Vec<&'static str>>, Fail> {
    let st = status_of(&store.status()?, name);
    let key = (
        name.to_string(),
        where_text(filters),
        st.done,
        st.cpu_seconds_done.to_bits(),
    );
    if let Some(hit) = app.kinds_cache.lock().expect("cache lock").get(&key) {
        return Ok(hit.clone());
    }
    let kinds = Arc::new(drawable_kinds(store, name, filters));
    let mut cache = app.kinds_cache.lock().expect("cache lock");
    if cache.len() > CACHED_FIGURES {
        cache.clear();
    }
    cache.insert(key, kinds.clone());
    Ok(kinds)
}

/// `/job/ID/history.svg`: η_nom and η_act against the iteration.
pub fn history(app: &App, store: &Store, prefix: &str, q: Option<&str>) -> Result<Svg, Fail> {
    app.params(q, HISTORY_PARAMS)?;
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
