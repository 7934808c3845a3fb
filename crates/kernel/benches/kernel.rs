//! Kernel benchmarks: shaft distance, one FB iteration, a whole sphere packing.
//! `cargo bench -p fbpack-kernel --bench kernel` (or `scripts/bench-kernel` for one table).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use fbpack_kernel::distance::shaft_shaft;
use fbpack_kernel::rng::PortableRng;
use fbpack_kernel::{LoopKind, Packer, Params};
use nalgebra::Vector3;

fn distance(c: &mut Criterion) {
    let mut rng = PortableRng::new(1);
    let cases: Vec<_> = (0..1024)
        .map(|_| {
            let r = Vector3::new(
                rng.uniform() - 0.5,
                rng.uniform() - 0.5,
                rng.uniform() - 0.5,
            ) * 3.0;
            (
                r,
                rng.unit_vector(),
                0.2 + rng.uniform(),
                rng.unit_vector(),
                0.2 + rng.uniform(),
            )
        })
        .collect();
    let mut g = c.benchmark_group("distance");
    g.throughput(Throughput::Elements(cases.len() as u64));
    g.bench_function("shaft_shaft", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(r, ui, a, uj, bb) in &cases {
                acc += shaft_shaft(black_box(r), ui, a, uj, bb).dist2;
            }
            acc
        })
    });
    g.finish();
}

/// A packer part way through its contraction (η_act at least `frac` of the way).
fn mid_run(gamma: f64, n: usize) -> Packer {
    let mut p = Params::monodisperse(n, gamma);
    p.eta0 = fbpack_kernel::auto_eta0(&p.species);
    let mut packer = Packer::new(p.validate().unwrap(), 1);
    // Late contraction: the regime where most iterations are spent.
    loop {
        let pr = packer.step(50);
        if pr.eta_act > 0.97 * pr.eta_nom || pr.state.is_finished() {
            break;
        }
    }
    packer
}

fn iteration(c: &mut Criterion) {
    let mut g = c.benchmark_group("fb");
    g.sample_size(20);
    for gamma in [0.0, 0.4, 10.0] {
        let n = 2000;
        let packer = mid_run(gamma, n);
        // 10 iterations per sample, so list rebuilds are amortised as in a real run.
        g.throughput(Throughput::Elements((10 * n) as u64));
        g.bench_function(format!("iteration/gamma={gamma}/n={n}"), |b| {
            b.iter_batched(|| packer.clone(), |mut p| p.step(10), BatchSize::LargeInput)
        });
    }
    g.bench_function("pack/spheres/n=2000", |b| {
        b.iter(|| {
            let p = Params::monodisperse(2000, 0.0);
            let mut packer = Packer::new(p.validate().unwrap(), 1);
            packer.run_to_end()
        })
    });
    g.finish();
}

/// What each effect costs: the same scene through loops of increasing generality, and
/// rods with and without rotation (10 iterations per sample from one snapshot).
fn effects(c: &mut Criterion) {
    let mut g = c.benchmark_group("effects");
    g.sample_size(20);
    let n = 2000;
    g.throughput(Throughput::Elements((10 * n) as u64));
    let spheres = mid_run(0.0, n);
    let sphere = LoopKind {
        ellipsoids: false,
        rods: false,
        polydisperse: false,
        rotation: false,
    };
    for (name, kind) in [
        ("spheres/general_entry", None),
        ("spheres/sphere_loop", Some(sphere)),
        (
            "spheres/rod_loop",
            Some(LoopKind {
                ellipsoids: false,
                rods: true,
                ..sphere
            }),
        ),
        (
            "spheres/rod_rotation_loop",
            Some(LoopKind {
                ellipsoids: false,
                rods: true,
                rotation: true,
                ..sphere
            }),
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter_batched(
                || spheres.clone(),
                |mut p| match kind {
                    Some(k) => p.step_with_loop(10, k),
                    None => Some(p.step(10)),
                },
                BatchSize::LargeInput,
            )
        });
    }
    let mut p = Params::monodisperse(n, 0.4);
    p.eps_r = 0.0;
    let mut norot = Packer::new(p.validate().unwrap(), 1);
    while norot.step(50).eta_act < 0.97 * norot.progress().eta_nom {}
    let rot = mid_run(0.4, n);
    for (name, start) in [("rods/eps_r=0", &norot), ("rods/eps_r=0.02", &rot)] {
        g.bench_function(name, |b| {
            b.iter_batched(|| start.clone(), |mut p| p.step(10), BatchSize::LargeInput)
        });
    }
    g.finish();
}

criterion_group!(benches, distance, iteration, effects);
criterion_main!(benches);
