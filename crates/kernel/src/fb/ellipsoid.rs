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
use super::reduce::half_pass;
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

    /// Each particle's partners in order, the push (and turn) of each overlapping one
    /// added, as for spheres.
    fn chunk<const POLY: bool, const ROT: bool>(
        v: &PairView,
        ch: &mut Chunk,
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
    ) {
        let mut m = v.rho;
        let mut any = false;
        for (k, s) in (ch.begin..ch.end).enumerate() {
            let mut acc = Vector3::zeros();
            let mut turn = Vector3::zeros();
            let (from, to) = (ch.offs[k] as usize, ch.offs[k + 1] as usize);
            let mid = from + ch.lower[k] as usize;
            for (e, &t) in ch.nbr[from..to].iter().enumerate() {
                let t = t as usize;
                let first = from + e >= mid;
                let (a, b) = if first { (s, t) } else { (t, s) };
                if let Some(o) = v.ellipsoid_pair::<ROT>(a, b) {
                    any = true;
                    m = m.min(o.scale);
                    acc += if first { o.fi } else { o.fj };
                    if ROT {
                        if let Some(t) = if first { o.ti } else { o.tj } {
                            turn += t;
                        }
                    }
                }
            }
            dr[k] = acc;
            if ROT {
                du[k] = turn;
            }
        }
        ch.rho_min = m;
        ch.any = any;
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
