//! The shape families of the loop: what the force-biased iteration needs of a particle
//! shape, as a trait whose implementations are compiled into loops of their own (a
//! sphere scene runs code with no shape dispatch in it).
//!
//! A family provides the pair work over the neighbour list's chunks and over the half
//! list (the push, the torques, and the smallest contact scale, `ρ_in`), and says what
//! the list must track: shafts sampled along their axes (rods), or bounding spheres that
//! turn freely inside their cell (spheres, ellipsoids). Adding a shape is a module with
//! an implementation of [`Family`] and its arm in [`crate::fb::Packer::step`].

use nalgebra::Vector3;

use super::list::Chunk;
use super::pair::PairView;
use super::root::Candidate;

/// A shape family of the loop.
pub(super) trait Family {
    /// Whether the list samples shafts and expires when an axis turns (rods); otherwise
    /// it holds every pair whose bounding spheres come within the skin.
    const SHAFTS: bool;
    /// Whether particles carry orientation quaternions and shape matrices (ellipsoids).
    const QUATERNIONS: bool;

    /// The pushes (into `dr`) and turns (into `du`, when `ROT`) of the particles of one
    /// chunk of the full list, with the chunk's `rho_min` and `any`.
    fn chunk<const POLY: bool, const ROT: bool>(
        v: &PairView,
        ch: &mut Chunk,
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
    );

    /// The half list's pass (`dr`, `du` zeroed before): (the smallest contact scale or
    /// `ρ_out`, whether any pair overlaps). `cands` is the rods' scratch.
    fn half<const POLY: bool, const ROT: bool>(
        v: &PairView,
        pairs: &[(u32, u32)],
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
        cands: &mut Vec<Candidate>,
    ) -> (f64, bool);
}

/// Spheres (one diameter or many): centre distances.
pub(super) struct Spheres;

/// Spherocylinders (and spheres among them): shaft distances, the exact `ρ_in` search.
pub(super) struct Rods;

/// Ellipsoids (and spheres among them): Perram–Wertheim contact, quaternion turns.
pub(super) struct Ellipsoids;
