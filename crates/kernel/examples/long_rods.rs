//! Seconds per iteration of long rods at the start of a packing (the neighbour list is
//! rebuilt every iteration there): `cargo run --release -p fbpack-kernel --example
//! long_rods -- [GAMMA] [N] [ITERATIONS] [THREADS]`.
use fbpack_kernel::{Packer, Params};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("number"))
        .collect();
    let (gamma, n, iters) = (
        a.first().copied().unwrap_or(80.0),
        a.get(1).copied().unwrap_or(15000.0) as usize,
        a.get(2).copied().unwrap_or(20.0) as u64,
    );
    let mut p = Params::monodisperse(n, gamma);
    p.eta0 = fbpack_kernel::auto_eta0(&p.species);
    let mut packer = Packer::new(p.validate().expect("valid"), 1);
    packer.set_threads(a.get(3).copied().unwrap_or(1.0) as usize);
    let t = std::time::Instant::now();
    let pr = packer.step(iters);
    let s = t.elapsed().as_secs_f64();
    println!("gamma {gamma} n {n} eta0 {:.4}: {} iterations, {} list builds, {:.3} s/iteration, eta_act {:.2e}", p.eta0, pr.iteration, packer.list_builds(), s / pr.iteration as f64, pr.eta_act);
}
