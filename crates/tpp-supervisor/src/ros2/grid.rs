//! Occupancy grids for ROS 2 (`nav_msgs/OccupancyGrid`, frame `map`, cell (0, 0) at the world's lower-left
//! corner, rows along +x): the world's known static map (what `sim-robot` latches on `/map`), and the
//! robot's sensed cells (`/da_tpp/sensed`).

use tpp_geom::io::limits::MAX_OBSTACLES;
use tpp_geom::io::ros::OccupancyGrid as RosGrid;
use tpp_geom::{Obstacle, ObstacleSource, PlacedShape, Real, SensedMap, World};

use super::msgs::{Header, OccupancyGrid, Pose3, Time};

/// The most cells a published grid has; a finer cell is coarsened (doubled) until the grid fits.
pub const MAX_GRID_CELLS: u64 = 4_000_000;

/// Cell size and dimensions of a grid over the world's bounds at `cell` (coarsened to fit).
fn dims(world: &World, cell: Real) -> (Real, u32, u32) {
    let mut cell = cell;
    loop {
        let w = (world.bounds.width() / cell).ceil().max(1.0) as u64;
        let h = (world.bounds.height() / cell).ceil().max(1.0) as u64;
        if w * h <= MAX_GRID_CELLS {
            return (cell, w as u32, h as u32);
        }
        cell *= 2.0;
    }
}

/// An empty grid and its cell size (the exact one: the message's `f32` resolution is rounded).
fn empty_grid(world: &World, cell: Real, t: Real, fill: i8) -> (OccupancyGrid, Real) {
    let (cell, width, height) = dims(world, cell);
    let grid = OccupancyGrid {
        header: Header::new(t, "map"),
        map_load_time: Time::from_secs(t),
        resolution: cell as f32,
        width,
        height,
        origin: Pose3::planar(world.bounds.min.x, world.bounds.min.y, 0.0),
        data: vec![fill; width as usize * height as usize],
    };
    (grid, cell)
}

/// The known static obstacles of `world` at `cell` metres: 100 where a known obstacle reaches into a cell's
/// inscribed disc (its centre closer than half a cell; a cell that only touches an obstacle's edge stays
/// free), 0 elsewhere inside the bounds.
pub fn known_map(world: &World, cell: Real, t: Real) -> OccupancyGrid {
    let (mut grid, res) = empty_grid(world, cell, t, 0);
    let (w, h) = (grid.width as i64, grid.height as i64);
    let o = world.bounds.min;
    for obstacle in world.obstacles.iter().filter(|o| o.known && o.is_static()) {
        let placed = PlacedShape::new(&obstacle.shape);
        let (lo, hi) = obstacle.shape.bounding_box();
        let i0 = (((lo.x - o.x) / res).floor() as i64 - 1).clamp(0, w - 1);
        let i1 = (((hi.x - o.x) / res).ceil() as i64 + 1).clamp(0, w - 1);
        let j0 = (((lo.y - o.y) / res).floor() as i64 - 1).clamp(0, h - 1);
        let j1 = (((hi.y - o.y) / res).ceil() as i64 + 1).clamp(0, h - 1);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let c = tpp_geom::point(o.x + (i as Real + 0.5) * res, o.y + (j as Real + 0.5) * res);
                if placed.distance_to_point(c) < 0.5 * res * (1.0 - 1e-6) {
                    grid.data[(j * w + i) as usize] = 100;
                }
            }
        }
    }
    grid
}

/// The robot's sensed cells over the world's bounds: 100 where sensed, -1 (unknown) elsewhere.
pub fn sensed_map(world: &World, sensed: &SensedMap, t: Real) -> OccupancyGrid {
    let (mut grid, res) = empty_grid(world, sensed.cell(), t, -1);
    let (w, h) = (i64::from(grid.width), i64::from(grid.height));
    for (i, j) in sensed.occupied_cells() {
        let c = sensed.cell_center(i, j);
        let gi = ((c.x - world.bounds.min.x) / res).floor() as i64;
        let gj = ((c.y - world.bounds.min.y) / res).floor() as i64;
        if (0..w).contains(&gi) && (0..h).contains(&gj) {
            grid.data[(gj * w + gi) as usize] = 100;
        }
    }
    grid
}

/// `world` with its static map taken from a received `/map` (`--map-topic`): the world's known static
/// obstacles are replaced by the grid's obstacle cells (anything not declared free, unknown included, as for
/// a ROS map file: `CONTRACTS.md` section 1), merged into rectangles, rotated by the origin's yaw; the
/// bounds, robot, landmarks, mission, the unknown obstacles and the movers stay the world file's.
///
/// # Errors
/// One sentence when the grid is empty, its resolution or origin is not finite and positive, or it has more
/// obstacle rectangles than a world may hold.
pub fn world_with_map(world: &World, map: &OccupancyGrid) -> Result<World, String> {
    let res = Real::from(map.resolution);
    let [x, y, _] = map.origin.position;
    let yaw = map.origin.yaw();
    if !(res.is_finite() && res > 0.0 && x.is_finite() && y.is_finite() && yaw.is_finite()) {
        return Err(format!(
            "the /map's resolution {res} or origin ({x}, {y}, yaw {yaw}) is not usable"
        ));
    }
    if map.width == 0 || map.height == 0 || map.data.len() as u64 != u64::from(map.width) * u64::from(map.height) {
        return Err(format!(
            "the /map is {} x {} cells with {} values",
            map.width,
            map.height,
            map.data.len()
        ));
    }
    let grid = RosGrid {
        width: map.width as usize,
        height: map.height as usize,
        resolution: res,
        origin: [x, y, yaw],
        cells: map.data.clone(),
    };
    let mut out = world.clone();
    out.obstacles.retain(|o| !(o.known && o.is_static()));
    let room = MAX_OBSTACLES.saturating_sub(out.obstacles.len());
    let shapes = grid
        .obstacle_shapes_at_most(room)
        .map_err(|n| format!("the /map has more than {room} obstacle rectangles ({n} made before giving up)"))?;
    out.obstacles.extend(
        shapes
            .into_iter()
            .map(|shape| Obstacle::fixed(shape, true, ObstacleSource::Generated)),
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_box_is_occupied_where_it_stands_and_nowhere_else() {
        let text = "[bounds]\nmin = [0, 0]\nmax = [10, 5]\n[[obstacles]]\nshape = \"rect\"\nmin = [4, 1]\nmax = [6, 2]\n[[obstacles]]\nshape = \"rect\"\nmin = [1, 3]\nmax = [2, 4]\nknown = false\n[[landmarks]]\nname = \"a\"\nat = [1, 1]\n[mission]\nstart = \"a\"\n";
        let world = tpp_geom::parse_world(text, std::path::Path::new("t.toml")).unwrap();
        let g = known_map(&world, 0.5, 1.0);
        assert_eq!((g.width, g.height, g.resolution), (20, 10, 0.5));
        let at = |x: f64, y: f64| g.data[((y / 0.5) as usize) * 20 + (x / 0.5) as usize];
        assert_eq!(at(5.0, 1.5), 100);
        assert_eq!(at(4.1, 1.1), 100);
        assert_eq!(at(3.9, 1.5), 0, "a cell touching the box's edge is free");
        assert_eq!(at(3.0, 1.5), 0);
        assert_eq!(at(1.5, 3.5), 0, "an unknown obstacle is not on the map");
        assert_eq!(g.data.iter().filter(|&&c| c == 100).count(), 4 * 2);
        let odd = known_map(&world, 0.35, 1.0);
        // 0.35 m cells over the box x 4-6, y 1-2: columns 11..=17 and rows 2..=5 reach within 0.175 m of
        // it, except the corner cell (17, 2), whose centre (6.125, 0.875) is 0.177 m from the corner.
        assert_eq!(odd.data.iter().filter(|&&c| c == 100).count(), 7 * 4 - 1);
    }

    #[test]
    fn a_received_map_replaces_the_known_obstacles_and_keeps_the_unknown_ones() {
        let text = "[bounds]\nmin = [0, 0]\nmax = [10, 5]\n[[obstacles]]\nshape = \"rect\"\nmin = [4, 1]\nmax = [6, 2]\n[[obstacles]]\nshape = \"rect\"\nmin = [1, 3]\nmax = [2, 4]\nknown = false\n[[landmarks]]\nname = \"a\"\nat = [1, 1]\n[mission]\nstart = \"a\"\n";
        let world = tpp_geom::parse_world(text, std::path::Path::new("t.toml")).unwrap();
        // A 4 x 2 map of 1 m cells at (2, 2): one occupied cell, one unknown, the rest free.
        let map = OccupancyGrid {
            resolution: 1.0,
            width: 4,
            height: 2,
            origin: Pose3::planar(2.0, 2.0, 0.0),
            data: vec![0, 100, 0, 0, 0, 0, 0, -1],
            ..OccupancyGrid::default()
        };
        let got = world_with_map(&world, &map).unwrap();
        let known: Vec<_> = got
            .obstacles
            .iter()
            .filter(|o| o.known)
            .map(|o| o.shape.bounding_box())
            .collect();
        let p = tpp_geom::point;
        assert_eq!(known.len(), 2);
        assert!(
            known.contains(&(p(3.0, 2.0), p(4.0, 3.0))) && known.contains(&(p(5.0, 3.0), p(6.0, 4.0))),
            "{known:?}"
        );
        assert_eq!(
            got.obstacles.iter().filter(|o| !o.known).count(),
            1,
            "the unknown box stays"
        );
        assert!(world_with_map(
            &world,
            &OccupancyGrid {
                data: vec![0; 3],
                ..map.clone()
            }
        )
        .is_err());
        assert!(world_with_map(
            &world,
            &OccupancyGrid {
                resolution: f32::NAN,
                ..map
            }
        )
        .is_err());
    }
}
