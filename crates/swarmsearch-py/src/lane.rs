//! The lane model's entry points: a chunk of replications and one replication's trace.

use crate::convert::{dict, engine};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use swarmsearch_core::lane::coverage::CoverageSpec;
use swarmsearch_core::{Model, Scenario};

/// Replications first .. first + count: the core's chunk tables (lane/metrics.rs).
pub fn run_chunk(py: Python<'_>, sc: Scenario, seed: u64, first: u64, count: u64, threads: usize) -> PyResult<Bound<'_, PyDict>> {
    let model = Model::new(sc);
    let table = engine(py, || model.chunk_table(seed, first, count, threads))?.map_err(PyRuntimeError::new_err)?;
    dict(py, table)
}

/// As `run_chunk`, with the coverage maps of `spec` (lane/coverage.rs); a bad spec is a ValueError.
pub fn run_chunk_covered<'py>(py: Python<'py>, sc: Scenario, seed: u64, first: u64, count: u64, threads: usize, spec: &CoverageSpec) -> PyResult<Bound<'py, PyDict>> {
    let model = Model::new(sc);
    if let Some(p) = spec.problem(&model) {
        return Err(PyValueError::new_err(p));
    }
    let table = engine(py, || model.chunk_table_covered(seed, first, count, threads, spec))?.map_err(PyRuntimeError::new_err)?;
    dict(py, table)
}

/// Frames of every vehicle's pose and mode, target and rock events, the lane's geometry (lane/trace.rs).
pub fn trace(py: Python<'_>, sc: Scenario, seed: u64, replication: u64, every_s: u32) -> PyResult<Bound<'_, PyDict>> {
    let model = Model::new(sc);
    let table = engine(py, || model.trace_table(seed, replication, every_s))?;
    dict(py, table)
}

/// Of `passes` straight passes at each lateral offset, those that detected the target
/// (lane/lateral.rs); bad offsets or passes are a ValueError.
pub fn lateral_range(py: Python<'_>, sc: Scenario, offsets: Vec<f64>, passes: u64, seed: u64, threads: usize) -> PyResult<Vec<u64>> {
    engine(py, || Model::lateral_range(&sc, &offsets, passes, seed, threads))?.map_err(PyValueError::new_err)
}
