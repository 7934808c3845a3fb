//! Where a packing's time goes, block by block: for one scene at N = 10⁴, one thread,
//! seed 1, every BLOCK iterations the CPU milliseconds per iteration, η_act, the half
//! list's entries per particle, its builds and repairs in the block, and how far the
//! particles moved over one iteration and over BLOCK (quantiles, in units of the smallest
//! reference diameter).
//!
//! `cargo run --release -p fbpack-kernel --example phase_cost -- [SCENE] [EPS] [N_TAU] [BLOCK] [SKIN] [ETA0]`
//!
//! SCENE: `mono`, `lognormal` (δ = 0.3) or `binary` (sizes 1 and 3 at equal volume
//! fractions; the default). SKIN, when given, fixes the skin at that fraction of the
//! mean diameter (the adaptive skin off), to show what a build costs and how long lists
//! last at that skin (`-` for the adaptive skin). ETA0, when given, is the start density
//! (default 0.8). Every skin gives the same φ and iterations (the list is exact); the
//! example prints both so that runs can be compared.
use cpu_time::ThreadTime;
use fbpack_kernel::sizes::{sample, SizeDist, SizeSpec, SizeTable};
use fbpack_kernel::{Packer, Params, Species};

/// Distances moved between two configurations (original order), minimum image.
fn moves(a: &[[f64; 3]], b: &[[f64; 3]], l: [f64; 3]) -> Vec<f64> {
    let mut m: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(p, q)| {
            (0..3)
                .map(|k| {
                    let x = p[k] - q[k];
                    let x = x - l[k] * (x / l[k]).round();
                    x * x
                })
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    m.sort_by(f64::total_cmp);
    m
}

fn quantile(sorted: &[f64], f: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * f) as usize]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let scene = args.next().unwrap_or_else(|| "binary".into());
    let arg = |a: Option<String>, name: &str, default: f64| {
        a.map(|s| {
            s.parse::<f64>()
                .unwrap_or_else(|_| panic!("{name}: a number"))
        })
        .unwrap_or(default)
    };
    let eps = arg(args.next(), "EPS", 0.3);
    let n_tau = arg(args.next(), "N_TAU", 5e4);
    let block = arg(args.next(), "BLOCK", 200.0) as u64;
    let skin = args
        .next()
        .filter(|s| s != "-")
        .map(|s| s.parse::<f64>().expect("SKIN: a number or -"));
    let eta0 = args
        .next()
        .map(|s| s.parse::<f64>().expect("ETA0: a number"));
    let n = 10_000;
    let mix = SizeTable(vec![[1.0, 0.5], [3.0, 0.5]]);
    let (mut p, d_min) = match scene.as_str() {
        "mono" => (Params::monodisperse(n, 0.0), 1.0),
        "lognormal" | "binary" => {
            let s = if scene == "binary" {
                SizeSpec::tabulated(SizeDist::VolumeMix, &mix)
            } else {
                SizeSpec::continuous(SizeDist::Lognormal, 0.3)
            };
            let d = sample(&s, n, 1);
            let d_min = d.iter().cloned().fold(f64::INFINITY, f64::min);
            (Params::with_species(vec![Species::sized(0.0, d)]), d_min)
        }
        other => panic!("SCENE: mono, lognormal or binary, not {other}"),
    };
    p.eps = eps;
    p.n_tau = n_tau;
    if let Some(e0) = eta0 {
        p.eta0 = e0;
    }
    let p = p.with_default_max_iter();
    let mut packer = Packer::new(p.validate().expect("valid scene"), 1);
    if let Some(s) = skin {
        packer.set_skin(s, 0.1);
        packer.set_skin_adapts(false);
    }
    let l = packer.scene().box_lens();
    println!(
        "scene {scene}, eps {eps}, n_tau {n_tau}, eta0 {}, N = {n}, one thread, seed 1{}",
        p.eta0,
        skin.map(|s| format!(", fixed skin {s}"))
            .unwrap_or_default()
    );
    println!(
        "{:>6} {:>7} {:>7} {:>8} {:>7} {:>7} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6}",
        "iter",
        "eta_act",
        "ms/it",
        "entries",
        "builds",
        "repairs",
        "1:q50",
        "1:q99",
        "1:max",
        "B:q50",
        "B:q99",
        "B:max"
    );
    // The packing's own time: the steps only (the configurations read for the moves are
    // left out).
    let mut total = 0.0;
    let (mut builds, mut repairs) = (0, 0);
    loop {
        let (start, _) = packer.configuration();
        let clock = ThreadTime::now();
        let first = packer.step(1);
        let mut secs = clock.elapsed().as_secs_f64();
        let (after_one, _) = packer.configuration();
        let pr = if first.state.is_finished() {
            first
        } else {
            let clock = ThreadTime::now();
            let pr = packer.step(block - 1);
            secs += clock.elapsed().as_secs_f64();
            pr
        };
        total += secs;
        let (end, _) = packer.configuration();
        let one = moves(&after_one, &start, l);
        let all = moves(&end, &start, l);
        let (b, r) = (packer.list_builds(), packer.list_repairs());
        let done = (pr.iteration - first.iteration + 1).max(1);
        println!(
            "{:>6} {:>7.4} {:>7.2} {:>8.1} {:>7} {:>7} | {:>6.3} {:>6.3} {:>6.3} | {:>6.3} {:>6.3} {:>6.3}",
            pr.iteration,
            pr.eta_act,
            1e3 * secs / done as f64,
            packer.list_entries_per_particle(),
            b - builds,
            r - repairs,
            quantile(&one, 0.5) / d_min,
            quantile(&one, 0.99) / d_min,
            quantile(&one, 1.0) / d_min,
            quantile(&all, 0.5) / d_min,
            quantile(&all, 0.99) / d_min,
            quantile(&all, 1.0) / d_min,
        );
        (builds, repairs) = (b, r);
        if pr.state.is_finished() {
            let phi = packer.packing().map(|q| q.phi).unwrap_or(f64::NAN);
            println!(
                "phi {phi:.16}, {} iterations, {total:.2} CPU s",
                pr.iteration
            );
            break;
        }
    }
}
