//! Size distributions: the diameters of a scene's particles drawn from a distribution
//! (lognormal, normal, uniform, power law), a discrete mixture (by number or by volume
//! fraction, or a binary mixture by its size ratio and small-sphere volume fraction), a
//! list of diameters or a sieve table, and the sampled sizes' statistics.
//!
//! A distribution makes one species whose particles carry their own diameters
//! ([`Sizes`], with its moments, so that the excluded volume and the start rule cost
//! O(1) per species: `contraction.rs`). The continuous distributions have mean 1 (the
//! reference diameter, the unit of length) and polydispersity `δ = sd/mean`; mixtures
//! and tables keep their sizes as given (a binary mixture's small spheres have diameter
//! 1, its large ones the size ratio: [`binary_table`]). The diameters are drawn from the seed's own
//! size stream ([`crate::rng::SIZE_STREAM`]), independent of the stream that places the
//! particles, with transcendental functions from a software libm ([`crate::rng::ln`],
//! [`crate::rng::exp`]) so that the same seed gives the same bits everywhere.
//! docs/ALGORITHM.md, "Size distributions", states how each is sampled.

use std::sync::Arc;

use crate::param::error::ParamError;
use crate::param::table::Param;
use crate::rng::{exp, ln, pow, PortableRng, LENGTH_STREAM, SIZE_STREAM};

/// A size distribution's kind: the row `size_dist`, written by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SizeDist {
    /// `ln d` normal, mean 1 and `sd = δ`: `σ² = ln(1 + δ²)`, `μ = −σ²/2`.
    Lognormal = 1,
    /// Normal, truncated at ±3 of its σ (resampled outside), σ chosen so that the
    /// truncated distribution has `sd = δ` exactly.
    Normal = 2,
    /// Uniform on `[1 − √3 δ, 1 + √3 δ]`.
    Uniform = 3,
    /// Number density `∝ d^(−a)` (`a` = `size_exponent`; 3.5 is Fuller's curve, mass
    /// passing `∝ d^0.5`) on `[d_min, r d_min]`, the ratio `r` set by `δ`, scaled to mean 1.
    PowerLaw = 4,
    /// The table's sizes with its number fractions.
    NumberMix = 5,
    /// The table's sizes with its volume fractions.
    VolumeMix = 6,
    /// A list of diameters: used as they are when it holds `n`, else drawn from with
    /// replacement.
    List = 7,
    /// A sieve table: cumulative mass fraction against size, mass spread uniformly in
    /// `d` within each class.
    Sieve = 8,
    /// Two sizes by parameters, not a table: small spheres of diameter 1 and large ones
    /// of diameter `r` (`size_ratio`), the small ones `x` of the volume (`size_small`);
    /// sampled as the volume mixture of [`binary_table`], bit for bit.
    Binary = 9,
}

impl SizeDist {
    /// Every kind, in code order (code = index + 1).
    pub const ALL: [SizeDist; 9] = [
        SizeDist::Lognormal,
        SizeDist::Normal,
        SizeDist::Uniform,
        SizeDist::PowerLaw,
        SizeDist::NumberMix,
        SizeDist::VolumeMix,
        SizeDist::List,
        SizeDist::Sieve,
        SizeDist::Binary,
    ];

    /// The names, in code order (the row's domain). A new kind is appended: the codes
    /// are stored in databases.
    pub const NAMES: [&'static str; 9] = [
        "lognormal",
        "normal",
        "uniform",
        "powerlaw",
        "number-mix",
        "volume-mix",
        "list",
        "sieve",
        "binary",
    ];

    /// Its name (as flags, sweep files and the canonical JSON write it).
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize - 1]
    }

    /// The kind of a name.
    pub fn from_name(name: &str) -> Option<SizeDist> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }

    /// The kind of a code (the row's integer value).
    pub fn from_code(code: u64) -> Option<SizeDist> {
        (1..=Self::ALL.len() as u64)
            .contains(&code)
            .then(|| Self::ALL[code as usize - 1])
    }

    /// Whether it is given by `δ` (`size_sd`), not by a table.
    pub fn continuous(self) -> bool {
        (self as u64) <= 4
    }

    /// Whether it is given by a size table (`size_mix` or `size_file`): the mixtures,
    /// lists and sieve tables; not the continuous kinds, nor `binary` (its parameters).
    pub fn tabulated(self) -> bool {
        matches!(
            self,
            SizeDist::NumberMix | SizeDist::VolumeMix | SizeDist::List | SizeDist::Sieve
        )
    }
}

impl std::fmt::Display for SizeDist {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for SizeDist {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for SizeDist {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<SizeDist, D::Error> {
        let name = String::deserialize(d)?;
        SizeDist::from_name(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown size_dist {name:?} (known: {})",
                SizeDist::NAMES.join(", ")
            ))
        })
    }
}

/// The rows of a tabulated distribution (`number-mix`, `volume-mix`: size and fraction;
/// `sieve`: size and cumulative mass fraction; `list`: size and 1), as the canonical JSON
/// holds them (`size_table`), so that a file's content is part of a job's identity.
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(transparent)
)]
pub struct SizeTable(pub Vec<[f64; 2]>);

/// Most rows a size table may hold.
pub const MAX_TABLE_ROWS: usize = crate::param::table::MAX_PARTICLES;

/// Largest size ratio `d_max / d_min` a power law may need (its `δ` and exponent set it).
pub const MAX_POWER_RATIO: f64 = 100.0;

/// Largest `δ` of the normal distribution: its smallest diameter `1 − 3σ` stays above
/// 0.08 (σ = δ / 0.98658).
pub const MAX_NORMAL_SD: f64 = 0.3;

/// Largest `δ` of the uniform distribution: its smallest diameter `1 − √3 δ` is 0.134
/// there (a size ratio of 7.5); at `1/√3` it would be 0.
pub const MAX_UNIFORM_SD: f64 = 0.5;

/// The standard deviation of the standard normal truncated at ±3:
/// `√(1 − 2·3 φ(3) / (2Φ(3) − 1))`, with `φ(3) = e^{−4.5}/√(2π)` and
/// `2Φ(3) − 1 = erf(3/√2) = 0.9973002039367398`.
pub const TRUNCATED_SD_3: f64 = 0.986_578_392_558_108_6;

/// A distribution as the parameters give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizeSpec<'a> {
    /// The kind.
    pub dist: SizeDist,
    /// `δ` (continuous kinds).
    pub sd: Option<f64>,
    /// The power law's exponent `a`.
    pub exponent: Option<f64>,
    /// The table (tabulated kinds).
    pub table: Option<&'a SizeTable>,
    /// A binary mixture's size ratio `d_large / d_small` (`size_ratio`).
    pub ratio: Option<f64>,
    /// A binary mixture's volume fraction of the small spheres (`size_small`).
    pub small: Option<f64>,
}

impl SizeSpec<'static> {
    /// A continuous distribution (lognormal, normal, uniform, power law at its default
    /// exponent) of polydispersity `sd`, nothing else given.
    pub fn continuous(dist: SizeDist, sd: f64) -> SizeSpec<'static> {
        SizeSpec {
            dist,
            sd: Some(sd),
            exponent: None,
            table: None,
            ratio: None,
            small: None,
        }
    }
}

impl<'a> SizeSpec<'a> {
    /// A tabulated distribution (a mixture by number or volume, a list of diameters, a
    /// sieve table) of `table`, nothing else given.
    pub fn tabulated(dist: SizeDist, table: &'a SizeTable) -> SizeSpec<'a> {
        SizeSpec {
            dist,
            sd: None,
            exponent: None,
            table: Some(table),
            ratio: None,
            small: None,
        }
    }
}

fn refuse(param: Param, value: impl std::fmt::Display, why: impl Into<String>) -> ParamError {
    ParamError::Sizes {
        param,
        value: value.to_string(),
        why: why.into(),
    }
}

impl SizeSpec<'_> {
    /// Checks that the distribution can be sampled for `n` particles: `δ` within the
    /// kind's own limit, the table's rows (a refusal names the row, counted from 1).
    pub fn check(&self, n: usize) -> Result<(), ParamError> {
        let sd = self.sd.unwrap_or(0.0);
        match self.dist {
            SizeDist::Normal if sd > MAX_NORMAL_SD => {
                return Err(refuse(
                    Param::SizeSd,
                    sd,
                    format!(
                        "the normal distribution takes size_sd <= {MAX_NORMAL_SD} (it is cut \
                         at +-3 sigma, and its smallest diameter 1 - 3 sigma must stay > 0)"
                    ),
                ))
            }
            SizeDist::Uniform if sd > MAX_UNIFORM_SD => {
                return Err(refuse(
                    Param::SizeSd,
                    sd,
                    format!(
                        "the uniform distribution takes size_sd <= {MAX_UNIFORM_SD} (its \
                         smallest diameter is 1 - sqrt(3) size_sd)"
                    ),
                ))
            }
            SizeDist::PowerLaw => {
                let a = self.exponent.unwrap_or(DEFAULT_EXPONENT);
                let max = power_sd(a, MAX_POWER_RATIO);
                if sd > max {
                    return Err(refuse(
                        Param::SizeSd,
                        sd,
                        format!(
                            "a power law of exponent {a} reaches at most size_sd = {max:.4} \
                             at the largest size ratio allowed, {MAX_POWER_RATIO}"
                        ),
                    ));
                }
            }
            _ => {}
        }
        if self.dist.continuous() {
            return Ok(());
        }
        if self.dist == SizeDist::Binary {
            return self.check_binary(n);
        }
        let Some(t) = self.table.filter(|t| !t.0.is_empty()) else {
            return Err(refuse(
                Param::SizeDist,
                self.dist,
                "needs a size table (--size-mix or --size-file; sweep key size_mix or \
                 size_file)",
            ));
        };
        check_table(self.dist, t, Some(n)).map_err(|(row, why)| {
            refuse(
                Param::SizeDist,
                self.dist,
                format!("size table row {row}: {why}"),
            )
        })
    }
}

impl SizeSpec<'_> {
    /// A binary mixture: both parameters given, and each size present at `x` strictly
    /// between 0 and 1 (the volume fractions turned into counts by the volume mixture's
    /// rule, [`mixture_counts`]).
    fn check_binary(&self, n: usize) -> Result<(), ParamError> {
        let (Some(r), Some(x)) = (self.ratio, self.small) else {
            return Err(refuse(
                Param::SizeDist,
                self.dist,
                "a binary mixture needs size_ratio (d_large/d_small) and size_small (the \
                 small spheres' volume fraction)",
            ));
        };
        let t = binary_table(r, x);
        let counts = mixture_counts(SizeDist::VolumeMix, &t, n);
        if t.0.len() == 2 {
            if let Some(i) = counts.iter().position(|c| *c == 0) {
                let (which, to) = if i == 0 {
                    ("small", "raise size_small")
                } else {
                    ("large", "lower size_small")
                };
                return Err(refuse(
                    Param::SizeSmall,
                    x,
                    format!(
                        "at size_ratio {r} and n = {n} the {which} spheres get no particle \
                         (size_small is their share of the volume): raise n, {to}, or give \
                         size_small 0 or 1 for one size"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The volume mixture a binary mixture is: small spheres of diameter 1 (the unit of
/// length, not rescaled to mean 1) and large ones of diameter `ratio`, with volume
/// fractions `small` and `1 − small`: the table `[[1, small], [ratio, 1 − small]]`.
/// One size where there is one: `small` 0 gives `[[ratio, 1]]`, `small` 1 and `ratio` 1
/// give `[[1, 1]]` (the same diameters as the two-row table, which at `ratio` 1 are all 1,
/// and which the volume mixture refuses at a fraction of 0).
pub fn binary_table(ratio: f64, small: f64) -> SizeTable {
    if small <= 0.0 {
        SizeTable(vec![[ratio, 1.0]])
    } else if small >= 1.0 || ratio == 1.0 {
        SizeTable(vec![[1.0, 1.0]])
    } else {
        SizeTable(vec![[1.0, small], [ratio, 1.0 - small]])
    }
}

/// The power law's default exponent: Fuller's curve (mass passing `∝ d^0.5`).
pub const DEFAULT_EXPONENT: f64 = 3.5;

/// Checks a table for a kind at `n` particles (`None`: the rows alone, as a file reader
/// checks them before `n` is known); `Err((row, why))` with the row counted from 1 (0: the
/// table as a whole). What a file reader maps back to the file's line.
pub fn check_table(dist: SizeDist, t: &SizeTable, n: Option<usize>) -> Result<(), (usize, String)> {
    if t.0.is_empty() {
        return Err((0, "the table has no rows".into()));
    }
    if t.0.len() > MAX_TABLE_ROWS {
        return Err((0, format!("{} rows, at most {MAX_TABLE_ROWS}", t.0.len())));
    }
    for (i, [d, f]) in t.0.iter().enumerate() {
        if !(d.is_finite() && *d > 0.0 && *d <= 1e6) {
            return Err((i + 1, format!("size {d} must be in (0, 1e6]")));
        }
        if !f.is_finite() {
            return Err((i + 1, format!("fraction {f} is not a finite number")));
        }
    }
    match dist {
        SizeDist::NumberMix | SizeDist::VolumeMix => {
            for (i, [_, f]) in t.0.iter().enumerate() {
                if *f <= 0.0 {
                    return Err((i + 1, format!("fraction {f} must be > 0")));
                }
            }
            let Some(n) = n else { return Ok(()) };
            let counts = mixture_counts(dist, t, n);
            if let Some(i) = counts.iter().position(|c| *c == 0) {
                return Err((
                    i + 1,
                    format!(
                        "size {} gets no particle of n = {n} at its fraction: raise n or \
                         the fraction",
                        t.0[i][0]
                    ),
                ));
            }
        }
        SizeDist::Sieve => {
            if t.0.len() < 2 {
                return Err((0, "a sieve table needs at least two rows".into()));
            }
            if t.0[0][1] != 0.0 {
                return Err((
                    1,
                    format!(
                        "the first row is the smallest size, with cumulative mass fraction 0, \
                         not {}",
                        t.0[0][1]
                    ),
                ));
            }
            for i in 1..t.0.len() {
                let ([d0, p0], [d1, p1]) = (t.0[i - 1], t.0[i]);
                if d1 <= d0 {
                    return Err((
                        i + 1,
                        format!("size {d1} must be larger than the row above's {d0}"),
                    ));
                }
                if p1 < p0 || p1 > 1.0 {
                    return Err((
                        i + 1,
                        format!(
                            "cumulative mass fraction {p1} must lie between the row above's \
                             {p0} and 1"
                        ),
                    ));
                }
            }
            let last = t.0[t.0.len() - 1][1];
            if last != 1.0 {
                return Err((
                    t.0.len(),
                    format!("the last row's cumulative mass fraction must be 1, not {last}"),
                ));
            }
        }
        _ => {}
    }
    Ok(())
}

/// The counts of a mixture's sizes at `n` particles: number fractions (the table's, or
/// volume fractions divided by `d³`, normalised), rounded by largest remainder (ties to
/// the earlier row) so that they sum to `n`.
pub fn mixture_counts(dist: SizeDist, t: &SizeTable, n: usize) -> Vec<usize> {
    let w: Vec<f64> =
        t.0.iter()
            .map(|[d, f]| match dist {
                SizeDist::VolumeMix => f / (d * d * d),
                _ => *f,
            })
            .collect();
    largest_remainder(&w, n)
}

fn largest_remainder(w: &[f64], n: usize) -> Vec<usize> {
    let total: f64 = w.iter().sum();
    if total.is_nan() || total <= 0.0 || w.is_empty() {
        return vec![0; w.len()];
    }
    let exact: Vec<f64> = w.iter().map(|x| x / total * n as f64).collect();
    let mut counts: Vec<usize> = exact.iter().map(|x| x.floor() as usize).collect();
    let given: usize = counts.iter().sum();
    let mut order: Vec<usize> = (0..w.len()).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (exact[a] - exact[a].floor(), exact[b] - exact[b].floor());
        rb.total_cmp(&ra).then(a.cmp(&b))
    });
    for &i in order.iter().take(n.saturating_sub(given)) {
        counts[i] += 1;
    }
    counts
}

/// `∫_1^r x^(e−1) dx = (r^e − 1)/e` (`ln r` at `e = 0`, by its series near 0).
fn power_integral(e: f64, r: f64) -> f64 {
    let lr = ln(r);
    let x = e * lr;
    if x.abs() < 1e-4 {
        lr * (1.0 + x / 2.0 + x * x / 6.0 + x * x * x / 24.0)
    } else {
        (exp(x) - 1.0) / e
    }
}

/// `E[d^k] / E[d^0]`-style moments of the number density `d^(−a)` on `[1, r]`.
fn power_moments(a: f64, r: f64) -> (f64, f64, f64) {
    let m0 = power_integral(1.0 - a, r);
    let m = |k: f64| power_integral(k + 1.0 - a, r) / m0;
    (m(1.0), m(2.0), m(3.0))
}

/// `δ` of the power law of exponent `a` on `[1, r]`.
pub fn power_sd(a: f64, r: f64) -> f64 {
    let (m1, m2, _) = power_moments(a, r);
    (m2 - m1 * m1).max(0.0).sqrt() / m1
}

/// The size ratio `r` at which the power law of exponent `a` has `δ = sd` (bisection on
/// `ln r` in `(0, ln MAX_POWER_RATIO]`; `δ` grows with `r`).
pub fn power_ratio(a: f64, sd: f64) -> f64 {
    if sd <= 0.0 {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0f64, ln(MAX_POWER_RATIO));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if power_sd(a, exp(mid)) < sd {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    exp(hi)
}

/// Draws the `n` diameters of a checked distribution ([`SizeSpec::check`]) from the size
/// stream of `seed`. Always `n` of them: an unchecked table that gives fewer (empty) is
/// filled with 1, which the check refuses before any run.
pub fn sample(spec: &SizeSpec<'_>, n: usize, seed: u64) -> Vec<f64> {
    let mut d = draw(spec, n, seed);
    d.resize(n, 1.0);
    d
}

fn draw(spec: &SizeSpec<'_>, n: usize, seed: u64) -> Vec<f64> {
    draw_from(spec, n, seed, &mut PortableRng::stream(seed, SIZE_STREAM))
}

fn draw_from(spec: &SizeSpec<'_>, n: usize, seed: u64, rng: &mut PortableRng) -> Vec<f64> {
    let sd = spec.sd.unwrap_or(0.0);
    let mut spare = None;
    match spec.dist {
        SizeDist::Lognormal => {
            let s2 = ln(1.0 + sd * sd);
            let (s, mu) = (s2.sqrt(), -0.5 * s2);
            (0..n)
                .map(|_| exp(mu + s * rng.normal(&mut spare)))
                .collect()
        }
        SizeDist::Normal => {
            let sigma = sd / TRUNCATED_SD_3;
            (0..n)
                .map(|_| loop {
                    let z = rng.normal(&mut spare);
                    if z.abs() <= 3.0 {
                        break 1.0 + sigma * z;
                    }
                })
                .collect()
        }
        SizeDist::Uniform => {
            let h = 3.0f64.sqrt() * sd;
            (0..n)
                .map(|_| 1.0 + h * (2.0 * rng.uniform() - 1.0))
                .collect()
        }
        SizeDist::PowerLaw => {
            let a = spec.exponent.unwrap_or(DEFAULT_EXPONENT);
            let r = power_ratio(a, sd);
            let (m1, _, _) = power_moments(a, r);
            let c = 1.0 - a;
            let rc = if c.abs() < 1e-12 {
                0.0
            } else {
                pow(r, c) - 1.0
            };
            (0..n)
                .map(|_| {
                    let u = rng.uniform();
                    let d = if c.abs() < 1e-12 {
                        exp(u * ln(r))
                    } else {
                        pow(1.0 + u * rc, 1.0 / c)
                    };
                    d.clamp(1.0, r) / m1
                })
                .collect()
        }
        SizeDist::Binary => {
            // the volume mixture of its table: the same counts and diameters, bit for bit
            let (Some(r), Some(x)) = (spec.ratio, spec.small) else {
                return Vec::new();
            };
            let t = binary_table(r, x);
            let mix = SizeSpec {
                dist: SizeDist::VolumeMix,
                table: Some(&t),
                ..*spec
            };
            draw(&mix, n, seed)
        }
        SizeDist::NumberMix | SizeDist::VolumeMix => {
            let t = spec.table.map_or(&[][..], |t| &t.0[..]);
            let counts = mixture_counts(spec.dist, spec.table.unwrap_or(&SizeTable::default()), n);
            t.iter()
                .zip(counts)
                .flat_map(|([d, _], c)| std::iter::repeat_n(*d, c))
                .collect()
        }
        SizeDist::List => {
            let t = spec.table.map_or(&[][..], |t| &t.0[..]);
            if t.is_empty() {
                return Vec::new();
            }
            if t.len() == n {
                t.iter().map(|[d, _]| *d).collect()
            } else {
                (0..n)
                    .map(|_| {
                        let i = ((rng.uniform() * t.len() as f64) as usize).min(t.len() - 1);
                        t[i][0]
                    })
                    .collect()
            }
        }
        SizeDist::Sieve => {
            let t = spec.table.map_or(&[][..], |t| &t.0[..]);
            // number per unit mass of a class [a, b] whose mass is uniform in d: ∝
            // (a⁻² − b⁻²) / (2 (b − a)); counts by largest remainder
            let w: Vec<f64> = t
                .windows(2)
                .map(|p| {
                    let ([a, pa], [b, pb]) = (p[0], p[1]);
                    (pb - pa) * (1.0 / (a * a) - 1.0 / (b * b)) / (2.0 * (b - a))
                })
                .collect();
            let counts = largest_remainder(&w, n);
            let mut out = Vec::with_capacity(n);
            for (p, c) in t.windows(2).zip(counts) {
                let (a, b) = (p[0][0], p[1][0]);
                let (ia, ib) = (1.0 / (a * a), 1.0 / (b * b));
                // number density ∝ d⁻³ on [a, b]: F(d) = (a⁻² − d⁻²)/(a⁻² − b⁻²)
                for _ in 0..c {
                    let u = rng.uniform();
                    out.push((1.0 / (ia - u * (ia - ib)).sqrt()).clamp(a, b));
                }
            }
            out
        }
    }
}

/// The diameters of a sized species and their moments (mean, `E[d²]`, `E[d³]`, summed in
/// particle order), smallest and largest: what the excluded volume, the box and eq. (17)
/// need, in O(1) once made.
#[derive(Clone, Debug, PartialEq)]
pub struct Sizes {
    d: Arc<[f64]>,
    m1: f64,
    m2: f64,
    m3: f64,
    min: f64,
    max: f64,
}

impl Sizes {
    /// The sizes of these diameters.
    pub fn new(d: Vec<f64>) -> Sizes {
        let n = d.len().max(1) as f64;
        let (mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0);
        let (mut min, mut max) = (f64::INFINITY, 0.0f64);
        for &x in &d {
            s1 += x;
            s2 += x * x;
            s3 += x * x * x;
            min = min.min(x);
            max = max.max(x);
        }
        Sizes {
            d: d.into(),
            m1: s1 / n,
            m2: s2 / n,
            m3: s3 / n,
            min,
            max,
        }
    }
    /// The diameters.
    pub fn diameters(&self) -> &[f64] {
        &self.d
    }
    /// `E[d]`, `E[d²]`, `E[d³]`.
    pub fn moments(&self) -> (f64, f64, f64) {
        (self.m1, self.m2, self.m3)
    }
    /// The smallest diameter.
    pub fn min(&self) -> f64 {
        self.min
    }
    /// The largest diameter.
    pub fn max(&self) -> f64 {
        self.max
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Sizes {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&self.d[..], s)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Sizes {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Sizes, D::Error> {
        Ok(Sizes::new(Vec::<f64>::deserialize(d)?))
    }
}

/// The statistics of a set of diameters, as `fbpack pack` prints them and the packing
/// file holds them: mean, `δ = sd/mean` (population sd), skewness
/// `E[(d − mean)³] / sd³`, smallest and largest, and the count.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SizeStats {
    /// Number of diameters.
    pub count: usize,
    /// Mean diameter.
    pub mean: f64,
    /// `sd / mean`.
    pub delta: f64,
    /// Skewness (0 for one size).
    pub skewness: f64,
    /// Smallest diameter.
    pub min: f64,
    /// Largest diameter.
    pub max: f64,
}

impl SizeStats {
    /// The statistics of `d` (two passes: the mean, then the central moments).
    pub fn of(d: &[f64]) -> SizeStats {
        let n = d.len().max(1) as f64;
        let mean = d.iter().sum::<f64>() / n;
        let (mut c2, mut c3) = (0.0, 0.0);
        for &x in d {
            let y = x - mean;
            c2 += y * y;
            c3 += y * y * y;
        }
        let (c2, c3) = (c2 / n, c3 / n);
        let sd = c2.sqrt();
        SizeStats {
            count: d.len(),
            mean,
            delta: sd / mean,
            skewness: if sd > 0.0 { c3 / (sd * sd * sd) } else { 0.0 },
            min: d.iter().copied().fold(f64::INFINITY, f64::min),
            max: d.iter().copied().fold(0.0, f64::max),
        }
    }
}

/// The kinds a length distribution (`length_dist`) takes, by name: the continuous ones
/// with a mean and a `δ`, whose codes are [`SizeDist`]'s (1, 2, 3), so the row's value is a
/// `SizeDist`.
pub const LENGTH_NAMES: [&str; 3] = ["lognormal", "normal", "uniform"];

/// Checks a length distribution before any sampling: its kind one of [`LENGTH_NAMES`] and
/// `δ_γ` (`length_sd`) within the kind's limit ([`MAX_NORMAL_SD`], [`MAX_UNIFORM_SD`]: no
/// aspect ratio reaches 0); a refusal names `length_dist` or `length_sd`. The domain of
/// `length_sd` itself, `[0, 1]`, is the table's (`crate::param::check`).
pub fn check_lengths(dist: SizeDist, sd: f64) -> Result<(), ParamError> {
    match dist {
        SizeDist::Lognormal => Ok(()),
        SizeDist::Normal if sd > MAX_NORMAL_SD => Err(refuse(
            Param::LengthSd,
            sd,
            format!(
                "the normal distribution takes length_sd <= {MAX_NORMAL_SD} (it is cut at \
                 +-3 sigma, and its shortest rod, gamma1 (1 - 3 sigma), must keep gamma > 0)"
            ),
        )),
        SizeDist::Uniform if sd > MAX_UNIFORM_SD => Err(refuse(
            Param::LengthSd,
            sd,
            format!(
                "the uniform distribution takes length_sd <= {MAX_UNIFORM_SD} (its shortest \
                 rod has gamma1 (1 - sqrt(3) length_sd))"
            ),
        )),
        SizeDist::Normal | SizeDist::Uniform => Ok(()),
        other => Err(refuse(
            Param::LengthDist,
            other,
            "the rods' aspect ratios take lognormal, normal or uniform (a mean gamma1 and \
             the spread length_sd)",
        )),
    }
}

/// The `n` aspect ratios of a checked length distribution ([`check_lengths`]):
/// `γ_j = gamma1 · f_j`, the factors `f_j` of mean 1 and `sd = δ` drawn as the diameters of
/// the same kind are (docs/ALGORITHM.md, "Size distributions"), from the seed's own
/// [`LENGTH_STREAM`]: the diameters of a size distribution and the centres and axes stay
/// those of the same seed without lengths.
pub fn sample_lengths(dist: SizeDist, sd: f64, gamma1: f64, n: usize, seed: u64) -> Vec<f64> {
    let spec = SizeSpec::continuous(dist, sd);
    let mut rng = PortableRng::stream(seed, LENGTH_STREAM);
    let mut f = draw_from(&spec, n, seed, &mut rng);
    f.resize(n, 1.0);
    f.into_iter().map(|x| gamma1 * x).collect()
}

/// The per-particle aspect ratios of a species with a length distribution, with their
/// mean, smallest and largest.
#[derive(Clone, Debug, PartialEq)]
pub struct Lengths {
    g: Arc<[f64]>,
    mean: f64,
    min: f64,
    max: f64,
}

impl Lengths {
    /// The lengths of these aspect ratios.
    pub fn new(g: Vec<f64>) -> Lengths {
        let n = g.len().max(1) as f64;
        let mean = g.iter().sum::<f64>() / n;
        let min = g.iter().copied().fold(f64::INFINITY, f64::min);
        let max = g.iter().copied().fold(0.0f64, f64::max);
        Lengths {
            g: g.into(),
            mean,
            min,
            max,
        }
    }
    /// The aspect ratios, one a particle.
    pub fn gammas(&self) -> &[f64] {
        &self.g
    }
    /// `E[γ]`.
    pub fn mean(&self) -> f64 {
        self.mean
    }
    /// The smallest aspect ratio.
    pub fn min(&self) -> f64 {
        self.min
    }
    /// The largest aspect ratio.
    pub fn max(&self) -> f64 {
        self.max
    }
    /// Whether every particle has the same aspect ratio (a `δ_γ` of 0).
    pub fn uniform(&self) -> bool {
        self.g.is_empty() || self.min == self.max
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Lengths {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&self.g[..], s)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Lengths {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Lengths, D::Error> {
        Ok(Lengths::new(Vec::<f64>::deserialize(d)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_codes_round_trip() {
        for (i, d) in SizeDist::ALL.iter().enumerate() {
            assert_eq!(*d as usize, i + 1);
            assert_eq!(SizeDist::from_name(d.name()), Some(*d));
            assert_eq!(SizeDist::from_code(i as u64 + 1), Some(*d));
        }
        assert_eq!(SizeDist::from_code(0), None);
        assert_eq!(SizeDist::from_code(9), Some(SizeDist::Binary));
        assert_eq!(SizeDist::from_code(10), None);
        assert_eq!(SizeDist::from_name("gauss"), None);
    }

    #[test]
    fn largest_remainder_sums_to_n_and_breaks_ties_by_row() {
        assert_eq!(largest_remainder(&[1.0, 1.0, 1.0], 10), vec![4, 3, 3]);
        assert_eq!(largest_remainder(&[0.7, 0.3], 10), vec![7, 3]);
        assert_eq!(largest_remainder(&[2.0, 1.0], 1), vec![1, 0]);
    }

    #[test]
    fn the_power_law_ratio_inverts_its_sd() {
        for &(a, sd) in &[(3.5, 0.3), (0.0, 0.2), (1.0, 0.4), (3.0, 0.5), (4.0, 0.1)] {
            let r = power_ratio(a, sd);
            assert!((power_sd(a, r) - sd).abs() < 1e-9, "{a} {sd}: {r}");
        }
    }
}
