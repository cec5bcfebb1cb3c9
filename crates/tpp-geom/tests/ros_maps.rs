//! ROS map_server import: every image format gives the same grid, the YAML keys act as map_server's do,
//! the ROS 1 and Nav2 variants differ where they should, and the obstacle rectangles cover exactly the
//! obstacle cells (checked cell by cell), staying few on a 2000 x 2000 map.

use std::path::{Path, PathBuf};

use tpp_geom::io::load_world;
use tpp_geom::io::ros::{load_map, merge_cells, MapMode, OccupancyGrid, Semantics};
use tpp_geom::{point, Bounds, ObstacleSource, Shape, World};

/// The test pattern (rows from the top, as in the image): 0 = black (occupied), 254 = white (free),
/// 205 = the saver's unknown gray.
const PATTERN: [[u8; 5]; 3] = [[0, 0, 254, 254, 205], [254, 254, 254, 254, 254], [0, 254, 254, 0, 0]];

/// The expected cells (row 0 at the bottom): 100, 0 or -1.
fn expected_cells() -> Vec<i8> {
    let mut out = Vec::new();
    for row in PATTERN.iter().rev() {
        for &g in row {
            out.push(match g {
                0 => 100,
                254 => 0,
                _ => -1,
            });
        }
    }
    out
}

fn yaml(image: &str, extra: &str) -> String {
    format!(
        "image: {image}\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}"
    )
}

fn write_map(dir: &Path, image_name: &str, image: &[u8], yaml_extra: &str) -> PathBuf {
    std::fs::write(dir.join(image_name), image).unwrap();
    let path = dir.join(format!("{image_name}.yaml"));
    std::fs::write(&path, yaml(image_name, yaml_extra)).unwrap();
    path
}

fn pgm_p5() -> Vec<u8> {
    let mut bytes = b"P5\n# written by a test\n5 3\n255\n".to_vec();
    bytes.extend(PATTERN.iter().flatten());
    bytes
}

fn pgm_p2_maxval_15() -> Vec<u8> {
    // Gray g of 255 becomes round(g * 15 / 255): 0 -> 0, 254 -> 15 (p = 0), 205 -> 12 (p = 0.2, unknown).
    let mut text = String::from("P2\n# comment before the size\n5 3 # width height\n# and before maxval\n15\n");
    for row in PATTERN {
        let cells: Vec<String> = row
            .iter()
            .map(|&g| ((f64::from(g) * 15.0 / 255.0).round() as u8).to_string())
            .collect();
        text.push_str(&cells.join(" "));
        text.push('\n');
    }
    text.into_bytes()
}

fn ppm_p6() -> Vec<u8> {
    let mut bytes = b"P6 5 3 255\n".to_vec();
    bytes.extend(PATTERN.iter().flatten().flat_map(|&g| [g, g, g]));
    bytes
}

fn ppm_p3() -> Vec<u8> {
    let samples: Vec<String> = PATTERN
        .iter()
        .flatten()
        .flat_map(|&g| [g, g, g])
        .map(|v| v.to_string())
        .collect();
    format!("P3\n5 3\n255\n{}\n", samples.join(" ")).into_bytes()
}

/// An 8-bit palette PNG whose three entries are the pattern's grays.
fn palette_png() -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 5, 3);
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_palette(vec![0, 0, 0, 254, 254, 254, 205, 205, 205]);
        let mut writer = enc.write_header().unwrap();
        let index = |g: u8| match g {
            0 => 0u8,
            254 => 1,
            _ => 2,
        };
        let data: Vec<u8> = PATTERN.iter().flatten().map(|&g| index(g)).collect();
        writer.write_image_data(&data).unwrap();
    }
    out
}

fn png(color: png::ColorType, depth: png::BitDepth, pixel: impl Fn(u8) -> Vec<u8>) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, 5, 3);
        enc.set_color(color);
        enc.set_depth(depth);
        let mut writer = enc.write_header().unwrap();
        let data: Vec<u8> = PATTERN.iter().flatten().flat_map(|&g| pixel(g)).collect();
        writer.write_image_data(&data).unwrap();
    }
    out
}

#[test]
fn every_image_format_gives_the_same_grid() {
    let dir = tempfile::tempdir().unwrap();
    let wide = |g: u8| {
        let v = u16::from(g) * 257;
        v.to_be_bytes().to_vec()
    };
    let images: Vec<(&str, Vec<u8>)> = vec![
        ("p5.pgm", pgm_p5()),
        ("p2.pgm", pgm_p2_maxval_15()),
        (
            "gray.png",
            png(png::ColorType::Grayscale, png::BitDepth::Eight, |g| vec![g]),
        ),
        (
            "gray16.png",
            png(png::ColorType::Grayscale, png::BitDepth::Sixteen, wide),
        ),
        (
            "rgb.png",
            png(png::ColorType::Rgb, png::BitDepth::Eight, |g| vec![g, g, g]),
        ),
        ("p6.ppm", ppm_p6()),
        ("p3.ppm", ppm_p3()),
        ("palette.png", palette_png()),
        // Scale mode below, so alpha is not averaged in: opaque pixels read as their colour.
        (
            "gray_alpha.png",
            png(png::ColorType::GrayscaleAlpha, png::BitDepth::Eight, |g| vec![g, 255]),
        ),
        (
            "rgba.png",
            png(png::ColorType::Rgba, png::BitDepth::Eight, |g| vec![g, g, g, 255]),
        ),
    ];
    for (name, bytes) in images {
        // Gray 205 is p = 0.196 08: scale mode writes 1 there, trinary -1; both are obstacles. Use trinary
        // for the formats without alpha and check the exact values.
        let with_alpha = name.contains("alpha") || name.contains("rgba");
        let extra = if with_alpha { "mode: scale\n" } else { "" };
        let path = write_map(dir.path(), name, &bytes, extra);
        let grid = load_map(&path, Semantics::Ros1).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            (grid.width, grid.height, grid.resolution, grid.origin),
            (5, 3, 0.5, [-1.0, 2.0, 0.0]),
            "{name}"
        );
        let mut expected = expected_cells();
        if with_alpha {
            for v in &mut expected {
                if *v == -1 {
                    *v = 1;
                }
            }
        }
        assert_eq!(grid.cells, expected, "{name}");
    }
}

#[test]
fn negate_swaps_black_and_white() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_map(dir.path(), "m.pgm", &pgm_p5(), "");
    std::fs::write(&path, yaml("m.pgm", "").replace("negate: 0", "negate: 1")).unwrap();
    let grid = load_map(&path, Semantics::Ros1).unwrap();
    // Black (p = 0 after negation) is free; 254 is p = 0.996, occupied; 205 is p = 0.804, occupied.
    assert_eq!(grid.cell(0, 2), 0);
    assert_eq!(grid.cell(2, 2), 100);
    assert_eq!(grid.cell(4, 2), 100);
}

#[test]
fn raw_mode_uses_the_pixel_as_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = b"P5 4 1 255\n".to_vec();
    bytes.extend([0u8, 50, 100, 255]);
    let path = write_map(dir.path(), "raw.pgm", &bytes, "mode: raw\n");
    let ros1 = load_map(&path, Semantics::Ros1).unwrap();
    assert_eq!(ros1.cells, vec![0, 50, 100, -1]);
    // Only the cell of value 0 is free.
    assert_eq!((0..4).filter(|&i| ros1.is_obstacle(i, 0)).count(), 3);
    let nav2 = load_map(&path, Semantics::Nav2).unwrap();
    assert_eq!(nav2.cells, vec![0, 50, 100, -1]);
}

#[test]
fn the_semantics_key_selects_ros1_or_nav2_threshold_rules() {
    // free_thresh 0.2 and gray 204: p = 51 / 255 = 0.2 exactly. ROS 1's strict `p < free` says unknown (an
    // obstacle); Nav2 2025's inclusive `p <= free` says free.
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = b"P5 2 1 255\n".to_vec();
    bytes.extend([204u8, 204]);
    std::fs::write(dir.path().join("t.pgm"), &bytes).unwrap();
    std::fs::write(dir.path().join("t.yaml"), yaml("t.pgm", "").replace("0.196", "0.2")).unwrap();
    let world_text = |semantics: &str| {
        format!(
            "[[occupancy]]\nmap = \"t.yaml\"\n{semantics}\n[[landmarks]]\nname = \"a\"\nat = [-0.5, 2.4]\n\
             [mission]\nstart = \"a\"\n[bounds]\nmin = [-2.0, 1.0]\nmax = [1.0, 4.0]\n"
        )
    };
    let load = |semantics: &str| -> Result<World, String> {
        let path = dir.path().join("w.toml");
        std::fs::write(&path, world_text(semantics)).unwrap();
        load_world(&path).map_err(|e| e.to_string())
    };
    // The landmark at (-0.5, 2.4) sits in the first cell: blocked under ROS 1, free under Nav2 2025.
    let e = load("").unwrap_err();
    assert!(e.contains("inside an occupied cell of occupancy[0]"), "{e}");
    let e = load("semantics = \"ros1\"").unwrap_err();
    assert!(e.contains("occupancy[0]"), "{e}");
    let w = load("semantics = \"nav2-2025\"").unwrap();
    assert!(w.obstacles.is_empty());
    // Old Nav2 computes 1 - 204/255 = 0.199 999..., below 0.2: free as well.
    let w = load("semantics = \"nav2\"").unwrap();
    assert!(w.obstacles.is_empty());
}

#[test]
fn bounds_default_to_the_union_of_the_map_extents_and_known_false_makes_unknown_obstacles() {
    let dir = tempfile::tempdir().unwrap();
    write_map(dir.path(), "a.pgm", &pgm_p5(), "");
    // A second map further right, with its origin at (10, 0).
    std::fs::write(
        dir.path().join("b.yaml"),
        yaml("a.pgm", "").replace("[-1.0, 2.0, 0.0]", "[10.0, 0.0, 0.0]"),
    )
    .unwrap();
    let text = "[[occupancy]]\nmap = \"a.pgm.yaml\"\n\n[[occupancy]]\nmap = \"b.yaml\"\nknown = false\n\n\
                [[landmarks]]\nname = \"a\"\nat = [5.0, 1.0]\n[mission]\nstart = \"a\"\n";
    let path = dir.path().join("w.toml");
    std::fs::write(&path, text).unwrap();
    let w = load_world(&path).unwrap();
    // Map a spans [-1, 1.5] x [2, 3.5]; map b spans [10, 12.5] x [0, 1.5].
    assert_eq!(w.bounds, Bounds::new(point(-1.0, 0.0), point(12.5, 3.5)));
    let from = |k: usize| {
        w.obstacles
            .iter()
            .filter(move |o| o.source == ObstacleSource::Occupancy(k))
    };
    assert!(from(0).all(|o| o.known) && from(0).count() > 0);
    assert!(from(1).all(|o| !o.known) && from(1).count() == from(0).count());
    // Every obstacle cell of map a is covered: 6 obstacle cells (5 occupied, 1 unknown) of 0.25 m^2.
    let area: f64 = from(0).map(|o| o.shape.area()).sum();
    assert!((area - 6.0 * 0.25).abs() < 1e-12, "{area}");
}

#[test]
fn nonzero_yaw_rotates_the_cells() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_map(dir.path(), "m.pgm", &pgm_p5(), "");
    std::fs::write(
        &path,
        yaml("m.pgm", "").replace("[-1.0, 2.0, 0.0]", "[0.0, 0.0, 1.5707963267948966]"),
    )
    .unwrap();
    let grid = load_map(&path, Semantics::Ros1).unwrap();
    let shapes = grid.obstacle_shapes();
    assert!(shapes
        .iter()
        .all(|s| matches!(s, Shape::Polygon { points } if points.len() == 4)));
    // The 2.5 x 1.5 m map turned by 90 degrees about the origin spans [-1.5, 0] x [0, 2.5].
    let e = grid.extent();
    assert!(
        (e.min - point(-1.5, 0.0)).norm() < 1e-12 && (e.max - point(0.0, 2.5)).norm() < 1e-12,
        "{e:?}"
    );
    // Rotated rectangles are valid simple polygons.
    for s in &shapes {
        let Shape::Polygon { points } = s else { unreachable!() };
        tpp_geom::shape::check_polygon(points).unwrap();
    }
}

/// Turns the world-frame rectangles of an axis-aligned grid back into cell sets and compares them with
/// the grid's obstacle cells, cell by cell.
fn assert_rects_cover_exactly(grid: &OccupancyGrid, shapes: &[Shape]) {
    let (w, h) = (grid.width, grid.height);
    let mut count = vec![0u8; w * h];
    let res = grid.resolution;
    for s in shapes {
        let Shape::Rect { min, max } = s else {
            panic!("axis-aligned maps give rects")
        };
        let to_cell = |v: f64, o: f64| ((v - o) / res).round() as usize;
        let (i0, i1) = (to_cell(min.x, grid.origin[0]), to_cell(max.x, grid.origin[0]));
        let (j0, j1) = (to_cell(min.y, grid.origin[1]), to_cell(max.y, grid.origin[1]));
        assert!(i0 < i1 && i1 <= w && j0 < j1 && j1 <= h, "{s:?}");
        for j in j0..j1 {
            for i in i0..i1 {
                count[j * w + i] += 1;
            }
        }
    }
    for j in 0..h {
        for i in 0..w {
            assert_eq!(count[j * w + i], u8::from(grid.is_obstacle(i, j)), "cell ({i}, {j})");
        }
    }
}

/// A deterministic pseudo-random blob pattern (no RNG crate needed: a fixed hash of the cell).
fn blobs(i: usize, j: usize) -> u8 {
    let h = (i / 3).wrapping_mul(73_856_093) ^ (j / 2).wrapping_mul(19_349_663);
    match h % 7 {
        0 | 1 => 0,
        2 => 205,
        _ => 254,
    }
}

#[test]
fn rectangles_cover_exactly_the_obstacle_cells() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (157, 93);
    let mut bytes = format!("P5 {w} {h} 255\n").into_bytes();
    for row in 0..h {
        for i in 0..w {
            bytes.push(blobs(i, row));
        }
    }
    let path = write_map(dir.path(), "blobs.pgm", &bytes, "");
    let grid = load_map(&path, Semantics::Ros1).unwrap();
    assert_eq!(
        grid.cell(0, h - 1),
        match blobs(0, 0) {
            0 => 100,
            205 => -1,
            _ => 0,
        }
    );
    let shapes = grid.obstacle_shapes();
    assert_rects_cover_exactly(&grid, &shapes);
    let cells = (0..h)
        .flat_map(|j| (0..w).map(move |i| (i, j)))
        .filter(|&(i, j)| grid.is_obstacle(i, j))
        .count();
    assert!(shapes.len() < cells, "{} rectangles for {cells} cells", shapes.len());
}

/// A 2000 x 2000 building: outer walls, a wall every 100 cells in both directions with a door in each
/// wall segment, and a few pillars. It must become a few thousand rectangles, not millions of cells.
#[test]
fn large_room_map_gives_few_rectangles() {
    let n = 2000usize;
    let wall = |i: usize, j: usize| {
        let on_wall_x = i % 100 < 2 || i >= n - 2;
        let on_wall_y = j % 100 < 2 || j >= n - 2;
        let door_x = on_wall_x && !on_wall_y && (j % 100) >= 45 && (j % 100) < 55 && i > 2 && i < n - 2;
        let door_y = on_wall_y && !on_wall_x && (i % 100) >= 45 && (i % 100) < 55 && j > 2 && j < n - 2;
        let pillar = (i % 100) >= 20 && (i % 100) < 24 && (j % 100) >= 70 && (j % 100) < 76;
        ((on_wall_x || on_wall_y) && !door_x && !door_y) || pillar
    };
    let mut bytes = format!("P5\n{n} {n}\n255\n").into_bytes();
    bytes.reserve(n * n);
    for row in 0..n {
        let j = n - 1 - row;
        bytes.extend((0..n).map(|i| if wall(i, j) { 0u8 } else { 254 }));
    }
    let dir = tempfile::tempdir().unwrap();
    write_map(dir.path(), "building.pgm", &bytes, "");
    let text = "[[occupancy]]\nmap = \"building.pgm.yaml\"\n[[landmarks]]\nname = \"a\"\nat = [25.0, 25.0]\n\
                [[landmarks]]\nname = \"b\"\nat = [975.0, 975.0]\n[mission]\nstart = \"a\"\n";
    let world_path = dir.path().join("w.toml");
    std::fs::write(&world_path, text).unwrap();
    let world = load_world(&world_path).unwrap();
    assert_eq!(world.bounds, Bounds::new(point(-1.0, 2.0), point(999.0, 1002.0)));
    let rects = world.obstacles.len();
    assert!(rects > 400 && rects < 5_000, "{rects} rectangles");
    // The covered area equals the number of wall cells times the cell area.
    let wall_cells = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .filter(|&(i, j)| wall(i, j))
        .count();
    let area: f64 = world.obstacles.iter().map(|o| o.shape.area()).sum();
    assert!(
        (area - wall_cells as f64 * 0.25).abs() < 1e-6 * area,
        "{area} vs {wall_cells} cells"
    );
    // And the merge itself is exact cell by cell on the same pattern.
    let merged = merge_cells(n, n, wall);
    let mut covered = vec![false; n * n];
    for r in &merged {
        for j in r.j0..r.j1 {
            for i in r.i0..r.i1 {
                assert!(!covered[j * n + i], "cell ({i}, {j}) covered twice");
                covered[j * n + i] = true;
            }
        }
    }
    assert!((0..n * n).all(|k| covered[k] == wall(k % n, k / n)));
}

#[test]
fn metadata_mode_names_follow_the_semantics() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_map(dir.path(), "m.pgm", &pgm_p5(), "mode: Trinary\n");
    let e = load_map(&path, Semantics::Ros1).unwrap_err().to_string();
    assert!(
        e.contains("mode must be \"trinary\", \"scale\" or \"raw\", found \"Trinary\""),
        "{e}"
    );
    let meta = tpp_geom::io::ros::read_metadata(&path, Semantics::Nav2).unwrap();
    assert_eq!(meta.mode, MapMode::Trinary);
}

mod never_panics {
    use proptest::prelude::*;
    use std::path::Path;
    use tpp_geom::io::ros::decode;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Any bytes after a PNM or PNG signature decode to an image or an error, never a panic.
        #[test]
        fn arbitrary_image_bytes(magic in 0usize..5, tail in proptest::collection::vec(any::<u8>(), 0..200)) {
            let heads: [&[u8]; 5] = [b"P5 ", b"P2\n", b"P6 3 ", b"P3 2 2 ", b"\x89PNG\r\n\x1a\n"];
            let mut bytes = heads[magic].to_vec();
            bytes.extend(tail);
            let _ = decode(&bytes, Path::new("x"));
        }

        /// Truncating a valid PNG anywhere gives an error or (when only trailing chunks are lost) the same
        /// image, never a panic.
        #[test]
        fn truncated_png(cut in 0usize..200) {
            let png = super::png(png::ColorType::Rgba, png::BitDepth::Eight, |g| vec![g, g, g, 255]);
            let full = decode(&png, Path::new("x")).unwrap();
            let cut = cut.min(png.len());
            if let Ok(img) = decode(&png[..cut], Path::new("x")) {
                prop_assert_eq!(img, full);
            }
        }
    }
}
