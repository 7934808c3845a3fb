//! Pair physics: the push, torques and contact scale of one overlapping pair (eq. 1–6,
//! 11–13), read from the packer's arrays through a [`PairView`].
//!
//! A pair is always computed in its canonical orientation `(a, b)` with
//! `orig[a] < orig[b]` (original particle indices), whatever the storage order, so that
//! its floating-point values never depend on where the particles are stored.

use nalgebra::{Matrix3, Vector3};

use crate::distance::{shaft_shaft, Contact};
use crate::periodic::minimum_image_inside;
use crate::rng::pair_direction;

/// What the pair loop reads: the hot per-particle arrays (storage order) and the
/// per-iteration constants.
pub(super) struct PairView<'a> {
    pub pos: &'a [Vector3<f64>],
    pub axis: &'a [Vector3<f64>],
    /// Diameters at `ρ_out` (polydisperse scenes).
    pub diam: &'a [f64],
    /// Shaft lengths at `ρ_out` (rods).
    pub len: &'a [f64],
    /// Shaft lengths at the reference scale (the ρ_in search).
    pub l_ref: &'a [f64],
    /// `d/l = 1/γ` per particle (0 for spheres): the torque arm `s/l` times `d`.
    pub d_over_l: &'a [f64],
    /// Original index of each stored particle.
    pub orig: &'a [u32],
    /// Ellipsoids: shape matrices at the reference scale (empty otherwise).
    pub shape_m: &'a [Matrix3<f64>],
    /// Ellipsoids: volume-equivalent diameters at the reference scale (empty otherwise).
    pub d_eq: &'a [f64],
    /// Reference diameters (an ellipsoid's: its bounding sphere's).
    pub d_ref: &'a [f64],
    pub rho: f64,
    pub box_len: Vector3<f64>,
    pub eps: f64,
    pub eps_r: f64,
    pub d_mono: f64,
    pub d_mono2: f64,
    pub d1: f64,
    /// A size distribution's push (Bezrukov, Bargieł and Stoyan's rule): each side of a
    /// pair is pushed by the *other's* diameter times the overlap, `ε d_j (1 − r²/σ²)` on
    /// `i` (the displacement of a force `d_i d_j (1 − r²/σ²)` over `d_i`). Otherwise
    /// (the paper's two-species mixtures) `ε d_1 (d_j/d_i)(1 − r²/σ²)`. Equal diameters
    /// push alike under both.
    pub sized: bool,
}

/// One overlapping pair's contribution: pushes on `a` and `b`, axis changes, and the
/// scale at which it just touches: exact for spheres; for rods ∞, with the pair's
/// bracket in `cand` (searched after the loop, see [`PairView::rho_in_of`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct PairOut {
    pub scale: f64,
    pub cand: Option<(f64, f64, f64)>,
    pub fi: Vector3<f64>,
    pub fj: Vector3<f64>,
    pub ti: Option<Vector3<f64>>,
    pub tj: Option<Vector3<f64>>,
}

impl PairView<'_> {
    /// The contact diameter `σ` of the pair `(a, b)` and `σ²`: the mean diameter, or the
    /// one diameter of a monodisperse scene.
    #[inline(always)]
    fn sigma<const POLY: bool>(&self, a: usize, b: usize) -> (f64, f64) {
        if POLY {
            let s = 0.5 * (self.diam[a] + self.diam[b]);
            (s, s * s)
        } else {
            (self.d_mono, self.d_mono2)
        }
    }

    /// The sphere pair `(a, b)` (canonical): its minimum-image centre vector and its
    /// square, and `σ`, `σ²`.
    #[inline(always)]
    fn sphere_gap<const POLY: bool>(&self, a: usize, b: usize) -> (Vector3<f64>, f64, f64, f64) {
        let r = minimum_image_inside(self.pos[b] - self.pos[a], self.box_len);
        let (sigma, sigma2) = self.sigma::<POLY>(a, b);
        (r, r.norm_squared(), sigma, sigma2)
    }

    /// Whether the sphere pair `(a, b)` (canonical) overlaps at `ρ_out`: exactly when
    /// [`PairView::sphere_pair`] gives `Some`.
    #[inline(always)]
    pub fn spheres_overlap<const POLY: bool>(&self, a: usize, b: usize) -> bool {
        let (_, dist2, _, sigma2) = self.sphere_gap::<POLY>(a, b);
        dist2 < sigma2
    }

    /// The sphere pair `(a, b)` (canonical): push and contact scale, `None` when it does
    /// not overlap at `ρ_out`.
    #[inline(always)]
    pub fn sphere_pair<const POLY: bool>(&self, a: usize, b: usize) -> Option<PairOut> {
        let rho = self.rho;
        let (r, dist2, sigma, sigma2) = self.sphere_gap::<POLY>(a, b);
        if dist2 >= sigma2 {
            return None;
        }
        let dir = if dist2 > 1e-24 * sigma2 {
            r / dist2.sqrt()
        } else {
            pair_direction(self.orig[a] as usize, self.orig[b] as usize)
        };
        let scale = rho * dist2.sqrt() / sigma;
        let overlap = 1.0 - dist2 / sigma2;
        let (pi, pj) = if POLY {
            let (di, dj) = (self.diam[a], self.diam[b]);
            if self.sized {
                (dj * overlap, di * overlap)
            } else {
                (self.d1 * (dj / di) * overlap, self.d1 * (di / dj) * overlap)
            }
        } else {
            (self.d_mono * overlap, self.d_mono * overlap)
        };
        Some(PairOut {
            scale,
            cand: None,
            fi: -(dir * (self.eps * pi)),
            fj: dir * (self.eps * pj),
            ti: None,
            tj: None,
        })
    }

    /// The shaft contact of the rod pair `(a, b)` (canonical) and its contact diameter
    /// `σ`, `σ²`.
    #[inline(always)]
    pub fn rod_contact<const POLY: bool>(&self, a: usize, b: usize) -> (Contact, f64, f64) {
        let r = minimum_image_inside(self.pos[b] - self.pos[a], self.box_len);
        let (sigma, sigma2) = self.sigma::<POLY>(a, b);
        let c = shaft_shaft(
            r,
            self.axis[a],
            0.5 * self.len[a],
            self.axis[b],
            0.5 * self.len[b],
        );
        (c, sigma, sigma2)
    }

    /// The push and torques of an overlapping rod pair `(a, b)` from its contact `c`.
    /// Written for a short chain of dependent operations (the loop is latency-bound):
    /// one reciprocal square root for the direction, torques from the unnormalised
    /// contact vector (the same vector as from the unit direction), the torque arm as
    /// `s · (d/l)` with `d/l` per particle, and the contact-scale bracket left to
    /// [`PairView::rho_in_of`].
    #[inline(always)]
    pub fn rod_push<const POLY: bool, const ROT: bool>(
        &self,
        a: usize,
        b: usize,
        c: &Contact,
        sigma: f64,
        sigma2: f64,
    ) -> PairOut {
        let (li, lj) = (self.len[a], self.len[b]);
        let (ui, uj) = (self.axis[a], self.axis[b]);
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
                pair_direction(self.orig[a] as usize, self.orig[b] as usize)
            };
            (d, d, 1.0)
        };
        let (pi, pj) = if POLY {
            let (di, dj) = (self.diam[a], self.diam[b]);
            if self.sized {
                (dj * overlap, di * overlap)
            } else {
                (self.d1 * (dj / di) * overlap, self.d1 * (di / dj) * overlap)
            }
        } else {
            (self.d_mono * overlap, self.d_mono * overlap)
        };
        let mut out = PairOut {
            scale: f64::INFINITY,
            cand: Some((c.dist2, sigma, q)),
            fi: -(dir * (self.eps * pi)),
            fj: dir * (self.eps * pj),
            ti: None,
            tj: None,
        };
        if ROT {
            // The push on a is along −base; its part normal to u_a turns a by eq. (12).
            let tiny = 1e-24 * base2;
            if li > 0.0 {
                let nr = base - ui * base.dot(&ui);
                let nr2 = nr.norm_squared();
                if nr2 > tiny {
                    let m = self.eps_r * overlap * c.s * self.d_over_l[a];
                    out.ti = Some(nr * (-m / nr2.sqrt()));
                }
            }
            if lj > 0.0 {
                let nr = base - uj * base.dot(&uj);
                let nr2 = nr.norm_squared();
                if nr2 > tiny {
                    let m = self.eps_r * overlap * c.t * self.d_over_l[b];
                    out.tj = Some(nr * (m / nr2.sqrt()));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two spheres of diameters 1 and 3 at centre distance 1.8 (σ = 2, overlap
    /// 1 − 1.8²/2² = 0.19), ε 0.1: a size distribution pushes each by the other's
    /// diameter (0.1 · 3 · 0.19 = 0.057 on the small one, 0.1 · 1 · 0.19 = 0.019 on the
    /// large one); the paper's mixture rule by d_1 (d_j/d_i) with d_1 = 1 (0.1 · 3 · 0.19
    /// = 0.057 and 0.1 · (1/3) · 0.19 = 0.00633…). Both along the line of centres, apart.
    #[test]
    fn a_size_distribution_pushes_by_the_other_diameter_and_a_mixture_by_the_ratio() {
        let pos = [Vector3::new(1.0, 5.0, 5.0), Vector3::new(2.8, 5.0, 5.0)];
        let axis = [Vector3::z(); 2];
        let diam = [1.0, 3.0];
        let zeros = [0.0; 2];
        let orig = [0u32, 1];
        let view = |sized: bool| PairView {
            pos: &pos,
            axis: &axis,
            diam: &diam,
            len: &zeros,
            l_ref: &zeros,
            d_over_l: &zeros,
            orig: &orig,
            shape_m: &[],
            d_eq: &[],
            d_ref: &diam,
            rho: 1.0,
            box_len: Vector3::repeat(10.0),
            eps: 0.1,
            eps_r: 0.0,
            d_mono: 1.0,
            d_mono2: 1.0,
            d1: 1.0,
            sized,
        };
        let overlap = 1.0 - 1.8f64 * 1.8 / 4.0;
        for (sized, (wi, wj)) in [(true, (3.0, 1.0)), (false, (3.0, 1.0 / 3.0))] {
            let v = view(sized);
            let out = v.sphere_pair::<true>(0, 1).expect("they overlap");
            // i is pushed towards −x, j towards +x
            assert!(
                (out.fi.x + 0.1 * wi * overlap).abs() < 1e-15,
                "{sized}: {:?}",
                out.fi
            );
            assert!(
                (out.fj.x - 0.1 * wj * overlap).abs() < 1e-15,
                "{sized}: {:?}",
                out.fj
            );
            assert!(out.fi.y.abs() + out.fi.z.abs() + out.fj.y.abs() + out.fj.z.abs() < 1e-15);
            assert!((out.scale - 0.9).abs() < 1e-15, "{}", out.scale);
        }
    }
}
