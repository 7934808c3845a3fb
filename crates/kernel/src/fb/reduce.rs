//! The force reduction: each particle sums the contributions of its overlapping partners
//! in increasing original index of the partner, starting from zero: the order of the
//! original one-pass loop over the sorted pair list, whatever the storage order, the
//! chunking or the number of threads. One loop serves one thread and many: the chunks
//! of the neighbour list are independent, and are visited in order or on a rayon pool.

use nalgebra::Vector3;

use super::family::{Family, Rods, Spheres};
use super::list::Chunk;
use super::pair::{PairOut, PairView};
use super::root::Candidate;
use crate::distance::Contact;

/// A rayon pool owned by one packer (threads inside one iteration).
#[derive(Clone)]
pub(super) struct ThreadPool(pub std::sync::Arc<rayon::ThreadPool>);

impl ThreadPool {
    pub fn new(threads: usize) -> Self {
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

/// Fills `dr` (and `du` when `ROT`) with every particle's summed push (and turn) and
/// each chunk's `rho_min` and `any`, through the family's [`Family::chunk`].
/// `parallel`: on the current rayon pool. `chunk` is the list's chunk length (`dr`, `du`
/// are cut the same way).
pub(super) fn forces<F: Family, const POLY: bool, const ROT: bool>(
    v: &PairView,
    chunks: &mut [Chunk],
    chunk: usize,
    dr: &mut [Vector3<f64>],
    du: &mut [Vector3<f64>],
    parallel: bool,
) {
    use rayon::prelude::*;
    let work = |ch: &mut Chunk, dr: &mut [Vector3<f64>], du: &mut [Vector3<f64>]| {
        F::chunk::<POLY, ROT>(v, ch, dr, du)
    };
    match (ROT, parallel) {
        (true, true) => chunks
            .par_iter_mut()
            .zip(dr.par_chunks_mut(chunk))
            .zip(du.par_chunks_mut(chunk))
            .for_each(|((ch, dr), du)| work(ch, dr, du)),
        (true, false) => chunks
            .iter_mut()
            .zip(dr.chunks_mut(chunk))
            .zip(du.chunks_mut(chunk))
            .for_each(|((ch, dr), du)| work(ch, dr, du)),
        (false, true) => chunks
            .par_iter_mut()
            .zip(dr.par_chunks_mut(chunk))
            .for_each(|(ch, dr)| work(ch, dr, &mut [])),
        (false, false) => chunks
            .iter_mut()
            .zip(dr.chunks_mut(chunk))
            .for_each(|(ch, dr)| work(ch, dr, &mut [])),
    }
}

impl Family for Spheres {
    const SHAFTS: bool = false;
    const QUATERNIONS: bool = false;

    fn chunk<const POLY: bool, const ROT: bool>(
        v: &PairView,
        ch: &mut Chunk,
        dr: &mut [Vector3<f64>],
        _du: &mut [Vector3<f64>],
    ) {
        sphere_chunk::<POLY>(v, ch, dr);
    }

    fn half<const POLY: bool, const ROT: bool>(
        v: &PairView,
        pairs: &[(u32, u32)],
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
        _cands: &mut Vec<Candidate>,
    ) -> (f64, bool) {
        let _ = du;
        sphere_half::<POLY>(v, pairs, dr)
    }
}

/// Pairs of one particle's run tested at a time by [`sphere_half`].
const ROW_BLOCK: usize = 64;

/// The spheres' half-list pass: [`half_pass`] a particle's run of pairs at a time (the
/// list is sorted by the first particle). A block of the run is first tested for overlap
/// without branching on the outcome (which is random from pair to pair), keeping the
/// overlapping partners; then those, in the same order, are computed and added. Each
/// particle's sum thus has the same terms in the same order: the same bits.
#[inline(always)]
fn sphere_half<const POLY: bool>(
    v: &PairView,
    pairs: &[(u32, u32)],
    dr: &mut [Vector3<f64>],
) -> (f64, bool) {
    let mut m = v.rho;
    let mut any = false;
    let mut hits = [0u32; ROW_BLOCK];
    let mut k = 0;
    while k < pairs.len() {
        let i = pairs[k].0;
        let mut end = k + 1;
        while end < pairs.len() && pairs[end].0 == i {
            end += 1;
        }
        let iu = i as usize;
        for block in pairs[k..end].chunks(ROW_BLOCK) {
            let mut h = 0;
            for &(_, j) in block {
                hits[h] = j;
                h += v.spheres_overlap::<POLY>(iu, j as usize) as usize;
            }
            for &j in &hits[..h] {
                let j = j as usize;
                if let Some(o) = v.sphere_pair::<POLY>(iu, j) {
                    any = true;
                    m = m.min(o.scale);
                    dr[iu] += o.fi;
                    dr[j] += o.fj;
                }
            }
        }
        k = end;
    }
    (m, any)
}

/// One pass over a half list of pairs `(i, j)`, `i < j`, sorted: each pair's
/// contribution from `pair` (`None`: no overlap) added to both particles as it comes
/// (turns too when `ROT`); returns the smallest contact scale (or `rho`) and whether any
/// pair overlaps. Each particle's sum has the order of the gather over the full list.
#[inline(always)]
pub(super) fn half_pass<const ROT: bool>(
    rho: f64,
    pairs: &[(u32, u32)],
    dr: &mut [Vector3<f64>],
    du: &mut [Vector3<f64>],
    mut pair: impl FnMut(usize, usize) -> Option<PairOut>,
) -> (f64, bool) {
    let mut m = rho;
    let mut any = false;
    for &(i, j) in pairs {
        let (i, j) = (i as usize, j as usize);
        if let Some(o) = pair(i, j) {
            any = true;
            m = m.min(o.scale);
            dr[i] += o.fi;
            dr[j] += o.fj;
            if ROT {
                if let Some(t) = o.ti {
                    du[i] += t;
                }
                if let Some(t) = o.tj {
                    du[j] += t;
                }
            }
        }
    }
    (m, any)
}

impl Family for Rods {
    const SHAFTS: bool = true;
    const QUATERNIONS: bool = false;

    fn chunk<const POLY: bool, const ROT: bool>(
        v: &PairView,
        ch: &mut Chunk,
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
    ) {
        ROD_PAIRS.with_borrow_mut(|cands| rod_chunk::<POLY, ROT>(v, ch, dr, du, cands));
    }

    /// One pass over a half list of pairs `(i, j)`, `i < j`, sorted, each pair computed
    /// once and its contributions added to both particles as it comes; then the exact
    /// `ρ_in` over the overlapping pairs ([`PairView::rho_in_of`]).
    fn half<const POLY: bool, const ROT: bool>(
        v: &PairView,
        pairs: &[(u32, u32)],
        dr: &mut [Vector3<f64>],
        du: &mut [Vector3<f64>],
        cands: &mut Vec<Candidate>,
    ) -> (f64, bool) {
        let it = pairs.iter().map(|&(i, j)| (i as usize, j as usize, ()));
        let any = rod_batches::<POLY, ROT, ()>(v, it, |i, j, (), o| {
            cands.extend(o.candidate(i, j));
            dr[i] += o.fi;
            dr[j] += o.fj;
            if ROT {
                if let Some(t) = o.ti {
                    du[i] += t;
                }
                if let Some(t) = o.tj {
                    du[j] += t;
                }
            }
        });
        (v.rho_in_of(cands, v.rho), any)
    }
}

/// Spheres: each particle's partners in order, the push of each overlapping one added.
/// Each pair is computed from both of its sides (a chunk-local lookup of the other
/// side's result was measured no faster for rods, and spheres' pairs are cheaper still).
#[inline(always)]
fn sphere_chunk<const POLY: bool>(v: &PairView, ch: &mut Chunk, dr: &mut [Vector3<f64>]) {
    let mut m = v.rho;
    let mut any = false;
    // A particle's entries a block at a time, as in [`sphere_half`]: tested for overlap
    // without branching on the outcome, then the overlapping ones computed in order.
    let mut hits = [0u32; ROW_BLOCK];
    for (k, s) in (ch.begin..ch.end).enumerate() {
        let mut acc = Vector3::zeros();
        let (from, to) = (ch.offs[k] as usize, ch.offs[k + 1] as usize);
        // The entries before `mid` are the pairs where s comes second.
        let mid = from + ch.lower[k] as usize;
        let pair_of = |e: usize| {
            let t = ch.nbr[e] as usize;
            if e >= mid {
                (s, t)
            } else {
                (t, s)
            }
        };
        for start in (from..to).step_by(ROW_BLOCK) {
            let mut h = 0;
            for e in start..(start + ROW_BLOCK).min(to) {
                let (a, b) = pair_of(e);
                hits[h] = e as u32;
                h += v.spheres_overlap::<POLY>(a, b) as usize;
            }
            for &e in &hits[..h] {
                let e = e as usize;
                let (a, b) = pair_of(e);
                if let Some(o) = v.sphere_pair::<POLY>(a, b) {
                    any = true;
                    m = m.min(o.scale);
                    acc += if e >= mid { o.fi } else { o.fj };
                }
            }
        }
        dr[k] = acc;
    }
    ch.rho_min = m;
    ch.any = any;
}

/// The gather over one chunk of the full list: each particle's partners in order (the
/// entries before `lower` are the pairs it comes second in), each pair in its canonical
/// orientation through `pair` (`None`: no overlap), its push (and turn, when `ROT`)
/// added to the particle's sum from zero; the chunk's smallest contact scale (or `rho`)
/// and whether any pair overlaps. Ellipsoids (spheres have their own, [`sphere_chunk`]).
#[inline(always)]
pub(super) fn gather_chunk<const ROT: bool>(
    rho: f64,
    ch: &mut Chunk,
    dr: &mut [Vector3<f64>],
    du: &mut [Vector3<f64>],
    mut pair: impl FnMut(usize, usize) -> Option<PairOut>,
) {
    let mut m = rho;
    let mut any = false;
    for (k, s) in (ch.begin..ch.end).enumerate() {
        let mut acc = Vector3::zeros();
        let mut turn = Vector3::zeros();
        let (from, to) = (ch.offs[k] as usize, ch.offs[k + 1] as usize);
        let mid = from + ch.lower[k] as usize;
        for (e, &t) in ch.nbr[from..to].iter().enumerate() {
            let t = t as usize;
            // The entries before `mid` are the pairs where s comes second.
            let first = from + e >= mid;
            let (a, b) = if first { (s, t) } else { (t, s) };
            if let Some(o) = pair(a, b) {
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

/// Entries of a rod batch.
const B: usize = 64;

/// The one rod batch loop: the listed pairs `(a, b, tag)` (canonical orientation) in
/// batches of [`B`], two passes per batch: first every pair's shaft distance
/// (independent work with no unpredictable branch, so the CPU overlaps several pairs),
/// kept when it overlaps; then `on_hit` with the push and torques of each kept pair, in
/// the order the pairs came. A NaN distance is kept, so that it shows as NaN downstream
/// instead of vanishing. Returns whether any pair overlaps.
#[inline(always)]
fn rod_batches<const POLY: bool, const ROT: bool, T: Copy + Default>(
    v: &PairView,
    pairs: impl Iterator<Item = (usize, usize, T)>,
    mut on_hit: impl FnMut(usize, usize, T, &PairOut),
) -> bool {
    let none = Contact {
        dist2: 0.0,
        s: 0.0,
        t: 0.0,
        delta: Vector3::zeros(),
    };
    let mut batch = [(0u32, 0u32, T::default()); B];
    let mut hit = [(0u32, 0u32, T::default(), none, 0.0f64, 0.0f64); B];
    let mut any = false;
    let mut flush = |batch: &[(u32, u32, T)]| {
        let mut nh = 0;
        for &(a, b, tag) in batch {
            let (c, sigma, sigma2) = v.rod_contact::<POLY>(a as usize, b as usize);
            hit[nh] = (a, b, tag, c, sigma, sigma2);
            nh += ((c.dist2 < sigma2) | c.dist2.is_nan()) as usize;
        }
        any |= nh > 0;
        for &(a, b, tag, c, sigma, sigma2) in &hit[..nh] {
            let (a, b) = (a as usize, b as usize);
            let o = v.rod_push::<POLY, ROT>(a, b, &c, sigma, sigma2);
            on_hit(a, b, tag, &o);
        }
    };
    let mut nb = 0;
    for (a, b, tag) in pairs {
        batch[nb] = (a as u32, b as u32, tag);
        nb += 1;
        if nb == B {
            flush(&batch);
            nb = 0;
        }
    }
    flush(&batch[..nb]);
    any
}

thread_local! {
    /// The overlapping rod pairs of the chunk being reduced on this thread: scratch of
    /// the ρ_in search, so that memory holds one chunk's pairs per thread, not every
    /// overlapping pair of the packing.
    static ROD_PAIRS: std::cell::RefCell<Vec<Candidate>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Rods: the chunk's entries through [`rod_batches`], each particle's contributions
/// added in entry order (so its sum has the order of [`sphere_chunk`]). Overlapping
/// pairs go to the ρ_in search once, from their first particle, into `cands` (this
/// thread's [`ROD_PAIRS`]), and the chunk's
/// `rho_min` is the smallest contact scale among them ([`PairView::rho_in_of`], `v.rho`
/// if none): the minimum over the chunks is the minimum over all pairs, in any order.
#[inline(always)]
fn rod_chunk<const POLY: bool, const ROT: bool>(
    v: &PairView,
    ch: &mut Chunk,
    dr: &mut [Vector3<f64>],
    du: &mut [Vector3<f64>],
    cands: &mut Vec<Candidate>,
) {
    cands.clear();
    for d in dr.iter_mut() {
        *d = Vector3::zeros();
    }
    if ROT {
        for d in du.iter_mut() {
            *d = Vector3::zeros();
        }
    }
    let begin = ch.begin;
    let (offs, lower, nbr) = (&ch.offs, &ch.lower, &ch.nbr);
    let entries = (0..ch.end - ch.begin).flat_map(|k| {
        let (from, to) = (offs[k] as usize, offs[k + 1] as usize);
        let mid = from + lower[k] as usize;
        (from..to).map(move |e| {
            let (s, t) = (begin + k, nbr[e] as usize);
            let first = e >= mid;
            let (a, b) = if first { (s, t) } else { (t, s) };
            (a, b, (k as u32, first))
        })
    });
    let any = rod_batches::<POLY, ROT, _>(v, entries, |a, b, (k, first), o| {
        let k = k as usize;
        if first {
            cands.extend(o.candidate(a, b));
            dr[k] += o.fi;
            if ROT {
                if let Some(t) = o.ti {
                    du[k] += t;
                }
            }
        } else {
            dr[k] += o.fj;
            if ROT {
                if let Some(t) = o.tj {
                    du[k] += t;
                }
            }
        }
    });
    ch.rho_min = v.rho_in_of(cands, v.rho);
    ch.any = any;
}
