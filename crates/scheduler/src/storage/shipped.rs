//! The final packings a dataset ships beside its rows (`packings/NAME-JOBPREFIX.json.gz`,
//! results/README.md): `import` stores each with its job's result, so that `fbpack serve`'s
//! 3D view, `render` and `export --job` show it as they show a packing run here.

use std::path::Path;

use rusqlite::{params, Connection};

/// A shipped packing's job: its id and the result the dataset gives it.
pub(crate) struct ShippedJob<'a> {
    /// The job id.
    pub id: &'a str,
    /// Its φ (the packing file must give the same bits).
    pub phi: f64,
    /// Iterations of its contraction.
    pub contraction_iterations: u64,
    /// φ at the end of its contraction.
    pub phi_contraction: f64,
}

impl<'a> ShippedJob<'a> {
    /// The job `id` with the result the dataset gives it: φ, and the contraction's
    /// iterations and end.
    pub fn new(id: &'a str, phi: f64, contraction: (u64, f64)) -> ShippedJob<'a> {
        ShippedJob {
            id,
            phi,
            contraction_iterations: contraction.0,
            phi_contraction: contraction.1,
        }
    }
}

/// Stores the packings of `dir/packings/` (if any) for the jobs given, keyed by the id
/// prefix after the last `-` of each file name; returns how many were new. A file whose
/// prefix names no job of the dataset, several, or whose φ is not its job's is refused.
pub(crate) fn store_shipped(
    tx: &Connection,
    dir: &Path,
    jobs: &[ShippedJob],
) -> Result<usize, (std::path::PathBuf, String)> {
    let folder = dir.join("packings");
    let Ok(entries) = std::fs::read_dir(&folder) else {
        return Ok(0);
    };
    let mut files: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    files.sort();
    let mut new = 0;
    for path in files {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let Some(stem) = name
            .strip_suffix(".json.gz")
            .or_else(|| name.strip_suffix(".json"))
        else {
            continue;
        };
        let bad = |why: String| (path.clone(), why);
        let prefix = stem.rsplit('-').next().unwrap_or(stem);
        let mut matching = jobs.iter().filter(|j| j.id.starts_with(prefix));
        let (Some(job), None) = (matching.next(), matching.next()) else {
            return Err(bad(format!(
                "the id prefix `{prefix}` names no single job of the dataset"
            )));
        };
        let doc = fbpack_format::read(&path).map_err(|e| bad(e.to_string()))?;
        if doc.phi.map(f64::to_bits) != Some(job.phi.to_bits()) {
            return Err(bad(format!(
                "phi = {:?} is not job {}'s result ({})",
                doc.phi, job.id, job.phi
            )));
        }
        let mut packing = doc.to_packing();
        packing.contraction_iterations = job.contraction_iterations;
        packing.phi_contraction = job.phi_contraction;
        let blob =
            crate::storage::blob::encode_packing(&packing).map_err(|e| bad(e.to_string()))?;
        new += tx
            .execute(
                "INSERT OR IGNORE INTO packings (job_key, packing)
                 SELECT key, ?2 FROM jobs WHERE id = ?1",
                params![job.id, blob],
            )
            .map_err(|e| bad(e.to_string()))?;
    }
    Ok(new)
}
