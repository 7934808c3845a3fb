//! The force-biased packer: a state machine that can be stepped, snapshotted and resumed.

use nalgebra::Vector3;
use thiserror::Error;

use crate::cells::{Geometry, PairList};
use crate::distance::shaft_shaft;
use crate::order::nematic_order;
use crate::periodic::{minimum_image_inside, wrap_vec};
use crate::rng::{pair_direction, PortableRng};
use crate::scene::Scene;
use crate::snapshot::{Phase, Snapshot, SNAPSHOT_VERSION};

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

/// One point of the convergence history.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HistoryPoint {
    /// Iteration number.
    pub iteration: u64,
    /// Nominal density `η_nom` (outer scale).
    pub eta_nom: f64,
    /// Actual density `η_act` (inner scale, overlap-free).
    pub eta_act: f64,
}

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
#[derive(Clone, Debug)]
pub struct Packer {
    scene: Scene,
    seed: u64,
    d_ref: Vec<f64>,
    l_ref: Vec<f64>,
    /// `d/l = 1/γ` per particle (0 for spheres): the torque arm `s/l` times `d`.
    d_over_l: Vec<f64>,
    species: Vec<usize>,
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
    list: PairList,
    dr: Vec<Vector3<f64>>,
    du: Vec<Vector3<f64>>,
    threads: usize,
    pool: Option<ThreadPool>,
    pair_buf: PairBuf,
    /// Overlapping rod pairs whose contact scale may set `ρ_in` (see [`Packer::rho_in_of`]).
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
}

/// An overlapping rod pair: its squared shaft distance and contact diameter `σ` at
/// `ρ_out`, from which [`Packer::rho_in_of`] forms the bracket of its contact scale.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    dist2: f64,
    sigma: f64,
    /// `dist²/σ²`: orders the pairs by their contact-scale bound `lo = ρ √q` (up to
    /// rounding, which [`Packer::rho_in_of`] allows for).
    q: f64,
    i: u32,
    j: u32,
}

impl Candidate {
    /// The proven non-overlapping scale `lo = dist / σ_ref`, `σ_ref = σ/ρ`.
    #[inline]
    fn lo(&self, rho: f64) -> f64 {
        self.dist2.sqrt() / (self.sigma / rho)
    }

    /// A value [`Packer::contact_scale`] never goes below (it may step one part in 10¹²
    /// under `lo` when rounding puts `lo` itself inside the overlap).
    #[inline]
    fn floor(&self, rho: f64) -> f64 {
        self.lo(rho) * (1.0 - 1e-12)
    }
}

/// Flags of [`PairBuf::flags`].
const PAIR_HIT: u8 = 1;
const PAIR_TI: u8 = 2;
const PAIR_TJ: u8 = 4;

/// Per-pair contributions of the parallel pair loop.
#[derive(Clone, Debug, Default)]
struct PairBuf {
    flags: Vec<u8>,
    push: Vec<[Vector3<f64>; 2]>,
    turn: Vec<[Vector3<f64>; 2]>,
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

/// A rayon pool owned by one packer (threads inside one iteration).
#[derive(Clone)]
struct ThreadPool(std::sync::Arc<rayon::ThreadPool>);

impl ThreadPool {
    fn new(threads: usize) -> Self {
        // Building a pool fails only when the OS refuses threads; fall back to the
        // global pool's size rather than fail inside the loop.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap_or_else(|_| {
                rayon::ThreadPoolBuilder::new()
                    .build()
                    .expect("a rayon pool")
            });
        ThreadPool(std::sync::Arc::new(pool))
    }
}

impl std::fmt::Debug for ThreadPool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ThreadPool({})", self.0.current_num_threads())
    }
}

/// The per-iteration constants of the pair loop.
struct PairConsts {
    rho: f64,
    box_len: f64,
    eps: f64,
    eps_r: f64,
    d_mono: f64,
    d_mono2: f64,
    d1: f64,
}

impl PairConsts {
    fn new(p: &Packer) -> Self {
        let rho = p.rho_out;
        let d_mono = rho * p.scene.d_min;
        PairConsts {
            rho,
            box_len: p.scene.box_len,
            eps: p.scene.params.eps,
            eps_r: p.scene.params.eps_r,
            d_mono,
            d_mono2: d_mono * d_mono,
            d1: d_mono,
        }
    }
}

/// One overlapping pair's contribution: pushes on `i` and `j`, axis changes, and the
/// scale at which it just touches: exact for spheres; for rods ∞, with the pair's
/// bracket in `cand` (searched after the loop, see [`Packer::rho_in_of`]).
#[derive(Clone, Copy, Debug)]
struct PairOut {
    scale: f64,
    cand: Option<(f64, f64, f64)>,
    fi: Vector3<f64>,
    fj: Vector3<f64>,
    ti: Option<Vector3<f64>>,
    tj: Option<Vector3<f64>>,
}

impl PairOut {
    /// The pair's entry for the ρ_in search (rods only).
    #[inline(always)]
    fn candidate(&self, i: u32, j: u32) -> Option<Candidate> {
        self.cand.map(|(dist2, sigma, q)| Candidate {
            dist2,
            sigma,
            q,
            i,
            j,
        })
    }

    /// Adds this contribution of pair `(i, j)` to the pushes `dr` and axis changes `du`
    /// (the one-thread loops).
    #[inline(always)]
    fn add_to<const ROT: bool>(
        &self,
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
        i: usize,
        j: usize,
    ) {
        dr[i] += self.fi;
        dr[j] += self.fj;
        if ROT {
            if let Some(t) = self.ti {
                du[i] += t;
            }
            if let Some(t) = self.tj {
                du[j] += t;
            }
        }
    }

    /// Writes this contribution into slot `q` of the parallel loop's per-pair buffers.
    #[inline(always)]
    fn store(
        &self,
        q: usize,
        fl: &mut [u8],
        pu: &mut [[Vector3<f64>; 2]],
        tu: Option<&mut [[Vector3<f64>; 2]]>,
    ) {
        pu[q] = [self.fi, self.fj];
        let mut f = PAIR_HIT;
        if let Some(tu) = tu {
            if let Some(t) = self.ti {
                tu[q][0] = t;
                f |= PAIR_TI;
            }
            if let Some(t) = self.tj {
                tu[q][1] = t;
                f |= PAIR_TJ;
            }
        }
        fl[q] = f;
    }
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
                species.push(k);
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
            list: PairList::new(),
            dr: vec![Vector3::zeros(); n],
            du: Vec::new(),
            threads: 1,
            pool: None,
            pair_buf: PairBuf::default(),
            cands: Vec::new(),
            skin: (SKIN, SKIN_PER_LENGTH),
            skin_factor: 1.0,
            built_at: None,
            skin_adapts: true,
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
        self.list = PairList::new();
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
        self.list.builds()
    }

    /// Current centres and axes (the contraction's state, overlapping at `ρ_out`).
    pub fn configuration(&self) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
        (
            self.pos.iter().map(|p| [p.x, p.y, p.z]).collect(),
            self.axis.iter().map(|p| [p.x, p.y, p.z]).collect(),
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

    fn run<const RODS: bool, const POLY: bool, const ROT: bool>(&mut self, budget: u64) {
        let p = &self.scene.params;
        let (max_iter, stride) = (p.max_iter, p.history_stride);
        let growth = p.growth.clone();
        let grows = self.scene.grows();
        for _ in 0..budget {
            if matches!(self.phase, Phase::Done { .. }) {
                return;
            }
            if self.iteration >= max_iter {
                self.finish_at_limit();
                return;
            }
            // The contraction is done when no pair overlaps at ρ_out. A growth attempt
            // approaches its target only geometrically (the push vanishes with the
            // overlap), so it succeeds once the overlap-free scale has gained half the
            // attempted growth, and the state is accepted at that scale.
            let accept_at = match &self.phase {
                Phase::Grow { g, rho_acc, .. } => *rho_acc * (1.0 + 0.5 * *g),
                _ => self.rho_out,
            };
            let free = self.iterate::<RODS, POLY, ROT>(accept_at);
            if !free && self.iteration.is_multiple_of(stride) {
                self.push_history();
            }
            match &mut self.phase {
                Phase::Contract => {
                    if free {
                        self.push_history();
                        let rho = self.rho_out;
                        let it = self.iteration;
                        if grows {
                            self.phase = Phase::Grow {
                                g: growth.g0,
                                k: 0,
                                rho_acc: rho,
                                contraction_iterations: it,
                                rho_contraction: rho,
                                saved_pos: to_arrays(&self.pos),
                                saved_axis: to_arrays(&self.axis),
                            };
                            self.rho_out = rho * (1.0 + growth.g0);
                        } else {
                            self.phase = Phase::Done {
                                converged: true,
                                rho,
                                contraction_iterations: it,
                                rho_contraction: rho,
                            };
                        }
                    } else {
                        self.contract();
                    }
                }
                Phase::Grow {
                    g,
                    k,
                    rho_acc,
                    saved_pos,
                    saved_axis,
                    ..
                } => {
                    if free {
                        *rho_acc = self.rho_in;
                        *k = 0;
                        *saved_pos = to_arrays(&self.pos);
                        *saved_axis = to_arrays(&self.axis);
                        self.rho_out = *rho_acc * (1.0 + *g);
                    } else {
                        *k += 1;
                        if *k >= growth.max_iter {
                            self.pos = from_arrays(saved_pos);
                            self.axis = from_arrays(saved_axis);
                            *g *= 0.5;
                            *k = 0;
                            if *g < growth.tol {
                                self.end_growth();
                            } else {
                                self.rho_out = *rho_acc * (1.0 + *g);
                            }
                        }
                    }
                }
                Phase::Done { .. } => unreachable!("checked at the top of the loop"),
            }
        }
    }

    fn end_growth(&mut self) {
        if let Phase::Grow {
            rho_acc,
            contraction_iterations,
            rho_contraction,
            saved_pos,
            saved_axis,
            ..
        } = std::mem::replace(&mut self.phase, Phase::Contract)
        {
            self.pos = from_arrays(&saved_pos);
            self.axis = from_arrays(&saved_axis);
            self.rho_out = rho_acc;
            self.rho_in = rho_acc;
            self.push_history();
            self.phase = Phase::Done {
                converged: true,
                rho: rho_acc,
                contraction_iterations,
                rho_contraction,
            };
        }
    }

    fn finish_at_limit(&mut self) {
        match &self.phase {
            // The contraction converged: the last accepted growth state is a valid packing.
            Phase::Grow { .. } => self.end_growth(),
            _ => {
                self.push_history();
                let rho = self.rho_in;
                self.phase = Phase::Done {
                    converged: false,
                    rho,
                    contraction_iterations: self.iteration,
                    rho_contraction: rho,
                };
            }
        }
    }

    fn push_history(&mut self) {
        let h = HistoryPoint {
            iteration: self.iteration,
            eta_nom: self.eta(self.rho_out),
            eta_act: self.eta(self.rho_in),
        };
        if self.history.last() != Some(&h) {
            self.history.push(h);
        }
    }

    /// Bargieł's ratchet: halve the step as the gap passes each power of ten, then shrink.
    fn contract(&mut self) {
        let gap = self.eta(self.rho_out) - self.eta(self.rho_in);
        while (self.halvings as usize) < GAP_THRESHOLDS.len()
            && gap < GAP_THRESHOLDS[self.halvings as usize]
        {
            self.step *= 0.5;
            self.halvings += 1;
        }
        self.rho_out = (self.rho_out - self.step).max(self.rho_in);
    }

    fn update_sizes(&mut self) {
        if self.size_scale == self.rho_out {
            return;
        }
        let rho = self.rho_out;
        self.diam.clear();
        self.diam.extend(self.d_ref.iter().map(|d| rho * d));
        self.len.clear();
        self.len.extend(self.l_ref.iter().map(|l| rho * l));
        self.size_scale = rho;
    }

    /// One overlap-elimination iteration at `ρ_out`. Updates `ρ_in` of the current
    /// configuration; returns whether `ρ_in ≥ accept_at` (then nothing moves).
    fn iterate<const RODS: bool, const POLY: bool, const ROT: bool>(
        &mut self,
        accept_at: f64,
    ) -> bool {
        self.update_sizes();
        let l = self.scene.box_len;
        let rho = self.rho_out;
        {
            let g = Geometry {
                box_len: l,
                pos: &self.pos,
                axis: &self.axis,
                diam: &self.diam,
                len: &self.len,
            };
            let age = self.built_at.map(|b| self.iteration - b);
            let stale = self.skin_factor > 1.0 && age.is_some_and(|a| a >= SKIN_LONG);
            if stale || !self.list.is_valid(&g, rho, RODS) {
                // Spheres and short rods only ([`SKIN_ADAPT_MAX_GAMMA`]).
                let adapts = self.skin_adapts
                    && (!RODS || self.scene.l_max <= SKIN_ADAPT_MAX_GAMMA * self.scene.d_max);
                if let Some(age) = age.filter(|_| adapts) {
                    if age < SKIN_SHORT {
                        self.skin_factor = (self.skin_factor * SKIN_STEP).min(SKIN_FACTOR_MAX);
                    } else if age >= SKIN_LONG {
                        self.skin_factor = (self.skin_factor / SKIN_STEP).max(1.0);
                    }
                }
                self.built_at = Some(self.iteration);
                let skin = rho
                    * (self.skin_factor * self.skin.0 * self.scene.d_max
                        + self.skin.1 * self.scene.l_max);
                if self.threads > 1 {
                    let threads = self.threads;
                    let pool = std::sync::Arc::clone(
                        &self.pool.get_or_insert_with(|| ThreadPool::new(threads)).0,
                    );
                    let list = &mut self.list;
                    pool.install(|| list.build_with(&g, rho, skin, RODS, true));
                } else {
                    self.list.build(&g, rho, skin, RODS);
                }
            }
        }
        for v in self.dr.iter_mut() {
            *v = Vector3::zeros();
        }
        if ROT {
            self.du.resize(self.pos.len(), Vector3::zeros());
            for v in self.du.iter_mut() {
                *v = Vector3::zeros();
            }
        }
        let k = PairConsts::new(self);
        let (rho_min, any) = if self.threads > 1 {
            self.forces_parallel::<RODS, POLY, ROT>(&k)
        } else {
            // One thread: accumulate as the pairs come (sorted), the order the parallel
            // path reproduces particle by particle.
            let mut rho_min = rho;
            let mut any = false;
            let mut cands = std::mem::take(&mut self.cands);
            cands.clear();
            if RODS {
                let (r_min, a) = self.rod_pairs_batched::<POLY, ROT>(&k, &mut cands);
                rho_min = r_min;
                any = a;
            }
            if !RODS {
                for &(i, j) in &self.list.pairs {
                    let (i, j) = (i as usize, j as usize);
                    if let Some(o) = self.pair::<RODS, POLY, ROT>(&k, i, j) {
                        any = true;
                        rho_min = rho_min.min(o.scale);
                        o.add_to::<ROT>(&mut self.dr, &mut self.du, i, j);
                    }
                }
            }
            if RODS {
                rho_min = self.rho_in_of(&mut cands, rho_min);
            }
            self.cands = cands;
            (rho_min, any)
        };
        self.rho_in = rho_min;
        if !any || rho_min >= accept_at {
            return true;
        }
        for (p, d) in self.pos.iter_mut().zip(&self.dr) {
            *p = wrap_vec(*p + d, l);
        }
        if ROT {
            for (u, d) in self.axis.iter_mut().zip(&self.du) {
                if *d != Vector3::zeros() {
                    let v = *u + d;
                    let n = v.norm();
                    if n > 0.0 && n.is_finite() {
                        *u = v / n;
                    }
                }
            }
        }
        self.iteration += 1;
        false
    }

    /// The push, torques and contact scale (spheres) or contact-scale bracket (rods) of
    /// one pair, `None` when it does not overlap at `ρ_out`.
    #[inline(always)]
    fn pair<const RODS: bool, const POLY: bool, const ROT: bool>(
        &self,
        k: &PairConsts,
        i: usize,
        j: usize,
    ) -> Option<PairOut> {
        if RODS {
            return self.rod_pair::<POLY, ROT>(k, i, j);
        }
        let rho = k.rho;
        let r = minimum_image_inside(self.pos[j] - self.pos[i], k.box_len);
        let (sigma, sigma2) = if POLY {
            let s = 0.5 * (self.diam[i] + self.diam[j]);
            (s, s * s)
        } else {
            (k.d_mono, k.d_mono2)
        };
        let dist2 = r.norm_squared();
        if dist2 >= sigma2 {
            return None;
        }
        let dir = if dist2 > 1e-24 * sigma2 {
            r / dist2.sqrt()
        } else {
            pair_direction(i, j)
        };
        let scale = rho * dist2.sqrt() / sigma;
        let overlap = 1.0 - dist2 / sigma2;
        let (pi, pj) = if POLY {
            let (di, dj) = (self.diam[i], self.diam[j]);
            (k.d1 * (dj / di) * overlap, k.d1 * (di / dj) * overlap)
        } else {
            (k.d_mono * overlap, k.d_mono * overlap)
        };
        Some(PairOut {
            scale,
            cand: None,
            fi: -(dir * (k.eps * pi)),
            fj: dir * (k.eps * pj),
            ti: None,
            tj: None,
        })
    }

    /// The one-thread rod pair loop in two passes over batches of listed pairs: first
    /// every pair's shaft distance (independent work with no unpredictable branch, so
    /// the CPU overlaps several pairs), kept when it overlaps; then the pushes of the
    /// kept pairs, added in list order. Same values and order as [`Packer::rod_pair`]
    /// pair by pair. Returns (the minimum scale so far, whether any pair overlaps) and
    /// fills `cands`.
    fn rod_pairs_batched<const POLY: bool, const ROT: bool>(
        &mut self,
        k: &PairConsts,
        cands: &mut Vec<Candidate>,
    ) -> (f64, bool) {
        const B: usize = 64;
        let mut any = false;
        let zero = crate::distance::Contact {
            dist2: 0.0,
            s: 0.0,
            t: 0.0,
            delta: Vector3::zeros(),
        };
        let mut hit = [(0u32, 0u32, zero, 0.0f64, 0.0f64); B];
        let pairs = std::mem::take(&mut self.list.pairs);
        for chunk in pairs.chunks(B) {
            let mut m = 0;
            for &(i, j) in chunk {
                let (c, sigma, sigma2) = self.rod_contact::<POLY>(k, i as usize, j as usize);
                hit[m] = (i, j, c, sigma, sigma2);
                // A NaN distance is kept, as the one-pair path keeps it, so that
                // it shows as NaN downstream instead of vanishing.
                m += ((c.dist2 < sigma2) | c.dist2.is_nan()) as usize;
            }
            any |= m > 0;
            for &(i, j, c, sigma, sigma2) in &hit[..m] {
                let (iu, ju) = (i as usize, j as usize);
                let o = self.rod_push::<POLY, ROT>(k, iu, ju, &c, sigma, sigma2);
                cands.extend(o.candidate(i, j));
                o.add_to::<ROT>(&mut self.dr, &mut self.du, iu, ju);
            }
        }
        self.list.pairs = pairs;
        (k.rho, any)
    }

    /// The shaft contact of a listed rod pair and its contact diameter `σ`, `σ²`.
    #[inline(always)]
    fn rod_contact<const POLY: bool>(
        &self,
        k: &PairConsts,
        i: usize,
        j: usize,
    ) -> (crate::distance::Contact, f64, f64) {
        let r = minimum_image_inside(self.pos[j] - self.pos[i], k.box_len);
        let (sigma, sigma2) = if POLY {
            let s = 0.5 * (self.diam[i] + self.diam[j]);
            (s, s * s)
        } else {
            (k.d_mono, k.d_mono2)
        };
        let c = shaft_shaft(
            r,
            self.axis[i],
            0.5 * self.len[i],
            self.axis[j],
            0.5 * self.len[j],
        );
        (c, sigma, sigma2)
    }

    /// [`Packer::pair`] for rods. Written for a short chain of dependent operations (the
    /// loop is latency-bound): one reciprocal square root for the direction, torques
    /// from the unnormalised contact vector (the same vector as from the unit direction),
    /// the torque arm as `s · (d/l)` with `d/l` per particle, and the contact-scale
    /// bracket left to [`Packer::rho_in_of`].
    #[inline(always)]
    fn rod_pair<const POLY: bool, const ROT: bool>(
        &self,
        k: &PairConsts,
        i: usize,
        j: usize,
    ) -> Option<PairOut> {
        let (c, sigma, sigma2) = self.rod_contact::<POLY>(k, i, j);
        if c.dist2 >= sigma2 {
            return None;
        }
        Some(self.rod_push::<POLY, ROT>(k, i, j, &c, sigma, sigma2))
    }

    /// The push and torques of an overlapping rod pair from its contact `c`
    /// ([`Packer::rod_pair`] after the overlap test).
    #[inline(always)]
    fn rod_push<const POLY: bool, const ROT: bool>(
        &self,
        k: &PairConsts,
        i: usize,
        j: usize,
        c: &crate::distance::Contact,
        sigma: f64,
        sigma2: f64,
    ) -> PairOut {
        let (li, lj) = (self.len[i], self.len[j]);
        let (ui, uj) = (self.axis[i], self.axis[j]);
        let q = c.dist2 / sigma2;
        let overlap = 1.0 - q;
        let n2 = c.delta.norm_squared();
        // `base` points along the push; `base2` is its squared length.
        let (dir, base, base2) = if n2 > 1e-24 * sigma2 {
            (c.delta * (1.0 / n2.sqrt()), c.delta, n2)
        } else {
            let w = ui.cross(&uj);
            let w2 = w.norm_squared();
            let d = if w2 > 1e-20 {
                w / w2.sqrt()
            } else {
                pair_direction(i, j)
            };
            (d, d, 1.0)
        };
        let (pi, pj) = if POLY {
            let (di, dj) = (self.diam[i], self.diam[j]);
            (k.d1 * (dj / di) * overlap, k.d1 * (di / dj) * overlap)
        } else {
            (k.d_mono * overlap, k.d_mono * overlap)
        };
        let mut out = PairOut {
            scale: f64::INFINITY,
            cand: Some((c.dist2, sigma, q)),
            fi: -(dir * (k.eps * pi)),
            fj: dir * (k.eps * pj),
            ti: None,
            tj: None,
        };
        if ROT {
            // The push on i is along −base; its part normal to u_i turns i by eq. (12).
            let tiny = 1e-24 * base2;
            if li > 0.0 {
                let nr = base - ui * base.dot(&ui);
                let nr2 = nr.norm_squared();
                if nr2 > tiny {
                    let m = k.eps_r * overlap * c.s * self.d_over_l[i];
                    out.ti = Some(nr * (-m / nr2.sqrt()));
                }
            }
            if lj > 0.0 {
                let nr = base - uj * base.dot(&uj);
                let nr2 = nr.norm_squared();
                if nr2 > tiny {
                    let m = k.eps_r * overlap * c.t * self.d_over_l[j];
                    out.tj = Some(nr * (m / nr2.sqrt()));
                }
            }
        }
        out
    }

    /// The pair loop on several threads (rayon), bit-identical to one thread: every
    /// pair's contribution is computed in parallel, then each particle sums its own in
    /// the order the sequential loop adds them (pairs `(i, k)` by `i`, then `(k, j)` by
    /// `j`: the lexicographic order of the sorted list).
    fn forces_parallel<const RODS: bool, const POLY: bool, const ROT: bool>(
        &mut self,
        k: &PairConsts,
    ) -> (f64, bool) {
        use rayon::prelude::*;
        const CHUNK: usize = 2048;
        let threads = self.threads;
        let pool =
            std::sync::Arc::clone(&self.pool.get_or_insert_with(|| ThreadPool::new(threads)).0);
        self.list.ensure_transpose(self.pos.len());
        let npairs = self.list.pairs.len();
        // Compact per-pair buffers, overwritten every iteration where they matter: the
        // flags always, the vectors when flagged (no clearing pass).
        let mut buf = std::mem::take(&mut self.pair_buf);
        buf.flags.resize(npairs, 0);
        buf.push.resize(npairs, [Vector3::zeros(); 2]);
        if ROT {
            buf.turn.resize(npairs, [Vector3::zeros(); 2]);
        }
        let this = &*self;
        let rho = k.rho;
        let fill = |fl: &mut [u8],
                    pu: &mut [[Vector3<f64>; 2]],
                    mut tu: Option<&mut [[Vector3<f64>; 2]]>,
                    pa: &[(u32, u32)]| {
            let mut m = rho;
            let mut any = false;
            let mut cands = Vec::new();
            if RODS {
                // The two passes of `rod_pairs_batched`, into the per-pair buffers.
                const B: usize = 64;
                let zero = crate::distance::Contact {
                    dist2: 0.0,
                    s: 0.0,
                    t: 0.0,
                    delta: Vector3::zeros(),
                };
                let mut hit = [(0usize, zero, 0.0f64, 0.0f64); B];
                for (b, chunk) in pa.chunks(B).enumerate() {
                    let mut n_hit = 0;
                    for (o, &(i, j)) in chunk.iter().enumerate() {
                        let q = b * B + o;
                        fl[q] = 0;
                        let (c, sigma, sigma2) =
                            this.rod_contact::<POLY>(k, i as usize, j as usize);
                        hit[n_hit] = (q, c, sigma, sigma2);
                        n_hit += ((c.dist2 < sigma2) | c.dist2.is_nan()) as usize;
                    }
                    any |= n_hit > 0;
                    for &(q, c, sigma, sigma2) in &hit[..n_hit] {
                        let (i, j) = pa[q];
                        let o = this
                            .rod_push::<POLY, ROT>(k, i as usize, j as usize, &c, sigma, sigma2);
                        cands.extend(o.candidate(i, j));
                        o.store(q, fl, pu, tu.as_deref_mut());
                    }
                }
                return (m, any, cands);
            }
            for (q, &(i, j)) in pa.iter().enumerate() {
                match this.pair::<RODS, POLY, ROT>(k, i as usize, j as usize) {
                    None => fl[q] = 0,
                    Some(o) => {
                        any = true;
                        m = m.min(o.scale);
                        o.store(q, fl, pu, tu.as_deref_mut());
                    }
                }
            }
            (m, any, cands)
        };
        let (rho_min, any, mut cands) = {
            let PairBuf { flags, push, turn } = &mut buf;
            let pairs = &this.list.pairs;
            pool.install(|| {
                let reduce = |mut a: (f64, bool, Vec<Candidate>),
                              b: (f64, bool, Vec<Candidate>)| {
                    a.2.extend_from_slice(&b.2);
                    (a.0.min(b.0), a.1 || b.1, a.2)
                };
                if ROT {
                    flags
                        .par_chunks_mut(CHUNK)
                        .zip(push.par_chunks_mut(CHUNK))
                        .zip(turn.par_chunks_mut(CHUNK))
                        .zip(pairs.par_chunks(CHUNK))
                        .map(|(((fl, pu), tu), pa)| fill(fl, pu, Some(tu), pa))
                        .reduce(|| (rho, false, Vec::new()), reduce)
                } else {
                    flags
                        .par_chunks_mut(CHUNK)
                        .zip(push.par_chunks_mut(CHUNK))
                        .zip(pairs.par_chunks(CHUNK))
                        .map(|((fl, pu), pa)| fill(fl, pu, None, pa))
                        .reduce(|| (rho, false, Vec::new()), reduce)
                }
            })
        };
        let list = &self.list;
        let b = &buf;
        let dr = &mut self.dr;
        let du = &mut self.du;
        pool.install(|| {
            dr.par_iter_mut().enumerate().for_each(|(p, dr)| {
                for &q in list.as_second(p) {
                    if b.flags[q as usize] & PAIR_HIT != 0 {
                        *dr += b.push[q as usize][1];
                    }
                }
                for q in list.first_range(p) {
                    if b.flags[q] & PAIR_HIT != 0 {
                        *dr += b.push[q][0];
                    }
                }
            });
            if ROT {
                du.par_iter_mut().enumerate().for_each(|(p, du)| {
                    for &q in list.as_second(p) {
                        if b.flags[q as usize] & PAIR_TJ != 0 {
                            *du += b.turn[q as usize][1];
                        }
                    }
                    for q in list.first_range(p) {
                        if b.flags[q] & PAIR_TI != 0 {
                            *du += b.turn[q][0];
                        }
                    }
                });
            }
        });
        self.pair_buf = buf;
        let rho_min = if RODS {
            self.rho_in_of(&mut cands, rho_min)
        } else {
            rho_min
        };
        (rho_min, any)
    }

    /// `ρ_in`: the smallest contact scale over the overlapping rod pairs `cands` and
    /// `best` (the minimum found so far). Each pair's scale is the root on its own
    /// bracket, a function of the pair alone, and no pair can go below its
    /// [`Candidate::floor`]; so searching only the pairs whose floor is under the
    /// running minimum, nearest pair first, gives exactly the minimum over all pairs,
    /// whatever order they came in. Usually one or a few roots are searched per
    /// iteration instead of one per overlapping pair.
    fn rho_in_of(&self, cands: &mut Vec<Candidate>, mut best: f64) -> f64 {
        let rho = self.rho_out;
        let Some(first) = (0..cands.len()).min_by(|&a, &b| cands[a].q.total_cmp(&cands[b].q))
        else {
            return best;
        };
        let c = cands.swap_remove(first);
        if c.floor(rho) < best {
            best = best.min(self.root_of(&c));
        }
        // lo = ρ√q up to a few ulps: a pair with q above this cannot have its floor
        // under `best` (the margin is far above rounding); the rest are checked exactly.
        let x = best / rho;
        let q_max = x * x * (1.0 + 1e-9);
        cands.retain(|c| c.q <= q_max && c.floor(rho) < best);
        cands.sort_unstable_by(|a, b| a.q.total_cmp(&b.q));
        for c in cands.iter() {
            if c.floor(rho) < best {
                best = best.min(self.root_of(c));
            }
        }
        best
    }

    /// The contact scale of one candidate pair (see [`Packer::contact_scale`]).
    fn root_of(&self, c: &Candidate) -> f64 {
        let (i, j) = (c.i as usize, c.j as usize);
        let rho = self.rho_out;
        let r = minimum_image_inside(self.pos[j] - self.pos[i], self.scene.box_len);
        let dist = c.dist2.sqrt();
        self.contact_scale(r, i, j, c.sigma / rho, c.lo(rho), rho, dist - c.sigma)
    }

    /// `dist(shafts at s) − s σ_ref` for the pair: ≥ 0 when it does not overlap at `s`.
    #[inline]
    fn apart_at(&self, r: Vector3<f64>, i: usize, j: usize, sref: f64, s: f64) -> f64 {
        let c = shaft_shaft(
            r,
            self.axis[i],
            0.5 * s * self.l_ref[i],
            self.axis[j],
            0.5 * s * self.l_ref[j],
        );
        c.dist2.sqrt() - s * sref
    }

    /// The scale `s* ∈ [lo, hi]` at which the pair `(i, j)` just touches: the root of
    /// `h(s) = dist(shafts at s) − s σ_ref`, one sign change (see `fb-algorithm.md`).
    /// `lo = dist(hi)/σ_ref` is a proven non-overlapping scale. Returns the
    /// non-overlapping end of the final bracket. Depends on the pair only, never on the
    /// order pairs are visited.
    #[allow(clippy::too_many_arguments)]
    fn contact_scale(
        &self,
        r: Vector3<f64>,
        i: usize,
        j: usize,
        sref: f64,
        lo: f64,
        hi: f64,
        h_hi: f64,
    ) -> f64 {
        let h = |s: f64| self.apart_at(r, i, j, sref, s);
        let (mut a, mut b) = (lo, hi);
        let (mut fa, mut fb) = (h(lo), h_hi);
        if fa < 0.0 {
            // Rounding at the proven bound: step just below it.
            a = lo * (1.0 - 1e-12);
            fa = h(a).max(0.0);
        }
        let mut side = 0i8;
        for _ in 0..60 {
            if b - a <= 1e-13 * b {
                break;
            }
            // Illinois regula falsi, safeguarded into the bracket.
            let mut m = b - fb * (b - a) / (fb - fa);
            if !(m > a && m < b) {
                m = 0.5 * (a + b);
            }
            let fm = h(m);
            if fm >= 0.0 {
                a = m;
                fa = fm;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                b = m;
                fb = fm;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        a
    }

    /// The finished packing if the run has packed by the contraction rule
    /// ([`crate::domain::check_contracted`]): `None` while running or after the iteration
    /// limit, `Some(Err)` when the run converged without packing anything. What `fbpack
    /// pack` and study jobs report.
    pub fn packed(&self) -> Option<Result<Packing, crate::NotPacked>> {
        let packing = self.packing()?;
        Some(crate::domain::check_packing(&packing, self.scene.params.eta0).map(|()| packing))
    }

    /// The finished packing (`None` until the packer has converged), whether or not it
    /// passes the contraction rule: see [`Packer::packed`].
    pub fn packing(&self) -> Option<Packing> {
        let Phase::Done {
            converged: true,
            rho,
            contraction_iterations,
            rho_contraction,
        } = self.phase
        else {
            return None;
        };
        let l = self.scene.box_len;
        let particles: Vec<Particle> = (0..self.pos.len())
            .map(|i| {
                let p = wrap_vec(self.pos[i], l);
                Particle {
                    center: [p.x, p.y, p.z],
                    axis: [self.axis[i].x, self.axis[i].y, self.axis[i].z],
                    diameter: rho * self.d_ref[i],
                    length: rho * self.l_ref[i],
                    species: self.species[i],
                }
            })
            .collect();
        let phi = packing_fraction(&particles, l);
        let rods: Vec<[f64; 3]> = particles
            .iter()
            .filter(|p| p.length > 0.0)
            .map(|p| p.axis)
            .collect();
        Some(Packing {
            box_len: l,
            phi,
            nematic_s: if rods.is_empty() {
                None
            } else {
                Some(nematic_order(&rods))
            },
            iterations: self.iteration,
            contraction_iterations,
            phi_contraction: if rho_contraction == rho {
                phi
            } else {
                self.eta(rho_contraction)
            },
            particles,
            history: self.history.clone(),
        })
    }

    /// The whole state as plain data.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            version: SNAPSHOT_VERSION,
            seed: self.seed,
            iteration: self.iteration,
            rho_out: self.rho_out,
            rho_in: self.rho_in,
            step: self.step,
            halvings: self.halvings,
            phase: self.phase.clone(),
            positions: to_arrays(&self.pos),
            axes: to_arrays(&self.axis),
            history: self.history.clone(),
        }
    }

    /// A packer that continues exactly where the snapshot was taken.
    pub fn from_snapshot(scene: Scene, snap: &Snapshot) -> Result<Packer, SnapshotError> {
        if snap.version != SNAPSHOT_VERSION {
            return Err(SnapshotError::Version {
                found: snap.version,
                expected: SNAPSHOT_VERSION,
            });
        }
        let n = scene.n;
        if snap.positions.len() != n || snap.axes.len() != n {
            return Err(SnapshotError::Count {
                found: snap.positions.len(),
                expected: n,
            });
        }
        let finite = |x: &[[f64; 3]]| x.iter().all(|p| p.iter().all(|c| c.is_finite()));
        if !finite(&snap.positions) || !finite(&snap.axes) {
            return Err(SnapshotError::Corrupt("positions/axes"));
        }
        if !(snap.rho_out.is_finite()
            && snap.rho_out > 0.0
            && snap.rho_in.is_finite()
            && snap.step.is_finite())
        {
            return Err(SnapshotError::Corrupt("rho_out/rho_in/step"));
        }
        if let Phase::Grow {
            saved_pos,
            saved_axis,
            ..
        } = &snap.phase
        {
            if saved_pos.len() != n || saved_axis.len() != n {
                return Err(SnapshotError::Corrupt("phase.saved"));
            }
        }
        let mut p = Packer::assemble(
            scene,
            snap.seed,
            from_arrays(&snap.positions),
            from_arrays(&snap.axes),
        );
        p.iteration = snap.iteration;
        p.rho_out = snap.rho_out;
        p.rho_in = snap.rho_in;
        p.step = snap.step;
        p.halvings = snap.halvings;
        p.phase = snap.phase.clone();
        p.history = snap.history.clone();
        Ok(p)
    }
}

/// `φ = Σ (π D³/6 + π D² L/4) / L_box³` over the particles.
pub fn packing_fraction(particles: &[Particle], box_len: f64) -> f64 {
    let v: f64 = particles
        .iter()
        .map(|p| {
            std::f64::consts::PI * p.diameter * p.diameter * (p.diameter / 6.0 + p.length / 4.0)
        })
        .sum();
    v / (box_len * box_len * box_len)
}

fn to_arrays(v: &[Vector3<f64>]) -> Vec<[f64; 3]> {
    v.iter().map(|p| [p.x, p.y, p.z]).collect()
}

fn from_arrays(v: &[[f64; 3]]) -> Vec<Vector3<f64>> {
    v.iter().map(|p| Vector3::from(*p)).collect()
}
