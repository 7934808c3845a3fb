//! Neighbour search: Verlet pair lists with a skin, built from a cell list of points
//! sampled along the shafts.
//!
//! Each shaft of (scaled) length `l` is cut into `m = max(1, ⌈l / h⌉)` pieces of length
//! `l/m ≤ h` and represented by their midpoints; every point of the shaft lies within
//! `e = l / (2m)` of a sample. Two shafts closer than `R` therefore have samples closer
//! than `R + e_i + e_j`, and a cell edge of at least `R_max + skin + 2 e_max` finds every
//! pair within `contact + skin` among the 27 neighbouring cells. Spheres and short rods
//! (`l ≤ h`) have one sample, their centre; a γ = 80 rod has about 80, so cells stay of
//! the order of a diameter and the build stays linear in N.
//!
//! The list is valid while every particle's shaft has moved less than `skin / 2` since the
//! build (a centre shift plus `l/2` times the axis change bounds it) and the scale has not
//! grown. Pairs are kept sorted (`i < j`, lexicographic), so the order of force
//! accumulation depends only on the set of overlapping pairs, never on when the list was
//! rebuilt.

use nalgebra::Vector3;

use crate::distance::shaft_shaft;
use crate::memory::vec_bytes;
use crate::periodic::{minimum_image, minimum_image_fast, minimum_image_inside, wrap_vec};

/// How shafts are sampled for a cell list, and the grid of cells that finds every pair
/// within contact + skin among the 27 cells around each sample (see the module text).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sampling {
    /// Sample spacing: one diameter (the largest).
    h: f64,
    /// Cells per box edge (x, y, z); an axis with fewer than 3 is searched whole, and
    /// with fewer than 3 on every axis the grid finds nothing the brute force would not.
    pub(crate) ncell: [usize; 3],
    /// `ncell / box_len`, per axis.
    f: Vector3<f64>,
}

impl Sampling {
    /// The sampling of shafts up to `l_max` long for diameters up to `d_max`, with the
    /// given skin, in a periodic box of edges `box_len`.
    pub(crate) fn new(d_max: f64, l_max: f64, skin: f64, box_len: Vector3<f64>) -> Self {
        let h = d_max.max(1e-300);
        let mut s = Sampling {
            h,
            ncell: [0; 3],
            f: Vector3::zeros(),
        };
        let e_max = if l_max <= h {
            0.5 * l_max
        } else {
            0.5 * l_max / s.pieces(l_max) as f64
        };
        let cutoff = d_max + skin + 2.0 * e_max;
        for a in 0..3 {
            s.ncell[a] = ((box_len[a] / cutoff).floor() as usize).max(1);
            s.f[a] = s.ncell[a] as f64 / box_len[a];
        }
        s
    }

    /// True when the grid is too coarse to use (fewer than 3 cells on every edge).
    pub(crate) fn brute(&self) -> bool {
        self.ncell.iter().all(|&n| n < 3)
    }

    /// True when some shaft is longer than the spacing (it has several samples).
    pub(crate) fn multi(&self, l_max: f64) -> bool {
        l_max > self.h
    }

    /// The number of samples of a shaft of length `li`: one, or `⌈li / h⌉`.
    pub(crate) fn pieces(&self, li: f64) -> usize {
        if li <= self.h {
            1
        } else {
            (li / self.h).ceil() as usize
        }
    }

    /// The offset along the axis of sample `k` of `m` on a shaft of length `li`.
    pub(crate) fn offset(li: f64, k: usize, m: usize) -> f64 {
        li * (-0.5 + (k as f64 + 0.5) / m as f64)
    }

    /// The number of cells.
    pub(crate) fn ncells(&self) -> usize {
        self.ncell[0] * self.ncell[1] * self.ncell[2]
    }

    /// The cell of a point inside the box.
    pub(crate) fn cell_of(&self, p: &Vector3<f64>) -> usize {
        let [nx, ny, nz] = self.ncell;
        let cx = ((p.x * self.f.x) as usize).min(nx - 1);
        let cy = ((p.y * self.f.y) as usize).min(ny - 1);
        let cz = ((p.z * self.f.z) as usize).min(nz - 1);
        (cx * ny + cy) * nz + cz
    }

    /// Calls `visit` with each of the 27 cells around cell `c` (itself included), across
    /// the periodic boundary, in a fixed order; on an axis of fewer than 3 cells, each of
    /// its cells once.
    #[inline]
    pub(crate) fn around(&self, c: usize, mut visit: impl FnMut(usize)) {
        let [nx, ny, nz] = self.ncell;
        let (cx, cy, cz) = (
            (c / (ny * nz)) as isize,
            ((c / nz) % ny) as isize,
            (c % nz) as isize,
        );
        let span = |n: usize| {
            if n < 3 {
                0..=(n as isize - 1)
            } else {
                -1..=1isize
            }
        };
        let at = |c: isize, d: isize, n: usize| {
            if n < 3 {
                d
            } else {
                (c + d).rem_euclid(n as isize)
            }
        };
        for dx in span(nx) {
            let x = at(cx, dx, nx);
            for dy in span(ny) {
                let y = at(cy, dy, ny);
                for dz in span(nz) {
                    let z = at(cz, dz, nz);
                    visit(((x * ny as isize + y) * nz as isize + z) as usize);
                }
            }
        }
    }
}

/// Above this ratio of the largest to the smallest diameter a sphere scene's neighbour
/// search sorts its particles into size classes, each with its own cell grid
/// ([`Levels`]); at or below it, one grid of edge `d_max + skin` (what monodisperse scenes
/// and narrow distributions always had).
pub(crate) const WIDE_RATIO: f64 = 2.0;

/// The ratio of the largest to the smallest diameter of one size class of [`Levels`].
pub(crate) const CLASS_RATIO: f64 = 2.0;

/// At most this many cells per particle of a class: a class of few particles (the large
/// spheres of a 1 : 10 mixture by volume, the small ones of a mixture by number) gets
/// cells wider than its reach, so that memory and the empty cells visited stay O(N).
const CELLS_PER_PARTICLE: f64 = 2.0;

/// One size class of [`Levels`]: its largest diameter and its cell grid (cells of edge at
/// least `d_hi + skin`; each cell lists the particles of the class in it, in index order).
#[derive(Clone, Debug, Default)]
struct Level {
    d_hi: f64,
    ncell: [usize; 3],
    f: Vector3<f64>,
    start: Vec<u32>,
    items: Vec<u32>,
}

/// The neighbour search of a sphere scene of widely spread sizes (d_max > [`WIDE_RATIO`]
/// d_min): the particles in size classes of ratio [`CLASS_RATIO`] (class `k` holds the
/// diameters in `[2^k d_min, 2^(k+1) d_min)`), each class in its own cell grid of edge
/// at least its largest diameter plus the skin. A particle of diameter `d` finds its
/// partners in class `k` among the cells of that grid that meet the cube of half-edge
/// `R = (d + d_hi,k)/2 + skin` around its centre: every partner within `σ + skin` lies
/// in that cube. A small sphere thus looks at a few small cells, and a large one at the
/// fine cells over its own reach, instead of every sphere looking at 27 cells sized for
/// the largest. Every particle lies in one cell of one class, so no partner is found
/// twice. The packer's full list keeps its `Levels` between builds; the half list of
/// small scenes makes one per build.
#[derive(Clone, Debug, Default)]
pub(crate) struct Levels {
    levels: Vec<Level>,
    class: Vec<u8>,
    cell: Vec<u32>,
    skin: f64,
    box_len: Vector3<f64>,
}

impl Levels {
    /// Whether a sphere scene with these diameters (at any one scale) is wide enough for
    /// size classes.
    pub(crate) fn wide(d_min: f64, d_max: f64) -> bool {
        d_max > WIDE_RATIO * d_min
    }

    /// Heap bytes held by the grids.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.levels
            .iter()
            .map(|l| vec_bytes(&l.start) + vec_bytes(&l.items))
            .sum::<usize>()
            + vec_bytes(&self.class)
            + vec_bytes(&self.cell)
    }

    /// Sorts the particles (centres inside `[0, box_len)`, diameters at the current
    /// scale) into their classes' grids for partners within `σ + skin`.
    pub(crate) fn build(
        &mut self,
        centre: &[Vector3<f64>],
        diam: &[f64],
        skin: f64,
        box_len: Vector3<f64>,
    ) {
        let n = centre.len();
        self.skin = skin;
        self.box_len = box_len;
        let d_min = diam.iter().cloned().fold(f64::INFINITY, f64::min);
        // Class of each particle, by doubling (no logarithm: the classes are plain
        // comparisons, the same on every machine; they change the cost, never the list).
        self.class.clear();
        let mut top = 0usize;
        for &d in diam {
            let mut k = 0usize;
            let mut edge = CLASS_RATIO * d_min;
            while d >= edge && k < u8::MAX as usize {
                k += 1;
                edge *= CLASS_RATIO;
            }
            top = top.max(k);
            self.class.push(k as u8);
        }
        let nclass = if n == 0 { 0 } else { top + 1 };
        self.levels.resize_with(nclass, Level::default);
        self.levels.truncate(nclass);
        let mut count = vec![0usize; nclass];
        for lv in self.levels.iter_mut() {
            lv.d_hi = 0.0;
        }
        for (&k, &d) in self.class.iter().zip(diam) {
            let lv = &mut self.levels[k as usize];
            lv.d_hi = lv.d_hi.max(d);
            count[k as usize] += 1;
        }
        let volume = box_len.x * box_len.y * box_len.z;
        for (lv, &m) in self.levels.iter_mut().zip(&count) {
            // at most CELLS_PER_PARTICLE cells a particle of the class, shared out by the
            // edges' lengths
            let per = (CELLS_PER_PARTICLE * m as f64 / volume).cbrt();
            for a in 0..3 {
                let reach = ((box_len[a] / (lv.d_hi + skin)).floor() as usize).max(1);
                let sparse = (box_len[a] * per).floor() as usize;
                lv.ncell[a] = reach.min(sparse.max(1));
                lv.f[a] = lv.ncell[a] as f64 / box_len[a];
            }
            lv.start.clear();
            lv.start
                .resize(lv.ncell[0] * lv.ncell[1] * lv.ncell[2] + 1, 0);
        }
        self.cell.clear();
        for (p, &k) in centre.iter().zip(&self.class) {
            let lv = &mut self.levels[k as usize];
            let c = lv.cell_of(p);
            lv.start[c + 1] += 1;
            self.cell.push(c as u32);
        }
        for lv in self.levels.iter_mut() {
            for c in 0..lv.start.len() - 1 {
                lv.start[c + 1] += lv.start[c];
            }
            lv.items.clear();
            lv.items.resize(lv.start[lv.start.len() - 1] as usize, 0);
        }
        // Fill by counting down from each cell's end, in reverse index order: each cell
        // then lists its particles in increasing index.
        let mut fill: Vec<Vec<u32>> = self.levels.iter().map(|l| l.start[1..].to_vec()).collect();
        for i in (0..n).rev() {
            let k = self.class[i] as usize;
            let c = self.cell[i] as usize;
            fill[k][c] -= 1;
            self.levels[k].items[fill[k][c] as usize] = i as u32;
        }
    }

    /// Calls `visit` with every particle (the particle itself included) of every class
    /// whose cell meets the cube of half-edge `(d + d_hi)/2 + skin` around `x` (a centre
    /// inside the box): a superset of the partners within `σ + skin` of a sphere of
    /// diameter `d` there. Each particle at most once.
    #[inline]
    pub(crate) fn candidates(&self, x: &Vector3<f64>, d: f64, mut visit: impl FnMut(u32)) {
        self.cells_near(x, d, |items| items.iter().for_each(|&t| visit(t)));
    }

    /// [`Levels::candidates`] a few cells at a time: `visit` gets the particles of runs of
    /// consecutive cells.
    #[inline]
    pub(crate) fn cells_near(&self, x: &Vector3<f64>, d: f64, mut visit: impl FnMut(&[u32])) {
        // A margin far above the rounding of a centre's fold and of the cell index, far
        // below any cell.
        let margin = 1e-9 * self.box_len.max();
        for lv in &self.levels {
            let reach = 0.5 * (d + lv.d_hi) + self.skin + margin;
            // The cells' range on an axis: its first cell folded into the grid, and how
            // many (each cell at most once).
            let span = |c: f64, a: usize| {
                let n = lv.ncell[a] as isize;
                let lo = ((c - reach) * lv.f[a]).floor() as isize;
                let hi = ((c + reach) * lv.f[a]).floor() as isize;
                if hi - lo + 1 >= n {
                    (0, n as usize)
                } else {
                    (lo.rem_euclid(n) as usize, (hi - lo + 1) as usize)
                }
            };
            let (x0, kx) = span(x.x, 0);
            let (y0, ky) = span(x.y, 1);
            let (z0, kz) = span(x.z, 2);
            let [nx, ny, nz] = lv.ncell;
            let next = |c: usize, n: usize| if c + 1 == n { 0 } else { c + 1 };
            // A row's cells along z are consecutive, and so are their particles: one
            // slice, or two where the range wraps.
            let z1 = (z0 + kz).min(nz);
            let wrap = z0 + kz - z1;
            let mut cx = x0;
            for _ in 0..kx {
                let mut cy = y0;
                for _ in 0..ky {
                    let row = (cx * ny + cy) * nz;
                    let run = |a: usize, b: usize| {
                        &lv.items[lv.start[row + a] as usize..lv.start[row + b] as usize]
                    };
                    visit(run(z0, z1));
                    if wrap > 0 {
                        visit(run(0, wrap));
                    }
                    cy = next(cy, ny);
                }
                cx = next(cx, nx);
            }
        }
    }
}

impl Level {
    fn cell_of(&self, p: &Vector3<f64>) -> usize {
        let [nx, ny, nz] = self.ncell;
        let cx = ((p.x * self.f.x) as usize).min(nx - 1);
        let cy = ((p.y * self.f.y) as usize).min(ny - 1);
        let cz = ((p.z * self.f.z) as usize).min(nz - 1);
        (cx * ny + cy) * nz + cz
    }
}

/// The geometry the neighbour search needs.
pub struct Geometry<'a> {
    /// Box edges.
    pub box_len: Vector3<f64>,
    /// Centres (inside the box or not: they are folded).
    pub pos: &'a [Vector3<f64>],
    /// Unit axes.
    pub axis: &'a [Vector3<f64>],
    /// Diameters at the current scale.
    pub diam: &'a [f64],
    /// Shaft lengths at the current scale.
    pub len: &'a [f64],
}

/// A Verlet list of candidate pairs.
#[derive(Clone, Debug, Default)]
pub struct PairList {
    /// Candidate pairs `(i, j)`, `i < j`, sorted.
    pub pairs: Vec<(u32, u32)>,
    ref_pos: Vec<Vector3<f64>>,
    ref_axis: Vec<Vector3<f64>>,
    ref_scale: f64,
    skin: f64,
    builds: u64,
    repairs: u64,
    /// Movers mended since the last build: their sum is bounded like one repair's, so a
    /// list mended again and again (whose extra pairs pile up) is rebuilt in time.
    mended: usize,
    /// [`PairList::repair`]'s search grid over the references (made at the first repair
    /// after a build, with the diameters `grid_d` at the list's scale), and the particles
    /// mended since it was made (their cells are stale): listed, and flagged.
    grid: Levels,
    grid_made: bool,
    /// The number of pairs the last build found.
    built_pairs: usize,
    grid_d: Vec<f64>,
    late: Vec<u32>,
    late_flag: Vec<bool>,
    /// The merge buffer of [`PairList::repair`] (the previous pairs, kept for reuse).
    merge: Vec<(u32, u32)>,
    // Transposed index for the parallel force sum, rebuilt lazily after each build.
    transposed_at: u64,
    first_start: Vec<u32>,
    second_start: Vec<u32>,
    second: Vec<u32>,
}

impl PairList {
    /// An empty list that must be built before use.
    pub fn new() -> Self {
        PairList {
            ref_scale: f64::NEG_INFINITY,
            ..Default::default()
        }
    }

    /// Heap bytes held by the list's buffers (their capacities): the pairs with their
    /// transposed index, and the reference positions and axes.
    pub fn heap_bytes(&self) -> (usize, usize) {
        (
            vec_bytes(&self.pairs)
                + vec_bytes(&self.first_start)
                + vec_bytes(&self.second_start)
                + vec_bytes(&self.second),
            vec_bytes(&self.ref_pos) + vec_bytes(&self.ref_axis),
        )
    }

    /// Prepares [`PairList::first_range`] and [`PairList::as_second`] for `n` particles.
    pub fn ensure_transpose(&mut self, n: usize) {
        if self.transposed_at == self.builds && self.first_start.len() == n + 1 {
            return;
        }
        self.first_start.clear();
        self.first_start.resize(n + 1, 0);
        self.second_start.clear();
        self.second_start.resize(n + 1, 0);
        for &(i, j) in &self.pairs {
            self.first_start[i as usize + 1] += 1;
            self.second_start[j as usize + 1] += 1;
        }
        for k in 0..n {
            self.first_start[k + 1] += self.first_start[k];
            self.second_start[k + 1] += self.second_start[k];
        }
        let mut fill = self.second_start.clone();
        self.second.clear();
        self.second.resize(self.pairs.len(), 0);
        // Scanning the sorted pairs keeps each particle's entries in increasing `i`.
        for (q, &(_, j)) in self.pairs.iter().enumerate() {
            self.second[fill[j as usize] as usize] = q as u32;
            fill[j as usize] += 1;
        }
        self.transposed_at = self.builds;
    }

    /// Indices of the pairs `(k, j)` (particle `k` first), in list order.
    /// Needs [`PairList::ensure_transpose`].
    pub fn first_range(&self, k: usize) -> std::ops::Range<usize> {
        self.first_start[k] as usize..self.first_start[k + 1] as usize
    }

    /// Indices of the pairs `(i, k)` (particle `k` second), in increasing `i`.
    /// Needs [`PairList::ensure_transpose`].
    pub fn as_second(&self, k: usize) -> &[u32] {
        &self.second[self.second_start[k] as usize..self.second_start[k + 1] as usize]
    }

    /// Number of builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Whether the list still holds every pair closer than contact at `scale`
    /// (`g.diam`/`g.len` are taken at `scale`; the list remembers its own).
    pub fn is_valid(&self, g: &Geometry, scale: f64, rods: bool) -> bool {
        if self.ref_pos.len() != g.pos.len() || scale > self.ref_scale {
            return false;
        }
        let limit = 0.5 * self.skin;
        let limit2 = limit * limit;
        // The packer keeps its centres in the box: then the cheap minimum image applies.
        let image = |d: Vector3<f64>| minimum_image_fast(d, g.box_len);
        if !rods {
            return g
                .pos
                .iter()
                .zip(&self.ref_pos)
                .all(|(p, q)| image(p - q).norm_squared() <= limit2);
        }
        let grow = self.ref_scale / scale;
        for i in 0..g.pos.len() {
            let dr = image(g.pos[i] - self.ref_pos[i]).norm();
            let du = (g.axis[i] - self.ref_axis[i]).norm();
            if dr + 0.5 * g.len[i] * grow * du > limit {
                return false;
            }
        }
        true
    }

    /// Mends an expired list of spheres (or ellipsoids' bounding spheres) in place when
    /// at most `max_movers` particles, counted over every repair since the last build,
    /// have moved more than half the skin since their reference position, and returns
    /// whether it did (otherwise the list must be
    /// rebuilt). Each such mover takes its current centre as its new reference and gains
    /// every partner whose reference lies within `σ + skin` of it, `σ` at the list's
    /// scale: found in a size-class grid ([`Levels`]) made over the references at the
    /// first repair after a build, and among the particles mended since, one by one (at
    /// most `max_movers`). The list then again holds every pair
    /// whose references are within `σ + skin`, so [`PairList::is_valid`]'s half-skin
    /// test against the references keeps it exact: every pair closer than contact is
    /// listed, in the same sorted order. It only ever adds pairs, and extra pairs change
    /// the cost, never a result.
    ///
    /// Moves in the first iterations of a wide size distribution at ε = 0.3 are the case:
    /// a few dozen small spheres pressed by large ones outrun a skin that all the others
    /// keep inside, and rebuilding the whole list for them every iteration cost three
    /// times the iterations themselves (docs/PERFORMANCE.md, "list repair").
    pub fn repair(&mut self, g: &Geometry, scale: f64, rods: bool, max_movers: usize) -> bool {
        let n = g.pos.len();
        if rods || self.ref_pos.len() != n || scale > self.ref_scale || g.diam.len() != n {
            return false;
        }
        let l = g.box_len;
        let image = |d: Vector3<f64>| minimum_image_fast(d, l);
        let limit = 0.5 * self.skin;
        let limit2 = limit * limit;
        let mut movers: Vec<u32> = Vec::new();
        for (i, (p, q)) in g.pos.iter().zip(&self.ref_pos).enumerate() {
            if image(p - q).norm_squared() > limit2 {
                if self.mended + movers.len() == max_movers {
                    return false;
                }
                movers.push(i as u32);
            }
        }
        if movers.is_empty() {
            return true;
        }
        // Mends only add pairs: a list grown by a quarter since its build is rebuilt
        // (its stale extra pairs cost every iteration).
        if 4 * self.pairs.len() > 5 * self.built_pairs {
            return false;
        }
        // The search grid over the references, once per list: diameters at the list's
        // own scale (a hair larger, so that the rounding of the rescaling cannot drop a
        // pair the build would have kept). Its cells hold every reference as it was when
        // the grid was made; references mended since ("late") are checked one by one.
        let grow = self.ref_scale / scale * (1.0 + 1e-12);
        if !self.grid_made {
            self.grid_d.clear();
            self.grid_d.extend(g.diam.iter().map(|d| d * grow));
            let centre: Vec<Vector3<f64>> = self.ref_pos.iter().map(|p| wrap_vec(*p, l)).collect();
            self.grid.build(&centre, &self.grid_d, self.skin, l);
            self.late_flag.clear();
            self.late_flag.resize(n, false);
            self.late.clear();
            self.grid_made = true;
        }
        for &i in &movers {
            self.ref_pos[i as usize] = g.pos[i as usize];
            if !self.late_flag[i as usize] {
                self.late_flag[i as usize] = true;
                self.late.push(i);
            }
        }
        let mut added: Vec<(u32, u32)> = Vec::new();
        let (grid, grid_d, late, late_flag) =
            (&self.grid, &self.grid_d, &self.late, &self.late_flag);
        let refs = &self.ref_pos;
        let skin = self.skin;
        let mut pair = |i: u32, j: u32| {
            let (iu, ju) = (i as usize, j as usize);
            let reach = 0.5 * (grid_d[iu] + grid_d[ju]) + skin;
            if ju != iu && image(refs[ju] - refs[iu]).norm_squared() < reach * reach {
                added.push((i.min(j), i.max(j)));
            }
        };
        for &i in &movers {
            let xi = wrap_vec(refs[i as usize], l);
            grid.candidates(&xi, grid_d[i as usize], |j| {
                if !late_flag[j as usize] {
                    pair(i, j);
                }
            });
            for &j in late {
                pair(i, j);
            }
        }
        added.sort_unstable();
        added.dedup();
        // Merge the sorted additions into the sorted list, once each: the list's runs
        // between them are copied whole (the additions are few).
        let old = std::mem::take(&mut self.pairs);
        let mut merged = std::mem::take(&mut self.merge);
        merged.clear();
        merged.reserve(old.len() + added.len());
        let mut a = 0;
        for &next in &added {
            let k = a + old[a..].partition_point(|&q| q < next);
            merged.extend_from_slice(&old[a..k]);
            a = k;
            if old.get(a) != Some(&next) {
                merged.push(next);
            }
        }
        merged.extend_from_slice(&old[a..]);
        self.pairs = merged;
        self.merge = old;
        self.repairs += 1;
        self.mended += movers.len();
        // The transposed index no longer matches the pairs.
        self.transposed_at = u64::MAX;
        true
    }

    /// Number of repairs ([`PairList::repair`]) so far.
    pub fn repairs(&self) -> u64 {
        self.repairs
    }

    /// Rebuilds the list for the geometry at `scale` with the given skin.
    pub fn build(&mut self, g: &Geometry, scale: f64, skin: f64, rods: bool) {
        self.build_with(g, scale, skin, rods, false);
    }

    /// [`PairList::build`], on the threads of the current rayon pool when `parallel`
    /// (the list is the same).
    pub fn build_with(&mut self, g: &Geometry, scale: f64, skin: f64, rods: bool, parallel: bool) {
        self.build_pairs(g, scale, skin, rods, parallel);
        self.built_pairs = self.pairs.len();
    }

    fn build_pairs(&mut self, g: &Geometry, scale: f64, skin: f64, rods: bool, parallel: bool) {
        let n = g.pos.len();
        self.pairs.clear();
        self.mended = 0;
        self.grid_made = false;
        self.skin = skin;
        self.ref_scale = scale;
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(g.pos);
        self.ref_axis.clear();
        self.ref_axis.extend_from_slice(g.axis);
        self.builds += 1;
        let l = g.box_len;
        let d_max = g.diam.iter().cloned().fold(0.0, f64::max);
        let l_max = g.len.iter().cloned().fold(0.0, f64::max);
        let grid = Sampling::new(d_max, l_max, skin, l);

        // Samples: (particle, point).
        let mut owner: Vec<u32> = Vec::with_capacity(n);
        let mut pts: Vec<Vector3<f64>> = Vec::with_capacity(n);
        for i in 0..n {
            let m = grid.pieces(g.len[i]);
            for k in 0..m {
                let lam = Sampling::offset(g.len[i], k, m);
                owner.push(i as u32);
                pts.push(wrap_vec(g.pos[i] + g.axis[i] * lam, l));
            }
        }

        // Centres folded into the box once, so that pairs take the cheap minimum image.
        let centre: Vec<Vector3<f64>> = g.pos.iter().map(|p| wrap_vec(*p, l)).collect();
        // Rods: the centres are close enough for the shafts to be within reach.
        let near = |i: usize, j: usize| -> bool {
            let r = minimum_image_inside(centre[j] - centre[i], l);
            let reach = 0.5 * (g.diam[i] + g.diam[j]) + skin;
            let ext = 0.5 * (g.len[i] + g.len[j]) + reach;
            r.norm_squared() < ext * ext
        };
        // The pair is within contact + skin.
        let keep = |i: usize, j: usize| -> bool {
            let r = minimum_image_inside(centre[j] - centre[i], l);
            let sigma = 0.5 * (g.diam[i] + g.diam[j]);
            let reach = sigma + skin;
            if rods {
                let c = shaft_shaft(r, g.axis[i], 0.5 * g.len[i], g.axis[j], 0.5 * g.len[j]);
                c.dist2 < reach * reach
            } else {
                r.norm_squared() < reach * reach
            }
        };

        let d_min = g.diam.iter().cloned().fold(f64::INFINITY, f64::min);
        // (Whatever the box: a class's grid may have fewer than 3 cells per edge.)
        if !rods && Levels::wide(d_min, d_max) {
            self.build_levels(&centre, g, skin, parallel);
            return;
        }

        if grid.brute() {
            for i in 0..n {
                for j in i + 1..n {
                    if keep(i, j) {
                        self.pairs.push((i as u32, j as u32));
                    }
                }
            }
            return;
        }

        // Counting sort of samples into cells (keeps particle order inside a cell).
        let ncells = grid.ncells();
        let mut start = vec![0u32; ncells + 1];
        let cells: Vec<usize> = pts.iter().map(|p| grid.cell_of(p)).collect();
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 0..ncells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        // Each cell lists the owners of its samples (not the samples: one indirection
        // less in the hot loop).
        let mut items = vec![0u32; pts.len()];
        for (k, &c) in cells.iter().enumerate() {
            items[fill[c] as usize] = owner[k];
            fill[c] += 1;
        }
        // First sample of each particle.
        let mut first = vec![0usize; n + 1];
        for &o in &owner {
            first[o as usize + 1] += 1;
        }
        for i in 0..n {
            first[i + 1] += first[i];
        }

        // Each cell and each partner is visited once per particle: stamps instead of a
        // sort of duplicates (a long rod's samples share most of their neighbour cells).
        let collect = |range: std::ops::Range<usize>, out: &mut Vec<(u32, u32)>| {
            let mut cand: Vec<u32> = Vec::new();
            let mut cell_stamp = vec![u32::MAX; ncells];
            let mut partner_stamp = vec![u32::MAX; n];
            for i in range {
                cand.clear();
                let stamp = i as u32;
                let mut prev = usize::MAX;
                for &c in &cells[first[i]..first[i + 1]] {
                    // Consecutive samples of a long rod often share a cell (and then its
                    // 27 neighbours): skip the repeats.
                    if c == prev {
                        continue;
                    }
                    prev = c;
                    grid.around(c, |cc| {
                        if cell_stamp[cc] == stamp {
                            return;
                        }
                        cell_stamp[cc] = stamp;
                        for &j in &items[start[cc] as usize..start[cc + 1] as usize] {
                            if j > stamp && partner_stamp[j as usize] != stamp {
                                partner_stamp[j as usize] = stamp;
                                cand.push(j);
                            }
                        }
                    });
                }
                // Test first, then sort the few that are kept. The tests compact the
                // candidates in place without branching on the outcome (which is random
                // from candidate to candidate): for rods, the centre-distance bound
                // first, then the shaft distance of the survivors.
                let mut m = 0;
                if rods {
                    for q in 0..cand.len() {
                        let j = cand[q];
                        cand[m] = j;
                        m += near(i, j as usize) as usize;
                    }
                    cand.truncate(m);
                    m = 0;
                }
                for q in 0..cand.len() {
                    let j = cand[q];
                    cand[m] = j;
                    m += keep(i, j as usize) as usize;
                }
                let from = out.len();
                out.extend(cand[..m].iter().map(|&j| (i as u32, j)));
                out[from..].sort_unstable();
            }
        };
        self.collect_pairs(n, parallel, collect);
    }
}

impl PairList {
    /// Appends the pairs that `collect` gives for the particles `0..n`: in ranges in
    /// parallel (in the caller's rayon pool) when asked and worth it, concatenated in
    /// order, so the list is the one a single thread builds.
    fn collect_pairs(
        &mut self,
        n: usize,
        parallel: bool,
        collect: impl Fn(std::ops::Range<usize>, &mut Vec<(u32, u32)>) + Sync,
    ) {
        if parallel && n >= 2048 {
            use rayon::prelude::*;
            let chunk = n.div_ceil(4 * rayon::current_num_threads()).max(512);
            let parts: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(chunk))
                .into_par_iter()
                .map(|k| {
                    let mut out = Vec::new();
                    collect(k * chunk..((k + 1) * chunk).min(n), &mut out);
                    out
                })
                .collect();
            for part in parts {
                self.pairs.extend_from_slice(&part);
            }
        } else {
            let mut out = std::mem::take(&mut self.pairs);
            collect(0..n, &mut out);
            self.pairs = out;
        }
    }

    /// The build of a wide sphere scene: each particle's partners of higher index from
    /// the size classes' grids ([`Levels`]) within `σ + skin`, sorted. The candidates
    /// are compacted in place without branching on the outcome (a partner of higher
    /// index, then one within reach: both random from candidate to candidate). The
    /// spheres' test is written here rather than taken from `build_pairs`' `keep`: through
    /// that closure a build of the 1 : 3 mixture cost about 10 % more.
    fn build_levels(&mut self, centre: &[Vector3<f64>], g: &Geometry, skin: f64, parallel: bool) {
        let n = centre.len();
        let l = g.box_len;
        let diam = g.diam;
        let mut levels = Levels::default();
        levels.build(centre, diam, skin, l);
        let collect = |range: std::ops::Range<usize>, out: &mut Vec<(u32, u32)>| {
            // Written by index (each particle is a candidate at most once).
            let mut cand = vec![0u32; n];
            for i in range {
                let above = i as u32;
                let mut m = 0;
                levels.cells_near(&centre[i], diam[i], |items| {
                    for &j in items {
                        cand[m] = j;
                        m += (j > above) as usize;
                    }
                });
                let (xi, di) = (centre[i], diam[i]);
                let mut k = 0;
                for q in 0..m {
                    let j = cand[q];
                    let r = minimum_image_inside(centre[j as usize] - xi, l);
                    let reach = 0.5 * (di + diam[j as usize]) + skin;
                    cand[k] = j;
                    k += (r.norm_squared() < reach * reach) as usize;
                }
                cand[..k].sort_unstable();
                out.extend(cand[..k].iter().map(|&j| (i as u32, j)));
            }
        };
        self.collect_pairs(n, parallel, collect);
    }
}

/// All pairs `(i, j)`, `i < j`, whose shafts are closer than `σ_ij + skin`, by brute
/// force over the minimum image (the oracle of the tests).
pub fn brute_force_pairs(g: &Geometry, skin: f64) -> Vec<(u32, u32)> {
    let n = g.pos.len();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let r = minimum_image(g.pos[j] - g.pos[i], g.box_len);
            let reach = 0.5 * (g.diam[i] + g.diam[j]) + skin;
            let c = shaft_shaft(r, g.axis[i], 0.5 * g.len[i], g.axis[j], 0.5 * g.len[j]);
            if c.dist2 < reach * reach {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::PortableRng;

    /// Every pair `(i, j)`, `i < j`, whose centres are closer than `σ_ij` now, by brute
    /// force.
    fn touching(pos: &[Vector3<f64>], diam: &[f64], l: f64) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let s = 0.5 * (diam[i] + diam[j]);
                if minimum_image(pos[j] - pos[i], Vector3::repeat(l)).norm_squared() < s * s {
                    out.push((i as u32, j as u32));
                }
            }
        }
        out
    }

    /// A mended list stays exact: after a build, move a few particles far (up to three
    /// skins) and the rest by less than half the skin, mend, and the list holds every
    /// pair closer than contact, sorted and once each, and is valid; after more small
    /// moves (within half a skin of the movers' new references) it still holds every
    /// touching pair. Too many movers, a grown scale, or rods are refused.
    #[test]
    fn a_mended_list_holds_every_touching_pair() {
        let (n, l) = (800, 12.0);
        // Spheres: the half list's geometry has zero shafts along some axis.
        let (axis, len) = (vec![Vector3::z(); n], vec![0.0; n]);
        let mut rng = PortableRng::new(3);
        let mut pos: Vec<Vector3<f64>> = (0..n)
            .map(|_| Vector3::new(rng.uniform() * l, rng.uniform() * l, rng.uniform() * l))
            .collect();
        // Lognormal-like spread over a ratio of about 4 (a wide scene) and one size.
        for wide in [true, false] {
            let diam: Vec<f64> = (0..n)
                .map(|_| {
                    if wide {
                        0.6 * (1.4 * rng.uniform()).exp()
                    } else {
                        1.0
                    }
                })
                .collect();
            let skin = 0.3;
            let mut list = PairList::new();
            let g = Geometry {
                box_len: Vector3::repeat(l),
                pos: &pos,
                axis: &axis,
                diam: &diam,
                len: &len,
            };
            list.build(&g, 1.0, skin, false);
            let mut moved = pos.clone();
            let fold = |p: Vector3<f64>| wrap_vec(p, Vector3::repeat(l));
            for (i, p) in moved.iter_mut().enumerate() {
                let far = i % 97 == 0;
                let step = if far { 3.0 * skin } else { 0.49 * skin };
                let u = Vector3::new(
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                    rng.uniform() - 0.5,
                )
                .normalize();
                *p = fold(*p + u * step * rng.uniform().max(if far { 0.2 } else { 0.0 }));
            }
            let g = Geometry {
                box_len: Vector3::repeat(l),
                pos: &moved,
                axis: &axis,
                diam: &diam,
                len: &len,
            };
            assert!(
                !list.repair(&g, 1.0, false, 3),
                "too many movers are refused"
            );
            assert!(!list.repair(&g, 1.1, false, 64), "a grown scale is refused");
            assert!(!list.repair(&g, 1.0, true, 64), "rods are refused");
            assert!(!list.is_valid(&g, 1.0, false), "the moves expired the list");
            assert!(list.repair(&g, 1.0, false, 64), "a few movers are mended");
            assert_eq!(list.repairs(), 1);
            assert!(list.is_valid(&g, 1.0, false), "valid after the repair");
            let check = |list: &PairList, p: &[Vector3<f64>], what: &str| {
                assert!(
                    list.pairs.windows(2).all(|w| w[0] < w[1]),
                    "{what}: sorted once"
                );
                for pair in touching(p, &diam, l) {
                    assert!(
                        list.pairs.binary_search(&pair).is_ok(),
                        "{what}: {pair:?} missing"
                    );
                }
            };
            check(&list, &moved, "after the repair");
            // Small moves from the references: at most half a skin in all.
            let refs = list.ref_pos.clone();
            let again: Vec<Vector3<f64>> = refs
                .iter()
                .map(|r| {
                    let u = Vector3::new(
                        rng.uniform() - 0.5,
                        rng.uniform() - 0.5,
                        rng.uniform() - 0.5,
                    )
                    .normalize();
                    fold(*r + u * 0.499 * skin)
                })
                .collect();
            let g = Geometry {
                box_len: Vector3::repeat(l),
                pos: &again,
                axis: &axis,
                diam: &diam,
                len: &len,
            };
            assert!(list.is_valid(&g, 1.0, false));
            check(&list, &again, "after further moves within half a skin");
            // A second repair (the grid made by the first, its movers now "late"): other
            // particles, and the first repair's movers again, move far.
            let mut third = again.clone();
            for (i, p) in third.iter_mut().enumerate() {
                if i % 89 == 1 || i % 97 == 0 {
                    let u = Vector3::new(
                        rng.uniform() - 0.5,
                        rng.uniform() - 0.5,
                        rng.uniform() - 0.5,
                    )
                    .normalize();
                    *p = fold(*p + u * skin * (0.6 + 2.0 * rng.uniform()));
                }
            }
            // Particle 1 lands on particle 0, a mover of both repairs (so neither is in
            // the grid where it now is).
            third[1] = fold(third[0] + Vector3::new(0.3 * diam[0], 0.0, 0.0));
            let g = Geometry {
                box_len: Vector3::repeat(l),
                pos: &third,
                axis: &axis,
                diam: &diam,
                len: &len,
            };
            assert!(!list.is_valid(&g, 1.0, false));
            assert!(list.repair(&g, 1.0, false, 64), "a second repair");
            assert!(list.is_valid(&g, 1.0, false));
            check(&list, &third, "after a second repair");
            // A mender that only added pairs: the old ones are all still there.
            let mut rebuilt = PairList::new();
            rebuilt.build(
                &Geometry {
                    box_len: Vector3::repeat(l),
                    pos: &pos,
                    axis: &axis,
                    diam: &diam,
                    len: &len,
                },
                1.0,
                skin,
                false,
            );
            assert!(rebuilt
                .pairs
                .iter()
                .all(|p| list.pairs.binary_search(p).is_ok()));
            pos = moved;
        }
    }
}
