//! `fbpack pack`: one packing from flags.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use fbpack_format::{write_atomic, PackingDoc};
use fbpack_kernel::scene::defaults;
use fbpack_kernel::{Growth, Packer, Params, RunState, Settings};

/// Flags of `fbpack pack`.
#[derive(Args, Debug)]
pub struct PackArgs {
    /// Number of particles N: an integer in [2, 50000000], and within this machine's
    /// memory (refused before any work otherwise). Eq. (17) sets a minimum that grows
    /// with gamma.
    #[arg(long, default_value_t = 2000)]
    pub n: usize,
    /// Aspect ratio gamma = l/d of species 1, in [0, 100] (0 = spheres).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub gamma: f64,
    /// Aspect ratio of species 2, in [0, 100] (makes a bidisperse mixture with equal
    /// particle volumes).
    #[arg(long, allow_hyphen_values = true)]
    pub gamma2: Option<f64>,
    /// Number fraction of species 1 in a mixture (with --gamma2), in [0, 1] (0: species 2
    /// only, 1: species 1 only); strictly between, round(x1 * n) must leave both species a
    /// particle.
    #[arg(long, default_value_t = defaults::X1, allow_hyphen_values = true)]
    pub x1: f64,
    /// Translation factor epsilon (eq. 1), in (0, 0.5]: above 0.5 the pushes overshoot and
    /// the packings fall apart.
    #[arg(long, default_value_t = defaults::EPS, allow_hyphen_values = true)]
    pub eps: f64,
    /// Rotation factor epsilon_r (eq. 11), in [0, 1] (0: no rotation).
    #[arg(long = "eps-r", default_value_t = defaults::EPS_R, allow_hyphen_values = true)]
    pub eps_r: f64,
    /// Contraction parameter N_tau, in [100, 1e9]: the first step is 1/(2 N_tau); larger
    /// is slower and denser.
    #[arg(long = "n-tau", default_value_t = defaults::N_TAU, allow_hyphen_values = true)]
    pub n_tau: f64,
    /// Nominal (initial) density eta_0, in (0, 1], dense enough that the start overlaps
    /// (see docs/PARAMETERS.md): at least the density a random packing of the scene
    /// reaches (0.625 for spheres). Default 0.8, or lower where eq. (17) needs it. A run
    /// whose contraction ends above 0.92 eta_0 has packed nothing and exits with code 2.
    #[arg(long, allow_hyphen_values = true)]
    pub eta0: Option<f64>,
    /// Seed of the initial configuration, an integer in [0, 9223372036854775807] (same
    /// seed, same packing, bit for bit).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Iteration limit, an integer in [1, 1e15] (default 64 N_tau + 10000); a run that
    /// reaches it has not converged.
    #[arg(long = "max-iter")]
    pub max_iter: Option<u64>,
    /// Growth phase for rods: first growth factor g_0, in [0, 1] (0: no growth phase).
    #[arg(long = "growth-g0", default_value_t = defaults::GROWTH_G0, allow_hyphen_values = true)]
    pub growth_g0: f64,
    /// Growth phase: iterations allowed to one growth attempt, an integer in [1, 1000000].
    #[arg(long = "growth-iter", default_value_t = defaults::GROWTH_ITER)]
    pub growth_iter: u64,
    /// Growth phase: stop when the growth factor falls below this, in (0, 1].
    #[arg(
        long = "growth-tol",
        default_value_t = defaults::GROWTH_TOL,
        allow_hyphen_values = true
    )]
    pub growth_tol: f64,
    /// Write the final packing as JSON: {"box", "phi", "nematic_s", "particles": [{"center", "axis", "diameter", "length"}]}.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the final packing as extended XYZ (opens in OVITO).
    #[arg(long)]
    pub xyz: Option<PathBuf>,
    /// Check the final packing for overlaps over all N(N-1)/2 pairs as well (slow for
    /// large N; every packing is checked through a fresh neighbour list anyway).
    #[arg(long)]
    pub check: bool,
    /// Threads inside each iteration, an integer >= 1. The packing is bit-identical for
    /// any number; cpu_seconds sums the CPU time of all threads.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Re-sort the particles' storage along a space-filling curve every this many
    /// iterations (0: never; scenes of at most 30000 particles on one thread keep the
    /// original order). Changes the speed, never the packing.
    #[arg(long = "sort-period", default_value_t = fbpack_kernel::fb::DEFAULT_SORT_PERIOD)]
    pub sort_period: u64,
}

/// Parameters from the flags.
pub fn params(a: &PackArgs) -> Params {
    Settings {
        n: a.n,
        gamma1: a.gamma,
        gamma2: a.gamma2,
        x1: a.x1,
        eps: a.eps,
        eps_r: a.eps_r,
        n_tau: a.n_tau,
        eta0: a.eta0,
        max_iter: a.max_iter,
        growth: Growth {
            g0: a.growth_g0,
            max_iter: a.growth_iter,
            tol: a.growth_tol,
        },
        history_stride: defaults::HISTORY_STRIDE,
    }
    .params()
}

/// Runs `fbpack pack`.
pub fn run(a: PackArgs) -> Result<ExitCode> {
    let p = params(&a);
    fbpack_kernel::domain::check_seed(a.seed).context("invalid parameters")?;
    let scene = p.validate().context("invalid parameters")?;
    fbpack_scheduler::memory::check_machine(&scene)?;
    if let Some(w) = fbpack_kernel::domain::eps_warning(p.eps) {
        eprintln!("warning: {w}");
    }
    let start = cpu_time::ProcessTime::now();
    let wall = std::time::Instant::now();
    let mut packer = Packer::new(scene, a.seed);
    packer.set_threads(a.threads.max(1));
    packer.set_sort_period(a.sort_period);
    let interactive = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let progress = loop {
        let pr = packer.step(500);
        if interactive {
            eprint!(
                "\riteration {:>9}  eta_nom {:.5}  eta_act {:.5}  {:?}   ",
                pr.iteration, pr.eta_nom, pr.eta_act, pr.state
            );
        }
        if pr.state.is_finished() {
            break pr;
        }
    };
    if interactive {
        eprintln!();
    }
    let cpu = start.elapsed().as_secs_f64();
    let wall = wall.elapsed().as_secs_f64();
    // a run that converged without contracting has packed nothing (docs/PARAMETERS.md)
    let (packing, not_packed) = match packer.packed() {
        None => (None, None),
        Some(Ok(pk)) => (Some(pk), None),
        Some(Err(why)) => (packer.packing(), Some(why)),
    };
    let converged = progress.state == RunState::Converged && not_packed.is_none();
    // what the packer held, per particle (-v); then free it before the check and the
    // output, so that their buffers do not add to its peak
    let n = p.n().max(1) as f64;
    for (part, bytes) in packer.heap_bytes() {
        tracing::info!(
            part,
            bytes_per_particle = format!("{:.1}", bytes as f64 / n),
            "heap"
        );
    }
    drop(packer);
    println!("n           {}", p.n());
    println!("eta0        {}", p.eta0);
    println!("converged   {converged}");
    println!("iterations  {}", progress.iteration);
    println!("cpu_seconds {cpu:.3}");
    println!("wall_seconds {wall:.3}");
    let Some(packing) = packing else {
        println!("phi         -");
        eprintln!(
            "error: no packing: the run stopped at the iteration limit ({}) before converging",
            progress.iteration
        );
        return Ok(ExitCode::from(2));
    };
    if let Some(why) = not_packed {
        println!("phi         -");
        eprintln!("error: {why}");
        return Ok(ExitCode::from(2));
    }
    println!("phi         {:.6}", packing.phi);
    match packing.nematic_s {
        Some(s) => println!("nematic_s   {s:.6}"),
        None => println!("nematic_s   -"),
    }
    // every packing passes the guard of study jobs: a fresh neighbour list (O(N)), and
    // with --check all N(N-1)/2 pairs as well
    use fbpack_kernel::check::{verify, Unsound};
    match verify(&packing, a.check) {
        Ok(()) => {}
        Err(Unsound::NonFinite) => anyhow::bail!("{}", Unsound::NonFinite),
        Err(Unsound::Overlap(o) | Unsound::OverlapAllPairs(o)) => {
            anyhow::bail!("overlap check failed: {o}")
        }
    }
    println!("check       no overlaps (neighbour list)");
    if a.check {
        println!("check       no overlaps (all pairs)");
    }
    if a.out.is_some() || a.xyz.is_some() {
        let doc = PackingDoc::from_packing(&packing);
        if let Some(path) = &a.out {
            write_atomic(path, &doc.to_json())
                .with_context(|| format!("writing {}", path.display()))?;
        }
        if let Some(path) = &a.xyz {
            write_atomic(path, doc.to_xyz().as_bytes())
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
