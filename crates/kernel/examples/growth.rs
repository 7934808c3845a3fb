//! Prints φ before and after the growth phase for a few settings:
//! `cargo run --release -p fbpack-kernel --example growth -- GAMMA N N_TAU`.
use fbpack_kernel::{Growth, Packer, Params};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (gamma, n, n_tau) = (
        a.first().copied().unwrap_or(1.0),
        a.get(1).copied().unwrap_or(300.0) as usize,
        a.get(2).copied().unwrap_or(1000.0),
    );
    for (g0, k, tol) in [
        (0.0, 1, 1.0),
        (0.01, 100, 1e-3),
        (0.01, 300, 1e-4),
        (0.001, 1000, 1e-5),
    ] {
        let mut p = Params::monodisperse(n, gamma);
        p.n_tau = n_tau;
        p.eta0 = fbpack_kernel::auto_eta0(&p.species);
        p.growth = Growth {
            g0,
            max_iter: k,
            tol,
        };
        let mut packer = Packer::new(p.validate().unwrap(), 5);
        let t = std::time::Instant::now();
        packer.run_to_end();
        let q = packer.packing().unwrap();
        let ok = fbpack_kernel::check::find_overlap_brute_force(&q, 1e-9).is_none();
        println!("g0 {g0} K {k} tol {tol}: phi_c {:.5} -> phi {:.5}  iters {} -> {}  {:.2}s overlap-free {ok}", q.phi_contraction, q.phi, q.contraction_iterations, q.iterations, t.elapsed().as_secs_f64());
    }
}
