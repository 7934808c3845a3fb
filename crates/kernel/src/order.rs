//! Orientational order.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::PortableRng;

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
