//! Keyword arguments into the kernel's parameter table: each keyword is a `fbpack pack`
//! flag with `_` for `-` (`gamma`, `n_tau`, `eps_r`) or a sweep key (`gamma1`); its value
//! an int, a float or `"auto"`. The values go through the kernel's own map of names to
//! values ([`Settings`]' `Deserialize`, the one a sweep file's keys and another language's
//! keywords share) and its one resolution ([`Settings::resolve_numbers`]), so that a
//! refusal reads as the command line's, naming the parameter.

use fbpack_kernel::param::{Param, ParamError, Resolved, Settings};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use serde_json::{Map, Number, Value as Json};

use crate::errors::value_err;

/// The parameter a keyword names: its flag with `_` for `-`, or its sweep key.
fn param_of(key: &str) -> Option<Param> {
    let flag = key.replace('_', "-");
    Param::SETTABLE
        .into_iter()
        .find(|p| p.spec().flag == Some(flag.as_str()))
        .or_else(|| Param::from_name(key).filter(|p| Param::SETTABLE.contains(p)))
}

/// The keyword of a parameter in Python: its flag with `_` for `-`.
pub fn keyword(p: Param) -> String {
    p.spec().flag.unwrap_or(p.name()).replace('-', "_")
}

/// A Python value as the JSON value the kernel's map reads (`None` for a non-finite
/// float, which JSON cannot hold and the caller refuses by name).
fn json_of(p: Param, v: &Bound<'_, PyAny>) -> PyResult<Option<Json>> {
    let kind = || {
        format!(
            "{} must be {}{}, not {}",
            keyword(p),
            p.spec().text,
            if p.takes_auto() { " or \"auto\"" } else { "" },
            v.get_type().name().map_or("?".into(), |n| n.to_string())
        )
    };
    if v.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(kind()));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Some(Json::String(s.to_cow()?.into_owned())));
    }
    // an int, or anything with __index__ (numpy's integers)
    if v.is_instance_of::<PyInt>() || (!v.is_instance_of::<PyFloat>() && v.hasattr("__index__")?) {
        if let Ok(n) = v.extract::<u64>() {
            return Ok(Some(Json::Number(n.into())));
        }
        if let Ok(n) = v.extract::<i64>() {
            return Ok(Some(Json::Number(n.into())));
        }
        // beyond 64 bits: as a float, refused by range
        let x: f64 = v.extract()?;
        return Ok(Number::from_f64(x).map(Json::Number));
    }
    match v.extract::<f64>() {
        Ok(x) => Ok(Number::from_f64(x).map(Json::Number)),
        Err(_) => Err(PyTypeError::new_err(kind())),
    }
}

/// The kernel's settings from keyword arguments (`None` values are left out: the
/// parameter's default).
pub fn settings(kwargs: &Bound<'_, PyDict>) -> PyResult<Settings> {
    let mut map = Map::new();
    for (k, v) in kwargs.iter() {
        let key: String = k.extract()?;
        let Some(p) = param_of(&key) else {
            let known: Vec<String> = Param::SETTABLE.into_iter().map(keyword).collect();
            return Err(PyTypeError::new_err(format!(
                "unknown parameter `{key}` (the parameters are {})",
                known.join(", ")
            )));
        };
        if v.is_none() {
            continue;
        }
        if map.contains_key(p.name()) {
            return Err(PyTypeError::new_err(format!(
                "parameter `{}` is given twice (as `{}` and `{key}`)",
                p.name(),
                keyword(p)
            )));
        }
        let Some(j) = json_of(p, &v)? else {
            let x: f64 = v.extract()?;
            return Err(value_err(format!(
                "invalid parameters: {}",
                ParamError::NonFinite {
                    param: p,
                    species: None,
                    value: x
                }
            )));
        };
        map.insert(p.name().to_string(), j);
    }
    serde_json::from_value::<Settings>(Json::Object(map))
        .map_err(|e| value_err(format!("invalid parameters: {e}")))
}

/// Every parameter resolved to a number, as `fbpack pack` resolves its flags (defaults,
/// "auto", the rule that x1 needs gamma2); not yet validated against the scene.
pub fn resolve_numbers(kwargs: &Bound<'_, PyDict>) -> PyResult<Resolved> {
    settings(kwargs)?
        .resolve_numbers()
        .map_err(|e| value_err(format!("invalid parameters: {e}")))
}

/// The parameters of `fbpack.pack`, one dict each, in the table's order: `keyword`,
/// `name` (the sweep key and database column), `integer`, `auto` (whether "auto" is
/// allowed), `default` (a number, or None where the default is "auto" or absent),
/// `default_text`, `domain` (in words) and `help`.
#[pyfunction]
pub fn param_table(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    let mut out = Vec::new();
    for p in Param::SETTABLE {
        let s = p.spec();
        let d = PyDict::new(py);
        d.set_item("keyword", keyword(p))?;
        d.set_item("name", s.name)?;
        d.set_item("integer", s.integer)?;
        d.set_item("auto", s.takes_auto())?;
        match p.default_number() {
            Some(x) if s.integer => d.set_item("default", x as u64)?,
            Some(x) => d.set_item("default", x)?,
            None => d.set_item("default", py.None())?,
        }
        d.set_item("default_text", s.default_text())?;
        d.set_item("domain", s.text)?;
        d.set_item("help", s.help)?;
        out.push(d);
    }
    Ok(out)
}

/// The parameters that keyword arguments resolve to, validated as `fbpack pack`
/// validates them: a JSON object of every parameter's name and number.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
pub fn resolve(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<String> {
    let empty = PyDict::new(py);
    let r = resolve_numbers(kwargs.unwrap_or(&empty))?;
    r.scene()
        .map_err(|e| value_err(format!("invalid parameters: {e}")))?;
    Ok(serde_json::to_string(&r).expect("parameters serialise"))
}
