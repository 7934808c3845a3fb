//! A packing as the format crate's document ([`PackingDoc`]): what `fbpack pack --out`
//! writes and `fbpack.load` reads. Its per-particle fields become numpy arrays by their
//! names in the file, generically (a number per particle: a vector; a list of numbers: a
//! row each), so that a field the format gains (an ellipsoid's semi-axes) comes to Python
//! without a change here.

use std::io::Write as _;
use std::path::PathBuf;

use fbpack_format::{write_atomic, PackingDoc};
use fbpack_kernel::Packing;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value as Json;

use crate::errors::{format_err, value_err, write_err};

/// A packing: the document of its file, where it came from, and (for a packing made by
/// `pack`) what the run reported.
#[pyclass(module = "fbpack._fbpack", frozen)]
pub struct Document {
    /// The file's document.
    pub doc: PackingDoc,
    /// Where it came from, in words (a file's path, as `fbpack analyze` names it).
    pub source: String,
    /// Whether φ is the stored one (a database's job) rather than recomputed from the
    /// particles on analysis (a file), as `fbpack analyze` does for each.
    pub stored_phi: bool,
    /// The run's report as a JSON object (`pack` only).
    pub info: Option<String>,
}

impl Document {
    /// The kernel packing that `fbpack analyze` analyses for this source.
    pub fn packing(&self) -> Packing {
        let mut p = self.doc.to_packing();
        if !self.stored_phi {
            p.phi = fbpack_analysis::phi_of(&p);
        }
        p
    }
}

/// The bytes of a packing file: the JSON of `fbpack pack --out`, gzipped for a name that
/// ends in `.gz` (which every reader of packing files gunzips, told by its magic bytes).
fn file_bytes(doc: &PackingDoc, path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    let json = doc.to_json();
    if path.extension().is_some_and(|e| e == "gz") {
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        enc.write_all(&json)?;
        return enc.finish();
    }
    Ok(json)
}

/// The numpy array of one per-particle field, or `None` for a field that is neither a
/// number nor a list of numbers in every particle.
fn field_array<'py>(py: Python<'py>, parts: &[Json], key: &str) -> Option<Bound<'py, PyAny>> {
    let values: Vec<&Json> = parts.iter().map(|p| &p[key]).collect();
    if values.iter().all(|v| v.is_u64()) {
        let v: Vec<i64> = values
            .iter()
            .map(|v| v.as_u64().unwrap_or(0) as i64)
            .collect();
        return Some(PyArray1::from_vec(py, v).into_any());
    }
    if values.iter().all(|v| v.is_number() || v.is_null()) {
        let v: Vec<f64> = values
            .iter()
            .map(|v| v.as_f64().unwrap_or(f64::NAN))
            .collect();
        return Some(PyArray1::from_vec(py, v).into_any());
    }
    let width = values.first()?.as_array()?.len();
    let mut flat = Vec::with_capacity(width * values.len());
    for v in &values {
        let row = v.as_array().filter(|r| r.len() == width)?;
        for x in row {
            flat.push(x.as_f64()?);
        }
    }
    let a = Array2::from_shape_vec((values.len(), width), flat).ok()?;
    Some(PyArray2::from_owned_array(py, a).into_any())
}

#[pymethods]
impl Document {
    /// The per-particle fields as numpy arrays, keyed by their names in the file
    /// (`center`, `axis`: float64 (N, 3); `diameter`, `length`: float64 (N,); `species`:
    /// int64 (N,); and whatever fields the format adds), in the file's particle order.
    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let parts: Vec<Json> = self
            .doc
            .particles
            .iter()
            .map(|p| serde_json::to_value(p).expect("a particle serialises"))
            .collect();
        let d = PyDict::new(py);
        if let Some(Json::Object(first)) = parts.first() {
            for key in first.keys() {
                if let Some(a) = field_array(py, &parts, key) {
                    d.set_item(key, a)?;
                }
            }
        }
        Ok(d)
    }

    /// The document's fields other than the particles (`box`, `phi`, `nematic_s`,
    /// `iterations`, ...), as a JSON object.
    fn header_json(&self) -> String {
        let mut v = self.doc.to_json_value();
        if let Json::Object(m) = &mut v {
            m.remove("particles");
        }
        v.to_string()
    }

    /// The number of particles.
    fn __len__(&self) -> usize {
        self.doc.particles.len()
    }

    /// The JSON file's bytes (those of `fbpack pack --out`).
    fn to_json(&self) -> Vec<u8> {
        self.doc.to_json()
    }

    /// Writes the packing file at `path` (through a temporary sibling and a rename): the
    /// bytes of `fbpack pack --out`, gzipped where the name ends in `.gz`.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let bytes = file_bytes(&self.doc, &path).map_err(|e| write_err(&path, e))?;
        write_atomic(&path, &bytes).map_err(|e| write_err(&path, e))
    }

    /// Writes extended XYZ at `path` (`fbpack pack --xyz`; opens in OVITO).
    fn save_xyz(&self, path: PathBuf) -> PyResult<()> {
        write_atomic(&path, self.doc.to_xyz().as_bytes()).map_err(|e| write_err(&path, e))
    }

    /// Where the packing came from, in words.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The run's report as JSON (`None` unless the packing was made by `pack`).
    #[getter]
    fn info(&self) -> Option<&str> {
        self.info.as_deref()
    }

    /// `fbpack analyze --format json` of this packing, as JSON text: gap tolerances
    /// `gaps` (None: the command's default list), `bins` of g(r), `r_max`,
    /// `nematic_radius` (None: the command's defaults).
    #[pyo3(signature = (gaps=None, bins=200, r_max=None, nematic_radius=None))]
    fn analyze(
        &self,
        py: Python<'_>,
        gaps: Option<Vec<f64>>,
        bins: usize,
        r_max: Option<f64>,
        nematic_radius: Option<f64>,
    ) -> PyResult<String> {
        let mut opts = fbpack_analysis::Options {
            bins,
            r_max,
            nematic_radius,
            ..fbpack_analysis::Options::default()
        };
        if let Some(g) = gaps {
            for &x in &g {
                fbpack_analysis::check_gap(x).map_err(|e| value_err(format!("gap: {e}")))?;
            }
            if !g.is_empty() {
                opts.gaps = g;
            }
        }
        let packing = self.packing();
        let report = py.detach(|| fbpack_analysis::analyze(&packing, &opts));
        let mut v = serde_json::to_value(&report).expect("a report serialises");
        v["source"] = Json::String(self.source.clone());
        Ok(serde_json::to_string(&v).expect("a report serialises"))
    }
}

/// Reads a packing file (JSON, or gzipped JSON), every field checked.
#[pyfunction]
pub fn load(path: PathBuf) -> PyResult<Document> {
    let doc = fbpack_format::read(&path).map_err(format_err)?;
    Ok(Document {
        doc,
        source: path.display().to_string(),
        stored_phi: false,
        info: None,
    })
}
