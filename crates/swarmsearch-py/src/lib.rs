//! `swarmsearch._core`: the thin PyO3 binding of swarmsearch-core.
//! Scenario JSON in, numpy arrays out. Validation problems come back as data (`check`), never as
//! a panic; the engine runs with the GIL released.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::Path;
use swarmsearch_core::AnyScenario;
use swarmsearch_core::land::{LandModel, LandScenario};
use swarmsearch_core::{Model, Problem, Scenario, ScenarioError};

fn parse(scenario_json: &str, base_dir: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_json_str(scenario_json, Path::new(base_dir))
}

fn invalid(e: ScenarioError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn problem_dict<'py>(py: Python<'py>, p: &Problem) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("path", &p.path)?;
    d.set_item("value", &p.value)?;
    d.set_item("allowed", &p.allowed)?;
    d.set_item("message", p.to_string())?;
    Ok(d)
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
    let sc = parse(scenario_json, base_dir).map_err(invalid)?;
    target_dict(py, &sc.target_list)
}

fn target_dict<'py>(py: Python<'py>, t: &[swarmsearch_core::lane::spec::Target]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x_m", PyArray1::from_vec(py, t.iter().map(|t| t.x).collect()))?;
    d.set_item("y_m", PyArray1::from_vec(py, t.iter().map(|t| t.y).collect()))?;
    let kinds: Vec<&str> = t.iter().map(|t| if t.threat { "threat" } else { "non-threat" }).collect();
    d.set_item("kind", kinds)?;
    Ok(d)
}

/// Run replications first .. first + count (threads = 0: all cores) of a scenario of either
/// kind and return numpy arrays (the lane's or the land's tables).
#[pyfunction]
#[pyo3(signature = (scenario_json, base_dir, seed, first, count, threads=0))]
fn run_chunk<'py>(
    py: Python<'py>,
    scenario_json: &str,
    base_dir: &str,
    seed: u64,
    first: u64,
    count: u64,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if count == 0 {
        return Err(PyValueError::new_err("count must be at least 1"));
    }
    match AnyScenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)? {
        AnyScenario::Lane(sc) => lane_run_chunk(py, *sc, seed, first, count, threads),
        AnyScenario::Land(sc) => land_run_chunk(py, *sc, seed, first, count, threads),
    }
}

/// The full trace of one replication of a scenario of either kind.
#[pyfunction]
#[pyo3(signature = (scenario_json, base_dir, seed, replication, every_s=1))]
fn trace<'py>(py: Python<'py>, scenario_json: &str, base_dir: &str, seed: u64, replication: u64, every_s: u32) -> PyResult<Bound<'py, PyDict>> {
    match AnyScenario::from_json_str(scenario_json, Path::new(base_dir)).map_err(invalid)? {
        AnyScenario::Lane(sc) => lane_trace(py, *sc, seed, replication, every_s),
        AnyScenario::Land(sc) => land_trace(py, *sc, seed, replication, every_s),
    }
}

fn lane_run_chunk<'py>(py: Python<'py>, sc: Scenario, seed: u64, first: u64, count: u64, threads: usize) -> PyResult<Bound<'py, PyDict>> {
    let model = Model::new(sc);
    let chunk = py
        .detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| model.run_chunk(seed, first, count, threads))))
        .map_err(|_| PyRuntimeError::new_err("swarmsearch engine failed (internal error); please report it"))?
        .map_err(PyRuntimeError::new_err)?;
    // a Ctrl-C pressed while the engine ran is raised here, as a KeyboardInterrupt
    py.check_signals()?;
    let reps = &chunk.replications;
    let col = |f: &dyn Fn(&swarmsearch_core::Replication) -> u32| -> Vec<u32> { reps.iter().map(f).collect() };

    let summary = PyDict::new(py);
    summary.set_item("replication", PyArray1::from_vec(py, reps.iter().map(|r| r.replication).collect()))?;
    summary.set_item("end_s", PyArray1::from_vec(py, reps.iter().map(|r| r.end_s as f64).collect()))?;
    summary.set_item("identified", PyArray1::from_vec(py, col(&|r| r.identified)))?;
    summary.set_item("threats", PyArray1::from_vec(py, col(&|r| r.threats)))?;
    summary.set_item("all_identified", PyArray1::from_vec(py, reps.iter().map(|r| r.all_identified()).collect()))?;
    summary.set_item("false_alarms", PyArray1::from_vec(py, col(&|r| r.false_alarms)))?;
    summary.set_item("encounters", PyArray1::from_vec(py, col(&|r| r.encounters)))?;
    summary.set_item("to_classifications", PyArray1::from_vec(py, col(&|r| r.to_classifications)))?;
    summary.set_item("nto_classifications", PyArray1::from_vec(py, col(&|r| r.nto_classifications)))?;
    summary.set_item("vehicle_steps", PyArray1::from_vec(py, reps.iter().map(|r| r.vehicle_steps).collect()))?;
    summary.set_item("obstacles", PyArray1::from_vec(py, reps.iter().map(|r| r.rocks.len() as u32).collect()))?;
    summary.set_item("mapped", PyArray1::from_vec(py, col(&|r| r.mapped)))?;
    summary.set_item("circumnavigations", PyArray1::from_vec(py, col(&|r| r.circumnavigations)))?;

    let minutes = model.minutes();
    let flat: Vec<u32> = reps.iter().flat_map(|r| r.curve.iter().copied()).collect();
    let curves = PyArray1::from_vec(py, flat).reshape([reps.len(), minutes + 1])?;

    let flat: Vec<u32> = reps.iter().flat_map(|r| r.mapped_curve.iter().copied()).collect();
    let mapped_curves = PyArray1::from_vec(py, flat).reshape([reps.len(), minutes + 1])?;

    // one row per replication and obstacle: truth, estimate, when and by whom it was mapped
    let rows = || reps.iter().flat_map(|r| r.rocks.iter().zip(r.board.rocks.iter()).enumerate().map(move |(i, (k, o))| (r.replication, i, k, o)));
    let obstacles = PyDict::new(py);
    obstacles.set_item("replication", PyArray1::from_vec(py, rows().map(|(r, ..)| r).collect()))?;
    obstacles.set_item("obstacle", PyArray1::from_vec(py, rows().map(|(_, i, ..)| i as u32).collect()))?;
    obstacles.set_item("x_m", PyArray1::from_vec(py, rows().map(|(_, _, k, _)| k.x).collect()))?;
    obstacles.set_item("y_m", PyArray1::from_vec(py, rows().map(|(_, _, k, _)| k.y).collect()))?;
    obstacles.set_item("diameter_m", PyArray1::from_vec(py, rows().map(|(_, _, k, _)| k.diameter).collect()))?;
    obstacles.set_item("mapped_s", PyArray1::from_vec(py, rows().map(|(.., o)| o.mapped_s).collect()))?;
    obstacles.set_item("by_vehicle", PyArray1::from_vec(py, rows().map(|(.., o)| o.by).collect()))?;
    obstacles.set_item("est_x_m", PyArray1::from_vec(py, rows().map(|(.., o)| o.est_x).collect()))?;
    obstacles.set_item("est_y_m", PyArray1::from_vec(py, rows().map(|(.., o)| o.est_y).collect()))?;
    obstacles.set_item("est_diameter_m", PyArray1::from_vec(py, rows().map(|(.., o)| o.est_d).collect()))?;
    obstacles.set_item("operational", PyArray1::from_vec(py, rows().map(|(.., o)| o.operational).collect()))?;
    obstacles.set_item("partial", PyArray1::from_vec(py, rows().map(|(.., o)| o.partial).collect()))?;

    let targets = target_dict(py, &model.target_rows())?;
    let tt = &chunk.targets;
    targets.set_item("encounters", PyArray1::from_vec(py, tt.encounters.clone()))?;
    targets.set_item("to", PyArray1::from_vec(py, tt.to.clone()))?;
    targets.set_item("nto", PyArray1::from_vec(py, tt.nto.clone()))?;
    targets.set_item("identified", PyArray1::from_vec(py, tt.identified.clone()))?;

    let out = PyDict::new(py);
    out.set_item("summary", summary)?;
    out.set_item("curves", curves)?;
    out.set_item("mapped_curves", mapped_curves)?;
    out.set_item("obstacles", obstacles)?;
    out.set_item("targets", targets)?;
    out.set_item("minutes", minutes)?;
    out.set_item("threats", model.field.threats)?;
    Ok(out)
}

/// The lane: frames of every vehicle's pose and mode, target events, the lane's geometry.
fn lane_trace<'py>(py: Python<'py>, sc: Scenario, seed: u64, replication: u64, every_s: u32) -> PyResult<Bound<'py, PyDict>> {
    let model = Model::new(sc);
    let tr = py
        .detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| model.trace(seed, replication, every_s))))
        .map_err(|_| PyRuntimeError::new_err("swarmsearch engine failed (internal error); please report it"))?;
    py.check_signals()?;
    let frames = tr.t.len();
    let shape = [frames, tr.vehicles];
    let d = PyDict::new(py);
    d.set_item("vehicles", tr.vehicles)?;
    d.set_item("t", PyArray1::from_vec(py, tr.t))?;
    d.set_item("x", PyArray1::from_vec(py, tr.x).reshape(shape)?)?;
    d.set_item("y", PyArray1::from_vec(py, tr.y).reshape(shape)?)?;
    d.set_item("heading", PyArray1::from_vec(py, tr.heading).reshape(shape)?)?;
    d.set_item("mode", PyArray1::from_vec(py, tr.mode).reshape(shape)?)?;
    d.set_item("mode_names", swarmsearch_core::lane::vehicle::MODE_NAMES.to_vec())?;
    d.set_item("identified", PyArray1::from_vec(py, tr.identified))?;
    d.set_item("mapped", PyArray1::from_vec(py, tr.mapped))?;
    let rocks = PyDict::new(py);
    rocks.set_item("x_m", PyArray1::from_vec(py, tr.rocks.iter().map(|k| k.x).collect()))?;
    rocks.set_item("y_m", PyArray1::from_vec(py, tr.rocks.iter().map(|k| k.y).collect()))?;
    rocks.set_item("diameter_m", PyArray1::from_vec(py, tr.rocks.iter().map(|k| k.diameter).collect()))?;
    rocks.set_item("mapped_s", PyArray1::from_vec(py, tr.rock_outcomes.iter().map(|o| o.mapped_s).collect()))?;
    rocks.set_item("est_x_m", PyArray1::from_vec(py, tr.rock_outcomes.iter().map(|o| o.est_x).collect()))?;
    rocks.set_item("est_y_m", PyArray1::from_vec(py, tr.rock_outcomes.iter().map(|o| o.est_y).collect()))?;
    rocks.set_item("est_diameter_m", PyArray1::from_vec(py, tr.rock_outcomes.iter().map(|o| o.est_d).collect()))?;
    d.set_item("rocks", rocks)?;
    d.set_item("end_s", tr.end_s)?;
    d.set_item("threats", model.field.threats)?;
    let targets = target_dict(py, &tr.targets)?;
    targets.set_item("first_encounter_s", PyArray1::from_vec(py, tr.first_encounter_s))?;
    targets.set_item("identified_s", PyArray1::from_vec(py, tr.identified_s))?;
    d.set_item("targets", targets)?;
    let lane = PyDict::new(py);
    lane.set_item("width_m", model.field.lane.width)?;
    lane.set_item("length_m", model.field.lane.length)?;
    lane.set_item("zone_bounds_m", model.field.lane.zone_bounds.clone())?;
    d.set_item("lane", lane)?;
    Ok(d)
}

fn engine<T>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T>
where
    T: Send,
{
    let out = py
        .detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|_| PyRuntimeError::new_err("swarmsearch engine failed (internal error); please report it"))?;
    py.check_signals()?;
    Ok(out)
}

/// Land PUCA: summary per replication, cleared-by-minute curves, one row per replication and target.
fn land_run_chunk<'py>(py: Python<'py>, sc: LandScenario, seed: u64, first: u64, count: u64, threads: usize) -> PyResult<Bound<'py, PyDict>> {
    let model = LandModel::new(sc);
    let reps = engine(py, || model.run_chunk(seed, first, count, threads))?.map_err(PyRuntimeError::new_err)?;
    let summary = PyDict::new(py);
    summary.set_item("replication", PyArray1::from_vec(py, reps.iter().map(|r| r.replication).collect()))?;
    summary.set_item("end_s", PyArray1::from_vec(py, reps.iter().map(|r| r.end_s as f64).collect()))?;
    summary.set_item("cleared", PyArray1::from_vec(py, reps.iter().map(|r| r.cleared).collect()))?;
    summary.set_item("targets", PyArray1::from_vec(py, reps.iter().map(|r| r.targets).collect()))?;
    summary.set_item("all_cleared", PyArray1::from_vec(py, reps.iter().map(|r| r.all_cleared()).collect()))?;
    summary.set_item("picked", PyArray1::from_vec(py, reps.iter().map(|r| r.picked).collect()))?;
    summary.set_item("contacts", PyArray1::from_vec(py, reps.iter().map(|r| r.contacts).collect()))?;
    summary.set_item("vehicle_steps", PyArray1::from_vec(py, reps.iter().map(|r| r.vehicle_steps).collect()))?;
    let minutes = model.minutes();
    let flat: Vec<u32> = reps.iter().flat_map(|r| r.curve.iter().copied()).collect();
    let curves = PyArray1::from_vec(py, flat).reshape([reps.len(), minutes + 1])?;
    let rows = || reps.iter().flat_map(|r| r.outcomes.iter().enumerate().map(move |(i, o)| (r.replication, i as u32, o)));
    let targets = PyDict::new(py);
    targets.set_item("replication", PyArray1::from_vec(py, rows().map(|(r, ..)| r).collect()))?;
    targets.set_item("target", PyArray1::from_vec(py, rows().map(|(_, i, _)| i).collect()))?;
    targets.set_item("x_m", PyArray1::from_vec(py, rows().map(|(.., o)| o.x).collect()))?;
    targets.set_item("y_m", PyArray1::from_vec(py, rows().map(|(.., o)| o.y).collect()))?;
    targets.set_item("picked_s", PyArray1::from_vec(py, rows().map(|(.., o)| o.picked_s).collect()))?;
    targets.set_item("cleared_s", PyArray1::from_vec(py, rows().map(|(.., o)| o.cleared_s).collect()))?;
    targets.set_item("by_vehicle", PyArray1::from_vec(py, rows().map(|(.., o)| o.by).collect()))?;
    let out = PyDict::new(py);
    out.set_item("summary", summary)?;
    out.set_item("curves", curves)?;
    out.set_item("targets", targets)?;
    out.set_item("minutes", minutes)?;
    Ok(out)
}

/// Land PUCA: frames of poses, modes and loads; obstacles, targets, field.
fn land_trace<'py>(py: Python<'py>, sc: LandScenario, seed: u64, replication: u64, every_s: u32) -> PyResult<Bound<'py, PyDict>> {
    let model = LandModel::new(sc);
    let tr = engine(py, || model.trace(seed, replication, every_s))?;
    let shape = [tr.t.len(), tr.vehicles];
    let d = PyDict::new(py);
    d.set_item("vehicles", tr.vehicles)?;
    d.set_item("t", PyArray1::from_vec(py, tr.t))?;
    d.set_item("x", PyArray1::from_vec(py, tr.x).reshape(shape)?)?;
    d.set_item("y", PyArray1::from_vec(py, tr.y).reshape(shape)?)?;
    d.set_item("mode", PyArray1::from_vec(py, tr.mode).reshape(shape)?)?;
    d.set_item("loaded", PyArray1::from_vec(py, tr.loaded).reshape(shape)?)?;
    d.set_item("mode_names", swarmsearch_core::land::vehicle::MODE_NAMES.to_vec())?;
    d.set_item("cleared", PyArray1::from_vec(py, tr.cleared))?;
    let pts = |v: &[(f64, f64)], py: Python<'py>| -> PyResult<Bound<'py, PyDict>> {
        let p = PyDict::new(py);
        p.set_item("x_m", PyArray1::from_vec(py, v.iter().map(|q| q.0).collect()))?;
        p.set_item("y_m", PyArray1::from_vec(py, v.iter().map(|q| q.1).collect()))?;
        Ok(p)
    };
    d.set_item("obstacles", pts(&tr.layout.obstacles, py)?)?;
    let targets = pts(&tr.layout.targets, py)?;
    let res = tr.result.expect("a trace has its result");
    targets.set_item("picked_s", PyArray1::from_vec(py, res.outcomes.iter().map(|o| o.picked_s).collect()))?;
    targets.set_item("cleared_s", PyArray1::from_vec(py, res.outcomes.iter().map(|o| o.cleared_s).collect()))?;
    d.set_item("targets", targets)?;
    d.set_item("end_s", res.end_s)?;
    d.set_item("side_m", model.square.side)?;
    d.set_item("fence_range_m", model.square.fence_range)?;
    d.set_item("pile", (model.pile.x, model.pile.y, model.pile.radius))?;
    Ok(d)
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
    Ok(())
}
