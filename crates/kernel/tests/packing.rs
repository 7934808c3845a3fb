//! Packings end to end through the kernel API: overlap-free results, determinism,
//! snapshot/resume, and the physics checks of issue 2.

use fbpack_kernel::check::{find_overlap, find_overlap_brute_force};
use fbpack_kernel::fb::packing_fraction;
use fbpack_kernel::{Packer, Packing, Params, RunState, Snapshot};

fn pack(p: &Params, seed: u64) -> Packing {
    let mut packer = Packer::new(p.validate().expect("valid"), seed);
    let pr = packer.run_to_end();
    assert_eq!(pr.state, RunState::Converged, "{pr:?}");
    packer.packing().expect("converged")
}

/// No pair closer than the sum of radii beyond 1e-9 relative (O(N²), independent of
/// the neighbour search), and φ recomputed from the particles equals the reported φ.
fn assert_valid(p: &Packing) {
    if let Some(o) = find_overlap_brute_force(p, 1e-9) {
        panic!("{o}");
    }
    assert!(find_overlap(p, 1e-9).is_none());
    let phi = packing_fraction(&p.particles, p.box_len);
    assert!((phi - p.phi).abs() <= 1e-12 * phi, "{phi} vs {}", p.phi);
    // and independently of packing_fraction: φ = Σ v / L³ by eq. (14)
    let v: f64 = p
        .particles
        .iter()
        .map(|q| {
            std::f64::consts::PI * q.diameter.powi(3) / 6.0 * (1.0 + 1.5 * q.length / q.diameter)
        })
        .sum();
    assert!(
        (v / p.box_len.powi(3) - p.phi).abs() <= 1e-12,
        "eq. 14 volume"
    );
}

fn quick(n: usize, gamma: f64) -> Params {
    let mut p = Params::monodisperse(n, gamma);
    p.n_tau = 1000.0;
    p.eta0 = fbpack_kernel::auto_eta0(&p.species);
    p.max_iter = fbpack_kernel::scene::default_max_iter(p.n_tau);
    p
}

/// `p` with a growth phase of at most `max_iter` iterations (g0 0.01, tol 1e-3).
fn with_growth(mut p: Params, max_iter: u64) -> Params {
    p.growth = fbpack_kernel::Growth {
        g0: 0.01,
        max_iter,
        tol: 1e-3,
    };
    p
}

/// Spheres of two diameters, 1 and `big`, `count` of each; N_τ = 1000.
fn two_sizes(count: usize, big: f64) -> Params {
    let species = |diameter| fbpack_kernel::Species::rod(count, 0.0, diameter);
    let mut p = Params::with_species(vec![species(1.0), species(big)]);
    p.n_tau = 1000.0;
    p
}

/// Spheres and rods of aspect ratio `gamma`, equal volumes, N = `n`; N_τ = 1000.
fn mixture(n: usize, gamma: f64) -> Params {
    let mut p = Params::bidisperse_equal_volume(n, 0.0, gamma, 0.5);
    p.n_tau = 1000.0;
    p
}

/// The two runs gave the same packing, bit for bit, with the same history.
fn assert_same(a: &Packing, b: &Packing, what: &str) {
    assert_eq!(bits(a), bits(b), "{what}");
    assert_eq!(a.history, b.history, "{what}");
}

#[test]
fn final_spheres_have_no_overlap() {
    assert_valid(&pack(&quick(500, 0.0), 1));
}

#[test]
fn final_rods_gamma_0_4_have_no_overlap() {
    assert_valid(&pack(&quick(500, 0.4), 2));
}

#[test]
fn final_rods_gamma_10_have_no_overlap() {
    let p = pack(&quick(500, 10.0), 3);
    assert!(p.phi > 0.1, "{}", p.phi);
    assert_valid(&p);
}

#[test]
fn final_sphere_rod_mixture_has_no_overlap() {
    let mut p = mixture(400, 2.0);
    p.eta0 = fbpack_kernel::auto_eta0(&p.species);
    let packing = pack(&p, 4);
    assert!(packing.particles.iter().any(|q| q.length == 0.0));
    assert!(packing.particles.iter().any(|q| q.length > 0.0));
    assert_valid(&packing);
}

#[test]
fn growth_phase_keeps_packings_valid_and_never_lowers_density() {
    let p = with_growth(quick(300, 1.0), 100);
    let packing = pack(&p, 5);
    assert_valid(&packing);
    assert!(
        packing.phi >= packing.phi_contraction,
        "{} < {}",
        packing.phi,
        packing.phi_contraction
    );
    assert!(packing.iterations > packing.contraction_iterations);
}

fn bits(p: &Packing) -> Vec<u64> {
    let mut v = vec![
        p.phi.to_bits(),
        p.iterations,
        p.nematic_s.unwrap_or(-1.0).to_bits(),
    ];
    for q in &p.particles {
        v.extend(q.center.iter().chain(&q.axis).map(|x| x.to_bits()));
        v.push(q.diameter.to_bits());
    }
    v
}

#[test]
fn same_seed_twice_is_bit_identical_and_other_seed_differs() {
    let p = quick(300, 0.4);
    let a = pack(&p, 11);
    let b = pack(&p, 11);
    assert_eq!(bits(&a), bits(&b));
    let c = pack(&p, 12);
    assert_ne!(bits(&a), bits(&c));
}

/// Snapshot at iteration k, resume in a fresh packer, finish: the result is the
/// uninterrupted run's, bit for bit; with rotation and with the growth phase.
#[test]
fn resume_from_snapshot_is_bit_identical() {
    let rods = with_growth(quick(300, 1.0), 50);
    for (p, seed) in [(quick(300, 0.0), 1u64), (quick(300, 0.4), 2), (rods, 3)] {
        let full = pack(&p, seed);
        for k in [
            1u64,
            37,
            full.contraction_iterations - 1,
            full.contraction_iterations + 3,
        ] {
            if k >= full.iterations {
                continue;
            }
            let scene = p.validate().unwrap();
            let mut first = Packer::new(scene.clone(), seed);
            first.step(k);
            let snap: Snapshot = first.snapshot();
            let copy = snap.clone();
            assert!(copy.bit_identical(&snap));
            let mut second = Packer::from_snapshot(scene, &copy).expect("restore");
            assert!(second.snapshot().bit_identical(&snap), "restore is exact");
            second.run_to_end();
            let resumed = second.packing().expect("converged");
            assert_same(&resumed, &full, &format!("seed {seed}, snapshot at {k}"));
        }
    }
}

#[test]
fn stepping_in_chunks_equals_one_run() {
    let p = quick(300, 0.4);
    let full = pack(&p, 9);
    let mut packer = Packer::new(p.validate().unwrap(), 9);
    while !packer.step(7).state.is_finished() {}
    assert_eq!(bits(&packer.packing().unwrap()), bits(&full));
}

/// Issue 2: N = 2000 monodisperse spheres with the default schedule end in
/// 0.63 ≤ φ ≤ 0.66 (random close packing; a plain single-threaded FB code measured 0.634 at this setting).
#[test]
fn spheres_n2000_default_schedule_reach_rcp() {
    let p = Params::monodisperse(2000, 0.0);
    let packing = pack(&p, 1);
    assert!(
        (0.63..=0.66).contains(&packing.phi),
        "phi = {}",
        packing.phi
    );
    assert!(packing.nematic_s.is_none());
}

/// Issue 2: γ = 0.4 rods pack denser than spheres with the same parameters (the
/// paper's central result; margins are large: 0.66 vs 0.63 measured).
#[test]
fn rods_gamma_0_4_pack_denser_than_spheres() {
    let spheres = pack(&Params::monodisperse(1000, 0.0), 1);
    let rods = pack(&Params::monodisperse(1000, 0.4), 1);
    assert!(
        rods.phi > spheres.phi + 0.01,
        "rods {} spheres {}",
        rods.phi,
        spheres.phi
    );
}

#[test]
fn eps_r_zero_changes_no_axis() {
    let mut p = quick(300, 2.0);
    p.eps_r = 0.0;
    let scene = p.validate().unwrap();
    let packer = Packer::new(scene.clone(), 5);
    let (_, axes0) = packer.configuration();
    let packing = pack(&p, 5);
    for (q, a) in packing.particles.iter().zip(&axes0) {
        assert_eq!(q.axis, *a);
    }
    // and with rotation on, axes do change
    let mut p2 = p.clone();
    p2.eps_r = 0.02;
    let turned = pack(&p2, 5);
    assert!(turned
        .particles
        .iter()
        .zip(&axes0)
        .any(|(q, a)| q.axis != *a));
}

#[test]
fn slower_contraction_packs_denser_spheres() {
    let mut fast = Params::monodisperse(500, 0.0);
    fast.n_tau = 300.0;
    let mut slow = fast.clone();
    slow.n_tau = 30000.0;
    slow.max_iter = fbpack_kernel::scene::default_max_iter(slow.n_tau);
    let (a, b) = (pack(&fast, 1), pack(&slow, 1));
    assert!(b.phi > a.phi, "slow {} fast {}", b.phi, a.phi);
    assert!(b.iterations > a.iterations);
}

#[test]
fn iteration_limit_gives_no_packing() {
    let mut p = quick(300, 0.0);
    p.max_iter = 10;
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    let pr = packer.run_to_end();
    assert_eq!(pr.state, RunState::IterationLimit);
    assert_eq!(pr.iteration, 10);
    assert!(packer.packing().is_none());
}

#[test]
fn history_is_coarse_and_monotone_in_iteration() {
    let p = pack(&quick(300, 0.0), 1);
    assert!(p.history.len() >= 3);
    assert!(p
        .history
        .windows(2)
        .all(|w| w[0].iteration < w[1].iteration));
    let last = p.history.last().unwrap();
    assert_eq!(last.iteration, p.iterations);
    assert!(p.history.iter().all(|h| h.eta_act <= h.eta_nom));
}

/// The neighbour list's skin changes the speed, never a result: packings with skins
/// from 0 (a rebuild every iteration) to several diameters and lengths are bit-identical,
/// for spheres, short and long rods, and a sphere–rod mixture. The list builds show that
/// the skins really differ.
#[test]
fn the_verlet_skin_changes_no_result() {
    for (k, p) in [
        quick(300, 0.0),
        quick(300, 0.4),
        quick(400, 8.0),
        mixture(300, 3.0),
    ]
    .into_iter()
    .enumerate()
    {
        let one = pack(&p, 5);
        let mut builds = Vec::new();
        for (per_d, per_l) in [(0.0, 0.0), (0.3, 0.0), (2.0, 0.5)] {
            let mut packer = Packer::new(p.validate().unwrap(), 5);
            packer.set_skin(per_d, per_l);
            packer.run_to_end();
            builds.push(packer.list_builds());
            let other = packer.packing().expect("converged");
            assert_same(&other, &one, &format!("case {k}, skin ({per_d}, {per_l})"));
        }
        assert!(builds[0] > builds[2], "case {k}: builds {builds:?}");
    }
}

/// The adaptive skin of sphere and short-rod scenes (it grows where lists last only a
/// few iterations, as at ε = 0.4) changes no result: bit-identical with it off, and after a resume from
/// a snapshot taken with a grown skin (the resumed packer starts from the base skin).
/// And it engages: under two thirds of the list builds with it off.
#[test]
fn the_adaptive_skin_changes_no_result() {
    let mut fast = quick(400, 0.0);
    fast.eps = 0.4;
    let mut poly = two_sizes(200, 1.7);
    poly.eps = 0.4;
    let mut short_rods = quick(400, 0.4);
    short_rods.eps = 0.4;
    for (k, p) in [fast, poly, short_rods, quick(400, 0.0)]
        .into_iter()
        .enumerate()
    {
        let run = |adapts: bool| {
            let mut packer = Packer::new(p.validate().unwrap(), 9);
            packer.set_skin_adapts(adapts);
            packer.run_to_end();
            (packer.packing().expect("converged"), packer.list_builds())
        };
        let (on, builds_on) = run(true);
        let (off, builds_off) = run(false);
        assert_same(&on, &off, &format!("case {k}"));
        if k < 3 {
            assert!(
                3 * builds_on < 2 * builds_off,
                "case {k}: {builds_on} builds adapting, {builds_off} without"
            );
        }
        let scene = p.validate().unwrap();
        let mut first = Packer::new(scene.clone(), 9);
        first.step(on.contraction_iterations / 2);
        let mut second = Packer::from_snapshot(scene, &first.snapshot()).expect("restore");
        second.run_to_end();
        assert_eq!(
            bits(&second.packing().unwrap()),
            bits(&on),
            "case {k}, resumed"
        );
    }
}

/// Threads inside an iteration change nothing: bit-identical to one thread, for
/// spheres, polydisperse spheres, rods with and without rotation, and a mixture.
#[test]
fn threads_inside_an_iteration_are_bit_identical_to_one() {
    let poly = two_sizes(150, 1.7);
    let mut norot = quick(300, 2.0);
    norot.eps_r = 0.0;
    for (k, p) in [
        quick(300, 0.0),
        poly,
        quick(300, 0.4),
        norot,
        mixture(300, 1.5),
    ]
    .into_iter()
    .enumerate()
    {
        let one = pack(&p, 21);
        for threads in [2, 3] {
            let mut packer = Packer::new(p.validate().unwrap(), 21);
            packer.set_threads(threads);
            packer.run_to_end();
            let many = packer.packing().expect("converged");
            assert_same(&many, &one, &format!("case {k}, {threads} threads"));
        }
    }
}

/// The storage order changes nothing: packing with the spatial re-sort off (the half
/// list in the original order), at every list rebuild, and at two periods (the full
/// list, on one thread and two) gives the same bits, the
/// same snapshots mid-run (in the original order), and a snapshot of a sorted run
/// resumes under another period to the same packing.
#[test]
fn storage_order_and_sort_period_change_no_result() {
    let mut fast = quick(1500, 0.0);
    fast.eps = 0.4;
    let cases = [
        quick(1500, 0.0),
        two_sizes(200, 1.6),
        quick(600, 0.4),
        with_growth(quick(400, 3.0), 50),
        mixture(400, 1.5),
        fast,
    ];
    for (k, p) in cases.into_iter().enumerate() {
        let scene = p.validate().unwrap();
        // Period 0 on one thread: the half list in the original order; otherwise the
        // sorted storage and the full list (the half list is turned off).
        let run = |period: u64, threads: usize, snap_at: u64| {
            let mut packer = Packer::new(scene.clone(), 5);
            packer.set_sort_period(period);
            if period > 0 {
                packer.set_half_list_limit(0);
            }
            packer.set_threads(threads);
            packer.step(snap_at);
            let snap = packer.snapshot();
            packer.run_to_end();
            (packer.packing().expect("converged"), snap)
        };
        let (off, snap_off) = run(0, 1, 40);
        let species: Vec<usize> = off.particles.iter().map(|q| q.species).collect();
        let lengths: Vec<u64> = off.particles.iter().map(|q| q.length.to_bits()).collect();
        for (period, threads) in [(1, 1), (7, 1), (50, 2), (1, 2)] {
            let (on, snap_on) = run(period, threads, 40);
            assert_same(
                &on,
                &off,
                &format!("case {k}, period {period}, {threads} threads"),
            );
            assert!(
                snap_on.bit_identical(&snap_off),
                "case {k}, period {period}: snapshot"
            );
            let sp: Vec<usize> = on.particles.iter().map(|q| q.species).collect();
            let ln: Vec<u64> = on.particles.iter().map(|q| q.length.to_bits()).collect();
            assert_eq!(
                (sp, ln),
                (species.clone(), lengths.clone()),
                "case {k}: order"
            );
            // Resume the sorted run's snapshot under another period.
            let mut resumed = Packer::from_snapshot(scene.clone(), &snap_on).expect("restore");
            resumed.set_sort_period(period + 3);
            resumed.set_half_list_limit(0);
            resumed.run_to_end();
            assert_eq!(
                bits(&resumed.packing().unwrap()),
                bits(&off),
                "case {k}: resumed"
            );
        }
    }
}
