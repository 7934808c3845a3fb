//! Time per particle-iteration and neighbour-list builds of one packing:
//! `cargo run --release -p fbpack-kernel --example profile -- GAMMA N N_TAU [EPS_R [EPS]]`,
//! one line per `STEP` iterations (environment, default 200), with the list entries per
//! particle (each pair counted twice) and the packer's heap bytes per particle.
//! `HALF_MAX` (environment) sets the largest N that keeps the half list on one thread
//! (0: always the sorted storage and the full list); `THREADS` the threads (default 1).
use fbpack_kernel::{Packer, Params};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (gamma, n, n_tau) = (a[0], a[1] as usize, a[2]);
    let mut p = Params::monodisperse(n, gamma);
    p.n_tau = n_tau;
    if let Some(e) = a.get(3) {
        p.eps_r = *e;
    }
    if let Some(e) = a.get(4) {
        p.eps = *e;
    }
    p.eta0 = fbpack_kernel::auto_eta0(&p.species);
    p.max_iter = fbpack_kernel::scene::default_max_iter(n_tau);
    println!("gamma {gamma} n {n} eta0 {:.4}", p.eta0);
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    if let Ok(h) = std::env::var("HALF_MAX") {
        packer.set_half_list_limit(h.parse().unwrap());
    }
    if let Ok(t) = std::env::var("THREADS") {
        packer.set_threads(t.parse().unwrap());
    }
    let step: u64 = std::env::var("STEP").map_or(200, |s| s.parse().unwrap());
    let t0 = std::time::Instant::now();
    loop {
        let t = std::time::Instant::now();
        let b0 = packer.list_builds();
        let i0 = packer.progress().iteration;
        let pr = packer.step(step);
        let di = (pr.iteration - i0).max(1);
        println!(
            "it {:>7} eta_nom {:.4} eta_act {:.4} {:>8.3} us/particle-iter builds {} entries {:.1} heap B/p {:.0}",
            pr.iteration,
            pr.eta_nom,
            pr.eta_act,
            t.elapsed().as_secs_f64() * 1e6 / (di as f64 * n as f64),
            packer.list_builds() - b0,
            packer.list_entries_per_particle(),
            packer.heap_bytes().iter().map(|x| x.1).sum::<usize>() as f64 / n as f64
        );
        if pr.state.is_finished() {
            break;
        }
    }
    let q = packer.packing().unwrap();
    println!("phi {:.5} total {:.2}s", q.phi, t0.elapsed().as_secs_f64());
}
