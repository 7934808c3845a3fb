//! The force-biased packer: a state machine that can be stepped, snapshotted and resumed.
//!
//! | file | one idea |
//! | --- | --- |
//! | `mod.rs` | `Packer`: its state, construction, settings, dispatch to the loops |
//! | `machine.rs` | the state machine: one iteration, the contraction schedule, the growth phase |
//! | `pair.rs` | pair physics: push, torques, contact scale of one pair |
//! | `reduce.rs` | the force reduction: one loop over the list's chunks, one thread or many |
//! | `root.rs` | the exact `ρ_in` of rods: each pair's contact scale, the order-free minimum |
//! | `list.rs` | the packer's chunked full neighbour list |
//! | `layout.rs` | storage order: the Morton sort and the permutations |
//! | `output.rs` | `Packing`, snapshots and restoring from them |

mod layout;
mod list;
mod machine;
mod output;
mod pair;
mod reduce;
mod root;

use nalgebra::Vector3;
use thiserror::Error;

use crate::periodic::wrap_vec;
use crate::rng::PortableRng;
use crate::scene::Scene;
use crate::snapshot::Phase;

pub use crate::snapshot::HistoryPoint;
pub use output::packing_fraction;

use list::NeighbourList;
use reduce::ThreadPool;
use root::Candidate;

/// The gap thresholds of the contraction schedule: the `k`-th halving of the step comes
/// when `η_nom − η_act` first falls below `10^-(k+1)` (written out: `log10` is not
/// bit-portable between platforms).
const GAP_THRESHOLDS: [f64; 8] = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];

/// Verlet skin: this fraction of the largest (current) diameter, plus
/// [`SKIN_PER_LENGTH`] times the largest shaft length.
const SKIN: f64 = 0.3;

/// The part of the Verlet skin that grows with the shaft length. A list expires when a
/// shaft has moved by half the skin, and a turn by `Δu` moves a shaft's ends by
/// `(l/2)|Δu|`: with the skin a fixed fraction of `d`, long rods rebuilt their list
/// nearly every iteration. The list is exact whatever the skin (every pair within
/// contact + skin is listed, in sorted order), so the skin changes the cost, never a
/// result. 0.1 came from timing `fbpack pack --n 2000 --n-tau 1000 --seed 1` with skins
/// from 0.3 d to 8 d at γ = 2, 5, 10, 20 (the best skins were 0.3–1 d, 0.6 d, 1.5–2 d and
/// 2 d) and at γ = 20 with `--n-tau 10000`; docs/PERFORMANCE.md has the numbers.
const SKIN_PER_LENGTH: f64 = 0.1;

/// Adaptive growth of the diameter part of the skin, for spheres and short rods
/// ([`SKIN_ADAPT_MAX_GAMMA`]). With large moves (ε = 0.4, or the first iterations of any
/// packing, where overlaps are deep) particles outrun 0.3 d in one or two iterations and
/// the list is rebuilt every iteration. So at each rebuild the factor on [`SKIN`] grows
/// by [`SKIN_STEP`] when the list lasted fewer than
/// [`SKIN_SHORT`] iterations (up to [`SKIN_FACTOR_MAX`]), and shrinks by it, down to 1,
/// when it lasted [`SKIN_LONG`] or more; a list older than [`SKIN_LONG`] with a grown
/// factor is rebuilt, to shrink it. The list is exact for any skin, so this changes the
/// cost, never a result; the factor depends only on the run's own states, and a resumed
/// run (which starts at 1) gives the same bits.
const SKIN_STEP: f64 = 1.5;
const SKIN_SHORT: u64 = 4;
const SKIN_LONG: u64 = 32;
const SKIN_FACTOR_MAX: f64 = 8.0;

/// The adaptive skin is used for rods up to this aspect ratio (l_max ≤ this · d_max).
/// A rod's listed pair costs a shaft distance, and longer rods turning at ε = 0.4 outrun
/// any skin. Measured with the `skin_scan` example, N = 2000, n_tau 1e4, ε = 0.4, adaptive
/// against fixed, CPU s: γ = 0.4: 2.1–2.3 against 4.1–4.2; γ = 1: 4.0–4.4 against
/// 5.6–6.6; γ = 1.5: 7.0–8.1 against 8.5–9.1; γ = 2: 12.2–12.8 against 8.8–9.9.
const SKIN_ADAPT_MAX_GAMMA: f64 = 1.5;

/// The adaptive skin grows only while the list holds fewer than this many entries per
/// particle (each pair is listed twice): a skin of about 0.7 d for dense spheres. It bounds
/// the list's memory (4 bytes an entry) in the deep overlaps of the first iterations,
/// where the factor would otherwise reach 8 and the list 200 entries a particle. Like
/// the skin, it changes the cost and never a result.
const SKIN_MAX_ENTRIES: usize = 24;

/// Scenes up to this many particles, on one thread, keep the original storage order and
/// a half pair list (each pair computed once, [`reduce::forces_half`]); larger ones, or
/// any on several threads, the Morton order and the chunked full list. Both give the
/// same bits; the crossover was measured with `scripts/bench-scale` (docs/PERFORMANCE.md,
/// "Scale").
pub const HALF_LIST_MAX_N: usize = 30_000;

/// Default storage re-sort period in iterations (at the first list rebuild after it has
/// passed); see [`Packer::set_sort_period`].
pub const DEFAULT_SORT_PERIOD: u64 = 100;

/// Where a packer stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RunState {
    /// Contracting (the main phase).
    Contracting,
    /// The growth phase after the contraction converged.
    Growing,
    /// Finished: an overlap-free packing is available.
    Converged,
    /// Stopped at the iteration limit before converging: no packing.
    IterationLimit,
}

impl RunState {
    /// Whether more steps would change anything.
    pub fn is_finished(self) -> bool {
        matches!(self, RunState::Converged | RunState::IterationLimit)
    }
}

/// Progress of a packer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Iterations done.
    pub iteration: u64,
    /// Current nominal density.
    pub eta_nom: f64,
    /// Current actual (overlap-free) density.
    pub eta_act: f64,
    /// Phase.
    pub state: RunState,
}

/// One particle of a finished packing, at the inner (overlap-free) scale.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Particle {
    /// Centre, in `[0, L)³`.
    pub center: [f64; 3],
    /// Unit axis.
    pub axis: [f64; 3],
    /// Diameter.
    pub diameter: f64,
    /// Shaft length (0 for a sphere).
    pub length: f64,
    /// Index of its species.
    pub species: usize,
}

/// A finished packing.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Packing {
    /// Box edge `L`.
    pub box_len: f64,
    /// Packing fraction `φ = η_act`, recomputed from the particles.
    pub phi: f64,
    /// Nematic order parameter of the rods (`None` when there are none).
    pub nematic_s: Option<f64>,
    /// Iterations taken, growth phase included.
    pub iterations: u64,
    /// Iterations of the contraction phase alone.
    pub contraction_iterations: u64,
    /// Density at the end of the contraction, before the growth phase.
    pub phi_contraction: f64,
    /// The particles.
    pub particles: Vec<Particle>,
    /// Coarse history of `(iteration, η_nom, η_act)`.
    pub history: Vec<HistoryPoint>,
}

/// A snapshot that does not fit the scene it is restored into.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SnapshotError {
    /// Written by another snapshot version.
    #[error("snapshot version {found} is not {expected}")]
    Version {
        /// Found.
        found: u32,
        /// Expected.
        expected: u32,
    },
    /// Particle count differs from the scene's.
    #[error("snapshot holds {found} particles, the scene {expected}")]
    Count {
        /// Found.
        found: usize,
        /// Expected.
        expected: usize,
    },
    /// A number in the snapshot is not finite or out of range.
    #[error("snapshot field {0} holds a non-finite or out-of-range value")]
    Corrupt(&'static str),
}

/// Why a start configuration is refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// Wrong number of centres or axes.
    #[error("{what}: {found} given, the scene has {expected} particles")]
    Count {
        /// Which array.
        what: &'static str,
        /// Found.
        found: usize,
        /// Expected.
        expected: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("particle {index}: {what} is not finite")]
    NonFinite {
        /// Particle index.
        index: usize,
        /// Which field.
        what: &'static str,
    },
    /// An axis of zero length.
    #[error("particle {index}: the axis has zero length")]
    ZeroAxis {
        /// Particle index.
        index: usize,
    },
}

/// The force-biased packer of one scene.
///
/// The per-particle arrays are kept in a *storage order* that follows the particles
/// through space ([`Packer::set_sort_period`]); `orig[s]` is the original index of the
/// particle stored at `s`. Nothing outside the packer sees that order.
#[derive(Clone, Debug)]
pub struct Packer {
    scene: Scene,
    seed: u64,
    d_ref: Vec<f64>,
    l_ref: Vec<f64>,
    /// `d/l = 1/γ` per particle (0 for spheres): the torque arm `s/l` times `d`.
    d_over_l: Vec<f64>,
    species: Vec<u32>,
    /// Original index of each stored particle.
    orig: Vec<u32>,
    vfrac: f64,
    pos: Vec<Vector3<f64>>,
    axis: Vec<Vector3<f64>>,
    rho_out: f64,
    rho_in: f64,
    step: f64,
    halvings: u32,
    iteration: u64,
    phase: Phase,
    history: Vec<HistoryPoint>,
    // Derived state, rebuilt at will: never changes a result.
    size_scale: f64,
    diam: Vec<f64>,
    len: Vec<f64>,
    list: NeighbourList,
    /// The half list of small one-thread scenes (see [`HALF_LIST_MAX_N`]).
    half: crate::cells::PairList,
    dr: Vec<Vector3<f64>>,
    du: Vec<Vector3<f64>>,
    threads: usize,
    pool: Option<ThreadPool>,
    /// Overlapping rod pairs whose contact scale may set `ρ_in` (see `root.rs`).
    cands: Vec<Candidate>,
    /// The Verlet skin per diameter and per shaft length ([`SKIN`], [`SKIN_PER_LENGTH`]
    /// unless [`Packer::set_skin`] changed them).
    skin: (f64, f64),
    /// The adaptive factor on `skin.0` ([`SKIN_STEP`]), and the iteration of the last
    /// build; not part of the state.
    skin_factor: f64,
    built_at: Option<u64>,
    /// Whether the factor adapts (else it stays 1); for benchmarks.
    skin_adapts: bool,
    /// Re-sort the storage every this many iterations (0: never); the iteration of the
    /// last sort.
    sort_period: u64,
    sorted_at: Option<u64>,
    /// [`HALF_LIST_MAX_N`] unless [`Packer::set_half_list_limit`] changed it.
    half_max_n: usize,
}

/// Which effects a pair loop simulates (see [`Packer::loop_kind`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoopKind {
    /// Shaft distances (some particle has `γ > 0`).
    pub rods: bool,
    /// Per-pair diameters, eq. (6) (the diameters differ).
    pub polydisperse: bool,
    /// Torques and rotations (rods and `ε_r > 0`).
    pub rotation: bool,
}

impl Packer {
    /// A packer at iteration 0: centres uniform in the box, axes uniform on the sphere,
    /// all drawn from the portable stream of `seed` (centres first, then axes).
    pub fn new(scene: Scene, seed: u64) -> Packer {
        let mut rng = PortableRng::new(seed);
        let l = scene.box_len;
        let n = scene.n;
        let pos: Vec<_> = (0..n)
            .map(|_| Vector3::new(rng.uniform() * l, rng.uniform() * l, rng.uniform() * l))
            .map(|p| wrap_vec(p, l))
            .collect();
        let axis: Vec<_> = (0..n).map(|_| rng.unit_vector()).collect();
        Packer::assemble(scene, seed, pos, axis)
    }

    /// A packer that starts from a given configuration (centres anywhere: they are folded
    /// into the box; axes of any non-zero length: they are normalised).
    pub fn with_configuration(
        scene: Scene,
        centres: &[[f64; 3]],
        axes: &[[f64; 3]],
    ) -> Result<Packer, ConfigError> {
        let n = scene.n;
        if centres.len() != n {
            return Err(ConfigError::Count {
                what: "centres",
                found: centres.len(),
                expected: n,
            });
        }
        if axes.len() != n {
            return Err(ConfigError::Count {
                what: "axes",
                found: axes.len(),
                expected: n,
            });
        }
        let l = scene.box_len;
        let mut pos = Vec::with_capacity(n);
        let mut axis = Vec::with_capacity(n);
        for (index, (c, a)) in centres.iter().zip(axes).enumerate() {
            if c.iter().any(|x| !x.is_finite()) {
                return Err(ConfigError::NonFinite {
                    index,
                    what: "centre",
                });
            }
            if a.iter().any(|x| !x.is_finite()) {
                return Err(ConfigError::NonFinite {
                    index,
                    what: "axis",
                });
            }
            // Scale by the largest component first: the norm of huge axes must not overflow.
            let big = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let u = if big > 0.0 {
                Vector3::from(*a) / big
            } else {
                Vector3::zeros()
            };
            let norm = u.norm();
            if norm.is_nan() || norm <= 0.0 || !norm.is_finite() {
                return Err(ConfigError::ZeroAxis { index });
            }
            pos.push(wrap_vec(Vector3::from(*c), l));
            axis.push(u / norm);
        }
        Ok(Packer::assemble(scene, 0, pos, axis))
    }

    fn assemble(
        scene: Scene,
        seed: u64,
        pos: Vec<Vector3<f64>>,
        axis: Vec<Vector3<f64>>,
    ) -> Packer {
        let n = scene.n;
        let mut d_ref = Vec::with_capacity(n);
        let mut l_ref = Vec::with_capacity(n);
        let mut d_over_l = Vec::with_capacity(n);
        let mut species = Vec::with_capacity(n);
        let mut volume = 0.0;
        for (k, s) in scene.params.species.iter().enumerate() {
            for _ in 0..s.count {
                d_ref.push(s.diameter);
                l_ref.push(s.gamma * s.diameter);
                d_over_l.push(if s.gamma > 0.0 { 1.0 / s.gamma } else { 0.0 });
                species.push(k as u32);
            }
            volume += s.count as f64 * s.volume();
        }
        let l = scene.box_len;
        let vfrac = volume / (l * l * l);
        let step = 1.0 / (2.0 * scene.params.n_tau);
        Packer {
            scene,
            seed,
            d_ref,
            l_ref,
            d_over_l,
            species,
            orig: (0..n as u32).collect(),
            vfrac,
            pos,
            axis,
            rho_out: 1.0,
            rho_in: 0.0,
            step,
            halvings: 0,
            iteration: 0,
            phase: Phase::Contract,
            history: Vec::new(),
            size_scale: f64::NAN,
            diam: Vec::new(),
            len: Vec::new(),
            list: NeighbourList::new(),
            half: crate::cells::PairList::new(),
            dr: vec![Vector3::zeros(); n],
            du: Vec::new(),
            threads: 1,
            pool: None,
            cands: Vec::new(),
            skin: (SKIN, SKIN_PER_LENGTH),
            skin_factor: 1.0,
            built_at: None,
            skin_adapts: true,
            sort_period: DEFAULT_SORT_PERIOD,
            sorted_at: None,
            half_max_n: HALF_LIST_MAX_N,
        }
    }

    /// Threads used inside one iteration (default 1). Results are bit-identical for any
    /// number: it is not part of the state and never enters a snapshot.
    pub fn set_threads(&mut self, threads: usize) {
        let threads = threads.max(1);
        if threads != self.threads {
            self.threads = threads;
            self.pool = None;
        }
    }

    /// Sets the neighbour list's Verlet skin to `per_diameter · d_max + per_length ·
    /// l_max` at the current scale (largest diameter and shaft length; defaults 0.3 and
    /// 0.1). The list is exact for any skin ≥ 0, so this changes the speed and never a
    /// result; it is not part of the state. For tests and tuning.
    #[doc(hidden)]
    pub fn set_skin(&mut self, per_diameter: f64, per_length: f64) {
        assert!(per_diameter >= 0.0 && per_length >= 0.0, "skin must be ≥ 0");
        self.skin = (per_diameter, per_length);
        self.list = NeighbourList::new();
        self.half = crate::cells::PairList::new();
        self.skin_factor = 1.0;
        self.built_at = None;
    }

    /// Whether the diameter part of the skin adapts to how long lists last ([`SKIN_STEP`];
    /// default on). Changes the speed, never a result. For benchmarks.
    #[doc(hidden)]
    pub fn set_skin_adapts(&mut self, adapts: bool) {
        self.skin_adapts = adapts;
        self.skin_factor = 1.0;
    }

    /// Threads used inside one iteration.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Runs the iterations on this rayon pool (its threads, whatever
    /// [`Packer::set_threads`] said) instead of a pool of the packer's own: a caller that
    /// measures CPU time can then ask the pool's threads for theirs. Results are
    /// bit-identical on any pool.
    pub fn set_thread_pool(&mut self, pool: std::sync::Arc<rayon::ThreadPool>) {
        self.threads = pool.current_num_threads().max(1);
        self.pool = Some(ThreadPool(pool));
    }

    /// Re-sorts the particles' storage along a space-filling curve every `period`
    /// iterations (at the first neighbour-list rebuild after it; 0: never; default
    /// [`DEFAULT_SORT_PERIOD`]). Scenes of at most [`HALF_LIST_MAX_N`] particles on one
    /// thread are never sorted (see there). The storage order is not part of the state: results are
    /// bit-identical for any period, and everything handed out is in the original order.
    pub fn set_sort_period(&mut self, period: u64) {
        self.sort_period = period;
    }

    /// Scenes up to `n` particles on one thread use the half list in the original order
    /// (default [`HALF_LIST_MAX_N`]; 0: always the sorted storage and the full list).
    /// Changes the speed, never a result. For tests and benchmarks.
    #[doc(hidden)]
    pub fn set_half_list_limit(&mut self, n: usize) {
        self.half_max_n = n;
    }

    /// Heap bytes the packer holds, by part (a diagnostic: each buffer's capacity, its
    /// high-water mark; transient buffers of a re-sort or a list build are not counted).
    pub fn heap_bytes(&self) -> Vec<(&'static str, usize)> {
        use crate::memory::vec_bytes as bytes;
        let (half_pairs, half_ref) = self.half.heap_bytes();
        let mut v = vec![
            (
                "state (centres, axes, species, original index)",
                bytes(&self.pos) + bytes(&self.axis) + bytes(&self.species) + bytes(&self.orig),
            ),
            (
                "sizes (reference and current d, l, d/l)",
                bytes(&self.d_ref)
                    + bytes(&self.l_ref)
                    + bytes(&self.d_over_l)
                    + bytes(&self.diam)
                    + bytes(&self.len),
            ),
            ("moves (pushes, turns)", bytes(&self.dr) + bytes(&self.du)),
            ("history", bytes(&self.history)),
            ("half list pairs", half_pairs),
            ("half list reference", half_ref),
            ("rod-pair scratch (half list)", bytes(&self.cands)),
        ];
        v.extend(self.list.heap_bytes());
        v
    }

    /// Neighbour-list entries per particle (a diagnostic; each pair counts twice).
    pub fn list_entries_per_particle(&self) -> f64 {
        let e = self.list.entries().max(2 * self.half.pairs.len());
        e as f64 / self.pos.len().max(1) as f64
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The seed it was made with (0 for [`Packer::with_configuration`]).
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Density at a scale.
    fn eta(&self, rho: f64) -> f64 {
        rho * rho * rho * self.vfrac
    }

    /// Where the packer stands.
    pub fn progress(&self) -> Progress {
        let state = match &self.phase {
            Phase::Contract => RunState::Contracting,
            Phase::Grow { .. } => RunState::Growing,
            Phase::Done {
                converged: true, ..
            } => RunState::Converged,
            Phase::Done {
                converged: false, ..
            } => RunState::IterationLimit,
        };
        Progress {
            iteration: self.iteration,
            eta_nom: self.eta(self.rho_out),
            eta_act: self.eta(self.rho_in),
            state,
        }
    }

    /// Number of neighbour-list builds so far (a diagnostic; not part of the state).
    pub fn list_builds(&self) -> u64 {
        self.list.builds() + self.half.builds()
    }

    /// Current centres and axes (the contraction's state, overlapping at `ρ_out`), in
    /// the original order.
    pub fn configuration(&self) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
        (
            output::to_arrays(&self.pos, &self.orig),
            output::to_arrays(&self.axis, &self.orig),
        )
    }

    /// Runs at most `max_iterations` iterations (fewer when it finishes) and returns the
    /// progress. The kernel decides nothing about time: the caller chooses the budget.
    pub fn step(&mut self, max_iterations: u64) -> Progress {
        let rods = self.scene.has_rods;
        let poly = self.scene.polydisperse;
        let rot = self.scene.rotates();
        match (rods, poly, rot) {
            (false, false, _) => self.run::<false, false, false>(max_iterations),
            (false, true, _) => self.run::<false, true, false>(max_iterations),
            (true, false, false) => self.run::<true, false, false>(max_iterations),
            (true, true, false) => self.run::<true, true, false>(max_iterations),
            (true, false, true) => self.run::<true, false, true>(max_iterations),
            (true, true, true) => self.run::<true, true, true>(max_iterations),
        }
        self.progress()
    }

    /// The loop [`Packer::step`] picks for this scene: the least general one that
    /// simulates every effect the scene holds.
    pub fn loop_kind(&self) -> LoopKind {
        LoopKind {
            rods: self.scene.has_rods,
            polydisperse: self.scene.polydisperse,
            rotation: self.scene.rotates(),
        }
    }

    /// Like [`Packer::step`], but through a given loop, which must be at least as
    /// general as [`Packer::loop_kind`] (a benchmark of what each effect costs: spheres
    /// through the rod loop pay for shaft distances they do not need). A more general
    /// loop simulates the same physics; its results may differ from the specialised
    /// loop's in the last bits (the contact scale is computed another way).
    pub fn step_with_loop(&mut self, max_iterations: u64, kind: LoopKind) -> Option<Progress> {
        let need = self.loop_kind();
        if (need.rods && !kind.rods)
            || (need.polydisperse && !kind.polydisperse)
            || (need.rotation && !kind.rotation)
        {
            return None;
        }
        match (kind.rods, kind.polydisperse, kind.rotation) {
            (false, false, false) => self.run::<false, false, false>(max_iterations),
            (false, true, false) => self.run::<false, true, false>(max_iterations),
            (false, _, true) => return None,
            (true, false, false) => self.run::<true, false, false>(max_iterations),
            (true, true, false) => self.run::<true, true, false>(max_iterations),
            (true, false, true) => self.run::<true, false, true>(max_iterations),
            (true, true, true) => self.run::<true, true, true>(max_iterations),
        }
        Some(self.progress())
    }

    /// Steps until finished.
    pub fn run_to_end(&mut self) -> Progress {
        loop {
            let p = self.step(1 << 20);
            if p.state.is_finished() {
                return p;
            }
        }
    }
}
