//! Ellipsoids: the Perram–Wertheim contact against the independent oracle, the named hard
//! cases of the contact function, and packings checked by the independent check.

use fbpack_kernel::check::verify;
use fbpack_kernel::param::{alpha_beta, Param, Settings, Value};
use fbpack_kernel::rng::PortableRng;
use fbpack_kernel::shape::ellipsoid::{contact, contact_below, shape_matrix, volume, MAX_STEPS};
use fbpack_kernel::shape::oracle::touch_scale;
use fbpack_kernel::Packer;
use nalgebra::Vector3;

fn quat(rng: &mut PortableRng) -> [f64; 4] {
    rng.unit_quaternion()
}

/// Random pairs of random ellipsoids (semi-axes 0.1–1 in any ratio up to 1 : 10) at
/// random separations: the contact scale by Perram–Wertheim agrees with the oracle to
/// 1e-10 relative. `pairs` of them from `seed`.
fn agree_on_random_pairs(pairs: usize, seed: u64) {
    let mut rng = PortableRng::new(seed);
    let mut worst = 0.0f64;
    for k in 0..pairs {
        let mut axes = || {
            let s = 0.1 + 0.9 * rng.uniform();
            [s, s * (1.0 + 9.0 * rng.uniform()).min(10.0), 1.0]
        };
        let (sa, sb) = (axes(), axes());
        let (qa, qb) = (quat(&mut rng), quat(&mut rng));
        let (ma, mb) = (shape_matrix(qa, sa), shape_matrix(qb, sb));
        let dist = 3.0 * rng.uniform() + 1e-3;
        let r = rng.unit_vector() * dist;
        let c = contact(r, &ma, &mb);
        assert!(c.steps <= MAX_STEPS, "pair {k}: {} steps", c.steps);
        let pw = c.f.sqrt();
        let or = touch_scale(r, &ma, &mb);
        let rel = (pw - or).abs() / or;
        worst = worst.max(rel);
        assert!(
            rel <= 1e-10,
            "pair {k}: PW {pw:.15e} oracle {or:.15e} (rel {rel:.2e}); {sa:?} {sb:?} r {r:?}"
        );
    }
    assert!(worst.is_finite());
}

#[test]
fn perram_wertheim_agrees_with_the_oracle_on_random_pairs() {
    agree_on_random_pairs(20_000, 1);
}

/// The long form: 10⁶ pairs (scripts/long-tests runs it).
#[test]
#[ignore = "long: 10^6 pairs, about a minute; run by scripts/long-tests"]
fn perram_wertheim_agrees_with_the_oracle_on_a_million_pairs() {
    agree_on_random_pairs(1_000_000, 2);
}

/// The loop's cut-off form decides every pair as the full contact function does: `None`
/// exactly when `max F ≥ 1`, and otherwise the same `F`, `λ` and normal, bit for bit (its
/// early exit after the first solve, `F(λ₀) ≥ 1`, only skips work). Pairs are drawn
/// around touching (centre distances 0.3–2.5, bounding radius 1), where a wrong exit
/// would show.
#[test]
fn the_cut_off_contact_decides_as_the_full_contact_function() {
    let mut rng = PortableRng::new(7);
    let (mut none, mut some) = (0, 0);
    for k in 0..50_000 {
        let mut axes = || {
            let s = 0.1 + 0.9 * rng.uniform();
            [s, s + (1.0 - s) * rng.uniform(), 1.0]
        };
        let (sa, sb) = (axes(), axes());
        let (qa, qb) = (quat(&mut rng), quat(&mut rng));
        let (ma, mb) = (shape_matrix(qa, sa), shape_matrix(qb, sb));
        let r = rng.unit_vector() * (0.3 + 2.2 * rng.uniform());
        let full = contact(r, &ma, &mb);
        match contact_below(r, &ma, &mb, 1.0) {
            None => {
                assert!(full.f >= 1.0, "pair {k}: cut off, but max F = {}", full.f);
                none += 1;
            }
            Some(c) => {
                assert!(full.f < 1.0, "pair {k}: kept, but max F = {}", full.f);
                assert_eq!(c.f.to_bits(), full.f.to_bits(), "pair {k}: F");
                assert_eq!(
                    c.lambda.to_bits(),
                    full.lambda.to_bits(),
                    "pair {k}: lambda"
                );
                assert_eq!(c.n, full.n, "pair {k}: normal");
                some += 1;
            }
        }
    }
    // both outcomes are well represented, so the test says something about each
    assert!(none > 5_000 && some > 5_000, "{none} cut off, {some} kept");
}

fn identity() -> [f64; 4] {
    [1.0, 0.0, 0.0, 0.0]
}

/// Both methods on one pair, with the expected scale when known.
fn case(
    name: &str,
    sa: [f64; 3],
    qa: [f64; 4],
    sb: [f64; 3],
    qb: [f64; 4],
    r: [f64; 3],
    want: Option<f64>,
) {
    let (ma, mb) = (shape_matrix(qa, sa), shape_matrix(qb, sb));
    let r = Vector3::from(r);
    let c = contact(r, &ma, &mb);
    assert!(c.f.is_finite() && c.lambda.is_finite(), "{name}: {c:?}");
    assert!(c.steps <= MAX_STEPS, "{name}: {} steps", c.steps);
    let pw = c.f.sqrt();
    let or = touch_scale(r, &ma, &mb);
    assert!(
        (pw - or).abs() <= 1e-10 * or.max(1e-300),
        "{name}: PW {pw:.16e} oracle {or:.16e}"
    );
    if let Some(w) = want {
        assert!(
            (pw - w).abs() <= 1e-12 * w,
            "{name}: {pw:.16e}, want {w:.16e}"
        );
    }
}

#[test]
fn hard_case_nearly_spherical() {
    let s = [1.0, 1.0, 1.0 + 1e-9];
    // along x the pair touches at centre distance 2: scale = dist / 2
    case(
        "nearly spherical",
        s,
        identity(),
        s,
        identity(),
        [1.5, 0.0, 0.0],
        Some(0.75),
    );
    case(
        "nearly spherical, along c",
        s,
        identity(),
        s,
        identity(),
        [0.0, 0.0, 3.0],
        Some(1.5 / (1.0 + 1e-9)),
    );
}

#[test]
fn hard_case_needles_and_plates() {
    let needle = [1.0, 1.0, 10.0];
    let plate = [1.0, 10.0, 10.0];
    case(
        "needles end to end",
        needle,
        identity(),
        needle,
        identity(),
        [0.0, 0.0, 25.0],
        Some(1.25),
    );
    case(
        "needles side by side",
        needle,
        identity(),
        needle,
        identity(),
        [1.0, 0.0, 0.0],
        Some(0.5),
    );
    case(
        "plates stacked",
        plate,
        identity(),
        plate,
        identity(),
        [3.0, 0.0, 0.0],
        Some(1.5),
    );
    case(
        "plates edge to edge",
        plate,
        identity(),
        plate,
        identity(),
        [0.0, 30.0, 0.0],
        Some(1.5),
    );
    let tilt = [0.9238795325112867, 0.3826834323650898, 0.0, 0.0]; // 45° about x
    case(
        "needle across a plate",
        needle,
        tilt,
        plate,
        identity(),
        [2.0, 1.0, 3.0],
        None,
    );
}

#[test]
fn hard_case_coincident_centres() {
    let s = [0.3, 0.5, 1.0];
    let (ma, mb) = (shape_matrix(identity(), s), shape_matrix(identity(), s));
    let c = contact(Vector3::zeros(), &ma, &mb);
    assert_eq!(c.f, 0.0);
    assert!(c.lambda.is_finite() && c.n.iter().all(|x| x.is_finite()));
    assert_eq!(touch_scale(Vector3::zeros(), &ma, &mb), 0.0);
}

#[test]
fn hard_case_exact_touching() {
    // spheroids 1 : 1 : 2 side by side along x, touching at centre distance 2
    let s = [1.0, 1.0, 2.0];
    case(
        "touching side by side",
        s,
        identity(),
        s,
        identity(),
        [2.0, 0.0, 0.0],
        Some(1.0),
    );
    case(
        "touching end to end",
        s,
        identity(),
        s,
        identity(),
        [0.0, 0.0, 4.0],
        Some(1.0),
    );
}

#[test]
fn hard_case_parallel_and_crossed() {
    let s = [0.5, 0.5, 2.0];
    case(
        "parallel, offset",
        s,
        identity(),
        s,
        identity(),
        [0.7, 0.2, 1.5],
        None,
    );
    // crossed: B's c axis along x
    let q = [
        std::f64::consts::FRAC_1_SQRT_2,
        0.0,
        std::f64::consts::FRAC_1_SQRT_2,
        0.0,
    ];
    case(
        "crossed, stacked along y",
        s,
        identity(),
        s,
        q,
        [0.0, 0.8, 0.0],
        Some(0.8),
    );
    case(
        "crossed, offset",
        s,
        identity(),
        s,
        q,
        [0.3, 0.9, 0.4],
        None,
    );
}

#[test]
fn hard_case_ellipsoid_against_a_sphere_twenty_times_its_size() {
    let small = [0.05, 0.07, 0.1];
    let big = [2.0, 2.0, 2.0];
    // along x: 0.05 + 2 = 2.05 at contact
    case(
        "small against big",
        small,
        identity(),
        big,
        identity(),
        [2.5, 0.0, 0.0],
        Some(2.5 / 2.05),
    );
    case(
        "small against big, tilted",
        small,
        [0.8, 0.6, 0.0, 0.0],
        big,
        identity(),
        [1.0, 1.2, -0.7],
        None,
    );
}

#[test]
fn alpha_beta_of_a_triple() {
    let (a, b) = alpha_beta([1.69, 1.0, 1.3]).unwrap();
    assert!(
        (a - 1.69).abs() < 1e-15 && (b - 0.5).abs() < 1e-12,
        "{a} {b}"
    );
    assert_eq!(alpha_beta([2.0, 2.0, 2.0]).unwrap(), (1.0, 0.0));
    let e = alpha_beta([1.0, 0.0, 2.0]).unwrap_err().to_string();
    assert!(e.contains("semi_axes") && e.contains('0'), "{e}");
}

fn ellipsoid_settings(n: u64, alpha: f64, beta: f64, n_tau: f64, seed: u64) -> Settings {
    Settings::new()
        .with(Param::N, Value::Int(n))
        .with(Param::Alpha, Value::Float(alpha))
        .with(Param::Beta, Value::Float(beta))
        .with(Param::NTau, Value::Float(n_tau))
        .with(Param::Seed, Value::Int(seed))
}

fn pack(s: &Settings, threads: usize) -> fbpack_kernel::Packing {
    let r = s.resolve().expect("valid");
    let mut p = Packer::new(r.scene().unwrap(), r.seed);
    p.set_threads(threads);
    p.run_to_end();
    p.packed().expect("finished").expect("packed")
}

#[test]
fn ellipsoid_packings_are_overlap_free_and_phi_is_the_sum_of_volumes() {
    for (alpha, beta) in [(1.3, 0.0), (1.69, 0.5), (2.0, 1.0)] {
        let p = pack(&ellipsoid_settings(400, alpha, beta, 1000.0, 3), 1);
        verify(&p, true).unwrap_or_else(|e| panic!("alpha {alpha} beta {beta}: {e}"));
        let v: f64 = p
            .particles
            .iter()
            .map(|q| volume(q.semi_axes.unwrap()))
            .sum();
        let phi = v / p.box_len.powi(3);
        assert!((phi - p.phi).abs() <= 1e-12 * phi, "{phi} {}", p.phi);
        assert!(
            p.phi > 0.55 && p.phi < 0.75,
            "alpha {alpha} beta {beta}: phi {}",
            p.phi
        );
        let s = p.particles[0].semi_axes.unwrap();
        assert!((s[2] / s[0] - alpha).abs() < 1e-9 * alpha, "{s:?}");
        for q in &p.particles {
            let o = q.orientation.unwrap();
            let n2: f64 = o.iter().map(|x| x * x).sum();
            assert!((n2 - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn ellipsoid_packings_are_bit_identical_on_one_and_two_threads() {
    let s = ellipsoid_settings(300, 1.69, 0.5, 500.0, 5);
    let (a, b) = (pack(&s, 1), pack(&s, 2));
    assert_eq!(format!("{:?}", a.particles), format!("{:?}", b.particles));
    assert_eq!(a.phi.to_bits(), b.phi.to_bits());
}

#[test]
fn an_ellipsoid_packing_resumed_from_a_snapshot_gives_the_same_bits() {
    let r = ellipsoid_settings(300, 1.5, 0.25, 500.0, 7)
        .resolve()
        .unwrap();
    let mut whole = Packer::new(r.scene().unwrap(), r.seed);
    whole.run_to_end();
    let mut first = Packer::new(r.scene().unwrap(), r.seed);
    first.step(57);
    let snap = first.snapshot();
    let mut resumed = Packer::from_snapshot(r.scene().unwrap(), &snap).unwrap();
    resumed.run_to_end();
    assert_eq!(
        format!("{:?}", whole.packing().unwrap().particles),
        format!("{:?}", resumed.packing().unwrap().particles)
    );
}

#[test]
fn ellipsoids_mixed_with_spheres_pack() {
    let s = ellipsoid_settings(400, 2.0, 0.0, 1000.0, 2)
        .with(Param::Gamma2, Value::Float(0.0))
        .with(Param::X1, Value::Float(0.5));
    let p = pack(&s, 1);
    verify(&p, true).unwrap();
    let spheres = p.particles.iter().filter(|q| q.species == 1).count();
    assert_eq!(spheres, 200);
    // equal particle volumes
    let v = |k: usize| {
        let q = p.particles.iter().find(|q| q.species == k).unwrap();
        volume(q.semi_axes.unwrap())
    };
    assert!((v(0) - v(1)).abs() < 1e-12 * v(0));
}

#[test]
fn beta_without_alpha_and_rods_with_ellipsoids_are_refused_by_name() {
    let e = Settings::new()
        .with(Param::Beta, Value::Float(0.5))
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(e.contains("beta") && e.contains("alpha"), "{e}");
    let e = ellipsoid_settings(400, 2.0, 0.0, 1000.0, 1)
        .with(Param::Gamma1, Value::Float(0.4))
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(e.contains("gamma"), "{e}");
    let e = ellipsoid_settings(400, 2.0, 0.0, 1000.0, 1)
        .with(Param::Gamma2, Value::Float(1.0))
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(e.contains("gamma") && e.contains("ellipsoids"), "{e}");
    let e = ellipsoid_settings(400, 12.0, 0.0, 1000.0, 1)
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(e.contains("alpha = 12"), "{e}");
}
