//! The domain of every parameter, in one table ([`DOMAINS`]), and the rule that a run
//! must have been contracted to count as a packing ([`start_overlaps`],
//! [`check_contracted`]).
//!
//! Both ways into the kernel check against this table: `fbpack pack` flags and sweep
//! files (through [`crate::Params::validate`] and the scheduler's sweep parser, which
//! call [`check`]). docs/PARAMETERS.md prints the same table, and a test keeps the two
//! and every flag's `--help` equal.

use std::f64::consts::PI;
use std::fmt;

use crate::scene::Species;
use crate::ParamError;

/// A parameter of a packing, as the user names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Knob {
    /// Number of particles `N`.
    N,
    /// Aspect ratio `γ = l/d` of species 1.
    Gamma1,
    /// Aspect ratio of species 2 (equal particle volume).
    Gamma2,
    /// Number fraction of species 1 in a mixture.
    X1,
    /// Translation factor `ε`.
    Eps,
    /// Rotation factor `ε_r`.
    EpsR,
    /// Contraction parameter `N_τ`.
    NTau,
    /// Nominal initial density `η_0`.
    Eta0,
    /// Seed of the initial configuration.
    Seed,
    /// Iteration limit.
    MaxIter,
    /// Growth phase: first growth factor `g_0`.
    GrowthG0,
    /// Growth phase: iterations per attempt `K`.
    GrowthIter,
    /// Growth phase: stop below this factor.
    GrowthTol,
    /// Seeds per grid point of a study (sweep files only).
    Replicas,
    /// A species' reference diameter (set by the mixture rule, not by the user).
    Diameter,
    /// A species' particle count (set from `N` and `x1`).
    Count,
    /// History stride (fixed by the caller).
    HistoryStride,
}

impl Knob {
    /// The parameter's name in sweep files, the database and error messages.
    pub fn name(self) -> &'static str {
        match self {
            Knob::N => "n",
            Knob::Gamma1 => "gamma1",
            Knob::Gamma2 => "gamma2",
            Knob::X1 => "x1",
            Knob::Eps => "eps",
            Knob::EpsR => "eps_r",
            Knob::NTau => "n_tau",
            Knob::Eta0 => "eta0",
            Knob::Seed => "seed",
            Knob::MaxIter => "max_iter",
            Knob::GrowthG0 => "growth_g0",
            Knob::GrowthIter => "growth_iter",
            Knob::GrowthTol => "growth_tol",
            Knob::Replicas => "replicas",
            Knob::Diameter => "diameter",
            Knob::Count => "count",
            Knob::HistoryStride => "history_stride",
        }
    }
}

impl Knob {
    /// The parameters a user sets (`pack` flags, sweep files, stored jobs), in canonical
    /// order: every knob but the study-level `replicas` and the derived ones.
    pub const SETTABLE: [Knob; 13] = [
        Knob::N,
        Knob::Gamma1,
        Knob::Gamma2,
        Knob::X1,
        Knob::Eps,
        Knob::EpsR,
        Knob::NTau,
        Knob::Eta0,
        Knob::Seed,
        Knob::MaxIter,
        Knob::GrowthG0,
        Knob::GrowthIter,
        Knob::GrowthTol,
    ];

    /// The settable parameter of a name (`"gamma1"`, `"n_tau"`, ...).
    pub fn from_name(name: &str) -> Option<Knob> {
        Knob::SETTABLE.into_iter().find(|k| k.name() == name)
    }

    /// Whether the parameter takes only integers (its row of [`DOMAINS`] says so).
    pub fn is_integer(self) -> bool {
        domain(self).is_some_and(|d| d.integer)
    }

    /// Whether a sweep may leave the value to the kernel with `"auto"` (`n`, `eta0` and
    /// `max_iter`, whose defaults depend on the scene: eq. 17 and the iteration budget).
    pub fn takes_auto(self) -> bool {
        matches!(self, Knob::N | Knob::Eta0 | Knob::MaxIter)
    }
}

impl fmt::Display for Knob {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One row of the domain table: `lo ≤ x ≤ hi`, with open ends where `*_open`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// The parameter.
    pub knob: Knob,
    /// Lower bound.
    pub lo: f64,
    /// Whether the lower bound itself is excluded.
    pub lo_open: bool,
    /// Upper bound.
    pub hi: f64,
    /// Whether the upper bound itself is excluded.
    pub hi_open: bool,
    /// Whether only integers are allowed.
    pub integer: bool,
    /// The domain in words, as `--help`, errors and docs/PARAMETERS.md print it.
    pub text: &'static str,
    /// Why the bounds are where they are.
    pub why: &'static str,
}

/// Above this ε the pushes move particles by a large part of a diameter in one iteration:
/// neighbour lists last one iteration whatever their skin, and the packings lose density
/// (docs/PERFORMANCE.md, "ε near 0.5"). Allowed up to 0.5, with [`eps_warning`].
pub const EPS_STEADY_MAX: f64 = 0.4;

/// The warning a run with translation factor `eps` gets, if any (above
/// [`EPS_STEADY_MAX`]): what it costs, as measured.
pub fn eps_warning(eps: f64) -> Option<String> {
    (eps > EPS_STEADY_MAX).then(|| {
        format!(
            "eps = {eps} is above {EPS_STEADY_MAX}: the moves outrun any neighbour-list skin, \
             so the list is rebuilt nearly every iteration (spheres, N 2000: eps 0.5 costs \
             15x eps 0.1 per particle-iteration) and the packing comes out looser (phi 0.614 \
             against 0.633 at eps 0.3); eps 0.3 is the fast setting (docs/PERFORMANCE.md)"
        )
    })
}

/// Most particles a scene may hold (indices are stored as `u32`; the memory a scene
/// needs is checked against the machine separately, see [`memory_bytes`]).
pub const MAX_PARTICLES: usize = 50_000_000;

/// The domain table. Scene-level rules that tie several parameters together (eq. 17,
/// [`min_eta0`], both species non-empty) are checked by
/// [`crate::Params::validate`] after these.
pub const DOMAINS: [Domain; 16] = [
    Domain {
        knob: Knob::N,
        lo: 2.0,
        lo_open: false,
        hi: MAX_PARTICLES as f64,
        hi_open: false,
        integer: true,
        text: "an integer in [2, 50000000]",
        why: "a packing needs two particles; indices are 32-bit, and the memory a packing \
              needs is checked against the machine's",
    },
    Domain {
        knob: Knob::Gamma1,
        lo: 0.0,
        lo_open: false,
        hi: 100.0,
        hi_open: false,
        integer: false,
        text: "in [0, 100]",
        why: "0 is a sphere; the paper's longest rods are gamma = 80, and eq. (17) puts \
              longer ones beyond millions of particles",
    },
    Domain {
        knob: Knob::Gamma2,
        lo: 0.0,
        lo_open: false,
        hi: 100.0,
        hi_open: false,
        integer: false,
        text: "in [0, 100]",
        why: "as gamma1",
    },
    Domain {
        knob: Knob::X1,
        lo: 0.0,
        lo_open: false,
        hi: 1.0,
        hi_open: false,
        integer: false,
        text: "in [0, 1] (0: species 2 only, 1: species 1 only)",
        why: "a number fraction; strictly between 0 and 1 both species must hold a \
              particle after rounding x1 * n",
    },
    Domain {
        knob: Knob::Eps,
        lo: 0.0,
        lo_open: true,
        hi: 0.5,
        hi_open: false,
        integer: false,
        text: "in (0, 0.5]",
        why: "0 moves nothing; above 0.5 the pushes overshoot and the packings fall apart \
              (N 1000 spheres, n_tau 1e4: phi 0.642 at eps 0.4, 0.625 at 0.5, 0.577 at 0.6, \
              0.442 at 0.8, at 20-50 times the cost)",
    },
    Domain {
        knob: Knob::EpsR,
        lo: 0.0,
        lo_open: false,
        hi: 1.0,
        hi_open: false,
        integer: false,
        text: "in [0, 1] (0: no rotation)",
        why: "as eps, for the turns of rods",
    },
    Domain {
        knob: Knob::NTau,
        lo: 100.0,
        lo_open: false,
        hi: 1e9,
        hi_open: false,
        integer: false,
        text: "in [100, 1e9]",
        why: "the first contraction step is 1/(2 n_tau): below 100 the first steps jump past \
              any jammed state and the run ends in a few iterations with a shrunk random \
              start (N 1000 spheres: phi 0.0125 at n_tau 1 in 2 iterations, 0.17 at 10, \
              0.31 at 30); 1e9 is beyond any run's iteration budget",
    },
    Domain {
        knob: Knob::Eta0,
        lo: 0.0,
        lo_open: true,
        hi: 1.0,
        hi_open: false,
        integer: false,
        text: "in (0, 1], dense enough that the start overlaps (see docs/PARAMETERS.md)",
        why: "a nominal density; the contraction rule needs an overlapped start",
    },
    Domain {
        knob: Knob::Seed,
        lo: 0.0,
        lo_open: false,
        hi: 9_223_372_036_854_775_807.0,
        hi_open: false,
        integer: true,
        text: "an integer in [0, 9223372036854775807]",
        why: "sweep files hold 64-bit signed integers, so a seed of `pack` can always be \
              given in a sweep file",
    },
    Domain {
        knob: Knob::MaxIter,
        lo: 1.0,
        lo_open: false,
        hi: 1e15,
        hi_open: false,
        integer: true,
        text: "an integer in [1, 1e15] (default 64 n_tau + 10000)",
        why: "a run needs one iteration; the default for the largest n_tau is below 1e15",
    },
    Domain {
        knob: Knob::GrowthG0,
        lo: 0.0,
        lo_open: false,
        hi: 1.0,
        hi_open: false,
        integer: false,
        text: "in [0, 1] (0: no growth phase)",
        why: "a relative growth of the particles; more than doubling them overlaps \
              everything",
    },
    Domain {
        knob: Knob::GrowthIter,
        lo: 1.0,
        lo_open: false,
        hi: 1e6,
        hi_open: false,
        integer: true,
        text: "an integer in [1, 1000000]",
        why: "one growth attempt needs an iteration; an attempt longer than 1e6 \
              iterations is a second contraction",
    },
    Domain {
        knob: Knob::GrowthTol,
        lo: 0.0,
        lo_open: true,
        hi: 1.0,
        hi_open: false,
        integer: false,
        text: "in (0, 1]",
        why: "the growth factor halves until below it: 0 would never stop",
    },
    Domain {
        knob: Knob::Replicas,
        lo: 1.0,
        lo_open: false,
        hi: 100_000.0,
        hi_open: false,
        integer: true,
        text: "an integer in [1, 100000]",
        why: "a study needs a seed per point; the whole study is also capped at 2000000 jobs",
    },
    Domain {
        knob: Knob::Diameter,
        lo: 0.0,
        lo_open: true,
        hi: 1e6,
        hi_open: false,
        integer: false,
        text: "in (0, 1e6]",
        why: "set by the equal-volume rule of mixtures",
    },
    Domain {
        knob: Knob::HistoryStride,
        lo: 1.0,
        lo_open: false,
        hi: 1e15,
        hi_open: false,
        integer: true,
        text: "an integer >= 1",
        why: "a history point every so many iterations",
    },
];

/// The table row of a parameter (`None` for [`Knob::Count`], which has no row: its
/// rule is that a species is never empty).
pub fn domain(knob: Knob) -> Option<&'static Domain> {
    DOMAINS.iter().find(|d| d.knob == knob)
}

impl Domain {
    /// Whether `x` lies in the domain.
    pub fn contains(&self, x: f64) -> bool {
        if !x.is_finite() {
            return false;
        }
        let lo = if self.lo_open {
            x > self.lo
        } else {
            x >= self.lo
        };
        let hi = if self.hi_open {
            x < self.hi
        } else {
            x <= self.hi
        };
        lo && hi && (!self.integer || x.fract() == 0.0)
    }
}

/// Checks one value against its row of [`DOMAINS`]; `species` says which species a
/// per-species value (gamma, diameter) belongs to, for the message.
pub fn check(knob: Knob, species: Option<usize>, x: f64) -> Result<(), ParamError> {
    let Some(d) = domain(knob) else {
        return Ok(());
    };
    if !x.is_finite() {
        return Err(ParamError::NonFinite {
            param: knob,
            species,
            value: x,
        });
    }
    if d.contains(x) {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            param: knob,
            species,
            value: x,
            expected: d.text,
        })
    }
}

/// Checks a seed against its row exactly (a `u64` near 2⁶³ does not survive the trip
/// through `f64` that [`check`] takes).
pub fn check_seed(seed: u64) -> Result<(), ParamError> {
    if seed <= i64::MAX as u64 {
        Ok(())
    } else {
        Err(ParamError::OutOfRange {
            param: Knob::Seed,
            species: None,
            value: seed as f64,
            expected: domain(Knob::Seed).map_or("", |d| d.text),
        })
    }
}

/// Excluded volume of two spherocylinders with random, independent orientations: the
/// volume around one that the other's centre may not enter. By the Minkowski formula for
/// convex bodies, `V_ex = V_a + V_b + (M_a S_b + M_b S_a) / (4π)`, with `V` the volume,
/// `S` the surface area and `M` the integrated mean curvature. For a spherocylinder of
/// radius `r` and shaft `l`: `V = π r² l + 4/3 π r³`, `S = 2π r l + 4π r²`,
/// `M = π l + 4π r`. Two equal ones give Onsager's `4/3 π d³ + 2π d² l + π/2 d l²`.
pub fn excluded_volume(a: &Species, b: &Species) -> f64 {
    let vsm = |s: &Species| {
        let r = 0.5 * s.diameter;
        let l = s.gamma * s.diameter;
        (
            PI * r * r * l + 4.0 / 3.0 * PI * r.powi(3),
            2.0 * PI * r * l + 4.0 * PI * r * r,
            PI * l + 4.0 * PI * r,
        )
    };
    let (va, sa, ma) = vsm(a);
    let (vb, sb, mb) = vsm(b);
    va + vb + (ma * sb + mb * sa) / (4.0 * PI)
}

/// A finished contraction counts as a packing only when it has brought the density
/// down from the start: `φ_contraction ≤ MAX_CONTRACTED_RATIO · η_0` (the particles shrank
/// by at least 2.7 %). A start that was free of overlaps ends with `φ = η_0`; one only
/// lightly overlapped relaxes to just below it.
pub const MAX_CONTRACTED_RATIO: f64 = 0.92;

/// A contraction shorter than this many iterations has packed nothing: its steps were
/// too large to stop near a jammed state.
pub const MIN_CONTRACTION_ITERATIONS: u64 = 10;

/// Expected number of overlapping neighbours of a particle in the random start (uniform
/// centres, isotropic axes) at nominal density `eta0`: the number density `η_0 / v̄` times
/// the mean excluded volume over pairs of species. Spheres: `8 η_0`.
pub fn start_overlaps(species: &[Species], eta0: f64) -> f64 {
    let n: f64 = species.iter().map(|s| s.count as f64).sum();
    if n <= 0.0 {
        return 0.0;
    }
    let mean_v: f64 = species
        .iter()
        .map(|s| s.count as f64 / n * s.volume())
        .sum();
    let mut mean_ex = 0.0;
    for a in species {
        for b in species {
            mean_ex += a.count as f64 / n * (b.count as f64 / n) * excluded_volume(a, b);
        }
    }
    eta0 / mean_v * mean_ex
}

/// A floor under the mean contact number of a random packing of rods of aspect ratio
/// `gamma`: `5 + 5 γ / (γ + 4)`, from 5 for spheres towards 10 for long rods. By the random
/// contact equation `φ = c v / V_ex` (Philipse), `c` contacts per particle set the density
/// a random packing reaches. The floor lies below the `c = φ V_ex / v` of fbpack's own
/// packings: 5.06 for spheres (φ 0.633), 5.53 at γ = 0.4 (0.666), 8.43 at γ = 5 (0.501;
/// these three N 1000, n_tau 1e4, seed 1), 9.23 at γ = 20 (0.1976, N 2000, n_tau 1e5) and
/// 10.9 at γ = 80 (φ γ = 5.21, the Fig. 3 study), against the floor's 5, 5.45, 7.78, 9.17
/// and 9.76.
pub fn random_contact_floor(gamma: f64) -> f64 {
    5.0 + 5.0 * gamma / (gamma + 4.0)
}

/// The density a random packing of these species reaches at least, by the random contact
/// equation with [`random_contact_floor`]: for one species `φ_min = c v / V_ex`; for a
/// mixture, the smallest of its species' own values (the equation counts contacts per
/// particle, which for very different sizes it does not predict; the smallest
/// component's value is a bound the mixture's density does not fall below in fbpack's
/// Fig. 5 mixtures). The start must be at least this dense, since the contraction only
/// ever lowers the density: a start below it is (nearly) free of overlaps, and its
/// "packing" is the random start relaxed.
pub fn min_eta0(species: &[Species]) -> f64 {
    species
        .iter()
        .map(|s| random_contact_floor(s.gamma) * s.volume() / excluded_volume(s, s))
        .fold(f64::INFINITY, f64::min)
}

/// Why a finished run is not a packing.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NotPacked {
    /// The start had no overlapping pair: the contraction never ran.
    #[error(
        "not a packing: the random start at eta0 = {eta0} had no overlapping pair, so the \
         contraction never ran (phi = {phi:.6} is the start's density); raise eta0"
    )]
    NoOverlapAtStart {
        /// The nominal density.
        eta0: f64,
        /// The final density.
        phi: f64,
    },
    /// The contraction took too few iterations to be one.
    #[error(
        "not a packing: the contraction ended after {iterations} iterations (a packing \
         needs at least {min}), at phi = {phi:.6} from eta0 = {eta0}: its steps jumped past \
         any jammed state; raise n_tau",
        min = MIN_CONTRACTION_ITERATIONS
    )]
    TooFewIterations {
        /// The nominal density.
        eta0: f64,
        /// Density at the end of the contraction.
        phi: f64,
        /// Iterations of the contraction.
        iterations: u64,
    },
    /// The contraction ended too close to the start.
    #[error(
        "not a packing: the contraction ended at phi = {phi:.6}, {pct:.1} % below its start \
         eta0 = {eta0} after {iterations} iterations (a packing must end at most \
         {max:.4} = {ratio} eta0): the start, not the contraction, set the density; raise eta0",
        pct = 100.0 * (1.0 - phi / eta0),
        max = MAX_CONTRACTED_RATIO * eta0,
        ratio = MAX_CONTRACTED_RATIO
    )]
    BarelyContracted {
        /// The nominal density.
        eta0: f64,
        /// Density at the end of the contraction.
        phi: f64,
        /// Iterations of the contraction.
        iterations: u64,
    },
}

/// The contraction rule for a finished run: `Err` when it has packed nothing. A run has
/// packed when its start overlapped (more than one iteration), its contraction ran for
/// at least [`MIN_CONTRACTION_ITERATIONS`], and it ended at most
/// [`MAX_CONTRACTED_RATIO`] `η_0`.
pub fn check_contracted(
    eta0: f64,
    phi_contraction: f64,
    contraction_iterations: u64,
) -> Result<(), NotPacked> {
    if contraction_iterations <= 1 {
        return Err(NotPacked::NoOverlapAtStart {
            eta0,
            phi: phi_contraction,
        });
    }
    if contraction_iterations < MIN_CONTRACTION_ITERATIONS {
        return Err(NotPacked::TooFewIterations {
            eta0,
            phi: phi_contraction,
            iterations: contraction_iterations,
        });
    }
    if phi_contraction > MAX_CONTRACTED_RATIO * eta0 {
        return Err(NotPacked::BarelyContracted {
            eta0,
            phi: phi_contraction,
            iterations: contraction_iterations,
        });
    }
    Ok(())
}

/// [`check_contracted`] for a finished packing made at nominal density `eta0`.
pub fn check_packing(packing: &crate::Packing, eta0: f64) -> Result<(), NotPacked> {
    check_contracted(
        eta0,
        packing.phi_contraction,
        packing.contraction_iterations,
    )
}

/// Peak bytes a packing of `n` particles needs, `gamma_max` the largest aspect ratio (0
/// for spheres): the peak resident memory per particle of `fbpack pack` (N = 2·10⁵, one
/// iteration's lists built, at `4bacf3e`: 384 bytes for spheres, 727 at γ = 0.4, 1326 at
/// γ = 10; the neighbour lists grow with the rods' length; at N = 10⁶, 20 iterations, at
/// `b3bab83`: 354 for spheres, 632 at γ = 0.4) with a margin of about 15 %, plus a fixed
/// 32 MiB for the process. Measured with `/usr/bin/time -f %M fbpack pack --n 200000
/// --gamma G --n-tau 100 --max-iter 30` (docs/PERFORMANCE.md, "Scale").
pub fn memory_bytes(n: usize, gamma_max: f64) -> u64 {
    (n as u64).saturating_mul(bytes_per_particle(gamma_max)) + (32 << 20)
}

/// Bytes per particle in [`memory_bytes`]: 450 for spheres, `800 + 95 γ` for rods.
pub fn bytes_per_particle(gamma_max: f64) -> u64 {
    if gamma_max > 0.0 {
        800 + (95.0 * gamma_max).ceil() as u64
    } else {
        450
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eps_above_the_steady_range_is_warned_and_names_its_value() {
        for eps in [0.01, 0.1, 0.3, EPS_STEADY_MAX] {
            assert_eq!(eps_warning(eps), None, "eps = {eps}");
        }
        for eps in [0.41, 0.5] {
            let w = eps_warning(eps).expect("a warning");
            assert!(w.starts_with(&format!("eps = {eps} is above 0.4")), "{w}");
        }
    }

    fn sp(count: usize, gamma: f64, diameter: f64) -> Species {
        Species {
            count,
            gamma,
            diameter,
        }
    }

    #[test]
    fn excluded_volume_is_onsagers_for_equal_rods_and_8v_for_spheres() {
        for &(g, d) in &[(0.0, 1.0), (0.4, 1.0), (20.0, 0.5), (80.0, 1.0)] {
            let s = sp(1, g, d);
            let l = g * d;
            let onsager = 4.0 / 3.0 * PI * d.powi(3) + 2.0 * PI * d * d * l + PI / 2.0 * d * l * l;
            let got = excluded_volume(&s, &s);
            assert!(
                (got - onsager).abs() < 1e-9 * onsager,
                "{g} {d}: {got} {onsager}"
            );
        }
        // two spheres of diameters a and b exclude a sphere of diameter a + b
        let ex = excluded_volume(&sp(1, 0.0, 1.0), &sp(1, 0.0, 3.0));
        assert!((ex - PI / 6.0 * 4.0f64.powi(3)).abs() < 1e-9);
        let s = sp(1, 0.0, 1.0);
        assert!((start_overlaps(std::slice::from_ref(&s), 0.5) - 4.0).abs() < 1e-12);
        // spheres: 5 contacts at 8 overlaps per unit density
        assert!((min_eta0(&[s]) - 0.625).abs() < 1e-12);
    }

    #[test]
    fn every_domain_has_its_edges() {
        for d in DOMAINS {
            assert!(d.contains(d.lo) != d.lo_open, "{:?} lower edge", d.knob);
            assert!(d.contains(d.hi) != d.hi_open, "{:?} upper edge", d.knob);
            let below = if d.integer {
                d.lo - 1.0
            } else {
                d.lo - 1e-9 * d.lo.abs().max(1.0)
            };
            let above = if d.integer {
                d.hi + 1e6
            } else {
                d.hi + 1e-9 * d.hi.abs().max(1.0)
            };
            assert!(!d.contains(below), "{:?} below {}", d.knob, below);
            assert!(!d.contains(above), "{:?} above {}", d.knob, above);
            assert!(!d.contains(f64::NAN) && !d.contains(f64::INFINITY));
        }
    }

    #[test]
    fn contraction_rule() {
        assert!(matches!(
            check_contracted(0.3, 0.3, 1),
            Err(NotPacked::NoOverlapAtStart { .. })
        ));
        assert!(matches!(
            check_contracted(0.8, 0.74, 50),
            Err(NotPacked::BarelyContracted { .. })
        ));
        assert!(check_contracted(0.8, 0.73, 50).is_ok());
        assert!(matches!(
            check_contracted(0.8, 0.1, 5),
            Err(NotPacked::TooFewIterations { .. })
        ));
        assert!(check_contracted(0.8, 0.645, 20000).is_ok());
    }
}
