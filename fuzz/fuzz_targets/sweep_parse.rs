//! Fuzz target: the sweep-file parser (`fbpack_scheduler::study::sweep::Study::parse`) and grid
//! expansion. Any text must give a study or an error with a message naming the file,
//! never a panic; a study that parses expands (when small) to jobs whose kernel
//! parameters validate and are finite, or to an error.
#![no_main]

use fbpack_scheduler::study::sweep::Study;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Study::parse(text, "fuzz.toml") {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("fuzz.toml"),
                "error without the file name: {msg}"
            );
        }
        Ok(study) => {
            // Expand only small studies (the parser caps a study at MAX_JOBS).
            let seeds = study.seeds.as_ref().map_or(1, |s| s.len().max(1));
            let points: usize = if study.grids.is_empty() {
                1
            } else {
                study
                    .grids
                    .iter()
                    .map(|g| {
                        g.axes
                            .iter()
                            .map(|(_, v)| v.len().max(1))
                            .fold(1usize, |x, y| x.saturating_mul(y))
                    })
                    .fold(0usize, |x, y| x.saturating_add(y))
            };
            if points.saturating_mul(seeds) > 2000 {
                return;
            }
            match study.expand() {
                Err(e) => {
                    let msg = e.to_string();
                    assert!(
                        msg.contains("fuzz.toml"),
                        "error without the file name: {msg}"
                    );
                }
                Ok(jobs) => {
                    for j in &jobs {
                        let p = j.params.to_kernel();
                        if let Err(e) = p.validate() {
                            panic!("expanded job {} does not validate: {e}", j.canonical);
                        }
                    }
                }
            }
        }
    }
});
