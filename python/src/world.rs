//! `World`: a world file loaded and checked as `da-tpp validate` loads it, with exact clearance and the
//! section-1 cost of polylines on numpy arrays.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use numpy::{PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;
use tpp_geom::{point, ObstacleSet, Point, Space, World};
use tpp_supervisor::cli::common::{escape_control, load_world_arg};
use tpp_supervisor::cli::load::planner_can_start;

use crate::errors;

/// The file name messages give a world read from a string.
const FROM_STRING: &str = "<string>";

/// Points per rayon task in `clearance`.
const CHUNK: usize = 4096;

/// A checked world (native half of `da_tpp.World`).
#[pyclass(frozen, module = "da_tpp._da_tpp")]
pub struct NativeWorld {
    /// The world.
    pub world: Arc<World>,
    /// The file it came from (messages name it; outputs may not overwrite it).
    pub file: PathBuf,
    /// The exact space of the known obstacles, built at the first query.
    space: OnceLock<Space>,
}

impl NativeWorld {
    fn new(world: World, file: PathBuf) -> Self {
        Self {
            world: Arc::new(world),
            file,
            space: OnceLock::new(),
        }
    }

    fn space(&self) -> &Space {
        self.space
            .get_or_init(|| Space::from_world(&self.world, ObstacleSet::Known))
    }
}

/// The rows of an `(N, 2)` float array as points, read in place when the array is C-contiguous.
pub fn points_of(py: Python<'_>, array: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Point>> {
    let shape = array.shape();
    if shape[1] != 2 {
        return Err(errors::bad_input(
            py,
            format!("{what} must be an array of shape (N, 2), not {shape:?}"),
        ));
    }
    let points: Vec<Point> = match array.as_slice() {
        Ok(flat) => flat.chunks_exact(2).map(|c| point(c[0], c[1])).collect(),
        Err(_) => array.as_array().rows().into_iter().map(|r| point(r[0], r[1])).collect(),
    };
    if let Some(k) = points.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(errors::bad_input(
            py,
            format!("{what}[{k}] must be a pair of finite numbers [x, y]"),
        ));
    }
    Ok(points)
}

#[pymethods]
impl NativeWorld {
    /// Loads and checks the world file at `path`, as `da-tpp validate` does (without the planner's check).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let world = py.detach(|| load_world_arg(&path)).map_err(|e| errors::cli(py, e))?;
        Ok(Self::new(world, path))
    }

    /// Parses and checks world TOML `text`; `path` (optional) is the file it stands for: messages name
    /// it, the default name is its stem and `[[occupancy]]` maps are relative to its folder.
    #[staticmethod]
    #[pyo3(signature = (text, path=None))]
    fn from_toml(py: Python<'_>, text: String, path: Option<PathBuf>) -> PyResult<Self> {
        let file = path.unwrap_or_else(|| PathBuf::from(FROM_STRING));
        let world = py
            .detach(|| tpp_geom::parse_world(&text, &file))
            .map_err(|e| errors::bad_input(py, escape_control(&e.to_string())))?;
        Ok(Self::new(world, file))
    }

    /// Runs the check `da-tpp validate` adds (every landmark free for the planner); the one-line summary.
    fn validate(&self, py: Python<'_>) -> PyResult<String> {
        py.detach(|| planner_can_start(&self.world, &self.file))
            .map_err(|e| errors::cli(py, e))?;
        Ok(escape_control(&tpp_geom::io::summary(&self.world)))
    }

    /// The world's name.
    #[getter]
    fn name(&self) -> &str {
        &self.world.name
    }

    /// The file it came from.
    #[getter]
    fn file(&self) -> &Path {
        &self.file
    }

    /// `((min_x, min_y), (max_x, max_y))`.
    #[getter]
    fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let b = &self.world.bounds;
        ((b.min.x, b.min.y), (b.max.x, b.max.y))
    }

    /// The robot's radius, metres.
    #[getter]
    fn robot_radius(&self) -> f64 {
        self.world.robot.radius
    }

    /// The landmarks in file order: `(name, (x, y), tasks)`.
    #[getter]
    fn landmarks(&self) -> Vec<(String, (f64, f64), Vec<String>)> {
        let l = &self.world.landmarks;
        l.iter()
            .map(|l| (l.name.clone(), (l.at.x, l.at.y), l.tasks.clone()))
            .collect()
    }

    /// `(start, goal)` landmark names (goal `None` when the mission has none).
    #[getter]
    fn mission(&self) -> (String, Option<String>) {
        let w = &self.world;
        let goal = w.mission.goal.map(|g| w.landmark(g).name.clone());
        (w.landmark(w.mission.start).name.clone(), goal)
    }

    /// Number of obstacles (known and unknown, occupancy cells merged into rectangles).
    #[getter]
    fn obstacle_count(&self) -> usize {
        self.world.obstacles.len()
    }

    /// The world as TOML (`da-tpp generate`'s writer).
    fn to_toml(&self) -> String {
        tpp_geom::world_to_toml(&self.world)
    }

    /// Exact clearance (distance to the nearest known obstacle or wall minus the robot radius) of each row
    /// of `points`, an `(N, 2)` float64 array; an `(N,)` float64 array. Computed with the GIL released,
    /// in parallel.
    fn clearance<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let shape = points.shape();
        if shape[1] != 2 {
            return Err(errors::bad_input(
                py,
                format!("points must be an array of shape (N, 2), not {shape:?}"),
            ));
        }
        let space = self.space();
        let out: Vec<f64> = match points.as_slice() {
            Ok(flat) => py.detach(|| {
                flat.par_chunks(2 * CHUNK)
                    .flat_map_iter(|c| c.chunks_exact(2).map(|q| space.clearance(point(q[0], q[1]))))
                    .collect()
            }),
            Err(_) => {
                let view = points.as_array();
                view.rows()
                    .into_iter()
                    .map(|r| space.clearance(point(r[0], r[1])))
                    .collect()
            }
        };
        Ok(PyArray1::from_vec(py, out))
    }

    /// `da-tpp cost` of one polyline (an `(N, 2)` float64 array, N >= 1): `(valid, cost, length,
    /// min_clearance)`, cost and min_clearance `None` as the command prints `null`.
    fn cost(&self, py: Python<'_>, path: PyReadonlyArray2<'_, f64>) -> PyResult<(bool, Option<f64>, f64, Option<f64>)> {
        let points = points_of(py, &path, "path")?;
        if points.is_empty() {
            return Err(errors::bad_input(py, "path is empty; a path needs at least one point"));
        }
        let space = self.space();
        let s = py.detach(|| tpp_supervisor::cli::cost::score(&self.world, space, &points));
        Ok((s.valid, s.cost, s.length, s.min_clearance))
    }

    fn __repr__(&self) -> String {
        format!(
            "World(name={:?}, landmarks={}, obstacles={}, file={:?})",
            self.world.name,
            self.world.landmarks.len(),
            self.world.obstacles.len(),
            self.file.display().to_string()
        )
    }
}
