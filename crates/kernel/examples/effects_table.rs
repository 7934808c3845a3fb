//! What each effect costs per particle-iteration, one thread, one run, one table of
//! ratios: `cargo run --release -p fbpack-kernel --example effects_table -- [N] [ITER]`.
//!
//! Every row starts from the same late-contraction snapshot of its scene and runs the
//! same number of iterations; rows of one scene differ only in the loop used.
use fbpack_kernel::{LoopKind, Packer, Params, Species};

const SPHERE: LoopKind = LoopKind {
    rods: false,
    polydisperse: false,
    rotation: false,
};

fn mid_run(p: &Params) -> Packer {
    let mut packer = Packer::new(p.validate().expect("valid"), 1);
    loop {
        let pr = packer.step(20);
        if pr.eta_act > 0.9 * pr.eta_nom || pr.state.is_finished() {
            return packer;
        }
    }
}

fn time(start: &Packer, iters: u64, kind: Option<LoopKind>, threads: usize) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let mut p =
            Packer::from_snapshot(start.scene().clone(), &start.snapshot()).expect("restore");
        p.set_threads(threads);
        p.step(1); // build the neighbour list outside the timing
        let i0 = p.progress().iteration;
        let t = std::time::Instant::now();
        match kind {
            Some(k) => {
                p.step_with_loop(iters, k).expect("loop general enough");
            }
            None => {
                p.step(iters);
            }
        }
        let done = (p.progress().iteration - i0).max(1);
        best = best.min(t.elapsed().as_secs_f64() * 1e6 / (done as f64 * start.scene().n() as f64));
    }
    best
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|s| s.parse().expect("N")).unwrap_or(10_000);
    let iters: u64 = args.next().map(|s| s.parse().expect("ITER")).unwrap_or(200);
    let spheres = mid_run(&Params::monodisperse(n, 0.0));
    let mut poly = Params::with_species(vec![
        Species {
            count: n / 2,
            gamma: 0.0,
            diameter: 1.0,
        },
        Species {
            count: n - n / 2,
            gamma: 0.0,
            diameter: 1.0 + 1e-9,
        },
    ]);
    poly.eta0 = 0.8;
    let poly = mid_run(&poly);
    let mut rods_norot = Params::monodisperse(n, 0.4);
    rods_norot.eps_r = 0.0;
    let rods_norot = mid_run(&rods_norot);
    let rods = mid_run(&Params::monodisperse(n, 0.4));
    let mixture = mid_run(&Params::bidisperse_equal_volume(n, 0.0, 0.4, 0.5));

    let base = time(&spheres, iters, None, 1);
    let rows: Vec<(&str, f64)> = vec![
        ("spheres, Packer::step (general entry point)", base),
        (
            "spheres, sphere-only loop called directly",
            time(&spheres, iters, Some(SPHERE), 1),
        ),
        (
            "spheres through the polydisperse loop",
            time(
                &spheres,
                iters,
                Some(LoopKind {
                    polydisperse: true,
                    ..SPHERE
                }),
                1,
            ),
        ),
        (
            "spheres through the rod loop",
            time(
                &spheres,
                iters,
                Some(LoopKind {
                    rods: true,
                    ..SPHERE
                }),
                1,
            ),
        ),
        (
            "spheres through the rod+rotation loop",
            time(
                &spheres,
                iters,
                Some(LoopKind {
                    rods: true,
                    rotation: true,
                    ..SPHERE
                }),
                1,
            ),
        ),
        (
            "polydisperse spheres (d ratio 1+1e-9)",
            time(&poly, iters, None, 1),
        ),
        (
            "rods gamma=0.4, eps_r = 0",
            time(&rods_norot, iters, None, 1),
        ),
        (
            "rods gamma=0.4, eps_r = 0 through the rotation loop",
            time(
                &rods_norot,
                iters,
                Some(LoopKind {
                    rods: true,
                    polydisperse: false,
                    rotation: true,
                }),
                1,
            ),
        ),
        ("rods gamma=0.4, eps_r = 0.02", time(&rods, iters, None, 1)),
        (
            "sphere + gamma=0.4 mixture (poly, rotation)",
            time(&mixture, iters, None, 1),
        ),
    ];
    println!("N = {n}, {iters} iterations per row from a late-contraction snapshot, best of 3, one thread");
    println!("{:<54} {:>13} {:>10}", "case", "us/part-iter", "vs first");
    for (label, t) in &rows {
        println!("{label:<54} {t:>13.4} {:>10.3}", t / base);
    }
    let cores = std::thread::available_parallelism()
        .map(|c| c.get())
        .unwrap_or(1);
    if cores > 1 {
        println!();
        println!("threads inside one iteration (bit-identical results), rods gamma=0.4:");
        let one = time(&rods, iters, None, 1);
        for t in [2usize, cores].into_iter().filter(|&t| t <= cores) {
            let many = time(&rods, iters, None, t);
            println!(
                "  {t} threads: {many:.4} us/part-iter, speedup {:.2}x",
                one / many
            );
        }
        let one = time(&spheres, iters, None, 1);
        let two = time(&spheres, iters, None, 2);
        println!("  spheres, 2 threads: speedup {:.2}x", one / two);
    }
}
