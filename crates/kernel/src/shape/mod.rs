//! Particle shapes beyond the spherocylinder (which [`crate::distance`] and
//! [`crate::species`] describe): their geometry, free of the loop.
//!
//! | file | one idea |
//! | --- | --- |
//! | `ellipsoid.rs` | ellipsoids: volume, shape matrix, Perram–Wertheim contact, Minkowski measures |
//! | `oracle.rs` | an independent contact scale of two ellipsoids (the check and the tests' oracle) |

pub mod ellipsoid;
pub mod oracle;
