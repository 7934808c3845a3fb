//! Orientational order: the nematic order parameter `S`, and the `S` that `N` random
//! axes have (the finite-N baseline an isotropic packing is compared with).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::rng::PortableRng;

/// Nematic order parameter `S`: the largest eigenvalue of
/// `Q = (1/N) Σ (3/2 u uᵀ − ½ I)` over the given unit axes (0 for an empty set).
///
/// ```
/// use fbpack_kernel::order::nematic_order;
/// assert!((nematic_order(&[[0.0, 0.0, 1.0]; 4]) - 1.0).abs() < 1e-12);
/// ```
pub fn nematic_order(axes: &[[f64; 3]]) -> f64 {
    if axes.is_empty() {
        return 0.0;
    }
    let mut q = Matrix3::zeros();
    for a in axes {
        let u = Vector3::from(*a);
        q += u * u.transpose() * 1.5;
    }
    q /= axes.len() as f64;
    q -= Matrix3::identity() * 0.5;
    let eig = SymmetricEigen::new(q);
    eig.eigenvalues
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Draws of [`random_axes_s`]: sets of random axes averaged.
pub const BASELINE_DRAWS: usize = 500;

/// Seed of [`random_axes_s`]'s portable random stream.
pub const BASELINE_SEED: u64 = 2008;

/// The finite-N baseline of `S`: the mean over draws of the nematic order of `n`
/// independent isotropic unit axes, with its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomAxesS {
    /// Mean `S` over the draws.
    pub mean: f64,
    /// Standard error of the mean (`None` for fewer than two draws).
    pub sem: Option<f64>,
    /// Number of draws.
    pub draws: usize,
    /// Seed of the draws' stream.
    pub seed: u64,
}

/// The `S` that a packing of `n` rods without any orientational order has: the mean
/// nematic order of `n` isotropic unit axes over [`BASELINE_DRAWS`] draws from the
/// portable stream seeded with [`BASELINE_SEED`]. The one baseline of fbpack: Fig. 4
/// and `compare` both print it.
///
/// ```
/// use fbpack_kernel::order::random_axes_s;
/// let b = random_axes_s(2000);
/// assert!(b.mean > 0.01 && b.mean < 0.03, "{b:?}");
/// ```
pub fn random_axes_s(n: usize) -> RandomAxesS {
    random_axes_s_with(n, BASELINE_DRAWS, BASELINE_SEED)
}

/// [`random_axes_s`] with another number of draws and seed. The standard error is the
/// sample standard deviation of the draws over `√draws`.
pub fn random_axes_s_with(n: usize, draws: usize, seed: u64) -> RandomAxesS {
    let mut rng = PortableRng::new(seed);
    let mut axes = vec![[0.0; 3]; n];
    let values: Vec<f64> = (0..draws)
        .map(|_| {
            for a in axes.iter_mut() {
                *a = rng.unit_vector().into();
            }
            nematic_order(&axes)
        })
        .collect();
    let count = values.len() as f64;
    let mean = if values.is_empty() {
        f64::NAN
    } else {
        values.iter().sum::<f64>() / count
    };
    let sem = (values.len() > 1).then(|| {
        let var = values.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (count - 1.0);
        var.sqrt() / count.sqrt()
    });
    RandomAxesS {
        mean,
        sem,
        draws,
        seed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_axes_baseline_is_one_for_one_axis_and_shrinks_as_one_over_root_n() {
        // one axis: Q = 3/2 uuᵀ − I/2 has eigenvalues 1, −1/2, −1/2
        let one = random_axes_s_with(1, 200, 7);
        assert!((one.mean - 1.0).abs() < 1e-12, "{one:?}");
        assert!(one.sem.unwrap() < 1e-12);
        let a = random_axes_s_with(500, 400, 1);
        let b = random_axes_s_with(2000, 400, 2);
        assert!(b.mean > 0.0 && b.mean < 0.04, "{b:?}");
        // S ∝ 1/√N for large N: a / b ≈ 2
        let ratio = a.mean / b.mean;
        assert!((ratio - 2.0).abs() < 0.2, "{ratio}");
        // seeded: the same numbers again; another seed, other numbers
        assert_eq!(random_axes_s_with(500, 400, 1), a);
        assert_ne!(random_axes_s_with(500, 400, 3).mean, a.mean);
        // the default is the 500 draws of seed 2008
        assert_eq!(random_axes_s(300), random_axes_s_with(300, 500, 2008));
        // no draws: no value, no error bar
        let none = random_axes_s_with(10, 0, 1);
        assert!(none.mean.is_nan() && none.sem.is_none());
    }

    #[test]
    fn isotropic_is_small_positive_and_aligned_is_one() {
        let mut r = PortableRng::new(5);
        let axes: Vec<[f64; 3]> = (0..2000).map(|_| r.unit_vector().into()).collect();
        let s = nematic_order(&axes);
        // finite-N baseline: of order 1/sqrt(N)
        assert!(s > 0.0 && s < 0.06, "{s}");
        let mixed: Vec<[f64; 3]> = (0..100)
            .map(|k| {
                if k % 2 == 0 {
                    [1.0, 0.0, 0.0]
                } else {
                    [-1.0, 0.0, 0.0]
                }
            })
            .collect();
        assert!((nematic_order(&mixed) - 1.0).abs() < 1e-12);
    }
}
