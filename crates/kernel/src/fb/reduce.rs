//! The force reduction: each particle sums the contributions of its overlapping partners
//! in increasing original index of the partner, starting from zero: the order of the
//! original one-pass loop over the sorted pair list, whatever the storage order, the
//! chunking or the number of threads. One loop serves one thread and many: the chunks
//! of the neighbour list are independent, and are visited in order or on a rayon pool.

use nalgebra::Vector3;

use super::list::Chunk;
use super::pair::PairView;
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

/// Fills `dr` (and `du` when `ROT`) with every particle's summed push (and axis change)
/// and each chunk's `rho_min`, `any` and (rods) `cands`. `parallel`: on the current
/// rayon pool. `chunk` is the list's chunk length (`dr`, `du` are cut the same way).
pub(super) fn forces<const RODS: bool, const POLY: bool, const ROT: bool>(
    v: &PairView,
    chunks: &mut [Chunk],
    chunk: usize,
    dr: &mut [Vector3<f64>],
    du: &mut [Vector3<f64>],
    parallel: bool,
) {
    use rayon::prelude::*;
    let work = |ch: &mut Chunk, dr: &mut [Vector3<f64>], du: &mut [Vector3<f64>]| {
        if RODS {
            rod_chunk::<POLY, ROT>(v, ch, dr, du);
        } else {
            sphere_chunk::<POLY>(v, ch, dr);
        }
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

/// Spheres: each particle's partners in order, the push of each overlapping one added.
/// Each pair is computed from both of its sides (a chunk-local lookup of the other
/// side's result was measured no faster for rods, and spheres' pairs are cheaper still).
#[inline(always)]
fn sphere_chunk<const POLY: bool>(v: &PairView, ch: &mut Chunk, dr: &mut [Vector3<f64>]) {
    let mut m = v.rho;
    let mut any = false;
    for (k, s) in (ch.begin..ch.end).enumerate() {
        let mut acc = Vector3::zeros();
        let (from, to) = (ch.offs[k] as usize, ch.offs[k + 1] as usize);
        let mid = from + ch.lower[k] as usize;
        for (e, &t) in ch.nbr[from..to].iter().enumerate() {
            let t = t as usize;
            // The entries before `mid` are the pairs where s comes second.
            let first = from + e >= mid;
            let (a, b) = if first { (s, t) } else { (t, s) };
            if let Some(o) = v.sphere_pair::<POLY>(a, b) {
                any = true;
                m = m.min(o.scale);
                acc += if first { o.fi } else { o.fj };
            }
        }
        dr[k] = acc;
    }
    ch.rho_min = m;
    ch.any = any;
}

/// Entries of a rod batch.
const B: usize = 64;

/// An overlapping listed rod pair of a batch: local particle, canonical pair, whether the
/// particle is its first, the contact.
#[derive(Clone, Copy)]
struct Hit {
    k: u32,
    a: u32,
    b: u32,
    first: bool,
    c: Contact,
    sigma: f64,
    sigma2: f64,
}

/// Rods: the chunk's entries in batches of [`B`], in two passes per batch: first every
/// entry's shaft distance (independent work with no unpredictable branch, so the CPU
/// overlaps several pairs), kept when it overlaps; then the pushes and torques of the
/// kept ones, added in entry order (so each particle's sum has the order of
/// [`sphere_chunk`]). Overlapping pairs go to the ρ_in search once, from their first
/// particle.
#[inline(always)]
fn rod_chunk<const POLY: bool, const ROT: bool>(
    v: &PairView,
    ch: &mut Chunk,
    dr: &mut [Vector3<f64>],
    du: &mut [Vector3<f64>],
) {
    let zero = Hit {
        k: 0,
        a: 0,
        b: 0,
        first: false,
        c: Contact {
            dist2: 0.0,
            s: 0.0,
            t: 0.0,
            delta: Vector3::zeros(),
        },
        sigma: 0.0,
        sigma2: 0.0,
    };
    let mut batch = [(0u32, 0u32, false); B];
    let mut hit = [zero; B];
    let mut nb = 0;
    let mut any = false;
    ch.cands.clear();
    for d in dr.iter_mut() {
        *d = Vector3::zeros();
    }
    if ROT {
        for d in du.iter_mut() {
            *d = Vector3::zeros();
        }
    }
    let begin = ch.begin;
    let mut flush = |batch: &[(u32, u32, bool)], cands: &mut Vec<Candidate>| {
        let mut nh = 0;
        for &(k, t, first) in batch {
            let s = begin + k as usize;
            let t = t as usize;
            let (a, b) = if first { (s, t) } else { (t, s) };
            let (c, sigma, sigma2) = v.rod_contact::<POLY>(a, b);
            hit[nh] = Hit {
                k,
                a: a as u32,
                b: b as u32,
                first,
                c,
                sigma,
                sigma2,
            };
            // A NaN distance is kept, so that it shows as NaN downstream instead of
            // vanishing.
            nh += ((c.dist2 < sigma2) | c.dist2.is_nan()) as usize;
        }
        any |= nh > 0;
        for h in &hit[..nh] {
            let (a, b, k) = (h.a as usize, h.b as usize, h.k as usize);
            let o = v.rod_push::<POLY, ROT>(a, b, &h.c, h.sigma, h.sigma2);
            if h.first {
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
        }
    };
    for k in 0..ch.end - ch.begin {
        let (from, to) = (ch.offs[k] as usize, ch.offs[k + 1] as usize);
        let mid = from + ch.lower[k] as usize;
        for e in from..to {
            batch[nb] = (k as u32, ch.nbr[e], e >= mid);
            nb += 1;
            if nb == B {
                flush(&batch, &mut ch.cands);
                nb = 0;
            }
        }
    }
    flush(&batch[..nb], &mut ch.cands);
    ch.rho_min = v.rho;
    ch.any = any;
}
