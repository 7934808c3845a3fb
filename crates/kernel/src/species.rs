//! One species of particles ([`Species`]: count, aspect ratio, diameter), its volume and
//! length, the excluded volume of two species, and the equal-volume mixture rule.

use std::f64::consts::PI;

/// One species of a mixture.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Species {
    /// Number of particles of this species (at least 1).
    pub count: usize,
    /// Aspect ratio `γ = l / d` (0 for spheres).
    pub gamma: f64,
    /// Reference diameter at the nominal scale `ρ_out = 1`.
    pub diameter: f64,
}

impl Species {
    /// Volume of one particle at the reference scale (eq. 14): `π d³/6 · (1 + 1.5 γ)`.
    pub fn volume(&self) -> f64 {
        PI * self.diameter.powi(3) / 6.0 * (1.0 + 1.5 * self.gamma)
    }
    /// Full length `d (1 + γ)` of one particle at the reference scale.
    pub fn extent(&self) -> f64 {
        self.diameter * (1.0 + self.gamma)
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

/// The species of a bidisperse mixture of `n` particles with equal particle volumes: a
/// number fraction `x1` of species 1 (aspect ratio `gamma1`, diameter 1) and the rest of
/// species 2 (aspect ratio `gamma2`, the diameter that gives the same volume). The count
/// of species 1 is `round(x1 n)`; an empty species is left out.
pub fn equal_volume_species(n: usize, gamma1: f64, gamma2: f64, x1: f64) -> Vec<Species> {
    let n1 = ((x1 * n as f64).round().max(0.0) as usize).min(n);
    let d2 = ((1.0 + 1.5 * gamma1) / (1.0 + 1.5 * gamma2)).cbrt();
    let mut out = Vec::new();
    if n1 > 0 {
        out.push(Species {
            count: n1,
            gamma: gamma1,
            diameter: 1.0,
        });
    }
    if n - n1 > 0 {
        out.push(Species {
            count: n - n1,
            gamma: gamma2,
            diameter: d2,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }

    #[test]
    fn equal_volume_mixture() {
        let s = equal_volume_species(100, 0.4, 2.0, 0.3);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].count + s[1].count, 100);
        assert_eq!(s[0].count, 30);
        assert!((s[0].volume() - s[1].volume()).abs() < 1e-12);
        assert_eq!(equal_volume_species(10, 0.4, 2.0, 1.0).len(), 1);
    }
}
