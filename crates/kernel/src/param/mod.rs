//! The parameter model: one description of every parameter ([`table`]: name, flag,
//! domain, default, help, typed field), the values a user gives ([`settings::Settings`])
//! and their one resolution into numbers ([`settings::Settings::resolve`] →
//! [`table::Resolved`]) and the refusals ([`error`]); behind `serde`, [`Settings`] reads
//! and writes as a map of parameter names to values. The `fbpack pack` flags are made
//! from the table by the CLI (it knows the command line; the kernel does not).

mod define;
pub mod error;
#[cfg(feature = "serde")]
mod map;
pub mod settings;
pub mod table;
pub mod value;

pub use error::{check, check_seed, eps_warning, ParamError, EPS_STEADY_MAX};
pub use settings::{alpha_beta, Settings};
pub use table::{Param, Resolved, AUTO_N_MIN, DEFAULT_ETA0, MAX_PARTICLES, SPECS};
pub use value::{Spec, Value};

#[cfg(test)]
mod tests;
