//! Independent checks of a finished packing.

use nalgebra::Vector3;

use crate::cells::{Geometry, PairList};
use crate::distance::shaft_shaft;
use crate::fb::Packing;
use crate::periodic::minimum_image;
use crate::shape::ellipsoid::particle_shape_matrix;

/// A pair closer than the sum of its radii.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlap {
    /// First particle.
    pub i: usize,
    /// Second particle.
    pub j: usize,
    /// Shaft–shaft distance.
    pub distance: f64,
    /// Contact distance `(d_i + d_j)/2`.
    pub contact: f64,
}

impl std::fmt::Display for Overlap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "particles {} and {} overlap: shaft distance {:.12e} < contact {:.12e} (relative {:.3e})",
            self.i,
            self.j,
            self.distance,
            self.contact,
            1.0 - self.distance / self.contact
        )
    }
}

fn pair_overlap(p: &Packing, i: usize, j: usize, rel_tol: f64) -> Option<Overlap> {
    let (a, b) = (&p.particles[i], &p.particles[j]);
    let r = minimum_image(Vector3::from(b.center) - Vector3::from(a.center), p.box_len);
    if a.semi_axes.is_some() || b.semi_axes.is_some() {
        return ellipsoid_overlap(a, b, r, i, j, rel_tol);
    }
    let c = shaft_shaft(
        r,
        Vector3::from(a.axis),
        0.5 * a.length,
        Vector3::from(b.axis),
        0.5 * b.length,
    );
    let contact = 0.5 * (a.diameter + b.diameter);
    let distance = c.dist2.sqrt();
    if distance < contact * (1.0 - rel_tol) || !distance.is_finite() {
        Some(Overlap {
            i,
            j,
            distance,
            contact,
        })
    } else {
        None
    }
}

/// Ellipsoids (and spheres among them): overlapping when the independent contact scale
/// ([`crate::shape::oracle::touch_scale`]) is below 1; reported as distance `scale · D`
/// against contact `D`, `D` the mean bounding diameter.
fn ellipsoid_overlap(
    a: &crate::fb::Particle,
    b: &crate::fb::Particle,
    r: Vector3<f64>,
    i: usize,
    j: usize,
    rel_tol: f64,
) -> Option<Overlap> {
    let contact = 0.5 * (a.diameter + b.diameter);
    if r.norm_squared() >= contact * contact {
        return None;
    }
    let s =
        crate::shape::oracle::touch_scale(r, &particle_shape_matrix(a), &particle_shape_matrix(b));
    if s < 1.0 - rel_tol || !s.is_finite() {
        Some(Overlap {
            i,
            j,
            distance: s * contact,
            contact,
        })
    } else {
        None
    }
}

/// The first overlapping pair over all `N(N−1)/2` pairs (O(N²); independent of the
/// neighbour search), or `None`.
pub fn find_overlap_brute_force(p: &Packing, rel_tol: f64) -> Option<Overlap> {
    let n = p.particles.len();
    (0..n).find_map(|i| (i + 1..n).find_map(|j| pair_overlap(p, i, j, rel_tol)))
}

/// The first overlapping pair among the pairs of a fresh neighbour list (O(N)), or `None`.
pub fn find_overlap(p: &Packing, rel_tol: f64) -> Option<Overlap> {
    let pos: Vec<Vector3<f64>> = p
        .particles
        .iter()
        .map(|q| Vector3::from(q.center))
        .collect();
    let axis: Vec<Vector3<f64>> = p.particles.iter().map(|q| Vector3::from(q.axis)).collect();
    let diam: Vec<f64> = p.particles.iter().map(|q| q.diameter).collect();
    let len: Vec<f64> = p.particles.iter().map(|q| q.length).collect();
    let rods = len.iter().any(|&l| l > 0.0);
    let g = Geometry {
        box_len: p.box_len,
        pos: &pos,
        axis: &axis,
        diam: &diam,
        len: &len,
    };
    let mut list = PairList::new();
    let d_max = diam.iter().cloned().fold(0.0, f64::max);
    list.build(&g, 1.0, 0.01 * d_max, rods);
    list.pairs
        .iter()
        .find_map(|&(i, j)| pair_overlap(p, i as usize, j as usize, rel_tol))
}

/// Why a finished packing is not sound.
#[derive(Clone, Debug, PartialEq)]
pub enum Unsound {
    /// A number in it is not finite.
    NonFinite,
    /// A pair of a fresh neighbour list overlaps ([`find_overlap`]).
    Overlap(Overlap),
    /// A pair overlaps in the check over all pairs ([`find_overlap_brute_force`]).
    OverlapAllPairs(Overlap),
}

impl std::fmt::Display for Unsound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unsound::NonFinite => f.write_str("the final packing holds a non-finite number"),
            Unsound::Overlap(o) => write!(f, "the final packing has an overlap: {o}"),
            Unsound::OverlapAllPairs(o) => {
                write!(f, "the final packing has an overlap (all-pairs check): {o}")
            }
        }
    }
}

/// The guard every finished packing passes before it counts (a study job's, `fbpack
/// pack`'s): all numbers finite, then no overlap (relative tolerance 10⁻⁹) among the pairs
/// of a fresh neighbour list, then, with `all_pairs`, none over all `N(N−1)/2` pairs.
pub fn verify(p: &Packing, all_pairs: bool) -> Result<(), Unsound> {
    if !all_finite(p) {
        return Err(Unsound::NonFinite);
    }
    if let Some(o) = find_overlap(p, 1e-9) {
        return Err(Unsound::Overlap(o));
    }
    if all_pairs {
        if let Some(o) = find_overlap_brute_force(p, 1e-9) {
            return Err(Unsound::OverlapAllPairs(o));
        }
    }
    Ok(())
}

/// Whether every number in the packing is finite.
pub fn all_finite(p: &Packing) -> bool {
    p.phi.is_finite()
        && p.box_len.is_finite()
        && p.nematic_s.is_none_or(f64::is_finite)
        && p.particles.iter().all(|q| {
            q.center.iter().chain(q.axis.iter()).all(|x| x.is_finite())
                && q.diameter.is_finite()
                && q.length.is_finite()
                && q.semi_axes.is_none_or(|s| s.iter().all(|x| x.is_finite()))
                && q.orientation
                    .is_none_or(|o| o.iter().all(|x| x.is_finite()))
        })
}
