//! Whole packings timed per particle-iteration, one thread, one table:
//! `cargo run --release -p fbpack-kernel --example bench_table -- [N]`.
//! Prints the ratio of each rod case to spheres measured in the same run.
use fbpack_kernel::{Packer, Params};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("N"))
        .unwrap_or(10_000);
    println!(
        "{:<28} {:>7} {:>10} {:>9} {:>12} {:>9}",
        "case", "phi", "iterations", "seconds", "us/part-iter", "vs sphere"
    );
    let mut sphere = f64::NAN;
    for (label, gamma, eps_r) in [
        ("spheres", 0.0, 0.02),
        ("rods gamma=0.4", 0.4, 0.02),
        ("rods gamma=1", 1.0, 0.02),
        ("rods gamma=2", 2.0, 0.02),
        ("rods gamma=2 eps_r=0", 2.0, 0.0),
    ] {
        let mut p = Params::monodisperse(n, gamma);
        p.eps_r = eps_r;
        p.eta0 = fbpack_kernel::auto_eta0(&p.species);
        let scene = p.validate().expect("valid");
        let t = cpu_seconds();
        let mut packer = Packer::new(scene, 1);
        let pr = packer.run_to_end();
        let secs = cpu_seconds() - t;
        let per = secs * 1e6 / (pr.iteration as f64 * n as f64);
        if gamma == 0.0 {
            sphere = per;
        }
        let phi = packer.packing().map(|q| q.phi).unwrap_or(f64::NAN);
        println!(
            "{label:<28} {phi:>7.4} {:>10} {secs:>9.2} {per:>12.3} {:>9.2}",
            pr.iteration,
            per / sphere
        );
    }
}

/// Process CPU time from /proc (no extra dependency; Linux only, like CI).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ticks: f64 = fields
        .get(11)
        .and_then(|u| u.parse::<f64>().ok())
        .unwrap_or(0.0)
        + fields
            .get(12)
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(0.0);
    ticks / 100.0
}
