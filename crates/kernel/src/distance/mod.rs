//! Distances between particle shafts.

pub mod shaft_shaft;

pub use shaft_shaft::{shaft_shaft, Contact};
