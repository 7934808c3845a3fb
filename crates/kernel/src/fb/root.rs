//! The exact `ρ_in` of rods: each overlapping pair's contact scale is the root of
//! `dist(shafts at s) − s σ_ref` on its own bracket, and the minimum over the pairs is
//! found without depending on the order they came in.

use nalgebra::Vector3;

use super::pair::{PairOut, PairView};
use crate::distance::shaft_shaft;
use crate::periodic::minimum_image_inside;

/// An overlapping rod pair `(i, j)` (storage indices, canonical orientation): its squared
/// shaft distance and contact diameter `σ` at `ρ_out`, from which
/// [`PairView::rho_in_of`] forms the bracket of its contact scale.
#[derive(Clone, Copy, Debug)]
pub(super) struct Candidate {
    dist2: f64,
    sigma: f64,
    /// `dist²/σ²`: orders the pairs by their contact-scale bound `lo = ρ √q` (up to
    /// rounding, which [`PairView::rho_in_of`] allows for).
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

    /// A value [`PairView::contact_scale`] never goes below (it may step one part in
    /// 10¹² under `lo` when rounding puts `lo` itself inside the overlap).
    #[inline]
    fn floor(&self, rho: f64) -> f64 {
        self.lo(rho) * (1.0 - 1e-12)
    }
}

impl PairOut {
    /// The pair's entry for the ρ_in search (rods only).
    #[inline(always)]
    pub(super) fn candidate(&self, i: usize, j: usize) -> Option<Candidate> {
        self.cand.map(|(dist2, sigma, q)| Candidate {
            dist2,
            sigma,
            q,
            i: i as u32,
            j: j as u32,
        })
    }
}

impl PairView<'_> {
    /// `ρ_in`: the smallest contact scale over the overlapping rod pairs `cands` and
    /// `best` (the minimum found so far). Each pair's scale is the root on its own
    /// bracket, a function of the pair alone, and no pair can go below its
    /// [`Candidate::floor`]; so searching only the pairs whose floor is under the
    /// running minimum, nearest pair first, gives exactly the minimum over all pairs,
    /// whatever order they came in (a skipped pair's root is at least its floor, at
    /// least the running minimum). Usually one or a few roots are searched per iteration
    /// instead of one per overlapping pair.
    pub fn rho_in_of(&self, cands: &mut Vec<Candidate>, mut best: f64) -> f64 {
        let rho = self.rho;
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

    /// The contact scale of one candidate pair (see [`PairView::contact_scale`]).
    fn root_of(&self, c: &Candidate) -> f64 {
        let (i, j) = (c.i as usize, c.j as usize);
        let rho = self.rho;
        let r = minimum_image_inside(self.pos[j] - self.pos[i], self.box_len);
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
    /// `h(s) = dist(shafts at s) − s σ_ref`, one sign change (ARCHITECTURE.md, ρ_in).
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
}
