//! The shipped fixtures (`fixtures/`): every world loads and validates, every landmark is reachable from the
//! start (with the known obstacles, and with all of them), the generated ones are what their recorded
//! command makes, the dynamic ones behave as their comments say, and the ROS office map is what its drawing
//! code below makes.
//!
//! To rewrite `fixtures/maps/office.{pgm,yaml}` after changing the drawing, run this test with
//! `DA_TPP_BLESS_FIXTURES=1`.

use std::path::{Path, PathBuf};
use std::process::Command;

use tpp_geom::generate::FreeGrid;
use tpp_geom::io::{as_written, load_world, parse_world};
use tpp_geom::{point, ObstacleSet, Point, Real, Shape, Space, World};

fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn fixture(name: &str) -> World {
    let path = fixtures_dir().join(name);
    load_world(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every `fixtures/*.toml`, sorted.
fn world_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(fixtures_dir())
        .expect("fixtures/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The obstacles of `world` that `which` selects, as shapes.
fn shapes(world: &World, which: ObstacleSet) -> Vec<Shape> {
    world
        .obstacles
        .iter()
        .filter(|o| which == ObstacleSet::All || o.known)
        .map(|o| o.shape.clone())
        .collect()
}

/// A conservative 0.25 m grid of `world` (see `FreeGrid`), with the obstacles `which` selects.
fn grid(world: &World, which: ObstacleSet) -> FreeGrid {
    FreeGrid::new(world.bounds, &shapes(world, which), world.robot.radius, 0.25)
}

/// Grid steps (0.25 m each, 4-connected) between two points, `None` when not connected.
fn grid_steps(g: &FreeGrid, a: Point, b: Point) -> Option<u32> {
    let (ca, cb) = (g.cell_of(a)?, g.cell_of(b)?);
    let steps = g.steps_from(ca);
    let (nx, _) = g.dims();
    let s = steps[(cb.iy * nx + cb.ix) as usize];
    (s != u32::MAX).then_some(s)
}

#[test]
fn every_fixture_loads_validates_and_is_reachable() {
    let files = world_files();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for expected in [
        "blocked-corridor.toml",
        "cluttered-100.toml",
        "cluttered-300.toml",
        "cluttered-50.toml",
        "office.toml",
        "small-obstacle.toml",
        "structured-100.toml",
        "structured-300.toml",
        "structured-50.toml",
        "walled-in-gaps.toml",
        "walled-in-room.toml",
        "warehouse.toml",
    ] {
        assert!(names.iter().any(|n| n == expected), "fixtures/{expected} is missing");
    }
    for path in &files {
        let world = load_world(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let start = world.landmark(world.mission.start).at;
        for which in [ObstacleSet::Known, ObstacleSet::All] {
            let g = grid(&world, which);
            let steps = g.steps_from(g.cell_of(start).expect("start inside the bounds"));
            let (nx, _) = g.dims();
            for l in &world.landmarks {
                let c = g.cell_of(l.at).expect("landmark inside the bounds");
                let reached = steps[(c.iy * nx + c.ix) as usize] != u32::MAX;
                // Walled-in fixtures name their sealed landmarks `sealed-*` (see walled_in_fixtures_exit_3).
                if l.name.starts_with("sealed") {
                    assert!(!reached, "{}: {} is reachable ({which:?})", path.display(), l.name);
                } else {
                    assert!(reached, "{}: {} unreachable ({which:?})", path.display(), l.name);
                }
            }
        }
    }
}

/// The walled-in fixtures (`fixtures/walled-in-*.toml`): `da-tpp plan` proves their `sealed-*` task
/// landmarks unreachable, exit 3, and lists exactly those in `unreachable` (none `unconnected`).
#[test]
fn walled_in_fixtures_exit_3() {
    let mut seen = 0;
    for path in world_files() {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.starts_with("walled-in-") {
            continue;
        }
        seen += 1;
        let world = load_world(&path).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
            .args(["plan", path.to_str().unwrap(), "--time", "5", "--json"])
            .output()
            .expect("da-tpp runs");
        assert_eq!(
            out.status.code(),
            Some(3),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let plan: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let sealed: Vec<&str> = world
            .landmarks
            .iter()
            .filter(|l| l.name.starts_with("sealed"))
            .map(|l| l.name.as_str())
            .collect();
        assert!(!sealed.is_empty(), "{name}");
        assert_eq!(plan["unreachable"], serde_json::json!(sealed), "{name}");
        assert_eq!(plan["unconnected"], serde_json::json!([]), "{name}");
        assert_eq!(plan["feasible"], false, "{name}");
    }
    assert!(seen >= 2, "{seen} walled-in fixtures");
}

/// The command recorded on the first line (`# da-tpp generate ...`) of a generated fixture, as arguments.
fn recorded_command(path: &Path) -> Option<Vec<String>> {
    let text = std::fs::read_to_string(path).ok()?;
    let first = text.lines().next()?;
    let rest = first.strip_prefix("# da-tpp generate ")?;
    Some(
        std::iter::once("generate".to_string())
            .chain(rest.split_whitespace().map(str::to_string))
            .collect(),
    )
}

#[test]
fn generated_fixtures_are_what_their_command_makes() {
    let mut generated = 0;
    for path in world_files() {
        let Some(args) = recorded_command(&path) else { continue };
        generated += 1;
        let out = Command::new(env!("CARGO_BIN_EXE_da-tpp"))
            .args(&args)
            .output()
            .expect("da-tpp runs");
        assert!(
            out.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let made = parse_world(&String::from_utf8(out.stdout).unwrap(), &path).unwrap();
        assert_eq!(
            as_written(&made),
            fixture(path.file_name().unwrap().to_str().unwrap()),
            "{}",
            path.display()
        );
    }
    assert!(generated >= 6, "only {generated} generated fixtures found");
}

#[test]
fn benchmark_fixture_sizes() {
    let c100 = fixture("cluttered-100.toml");
    assert!(c100.obstacles.len() >= 60, "{}", c100.obstacles.len());
    assert_eq!(c100.landmarks.len(), 10);
    for (name, side) in [
        ("cluttered-50.toml", 50.0),
        ("cluttered-300.toml", 300.0),
        ("structured-50.toml", 50.0),
        ("structured-100.toml", 100.0),
        ("structured-300.toml", 300.0),
    ] {
        let w = fixture(name);
        assert_eq!((w.bounds.width(), w.bounds.height()), (side, side), "{name}");
        assert_eq!(w.landmarks.len(), 8, "{name}");
    }
    let office = fixture("office.toml");
    assert!(
        office.obstacles.len() > 10,
        "the office map's occupied cells became obstacles"
    );
}

/// Straight segment between two landmarks: valid against the known obstacles, invalid against all.
fn blocked_in_truth(world: &World, a: &str, b: &str) -> bool {
    let (pa, pb) = (
        world.landmark(world.landmark_id(a).unwrap()).at,
        world.landmark(world.landmark_id(b).unwrap()).at,
    );
    let known = Space::from_world(world, ObstacleSet::Known);
    let all = Space::from_world(world, ObstacleSet::All);
    known.segment_valid(pa, pb) && !all.segment_valid(pa, pb)
}

/// The ratio of grid path lengths between two landmarks, all obstacles over known ones.
fn detour_ratio(world: &World, a: &str, b: &str) -> Real {
    let (pa, pb) = (
        world.landmark(world.landmark_id(a).unwrap()).at,
        world.landmark(world.landmark_id(b).unwrap()).at,
    );
    let known = grid_steps(&grid(world, ObstacleSet::Known), pa, pb).expect("connected on the map");
    let all = grid_steps(&grid(world, ObstacleSet::All), pa, pb).expect("connected in truth");
    Real::from(all) / Real::from(known)
}

#[test]
fn blocked_corridor_forces_a_long_detour() {
    let w = fixture("blocked-corridor.toml");
    assert!(blocked_in_truth(&w, "base", "target"));
    let ratio = detour_ratio(&w, "base", "target");
    assert!(ratio > 1.5, "detour ratio {ratio}");
}

#[test]
fn small_obstacle_is_passed_closely() {
    let w = fixture("small-obstacle.toml");
    assert!(blocked_in_truth(&w, "base", "target"));
    let ratio = detour_ratio(&w, "base", "target");
    assert!(ratio < 1.2, "detour ratio {ratio}");
}

#[test]
fn warehouse_has_its_blocking_wall_and_its_pallet() {
    let w = fixture("warehouse.toml");
    assert_eq!(w.unknown_obstacles().count(), 3);
    assert!(w.task_count() >= 6);
    // The barrier seals the aisle of shelf-b from the cross-aisle: entering it from its west end now means
    // going round through the east aisle.
    let aisle_west = point(36.0, 19.3);
    let known = Space::from_world(&w, ObstacleSet::Known);
    let all = Space::from_world(&w, ObstacleSet::All);
    let shelf_b = w.landmark(w.landmark_id("shelf-b").unwrap()).at;
    assert!(known.segment_valid(aisle_west, shelf_b) && !all.segment_valid(aisle_west, shelf_b));
    let ratio = {
        let k = grid_steps(&grid(&w, ObstacleSet::Known), aisle_west, shelf_b).unwrap();
        let a = grid_steps(&grid(&w, ObstacleSet::All), aisle_west, shelf_b).unwrap();
        Real::from(a) / Real::from(k)
    };
    assert!(ratio > 2.0, "detour ratio {ratio}");
    // The pallet sits in the cross-aisle on the straight run from (35, 11) to (35, 20), with room beside it.
    let (south, north) = (point(35.0, 11.0), point(35.0, 20.0));
    assert!(known.segment_valid(south, north) && !all.segment_valid(south, north));
    let k = grid_steps(&grid(&w, ObstacleSet::Known), south, north).unwrap();
    let a = grid_steps(&grid(&w, ObstacleSet::All), south, north).unwrap();
    assert!(Real::from(a) / Real::from(k) < 1.4, "{k} -> {a}");
}

// ---- The ROS office map ----

/// Map size in cells and resolution.
const OFFICE_COLS: usize = 200;
const OFFICE_ROWS: usize = 150;
const FREE: u8 = 254;
const OCCUPIED: u8 = 0;
const UNKNOWN: u8 = 205;

/// The office map as (value, rectangle in decimetres `[x0, y0, x1, y1)`, from the lower-left corner),
/// painted in order.
fn office_drawing() -> Vec<(u8, [usize; 4])> {
    let mut d: Vec<(u8, [usize; 4])> = Vec::new();
    // The building (everything outside it stays unexplored).
    d.push((FREE, [10, 10, 190, 140]));
    // Outer walls, 0.2 m.
    for r in [
        [10, 10, 190, 12],
        [10, 138, 190, 140],
        [10, 10, 12, 140],
        [188, 10, 190, 140],
    ] {
        d.push((OCCUPIED, r));
    }
    // The corridor's walls (y 5.9..6.1 and 8.4..8.6) with 1.4 m doorways.
    for r in [[12, 59, 43, 61], [57, 59, 143, 61], [157, 59, 188, 61]] {
        d.push((OCCUPIED, r));
    }
    for r in [
        [12, 84, 33, 86],
        [47, 84, 93, 86],
        [107, 84, 153, 86],
        [167, 84, 188, 86],
    ] {
        d.push((OCCUPIED, r));
    }
    // Partitions between rooms: three offices above the corridor, two rooms below.
    d.push((OCCUPIED, [69, 86, 71, 138]));
    d.push((OCCUPIED, [129, 86, 131, 138]));
    d.push((OCCUPIED, [99, 12, 101, 59]));
    // Furniture: desks, a cabinet, a desk block, a kitchen counter and a meeting table.
    for r in [
        [20, 100, 40, 110],
        [20, 120, 40, 130],
        [115, 128, 128, 138],
        [145, 105, 170, 120],
        [12, 12, 50, 20],
        [125, 25, 165, 40],
    ] {
        d.push((OCCUPIED, r));
    }
    // An unexplored corner of the north-east office.
    d.push((UNKNOWN, [176, 126, 188, 138]));
    d
}

/// The office map as a binary PGM (P5), top row first, as ROS map_saver writes it.
fn office_pgm() -> Vec<u8> {
    let mut cells = vec![UNKNOWN; OFFICE_COLS * OFFICE_ROWS];
    for (value, [x0, y0, x1, y1]) in office_drawing() {
        for y in y0..y1 {
            for x in x0..x1 {
                // Row 0 of the image is the top (largest y).
                cells[(OFFICE_ROWS - 1 - y) * OFFICE_COLS + x] = value;
            }
        }
    }
    let mut bytes = format!(
        "P5\n# CREATOR: da-tpp fixtures (crates/tpp-supervisor/tests/fixtures.rs) 0.100 m/pix\n{OFFICE_COLS} {OFFICE_ROWS}\n255\n"
    )
    .into_bytes();
    bytes.extend_from_slice(&cells);
    bytes
}

const OFFICE_YAML: &str = "image: office.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

#[test]
fn office_map_is_what_its_drawing_makes() {
    let dir = fixtures_dir().join("maps");
    let (pgm, yaml) = (dir.join("office.pgm"), dir.join("office.yaml"));
    if std::env::var_os("DA_TPP_BLESS_FIXTURES").is_some() {
        std::fs::write(&pgm, office_pgm()).unwrap();
        std::fs::write(&yaml, OFFICE_YAML).unwrap();
    }
    let bytes = std::fs::read(&pgm).expect("fixtures/maps/office.pgm");
    assert!(
        bytes == office_pgm(),
        "office.pgm is stale: rerun with DA_TPP_BLESS_FIXTURES=1"
    );
    assert_eq!(std::fs::read_to_string(&yaml).unwrap(), OFFICE_YAML);
    // Trinary values only, binary P5 of the stated size.
    let data = &bytes[bytes.len() - OFFICE_COLS * OFFICE_ROWS..];
    assert!(bytes.starts_with(b"P5\n"));
    assert!(data.iter().all(|v| [FREE, OCCUPIED, UNKNOWN].contains(v)));
    // The world using it takes its extent as the bounds.
    let office = fixture("office.toml");
    assert_eq!(
        (office.bounds.min, office.bounds.max),
        (point(0.0, 0.0), point(20.0, 15.0))
    );
}
