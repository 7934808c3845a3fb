//! Snapshots: the packer's whole state as plain data (numbers and arrays).
//!
//! A snapshot taken at any iteration and restored with [`crate::Packer::from_snapshot`]
//! continues to the bit-identical result of the uninterrupted run: everything that
//! influences a result is in here, and what is not (the neighbour list, scratch buffers)
//! never changes a result. How to encode it is the caller's business; with the `serde`
//! feature it derives `Serialize`/`Deserialize` (use a format that keeps every f64 bit).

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

/// The snapshot layout version.
pub const SNAPSHOT_VERSION: u32 = 1;

/// The phase of a packer.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Phase {
    /// The contraction.
    Contract,
    /// The growth phase.
    Grow {
        /// Current growth factor.
        g: f64,
        /// Iterations spent on the current attempt.
        k: u64,
        /// Last accepted (overlap-free) scale.
        rho_acc: f64,
        /// Iterations the contraction took.
        contraction_iterations: u64,
        /// Scale at the end of the contraction.
        rho_contraction: f64,
        /// Centres of the last accepted state.
        saved_pos: Vec<[f64; 3]>,
        /// Axes of the last accepted state.
        saved_axis: Vec<[f64; 3]>,
        /// Ellipsoids' orientations of the last accepted state (empty otherwise).
        #[cfg_attr(feature = "serde", serde(skip))]
        saved_quat: Vec<[f64; 4]>,
    },
    /// Finished.
    Done {
        /// Whether an overlap-free packing was reached.
        converged: bool,
        /// Final (inner) scale.
        rho: f64,
        /// Iterations the contraction took.
        contraction_iterations: u64,
        /// Scale at the end of the contraction.
        rho_contraction: f64,
    },
}

/// The state of a packer.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Snapshot {
    /// Layout version ([`SNAPSHOT_VERSION`]).
    pub version: u32,
    /// The seed of the initial configuration.
    pub seed: u64,
    /// Iterations done.
    pub iteration: u64,
    /// Outer scale.
    pub rho_out: f64,
    /// Inner scale of the current configuration.
    pub rho_in: f64,
    /// Current contraction step `Δ`.
    pub step: f64,
    /// Halvings of the step so far.
    pub halvings: u32,
    /// Phase.
    pub phase: Phase,
    /// Centres.
    pub positions: Vec<[f64; 3]>,
    /// Axes.
    pub axes: Vec<[f64; 3]>,
    /// Ellipsoids' orientations, unit quaternions `[w, x, y, z]` (empty otherwise). Left
    /// out of the serde form, as the growth phase's saved ones are (the form of spheres'
    /// and rods' snapshots stays that of the stored checkpoints): a store appends them.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub orientations: Vec<[f64; 4]>,
    /// History so far.
    pub history: Vec<HistoryPoint>,
}

impl Snapshot {
    /// Whether two snapshots are equal bit for bit (`==` would call `-0.0 == 0.0` equal
    /// and NaN unequal to itself).
    pub fn bit_identical(&self, other: &Snapshot) -> bool {
        fn bits(v: &[[f64; 3]]) -> Vec<u64> {
            v.iter()
                .flat_map(|p| p.iter().map(|x| x.to_bits()))
                .collect()
        }
        self.version == other.version
            && self.seed == other.seed
            && self.iteration == other.iteration
            && self.rho_out.to_bits() == other.rho_out.to_bits()
            && self.rho_in.to_bits() == other.rho_in.to_bits()
            && self.step.to_bits() == other.step.to_bits()
            && self.halvings == other.halvings
            && format!("{:?}", self.phase) == format!("{:?}", other.phase)
            && bits(&self.positions) == bits(&other.positions)
            && bits(&self.axes) == bits(&other.axes)
            && self.orientations.len() == other.orientations.len()
            && self
                .orientations
                .iter()
                .zip(&other.orientations)
                .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits))
            && self.history.len() == other.history.len()
            && self.history.iter().zip(&other.history).all(|(a, b)| {
                a.iteration == b.iteration
                    && a.eta_nom.to_bits() == b.eta_nom.to_bits()
                    && a.eta_act.to_bits() == b.eta_act.to_bits()
            })
    }
}
