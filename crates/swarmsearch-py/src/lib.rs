//! `swarmsearch._core`: the thin PyO3 binding of swarmsearch-core.
//! Scenario JSON in, numpy arrays out: the core's own tables converted generically (convert.rs);
//! the lane's and the land's entry points in lane.rs and land.rs. Validation problems come back
//! as data (`check`), never as a panic; the engine runs with the GIL released.

mod convert;
mod land;
mod lane;

use convert::{dict, problem_dict};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::Path;
use swarmsearch_core::lane::coverage::CoverageSpec;
use swarmsearch_core::lane::metrics::target_table;
use swarmsearch_core::{AnyScenario, Scenario, ScenarioError};

fn invalid(e: ScenarioError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The engine's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// Every problem of a scenario (JSON text) as a list of dicts; empty if it is valid.
#[pyfunction]
fn check<'py>(py: Python<'py>, scenario_json: &str, base_dir: &str) -> PyResult<Bound<'py, PyList>> {
    let problems = match AnyScenario::from_json_str(scenario_json, Path::new(base_dir)) {
        Ok(_) => Vec::new(),
        Err(e) => e.problems,
    };
    let items: Vec<Bound<'py, PyDict>> = problems.iter().map(|p| problem_dict(py, p)).collect::<PyResult<_>>()?;
    PyList::new(py, items)
}

/// The scenario with every default filled in, as JSON text.
#[pyfunction]
fn resolve(scenario_json: &str, base_dir: &str) -> PyResult<String> {
    let sc = AnyScenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)?;
    Ok(sc.to_json_value().to_string())
}

/// The target layout of a scenario: x_m, y_m, kind.
#[pyfunction]
fn targets<'py>(py: Python<'py>, scenario_json: &str, base_dir: &str) -> PyResult<Bound<'py, PyDict>> {
    let sc = Scenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)?;
    dict(py, target_table(&sc.target_list))
}

/// Run replications first .. first + count (threads = 0: all cores) of a scenario of either
/// kind and return numpy arrays (the lane's or the land's tables). With `coverage_cell_m`
/// (a lane only), also the coverage maps at `coverage_times_s` (lane/coverage.rs).
#[pyfunction]
#[pyo3(signature = (scenario_json, base_dir, seed, first, count, threads=0, coverage_cell_m=None, coverage_times_s=None))]
#[allow(clippy::too_many_arguments)]
fn run_chunk<'py>(
    py: Python<'py>,
    scenario_json: &str,
    base_dir: &str,
    seed: u64,
    first: u64,
    count: u64,
    threads: usize,
    coverage_cell_m: Option<f64>,
    coverage_times_s: Option<Vec<u32>>,
) -> PyResult<Bound<'py, PyDict>> {
    if count == 0 {
        return Err(PyValueError::new_err("count must be at least 1"));
    }
    let coverage = coverage_cell_m.map(|cell_m| CoverageSpec { cell_m, times_s: coverage_times_s.unwrap_or_default() });
    match (AnyScenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)?, coverage) {
        (AnyScenario::Lane(sc), None) => lane::run_chunk(py, *sc, seed, first, count, threads),
        (AnyScenario::Lane(sc), Some(c)) => lane::run_chunk_covered(py, *sc, seed, first, count, threads, &c),
        (AnyScenario::Land(sc), None) => land::run_chunk(py, *sc, seed, first, count, threads),
        (AnyScenario::Land(_), Some(_)) => Err(PyValueError::new_err("coverage: only a lane scenario has coverage maps")),
    }
}

/// The full trace of one replication of a scenario of either kind.
#[pyfunction]
#[pyo3(signature = (scenario_json, base_dir, seed, replication, every_s=1))]
fn trace<'py>(py: Python<'py>, scenario_json: &str, base_dir: &str, seed: u64, replication: u64, every_s: u32) -> PyResult<Bound<'py, PyDict>> {
    match AnyScenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)? {
        AnyScenario::Lane(sc) => lane::trace(py, *sc, seed, replication, every_s),
        AnyScenario::Land(sc) => land::trace(py, *sc, seed, replication, every_s),
    }
}

/// The lateral range curve's raw counts: of `passes` straight passes past one target at each
/// of `offsets` (m), those that detected it (a lane scenario's sensor; lane/lateral.rs).
#[pyfunction]
#[pyo3(signature = (scenario_json, base_dir, offsets, passes, seed, threads=0))]
fn lateral_range(py: Python<'_>, scenario_json: &str, base_dir: &str, offsets: Vec<f64>, passes: u64, seed: u64, threads: usize) -> PyResult<Vec<u64>> {
    match AnyScenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)? {
        AnyScenario::Lane(sc) => lane::lateral_range(py, *sc, offsets, passes, seed, threads),
        AnyScenario::Land(_) => Err(PyValueError::new_err("lateral_range: only a lane scenario has a target sensor's passes")),
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // load numpy's C API now, so a later signal cannot interrupt its first use
    let _ = PyArray1::<u8>::from_vec(m.py(), Vec::new());
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(resolve, m)?)?;
    m.add_function(wrap_pyfunction!(targets, m)?)?;
    m.add_function(wrap_pyfunction!(run_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(trace, m)?)?;
    m.add_function(wrap_pyfunction!(lateral_range, m)?)?;
    Ok(())
}
