//! The queries behind a paper's datasets, on a [`Store`]: per dataset, the candidate
//! study with the most finished jobs meeting its conditions (every job where the database
//! has none of them), one setting per point. This is the only part of the engine that
//! reads the database; [`super::assess`] is a pure function of what it returns.

use fbpack_scheduler::stats::query::{query, Filter, QueryTable, Selection};
use fbpack_scheduler::storage::store::{Store, StoreError};
use thiserror::Error;

use super::assess::{assess, Report};
use super::dataset::{Dataset, Source};
use super::spec::{DatasetSpec, Paper};
use crate::grid::{one_setting_per_point, BY_POINT, BY_SETTING_ETA0};

/// The datasets of a paper, by name, in the paper file's order.
pub type Inputs = Vec<(String, Dataset)>;

/// What went wrong in [`compare`].
#[derive(Debug, Error)]
pub enum CompareError {
    /// The database could not be read.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The database holds no finished job at all.
    #[error(
        "{path}: no finished jobs yet, nothing to compare (the claims read the studies {studies}: `fbpack run sweeps/NAME.toml` fills them)"
    )]
    NoResults {
        /// The database.
        path: String,
        /// The studies the paper's datasets name.
        studies: String,
    },
}

/// Queries one dataset: from the candidate study (present in `names`) with the most
/// finished jobs meeting `filters`, the first on a tie; from every job when no
/// candidate study exists.
fn dataset(store: &Store, names: &[String], spec: &DatasetSpec) -> Result<Dataset, StoreError> {
    let select = |study: Option<&str>, filters: &[Filter]| Selection {
        study: study.map(str::to_string),
        filters: filters.to_vec(),
    };
    let present: Vec<&str> = spec
        .studies
        .iter()
        .map(String::as_str)
        .filter(|c| names.iter().any(|n| n == c))
        .collect();
    let mut best: Option<(Source, u64)> = None;
    if present.is_empty() {
        best = Some((Source::AllJobs, 0));
    }
    for study in present {
        let t: QueryTable = query(store, &select(Some(study), &spec.filters), Some(&BY_POINT))?;
        let jobs: u64 = t.rows.iter().map(|r| r.count).sum();
        if best.as_ref().is_none_or(|b| jobs > b.1) {
            best = Some((Source::Study(study.to_string()), jobs));
        }
    }
    let (source, _) = best.expect("one source at least");
    let study = match &source {
        Source::Study(s) => Some(s.as_str()),
        Source::AllJobs => None,
    };
    let full = query(store, &select(study, &spec.filters), Some(&BY_SETTING_ETA0))?;
    let (points, settings, left_out) = one_setting_per_point(&full);
    Ok(Dataset {
        wanted: spec.studies[0].clone(),
        source,
        points,
        settings,
        left_out,
    })
}

/// Runs the queries of every dataset of `paper`.
pub fn gather(store: &Store, paper: &Paper) -> Result<Inputs, StoreError> {
    let names = store.study_names()?;
    paper
        .datasets
        .iter()
        .map(|d| Ok((d.name.clone(), dataset(store, &names, d)?)))
        .collect()
}

/// Gathers and assesses; refuses a database without any finished job.
pub fn compare(store: &Store, paper: &Paper) -> Result<Report, CompareError> {
    let all = query(store, &Selection::default(), Some(&[]))?;
    if all.rows.is_empty() {
        let mut studies: Vec<&str> = Vec::new();
        for s in paper.datasets.iter().flat_map(|d| &d.studies) {
            if !studies.contains(&s.as_str()) {
                studies.push(s);
            }
        }
        return Err(CompareError::NoResults {
            path: store.path().to_string(),
            studies: studies.join(", "),
        });
    }
    Ok(assess(paper, &gather(store, paper)?))
}
