//! `fbpack._fbpack`: the native part of the Python package `fbpack`. Glue only, as the
//! command line is: keyword arguments into the kernel's parameter table
//! ([`params`]), the run loop of `fbpack pack` with the GIL released ([`pack`]), packing
//! documents of the format crate as numpy arrays ([`document`]), and a results database
//! and `fbpack run` ([`store`]). The Python modules in `python/fbpack/` wrap it.

use pyo3::prelude::*;

mod document;
mod errors;
mod pack;
mod params;
mod store;

/// The module `fbpack._fbpack`.
#[pymodule]
fn _fbpack(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "DEFAULT_SORT_PERIOD",
        fbpack_kernel::fb::DEFAULT_SORT_PERIOD,
    )?;
    m.add("NoPacking", py.get_type::<errors::NoPacking>())?;
    m.add("DatabaseError", py.get_type::<errors::DatabaseError>())?;
    m.add_class::<document::Document>()?;
    m.add_function(wrap_pyfunction!(document::load, m)?)?;
    m.add_function(wrap_pyfunction!(params::param_table, m)?)?;
    m.add_function(wrap_pyfunction!(params::resolve, m)?)?;
    m.add_function(wrap_pyfunction!(pack::pack, m)?)?;
    m.add_class::<store::Database>()?;
    m.add_function(wrap_pyfunction!(store::run, m)?)?;
    Ok(())
}
