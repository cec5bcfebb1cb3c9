//! The UP2TA baseline (Muñoz, R-Moreno and Barrero, RAS 2016) as the DA-TPP paper ran it: a grid "greedy"
//! search for approximate move costs (Basic Theta* with Euclidean `g`, so the cost map is ignored, as UP2TA's
//! COST requests do), the same task planner as everyone else, then Theta* paths for the chosen moves. Each path
//! runs landmark -> nearest usable grid corner -> Theta* corners -> landmark and is scored by the suite's exact
//! eq. (1) code; a path that is not valid as a continuous polyline makes the plan fail.

use tpp_geom::{Point, Real, Space, World};

use super::grid::BlockedGrid;
use super::theta_star::ThetaStar;

/// Settings of the baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Up2taConfig {
    /// Grid cell in metres. The paper's maps used unit cells; the default is half the default robot radius
    /// (0.25 m), the resolution at which the generators guarantee every landmark reachable, so the grid keeps
    /// open every passage the worlds have (at 1 m, doorways of structured worlds close).
    pub cell: Real,
    /// How many cells around a landmark to look for a corner it can reach in a straight line.
    pub attach_radius_cells: usize,
}

impl Default for Up2taConfig {
    fn default() -> Self {
        Self {
            cell: 0.25,
            attach_radius_cells: 8,
        }
    }
}

/// The grid corners each landmark attaches to and the all-pairs Theta* results.
pub struct Up2taSearch {
    /// `paths[i][j]`: the polyline from landmark i to landmark j, when the grid connects them.
    pub paths: Vec<Vec<Option<Vec<Point>>>>,
}

impl Up2taSearch {
    /// The greedy COST of moving from `i` to `j`: the polyline's Euclidean length, infinite when none.
    pub fn cost(&self, i: usize, j: usize) -> Real {
        match &self.paths[i][j] {
            Some(p) => tpp_geom::math::polyline_length(p),
            None => Real::INFINITY,
        }
    }
}

/// The nearest usable corner that `at` reaches by a valid straight segment, within `radius` cells.
fn attach(grid: &BlockedGrid, space: &Space, at: Point, radius: usize) -> Option<(usize, usize)> {
    let (ci, cj) = grid.nearest_node(at);
    let (w, h) = grid.node_dims();
    let mut candidates = Vec::new();
    for j in cj.saturating_sub(radius)..=(cj + radius).min(h - 1) {
        for i in ci.saturating_sub(radius)..=(ci + radius).min(w - 1) {
            let p = grid.node_point(i, j);
            candidates.push(((p - at).norm(), i, j));
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
    candidates
        .into_iter()
        .find(|&(_, i, j)| grid.node_usable(i, j) && space.segment_valid(at, grid.node_point(i, j)))
        .map(|(_, i, j)| (i, j))
}

/// UP2TA's preprocessing: the blocked-cell grid of `space` at `config.cell`.
pub fn build_grid(space: &Space, config: &Up2taConfig) -> BlockedGrid {
    BlockedGrid::new(space, config.cell)
}

/// The queries alone: the grid search between every pair of landmarks of `world` on a built `grid`.
pub fn search_all_pairs_on(grid: &BlockedGrid, world: &World, space: &Space, config: &Up2taConfig) -> Up2taSearch {
    let n = world.landmarks.len();
    let nodes: Vec<Option<(usize, usize)>> = world
        .landmarks
        .iter()
        .map(|l| attach(grid, space, l.at, config.attach_radius_cells))
        .collect();
    let mut search = ThetaStar::new(grid);
    let mut paths = vec![vec![None; n]; n];
    for i in 0..n {
        for j in (i + 1)..n {
            let (Some(a), Some(b)) = (nodes[i], nodes[j]) else {
                continue;
            };
            let Some(found) = search.search(a, b) else { continue };
            let mut path = Vec::with_capacity(found.points.len() + 2);
            path.push(world.landmarks[i].at);
            path.extend(
                found
                    .points
                    .iter()
                    .copied()
                    .filter(|p| *p != world.landmarks[i].at && *p != world.landmarks[j].at),
            );
            path.push(world.landmarks[j].at);
            let mut back = path.clone();
            back.reverse();
            paths[i][j] = Some(path);
            paths[j][i] = Some(back);
        }
    }
    Up2taSearch { paths }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Landmark, LandmarkId, Mission, Shape};

    #[test]
    fn pairs_are_found_around_a_wall_and_are_symmetric() {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(30.0, 20.0)),
            0.5,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Rect {
            min: point(14.0, 0.0),
            max: point(16.0, 14.0),
        });
        let world = World {
            name: "w".into(),
            bounds: space.bounds(),
            robot: Default::default(),
            cost: Default::default(),
            planner: Default::default(),
            obstacles: vec![],
            landmarks: vec![
                Landmark {
                    name: "base".into(),
                    at: point(4.3, 4.7),
                    tasks: vec![],
                },
                Landmark {
                    name: "a".into(),
                    at: point(25.2, 5.1),
                    tasks: vec!["x".into()],
                },
            ],
            mission: Mission {
                start: LandmarkId(0),
                goal: None,
                start_heading: None,
            },
        };
        let config = Up2taConfig::default();
        let s = search_all_pairs_on(&build_grid(&space, &config), &world, &space, &config);
        let p = s.paths[0][1].as_ref().expect("a way around the wall");
        assert_eq!(p.first(), Some(&point(4.3, 4.7)));
        assert_eq!(p.last(), Some(&point(25.2, 5.1)));
        assert!(p.iter().any(|q| q.y >= 14.0), "over the top of the wall");
        assert!((s.cost(0, 1) - s.cost(1, 0)).abs() < 1e-9);
        assert!(
            space.score_path(p).valid,
            "the grid path is valid as a continuous polyline here"
        );
    }
}
