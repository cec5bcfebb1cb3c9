//! `Trace`: a finished `da-tpp simulate` run: the trace JSON of section 5, the driven path as numpy, and
//! the views of section 7 written by the command line's own writers.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::PyArray2;
use pyo3::prelude::*;
use tpp_geom::World;
use tpp_supervisor::cli::planner_flags::write_output;
use tpp_supervisor::cli::simulate::run_svg;
use tpp_supervisor::cli::views::ViewArgs;
use tpp_supervisor::sim::SimOutcome;

use crate::errors;

/// A finished run (native half of `da_tpp.Trace`).
#[pyclass(frozen, module = "da_tpp._da_tpp")]
pub struct NativeTrace {
    world: Arc<World>,
    file: PathBuf,
    out: SimOutcome,
}

impl NativeTrace {
    /// The run `out` of `world` (loaded from `file`).
    pub fn new(world: Arc<World>, file: PathBuf, out: SimOutcome) -> Self {
        Self { world, file, out }
    }

    fn views(&self, py: Python<'_>, html: Option<&PathBuf>, mcap: Option<&PathBuf>) -> PyResult<()> {
        if self.out.log.is_none() {
            return Err(errors::raise(
                py,
                "Error",
                "this run was not recorded: simulate it with record=True to write its views",
            ));
        }
        py.detach(|| {
            ViewArgs::checked(html.map(PathBuf::as_path), mcap.map(PathBuf::as_path), &self.file)?
                .write(&self.world, &self.out)
        })
        .map_err(|e| errors::cli(py, e))
    }
}

#[pymethods]
impl NativeTrace {
    /// The trace JSON, as `da-tpp simulate --trace FILE` writes it (pretty-printed, final newline).
    fn to_json(&self) -> String {
        self.out.trace.to_json_string()
    }

    /// True when the robot ended at the goal with every task done (sealed landmarks excused).
    #[getter]
    fn completed(&self) -> bool {
        self.out.trace.completed
    }

    /// The driven path: an `(N, 3)` float64 array of `[t, x, y]` rows.
    fn executed_path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let path = &self.out.trace.executed_path;
        let flat: Vec<f64> = path.iter().flatten().copied().collect();
        let array = Array2::from_shape_vec((path.len(), 3), flat)
            .map_err(|e| errors::raise(py, "InternalError", &format!("executed path: {e}")))?;
        Ok(PyArray2::from_owned_array(py, array))
    }

    /// Writes the self-contained HTML replay page (section 7), as `simulate --html FILE`.
    fn write_html(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        self.views(py, Some(&path), None)
    }

    /// Writes the MCAP file for Foxglove (section 7), as `simulate --mcap FILE`.
    fn write_mcap(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        self.views(py, None, Some(&path))
    }

    /// Draws the run over the world into an SVG file, as `simulate --svg FILE`.
    fn write_svg(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let svg = py.detach(|| run_svg(&self.world, &self.out));
        write_output(&path, &svg, "SVG").map_err(|e| errors::cli(py, e))
    }
}
