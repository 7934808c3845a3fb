//! Speedup of threads inside one iteration (issue 6, "using all cores on the tail"):
//! `cargo run --release -p fbpack-kernel --example tail_threads -- [THREADS] [N]`.
//!
//! For each scene it runs the same first iterations of a packing with one thread and with
//! THREADS threads, alternating the two three times, prints the best time of each and
//! their ratio, and checks that the two end in bit-identical configurations.
use fbpack_kernel::{Packer, Params};
use std::time::Instant;

fn run(p: &Params, threads: usize, iters: u64) -> (f64, Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut packer = Packer::new(p.clone().validate().expect("valid"), 7);
    packer.set_threads(threads);
    let t = Instant::now();
    packer.step(iters);
    let s = t.elapsed().as_secs_f64();
    let (pos, axis) = packer.configuration();
    (s, pos, axis)
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let threads: usize = a.first().map_or(2, |s| s.parse().expect("THREADS"));
    let n: usize = a.get(1).map_or(15000, |s| s.parse().expect("N"));
    println!("threads inside an iteration, N = {n}: best of 3 alternating runs each");
    println!(
        "{:<24} {:>6} {:>10} {:>10} {:>8} {:>10}",
        "scene",
        "iters",
        "1 thread s",
        format!("{threads} threads s"),
        "speedup",
        "identical"
    );
    // (name, gamma, n_tau, iterations)
    for (name, gamma, n_tau, iters) in [
        ("spheres", 0.0, 1e4, 400u64),
        ("rods gamma=0.4", 0.4, 1e4, 300),
        ("rods gamma=80", 80.0, 1e3, 60),
    ] {
        let mut p = Params::monodisperse(n, gamma);
        p.n_tau = n_tau;
        p.eta0 = fbpack_kernel::auto_eta0(&p.species);
        p.max_iter = fbpack_kernel::scene::default_max_iter(n_tau);
        if p.clone().validate().is_err() {
            println!("{name:<24} skipped: N = {n} is too small for eq. (17)");
            continue;
        }
        let (mut best1, mut bestt) = (f64::INFINITY, f64::INFINITY);
        let mut same = true;
        for _ in 0..3 {
            let (s1, p1, a1) = run(&p, 1, iters);
            let (st, pt, at) = run(&p, threads, iters);
            best1 = best1.min(s1);
            bestt = bestt.min(st);
            let bits = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            same &= bits(&p1) == bits(&pt) && bits(&a1) == bits(&at);
        }
        println!(
            "{name:<24} {iters:>6} {best1:>10.3} {bestt:>10.3} {:>7.2}x {:>10}",
            best1 / bestt,
            if same { "yes" } else { "NO" }
        );
    }
}
