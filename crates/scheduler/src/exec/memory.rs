//! Whether a packing fits this machine's memory: checked before any work, by `fbpack
//! pack` and by `fbpack run` for every job of a study, so that a request too large is
//! refused with both numbers instead of being killed by the operating system.

use fbpack_kernel::memory::{bytes_per_particle, memory_bytes};
use fbpack_kernel::Scene;
use thiserror::Error;

/// A packing that would not fit.
#[derive(Debug, Error)]
#[error(
    "n = {n} needs about {need_mib} MiB of memory ({per} bytes per particle plus 32 MiB), \
     more than this machine's {have_mib} MiB: use a smaller n or a machine with more memory"
)]
pub struct MemoryError {
    /// The number of particles.
    pub n: usize,
    /// What the packing needs, MiB.
    pub need_mib: u64,
    /// What the machine has, MiB.
    pub have_mib: u64,
    /// Bytes per particle of the estimate.
    pub per: u64,
}

/// The machine's total memory in bytes (`MemTotal` of /proc/meminfo), `None` where it
/// cannot be read (then nothing is refused).
pub fn machine_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Refuses a scene whose estimated peak memory exceeds `have` bytes.
pub fn check_fits(scene: &Scene, have: u64) -> Result<(), MemoryError> {
    let gamma = scene
        .params()
        .species
        .iter()
        .map(|s| s.gamma)
        .fold(0.0, f64::max);
    let need = memory_bytes(scene.n(), gamma);
    if need <= have {
        return Ok(());
    }
    Err(MemoryError {
        n: scene.n(),
        need_mib: need >> 20,
        have_mib: have >> 20,
        per: bytes_per_particle(gamma),
    })
}

/// [`check_fits`] against this machine's memory.
pub fn check_machine(scene: &Scene) -> Result<(), MemoryError> {
    match machine_bytes() {
        Some(have) => check_fits(scene, have),
        None => Ok(()),
    }
}

/// A job of a study that would not fit this machine.
#[derive(Debug, Error)]
#[error("job {} ({}): {why}", job.short_id(), job.describe())]
pub struct JobTooLarge {
    /// The job.
    pub job: Box<crate::study::job::JobSpec>,
    /// Why.
    pub why: MemoryError,
}

/// [`check_machine`] for every job of a study whose parameters make a valid scene (an
/// invalid one is refused elsewhere, with its parameter named): the first that would not
/// fit is refused, before anything is stored.
pub fn check_jobs(jobs: &[crate::study::job::JobSpec]) -> Result<(), JobTooLarge> {
    for j in jobs {
        if let Ok(scene) = j.params.to_kernel().validate() {
            check_machine(&scene).map_err(|why| JobTooLarge {
                job: Box::new(j.clone()),
                why,
            })?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_kernel::Params;

    #[test]
    fn a_scene_larger_than_the_memory_is_refused_with_both_numbers() {
        let scene = Params::monodisperse(10_000_000, 0.0).validate().unwrap();
        let need = memory_bytes(10_000_000, 0.0);
        assert!(check_fits(&scene, need).is_ok());
        let e = check_fits(&scene, need - 1).unwrap_err().to_string();
        assert!(
            e.contains("n = 10000000") && e.contains(&format!("{} MiB", need >> 20)),
            "{e}"
        );
        assert!(e.contains(&format!("{} MiB", (need - 1) >> 20)), "{e}");
    }
}
