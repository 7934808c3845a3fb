//! What the analysis costs beside the packing it analyses: N = 2000 packings (spheres and
//! rods, eps 0.1, eps_r 0.02) at a given n_tau, each timed on this thread, then the
//! stored analysis (`summary`, what every finished job gets) and the full report
//! (`analyze`, what `fbpack analyze` prints) timed on the same packing.
//!
//! `cargo run --release -p fbpack-analysis --example cost -- [N_TAU] [GAMMA ...]`
//! (scripts/bench-analysis).

use cpu_time::ThreadTime;
use fbpack_kernel::{auto_eta0, Packer, Params};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n_tau: f64 = args
        .first()
        .map_or(1e4, |s| s.parse().expect("N_TAU is a number"));
    let gammas: Vec<f64> = if args.len() > 1 {
        args[1..]
            .iter()
            .map(|s| s.parse().expect("GAMMA is a number"))
            .collect()
    } else {
        vec![0.0, 0.4, 2.0, 20.0]
    };
    println!("N = 2000, eps 0.1, eps_r 0.02, n_tau {n_tau}, seed 1; CPU seconds on one thread");
    println!(
        "{:>6} {:>8} {:>10} {:>10} {:>9} {:>10} {:>9}",
        "gamma", "phi", "packing", "stored", "ratio", "full", "ratio"
    );
    for gamma in gammas {
        let mut p = Params::monodisperse(2000, gamma);
        p.n_tau = n_tau;
        p.eta0 = auto_eta0(&p.species);
        p.max_iter = fbpack_kernel::scene::default_max_iter(n_tau);
        let t = ThreadTime::now();
        let mut packer = Packer::new(p.validate().expect("valid parameters"), 1);
        packer.run_to_end();
        let packing = packer.packing().expect("converged");
        let t_pack = t.elapsed().as_secs_f64();
        // the analyses are fast: repeat them for a stable time
        let reps = 5;
        let t = ThreadTime::now();
        for _ in 0..reps {
            std::hint::black_box(fbpack_analysis::summary(&packing));
        }
        let t_sum = t.elapsed().as_secs_f64() / reps as f64;
        let t = ThreadTime::now();
        for _ in 0..reps {
            std::hint::black_box(fbpack_analysis::analyze(
                &packing,
                &fbpack_analysis::Options::default(),
            ));
        }
        let t_full = t.elapsed().as_secs_f64() / reps as f64;
        println!(
            "{gamma:>6} {:>8.5} {t_pack:>10.3} {t_sum:>10.4} {:>8.2}% {t_full:>10.4} {:>8.2}%",
            packing.phi,
            100.0 * t_sum / t_pack,
            100.0 * t_full / t_pack
        );
    }
}
