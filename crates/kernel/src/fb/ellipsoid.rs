//! The ellipsoid family of the loop: each listed pair's Perram–Wertheim contact
//! ([`crate::shape::ellipsoid::contact`]), the push along the contact normal, the turns
//! from the contact point, and the exact contact scale `ρ √max F` (no root search: the
//! contact function gives it directly).
//!
//! The list holds the pairs whose bounding spheres come within the skin, so a turn
//! never expires it. Spheres in an ellipsoid scene are ellipsoids with equal semi-axes.

use nalgebra::Vector3;

use super::family::{Ellipsoids, Family};
use super::list::Chunk;
use super::pair::{PairOut, PairView};
use super::reduce::{gather_chunk, half_pass};
use super::root::Candidate;
use crate::periodic::minimum_image_inside;
use crate::rng::pair_direction;
use crate::shape::ellipsoid::contact_below;

impl PairView<'_> {
    /// The ellipsoid pair `(a, b)` (canonical): push, turns and contact scale, `None`
    /// when it does not overlap at `ρ_out`.
    ///
    /// With `f = max F` at `ρ_out` (below 1: overlap), the overlap is `1 − f` (for two
    /// spheres `1 − dist²/σ²`, eq. 4) and each side is pushed by `ε σ* (1 − f) w`
    /// along the unit normal, with `σ* = |r| / √f` the centre distance at which the pair
    /// would touch along `r` (σ for spheres) and `w` the ratio of the other's
    /// volume-equivalent diameter to its own (1 for equal particles). A pair turns each
    /// side by the vector `ε_r (1 − f) (arm × n̂) / R`: the torque of its push about its
    /// centre (`arm` from the centre to the contact point, `n̂` the push direction) per
    /// unit push, over the bounding radius `R`, so at most `ε_r (1 − f)`, and none when
    /// the push points through the centre (a sphere). The summed vector `θ` of a particle
    /// turns it by `atan |θ|` ([`crate::shape::ellipsoid::turn`]).
    #[inline(always)]
    pub fn ellipsoid_pair<const ROT: bool>(&self, a: usize, b: usize) -> Option<PairOut> {
        let rho = self.rho;
        let r = minimum_image_inside(self.pos[b] - self.pos[a], self.box_len);
        let reach = 0.5 * (self.diam[a] + self.diam[b]);
        let dist2 = r.norm_squared();
        if dist2 >= reach * reach {
            return None;
        }
        let (ma, mb) = (&self.shape_m[a], &self.shape_m[b]);
        let inv = 1.0 / rho;
        let c = contact_below(r * inv, ma, mb, 1.0)?;
        let f = c.f;
        let scale = rho * f.sqrt();
        let overlap = 1.0 - f;
        let n2 = c.n.norm_squared();
        let dir = if f > 1e-24 && n2 > 0.0 && n2.is_finite() {
            c.n * (1.0 / n2.sqrt())
        } else {
            pair_direction(self.orig[a] as usize, self.orig[b] as usize)
        };
        let sigma = if f > 1e-24 {
            dist2.sqrt() / f.sqrt()
        } else {
            0.5 * rho * (self.d_eq[a] + self.d_eq[b])
        };
        let (ea, eb) = (self.d_eq[a], self.d_eq[b]);
        let (pi, pj) = (sigma * overlap * (eb / ea), sigma * overlap * (ea / eb));
        let mut out = PairOut {
            scale,
            cand: None,
            fi: -(dir * (self.eps * pi)),
            fj: dir * (self.eps * pj),
            ti: None,
            tj: None,
        };
        if ROT && f > 1e-24 {
            let m = self.eps_r * overlap;
            out.ti = Some(c.arm_a(ma).cross(&(-dir)) * (m / (0.5 * self.d_ref[a])));
            out.tj = Some(c.arm_b(mb).cross(&dir) * (m / (0.5 * self.d_ref[b])));
        }
        Some(out)
    }
}

impl Family for Ellipsoids {
    const SHAFTS: bool = false;
    const QUATERNIONS: bool = true;

    /// The gather over the chunk ([`gather_chunk`]).
    fn chunk<const POLY: bool, const ROT: bool>(
        v: &PairView,
        ch: &mut Chunk,
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
    ) {
        gather_chunk::<ROT>(v.rho, ch, dr, du, |a, b| v.ellipsoid_pair::<ROT>(a, b));
    }

    fn half<const POLY: bool, const ROT: bool>(
        v: &PairView,
        pairs: &[(u32, u32)],
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
        _cands: &mut Vec<Candidate>,
    ) -> (f64, bool) {
        half_pass::<ROT>(v.rho, pairs, dr, du, |i, j| v.ellipsoid_pair::<ROT>(i, j))
    }
}
