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
        _du: &mut [Vector3<f64>],
        _cands: &mut Vec<Candidate>,
    ) -> (f64, bool) {
        // Through the batch loop: each pair's push added to both particles as it comes,
        // in list order.
        let mut m = v.rho;
        let it = pairs.iter().map(|&(i, j)| (i as usize, j as usize, ()));
        let any = sphere_batches::<POLY, ()>(v, it, |i, j, (), o| {
            m = m.min(o.scale);
            dr[i] += o.fi;
            dr[j] += o.fj;
        });
        (m, any)
    }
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
    for d in dr.iter_mut() {
        *d = Vector3::zeros();
    }
    let mut m = v.rho;
    let any = sphere_batches::<POLY, _>(v, chunk_entries(ch), |_, _, (k, first), o| {
        m = m.min(o.scale);
        dr[k as usize] += if first { o.fi } else { o.fj };
    });
    ch.rho_min = m;
    ch.any = any;
}

/// A chunk's entries in order as canonical pairs `(a, b)`, tagged with the entry's
/// particle (its index in the chunk) and whether that particle comes first.
#[inline(always)]
fn chunk_entries(ch: &Chunk) -> impl Iterator<Item = (usize, usize, (u32, bool))> + '_ {
    let begin = ch.begin;
    let (offs, lower, nbr) = (&ch.offs, &ch.lower, &ch.nbr);
    (0..ch.end - ch.begin).flat_map(move |k| {
        let (from, to) = (offs[k] as usize, offs[k + 1] as usize);
        let mid = from + lower[k] as usize;
        (from..to).map(move |e| {
            let (s, t) = (begin + k, nbr[e] as usize);
            let first = e >= mid;
            let (a, b) = if first { (s, t) } else { (t, s) };
            (a, b, (k as u32, first))
        })
    })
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

/// The one batch loop of the pair passes: the listed pairs `(a, b, tag)` (canonical
/// orientation) in batches of [`B`], two passes per batch: first `test` of every pair
/// (independent work with no unpredictable branch, so the CPU overlaps several pairs),
/// the pair kept when it says so, with what it found; then `on_hit` with each kept pair,
/// in the order the pairs came. Returns whether any pair was kept.
#[inline(always)]
fn batches<T: Copy + Default, H: Copy>(
    pairs: impl Iterator<Item = (usize, usize, T)>,
    none: H,
    test: impl Fn(usize, usize) -> (bool, H),
    mut on_hit: impl FnMut(usize, usize, T, H),
) -> bool {
    let mut batch = [(0u32, 0u32, T::default()); B];
    let mut hit = [(0u32, 0u32, T::default(), none); B];
    let mut any = false;
    let mut flush = |batch: &[(u32, u32, T)]| {
        let mut nh = 0;
        for &(a, b, tag) in batch {
            let (keep, h) = test(a as usize, b as usize);
            hit[nh] = (a, b, tag, h);
            nh += keep as usize;
        }
        any |= nh > 0;
        for &(a, b, tag, h) in &hit[..nh] {
            on_hit(a as usize, b as usize, tag, h);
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

/// Rods through [`batches`]: the test is the shaft distance (a NaN distance is kept, so
/// that it shows as NaN downstream instead of vanishing), `on_hit` gets the push and
/// torques of each overlapping pair.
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
    batches(
        pairs,
        (none, 0.0, 0.0),
        |a, b| {
            let (c, sigma, sigma2) = v.rod_contact::<POLY>(a, b);
            ((c.dist2 < sigma2) | c.dist2.is_nan(), (c, sigma, sigma2))
        },
        |a, b, tag, (c, sigma, sigma2)| {
            let o = v.rod_push::<POLY, ROT>(a, b, &c, sigma, sigma2);
            on_hit(a, b, tag, &o);
        },
    )
}

/// Spheres through [`batches`]: the test is the overlap, `on_hit` gets the push and
/// contact scale of each overlapping pair. An overlapping pair's gap is computed again
/// for its push rather than kept from the test, as the rods keep their contact: keeping
/// it (a batch entry four times larger) was measured slower, 2–7 % of whole runs on
/// polydisperse scenes of 10⁴ spheres, with the same bits.
#[inline(always)]
fn sphere_batches<const POLY: bool, T: Copy + Default>(
    v: &PairView,
    pairs: impl Iterator<Item = (usize, usize, T)>,
    mut on_hit: impl FnMut(usize, usize, T, PairOut),
) -> bool {
    batches(
        pairs,
        (),
        |a, b| (v.spheres_overlap::<POLY>(a, b), ()),
        |a, b, tag, ()| {
            if let Some(o) = v.sphere_pair::<POLY>(a, b) {
                on_hit(a, b, tag, o);
            }
        },
    )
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
    let any = rod_batches::<POLY, ROT, _>(v, chunk_entries(ch), |a, b, (k, first), o| {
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
