//! The core's output tables to Python (a dict of numpy arrays, nested dicts and scalars, in the
//! table's order), the core's problems to dicts, and the one wrapper every engine call runs in.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use swarmsearch_core::Problem;
use swarmsearch_core::common::table::{Column, Entry, Matrix, Table};

/// Run `f` with the GIL released, a panic turned into a RuntimeError; then raise a Ctrl-C
/// pressed while it ran, as a KeyboardInterrupt.
pub fn engine<T: Send>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    let out = py
        .detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|_| PyRuntimeError::new_err("swarmsearch engine failed (internal error); please report it"))?;
    py.check_signals()?;
    Ok(out)
}

/// `table` as a dict: columns become 1-D numpy arrays, matrices 2-D ones, tables dicts,
/// names and floats lists, tuples tuples, scalars Python ints and floats.
pub fn dict(py: Python<'_>, table: Table) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (name, entry) in table.entries {
        match entry {
            Entry::Column(c) => d.set_item(name, column(py, c))?,
            Entry::Matrix(m) => d.set_item(name, matrix(py, m)?)?,
            Entry::Table(t) => d.set_item(name, dict(py, t)?)?,
            Entry::Int(i) => d.set_item(name, i)?,
            Entry::Float(x) => d.set_item(name, x)?,
            Entry::Names(v) => d.set_item(name, v)?,
            Entry::Floats(v) => d.set_item(name, v)?,
            Entry::Tuple(v) => d.set_item(name, PyTuple::new(py, v)?)?,
        }
    }
    Ok(d)
}

/// Apply `$f` to the column's vector, whatever its element type.
macro_rules! each_type {
    ($c:expr, $v:ident => $f:expr) => {
        match $c {
            Column::F64($v) => $f,
            Column::F32($v) => $f,
            Column::U8($v) => $f,
            Column::U32($v) => $f,
            Column::U64($v) => $f,
            Column::I64($v) => $f,
            Column::Bool($v) => $f,
        }
    };
}

fn column(py: Python<'_>, c: Column) -> Bound<'_, PyAny> {
    each_type!(c, v => PyArray1::from_vec(py, v).into_any())
}

fn matrix(py: Python<'_>, m: Matrix) -> PyResult<Bound<'_, PyAny>> {
    let shape = [m.rows, m.cols];
    Ok(each_type!(m.data, v => PyArray1::from_vec(py, v).reshape(shape)?.into_any()))
}

/// One scenario problem as a dict: path, value, allowed, message.
pub fn problem_dict<'py>(py: Python<'py>, p: &Problem) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("path", &p.path)?;
    d.set_item("value", &p.value)?;
    d.set_item("allowed", &p.allowed)?;
    d.set_item("message", p.to_string())?;
    Ok(d)
}
