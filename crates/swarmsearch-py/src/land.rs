//! The land PUCA model's entry points: a chunk of replications and one replication's trace.

use crate::convert::{dict, engine};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use swarmsearch_core::land::{LandModel, LandScenario};

/// Replications first .. first + count: the core's chunk tables (land/metrics.rs).
pub fn run_chunk(py: Python<'_>, sc: LandScenario, seed: u64, first: u64, count: u64, threads: usize) -> PyResult<Bound<'_, PyDict>> {
    let model = LandModel::new(sc);
    let table = engine(py, || model.chunk_table(seed, first, count, threads))?.map_err(PyRuntimeError::new_err)?;
    dict(py, table)
}

/// Frames of poses, modes and loads; obstacles, targets, the field (land/trace.rs).
pub fn trace(py: Python<'_>, sc: LandScenario, seed: u64, replication: u64, every_s: u32) -> PyResult<Bound<'_, PyDict>> {
    let model = LandModel::new(sc);
    let table = engine(py, || model.trace_table(seed, replication, every_s))?;
    dict(py, table)
}
