//! What mending the half list for the few spheres that outran its skin saves
//! (`PairList::repair`), one thread, whole packings, CPU seconds:
//! `cargo run --release -p fbpack-kernel --example list_repair -- [N] [N_TAU] [EPS,...]`.
//!
//! Rows: one size, lognormal δ = 0.1, 0.2, 0.3 (seed 1) and sizes 1 and 3 at equal volume
//! fractions, each at every ε, with the repair on (the default) and off; per row the
//! iterations, list builds and repairs, CPU seconds and the ratio off/on. The two runs of
//! a row must give the same φ bits and iterations (the list is exact either way), which
//! the example asserts.
use cpu_time::ThreadTime;
use fbpack_kernel::sizes::{sample, SizeDist, SizeSpec, SizeTable};
use fbpack_kernel::{Packer, Params, Species};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|s| s.parse().expect("N")).unwrap_or(10_000);
    let n_tau: f64 = args
        .next()
        .map(|s| s.parse().expect("N_TAU"))
        .unwrap_or(1e4);
    let eps: Vec<f64> = args
        .next()
        .map(|s| s.split(',').map(|e| e.parse().expect("EPS")).collect())
        .unwrap_or_else(|| vec![0.2, 0.3]);
    let mix = SizeTable(vec![[1.0, 0.5], [3.0, 0.5]]);
    let mut scenes: Vec<(String, Params)> = vec![("one size".into(), Params::monodisperse(n, 0.0))];
    for sd in [0.1, 0.2, 0.3] {
        let d = sample(&SizeSpec::continuous(SizeDist::Lognormal, sd), n, 1);
        scenes.push((
            format!("lognormal {sd}"),
            Params::with_species(vec![Species::sized(0.0, d)]),
        ));
    }
    let d = sample(&SizeSpec::tabulated(SizeDist::VolumeMix, &mix), n, 1);
    scenes.push((
        "1:3 by volume".into(),
        Params::with_species(vec![Species::sized(0.0, d)]),
    ));
    println!("N = {n}, n_tau = {n_tau}, one thread, seed 1, CPU seconds");
    println!(
        "{:<16} {:>5} {:>7} {:>7} | {:>7} {:>8} {:>7} | {:>7} {:>7} | {:>7}",
        "scene", "eps", "phi", "iter", "builds", "repairs", "CPU s", "builds", "CPU s", "off/on"
    );
    for (name, base) in &scenes {
        for &e in &eps {
            let mut p = base.clone();
            p.eps = e;
            p.n_tau = n_tau;
            let p = p.with_default_max_iter();
            let run = |mend: bool| {
                let t = ThreadTime::now();
                let mut packer = Packer::new(p.validate().expect("valid scene"), 1);
                packer.set_list_repair(mend);
                let pr = packer.run_to_end();
                let secs = t.elapsed().as_secs_f64();
                let phi = packer.packing().map(|q| q.phi).unwrap_or(f64::NAN);
                (
                    phi,
                    pr.iteration,
                    packer.list_builds(),
                    packer.list_repairs(),
                    secs,
                )
            };
            let on = run(true);
            let off = run(false);
            assert_eq!(on.0.to_bits(), off.0.to_bits(), "{name}, eps {e}: phi");
            assert_eq!(on.1, off.1, "{name}, eps {e}: iterations");
            println!(
                "{:<16} {:>5} {:>7.4} {:>7} | {:>7} {:>8} {:>7.2} | {:>7} {:>7.2} | {:>7.2}",
                name,
                e,
                on.0,
                on.1,
                on.2,
                on.3,
                on.4,
                off.2,
                off.4,
                off.4 / on.4
            );
        }
    }
}
