//! ROS map_server maps: a YAML file plus a PGM/PPM or PNG image, turned into obstacles.
//!
//! The YAML keys are those of ROS map_server: `image` (relative to the YAML's directory), `resolution`
//! (m per cell), `origin: [x, y, yaw]` (the pose of the lower-left pixel), `negate` (0/1 or true/false),
//! `occupied_thresh`, `free_thresh` and `mode` (`trinary` by default, `scale`, `raw`). Other keys are
//! ignored, as map_server ignores them. The per-pixel rules of ROS 1 and of Nav2, exactly, are in
//! [`cells`].
//!
//! Paths: `image` resolves against the YAML's directory. Nav2 expands a leading `~/` from `HOME`; this
//! module reads no environment variable, so under the Nav2 semantics such a path is an error, and under
//! ROS 1 (which does not expand it) it is a relative path like any other.
//!
//! Turning a grid into obstacles: only cells the map declares free (value 0) are free. Occupied cells
//! (100), unknown cells (-1, which the contract counts as occupied) and the in-between values of scale
//! and raw maps (1..=99: not known to be free) are obstacles. They are merged into rectangles
//! ([`merge_cells`]). A non-zero `origin` yaw rotates the map about its origin: the rectangles then
//! become rotated four-point polygons, and the extent is their bounding box.
//!
//! ```
//! use tpp_geom::io::ros::merge_cells;
//! // Two stacked runs with the same columns merge into one rectangle.
//! let rects = merge_cells(4, 2, |i, _j| i >= 2);
//! assert_eq!(rects.len(), 1);
//! assert_eq!(rects[0].cells(), 4);
//! ```

pub mod cells;
mod image;
mod merge;

use std::path::{Path, PathBuf};

pub use image::{decode, decode_rows, Header, Image, MAX_PIXELS, MAX_PNG_BYTES};
pub use merge::{merge_cells, merge_cells_at_most, CellRect};

use crate::io::errors::fmt_num;
pub(crate) use crate::io::errors::lowercase_first;
use crate::math::{point, Point, Real};
use crate::shape::Shape;
use crate::world::Bounds;

/// Which map_server's pixel rules to follow (`[[occupancy]] semantics = "..."` in a world file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Semantics {
    /// ROS 1 `map_server` (noetic): strict comparisons, plain channel means. The default.
    #[default]
    Ros1,
    /// Nav2 `nav2_map_server` before April 2025 (Humble, Jazzy): strict comparisons, gray counted as
    /// three equal channels, transparency unknown in scale mode, raw mode ignores `negate`.
    Nav2,
    /// Nav2 from PR #5071 (April 2025): inclusive comparisons, free winning ties, translucent pixels
    /// unknown in every mode.
    Nav2Inclusive,
}

impl Semantics {
    /// The names the world file accepts, in the order of the variants.
    pub const NAMES: &'static [&'static str] = &["ros1", "nav2", "nav2-2025"];

    /// The variant named `name` (one of [`Semantics::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "ros1" => Some(Self::Ros1),
            "nav2" => Some(Self::Nav2),
            "nav2-2025" => Some(Self::Nav2Inclusive),
            _ => None,
        }
    }

    /// The world-file name of this variant.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ros1 => Self::NAMES[0],
            Self::Nav2 => Self::NAMES[1],
            Self::Nav2Inclusive => Self::NAMES[2],
        }
    }
}

/// How pixel values become occupancy values (the YAML's `mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MapMode {
    /// Occupied, free or unknown by the two thresholds.
    #[default]
    Trinary,
    /// Like trinary, with in-between values scaled to 1..=99 and transparency unknown.
    Scale,
    /// The pixel value is the occupancy value.
    Raw,
}

/// The checked contents of a map YAML file.
#[derive(Clone, Debug, PartialEq)]
pub struct MapMetadata {
    /// The image file, resolved against the YAML's directory.
    pub image: PathBuf,
    /// Metres per cell (> 0).
    pub resolution: Real,
    /// `[x, y, yaw]` of the lower-left pixel's corner in the world frame.
    pub origin: [Real; 3],
    /// Swap the meaning of white and black.
    pub negate: bool,
    /// Occupancy probability above which a cell is occupied, in [0, 1].
    pub occupied_thresh: Real,
    /// Occupancy probability below which a cell is free, in [0, `occupied_thresh`].
    pub free_thresh: Real,
    /// The pixel rule.
    pub mode: MapMode,
}

/// Why a ROS map could not be loaded. Messages start with the file they are about.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RosMapError {
    /// The YAML or image file could not be read.
    #[error("{}: cannot read the file: {}", file.display(), lowercase_first(&source.to_string()))]
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The YAML text does not parse.
    #[error("{}{}: invalid yaml: {message}", file.display(), line_col.map_or_else(String::new, |(l, c)| format!(":{l}:{c}")))]
    Yaml {
        /// The YAML file.
        file: PathBuf,
        /// 1-based line and column, when known.
        line_col: Option<(usize, usize)>,
        /// The parser's reason.
        message: String,
    },
    /// A required key is absent.
    #[error("{}: missing key \"{key}\", which ROS map_server requires", file.display())]
    MissingKey {
        /// The YAML file.
        file: PathBuf,
        /// The key.
        key: String,
    },
    /// A key with a value map_server would not accept.
    #[error("{}: {key} must be {expected}, found {found}", file.display())]
    BadValue {
        /// The YAML file.
        file: PathBuf,
        /// The key.
        key: String,
        /// What is allowed.
        expected: String,
        /// What the file has.
        found: String,
    },
    /// The image is not a supported, well-formed image.
    #[error("{}: {reason}", file.display())]
    Image {
        /// The image file.
        file: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The map is too large (pixels or extent).
    #[error("{}: {what}", file.display())]
    TooLarge {
        /// The file.
        file: PathBuf,
        /// What is too large, and the limit.
        what: String,
    },
}

/// A loaded occupancy grid, as ROS would publish it.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Metres per cell.
    pub resolution: Real,
    /// `[x, y, yaw]` of the lower-left corner.
    pub origin: [Real; 3],
    /// Occupancy values (`-1` unknown, `0` free, `1..=100` occupied), row-major from the bottom row:
    /// cell `(i, j)` is at `j * width + i`.
    pub cells: Vec<i8>,
}

impl OccupancyGrid {
    /// The value of cell (`i`, `j`), row 0 at the bottom.
    pub fn cell(&self, i: usize, j: usize) -> i8 {
        self.cells[j * self.width + i]
    }

    /// True when cell (`i`, `j`) is an obstacle: anything the map does not declare free.
    pub fn is_obstacle(&self, i: usize, j: usize) -> bool {
        self.cell(i, j) != 0
    }

    /// The obstacle cells merged into disjoint rectangles (see [`merge_cells`]).
    pub fn obstacle_rects(&self) -> Vec<CellRect> {
        merge_cells(self.width, self.height, |i, j| self.is_obstacle(i, j))
    }

    /// The world-frame position of grid corner (`i`, `j`) (cell `(i, j)`'s lower-left corner).
    pub fn corner(&self, i: usize, j: usize) -> Point {
        let (x0, y0, yaw) = (self.origin[0], self.origin[1], self.origin[2]);
        let (u, v) = (i as Real * self.resolution, j as Real * self.resolution);
        if yaw == 0.0 {
            point(x0 + u, y0 + v)
        } else {
            let (s, c) = yaw.sin_cos();
            point(x0 + c * u - s * v, y0 + s * u + c * v)
        }
    }

    /// The obstacle shapes in the world frame: axis-aligned rectangles when the yaw is 0, rotated
    /// four-point polygons otherwise.
    pub fn obstacle_shapes(&self) -> Vec<Shape> {
        self.shapes_of(self.obstacle_rects())
    }

    /// Like [`OccupancyGrid::obstacle_shapes`], but `Err(n)` as soon as more than `max` shapes would be
    /// made (`n > max` is how many were made when merging gave up), with memory bounded by `max`.
    pub fn obstacle_shapes_at_most(&self, max: usize) -> Result<Vec<Shape>, usize> {
        let rects = merge_cells_at_most(self.width, self.height, max, |i, j| self.is_obstacle(i, j))
            .map_err(|made| made.len())?;
        Ok(self.shapes_of(rects))
    }

    fn shapes_of(&self, rects: Vec<CellRect>) -> Vec<Shape> {
        rects
            .into_iter()
            .map(|r| {
                if self.origin[2] == 0.0 {
                    Shape::Rect {
                        min: self.corner(r.i0, r.j0),
                        max: self.corner(r.i1, r.j1),
                    }
                } else {
                    Shape::Polygon {
                        points: vec![
                            self.corner(r.i0, r.j0),
                            self.corner(r.i1, r.j0),
                            self.corner(r.i1, r.j1),
                            self.corner(r.i0, r.j1),
                        ],
                    }
                }
            })
            .collect()
    }

    /// The bounding box of the whole map in the world frame.
    pub fn extent(&self) -> Bounds {
        let corners = [
            self.corner(0, 0),
            self.corner(self.width, 0),
            self.corner(self.width, self.height),
            self.corner(0, self.height),
        ];
        let lo = corners.iter().fold(point(Real::INFINITY, Real::INFINITY), |a, p| {
            point(a.x.min(p.x), a.y.min(p.y))
        });
        let hi = corners
            .iter()
            .fold(point(Real::NEG_INFINITY, Real::NEG_INFINITY), |a, p| {
                point(a.x.max(p.x), a.y.max(p.y))
            });
        Bounds::new(lo, hi)
    }
}

/// Loads the map described by the YAML file `yaml`, with the pixel rules of `semantics`.
pub fn load_map(yaml: &Path, semantics: Semantics) -> Result<OccupancyGrid, RosMapError> {
    let meta = read_metadata(yaml, semantics)?;
    let bytes = crate::io::limits::read_file(&meta.image).map_err(|source| RosMapError::Read {
        file: meta.image.clone(),
        source,
    })?;
    // Row by row into one byte per cell: the decoded image is never held whole as samples.
    let mut cells: Vec<i8> = Vec::new();
    let header = decode_rows(&bytes, &meta.image, &mut |h, r, row| {
        if cells.is_empty() {
            cells = vec![0; h.width * h.height];
        }
        cells::fill_row(&mut cells, h, r, row, &meta, semantics);
    })?;
    drop(bytes);
    Ok(OccupancyGrid {
        width: header.width,
        height: header.height,
        resolution: meta.resolution,
        origin: meta.origin,
        cells,
    })
}

/// The occupancy grid of a decoded `image` under `meta`.
pub fn grid_from_image(image: &Image, meta: &MapMetadata, semantics: Semantics) -> OccupancyGrid {
    OccupancyGrid {
        width: image.width,
        height: image.height,
        resolution: meta.resolution,
        origin: meta.origin,
        cells: cells::cell_values(image, meta, semantics),
    }
}

/// Reads and checks the YAML file `yaml`.
pub fn read_metadata(yaml: &Path, semantics: Semantics) -> Result<MapMetadata, RosMapError> {
    let bytes = crate::io::limits::read_file(yaml).map_err(|source| RosMapError::Read {
        file: yaml.to_path_buf(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|_| RosMapError::Yaml {
        file: yaml.to_path_buf(),
        line_col: None,
        message: "the file is not UTF-8 text".into(),
    })?;
    parse_metadata(&text, yaml, semantics)
}

/// Parses and checks map YAML `text`; `yaml` is its path (for messages and to resolve `image`).
pub fn parse_metadata(text: &str, yaml: &Path, semantics: Semantics) -> Result<MapMetadata, RosMapError> {
    let file = yaml.to_path_buf();
    // The YAML parser is slow on deep flow nesting (quadratic); a ROS map needs one level.
    let limit = crate::io::limits::MAX_YAML_DEPTH;
    if crate::io::limits::yaml_flow_depth(text, limit) > limit {
        return Err(RosMapError::Yaml {
            file,
            line_col: None,
            message: format!("lists or mappings are nested more than {limit} deep, the limit"),
        });
    }
    let doc: serde_yaml_ng::Value = serde_yaml_ng::from_str(text).map_err(|e| RosMapError::Yaml {
        file: file.clone(),
        line_col: e.location().map(|l| (l.line(), l.column())),
        message: lowercase_first(&e.to_string()),
    })?;
    let serde_yaml_ng::Value::Mapping(map) = doc else {
        return Err(RosMapError::Yaml {
            file,
            line_col: None,
            message: "the document must be a mapping of keys such as image and resolution".into(),
        });
    };
    let y = Yaml { map: &map, file: &file };
    let image_name = y.string("image")?;
    if image_name.is_empty() {
        return Err(y.bad("image", "a non-empty path", "an empty string"));
    }
    if semantics != Semantics::Ros1 && image_name.starts_with("~/") {
        return Err(y.bad(
            "image",
            "a relative or absolute path (Nav2 expands a leading ~/ from HOME, which da-tpp does not read)",
            &format!("\"{image_name}\""),
        ));
    }
    let image = yaml.parent().unwrap_or(Path::new("")).join(&image_name);
    let resolution = y.number("resolution")?;
    if !(resolution > 0.0 && resolution <= 1e6) {
        return Err(y.bad("resolution", "a number in (0, 1e6]", &fmt_num(resolution)));
    }
    let origin = y.origin()?;
    let negate = y.negate()?;
    let occupied_thresh = y.number("occupied_thresh")?;
    let free_thresh = y.number("free_thresh")?;
    for (key, v) in [("occupied_thresh", occupied_thresh), ("free_thresh", free_thresh)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(y.bad(key, "a probability in [0, 1]", &fmt_num(v)));
        }
    }
    if free_thresh > occupied_thresh {
        return Err(y.bad(
            "free_thresh",
            &format!("at most occupied_thresh ({})", fmt_num(occupied_thresh)),
            &fmt_num(free_thresh),
        ));
    }
    let mode = y.mode(semantics)?;
    Ok(MapMetadata {
        image,
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// Typed access to the keys of a map YAML mapping.
struct Yaml<'a> {
    map: &'a serde_yaml_ng::Mapping,
    file: &'a Path,
}

impl Yaml<'_> {
    fn get(&self, key: &str) -> Result<&serde_yaml_ng::Value, RosMapError> {
        self.map.get(key).ok_or_else(|| RosMapError::MissingKey {
            file: self.file.to_path_buf(),
            key: key.into(),
        })
    }

    fn bad(&self, key: &str, expected: &str, found: &str) -> RosMapError {
        RosMapError::BadValue {
            file: self.file.to_path_buf(),
            key: key.into(),
            expected: expected.into(),
            found: found.into(),
        }
    }

    fn string(&self, key: &str) -> Result<String, RosMapError> {
        match self.get(key)? {
            serde_yaml_ng::Value::String(s) => Ok(s.clone()),
            other => Err(self.bad(key, "a string", &describe(other))),
        }
    }

    /// A finite number; yaml-cpp reads quoted numbers too, so numeric strings are accepted.
    fn number_value(&self, key: &str, v: &serde_yaml_ng::Value) -> Result<Real, RosMapError> {
        let x = match v {
            serde_yaml_ng::Value::Number(n) => n.as_f64(),
            serde_yaml_ng::Value::String(s) => s.trim().parse::<f64>().ok(),
            _ => None,
        };
        match x {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(self.bad(key, "a finite number", &describe(v))),
        }
    }

    fn number(&self, key: &str) -> Result<Real, RosMapError> {
        self.number_value(key, self.get(key)?)
    }

    fn origin(&self) -> Result<[Real; 3], RosMapError> {
        let v = self.get("origin")?;
        let serde_yaml_ng::Value::Sequence(items) = v else {
            return Err(self.bad("origin", "a list [x, y, yaw]", &describe(v)));
        };
        if items.len() != 3 {
            return Err(self.bad(
                "origin",
                "a list of 3 numbers [x, y, yaw]",
                &format!("{} items", items.len()),
            ));
        }
        let mut out = [0.0; 3];
        for (k, item) in items.iter().enumerate() {
            out[k] = self.number_value(&format!("origin[{k}]"), item)?;
            if out[k].abs() > 1e6 {
                return Err(self.bad(&format!("origin[{k}]"), "within 1e6 in magnitude", &fmt_num(out[k])));
            }
        }
        Ok(out)
    }

    fn negate(&self) -> Result<bool, RosMapError> {
        let v = self.get("negate")?;
        match v {
            serde_yaml_ng::Value::Bool(b) => Ok(*b),
            serde_yaml_ng::Value::Number(n) if n.as_i64() == Some(0) => Ok(false),
            serde_yaml_ng::Value::Number(n) if n.as_i64() == Some(1) => Ok(true),
            _ => Err(self.bad("negate", "0, 1, true or false", &describe(v))),
        }
    }

    fn mode(&self, semantics: Semantics) -> Result<MapMode, RosMapError> {
        let Some(v) = self.map.get("mode") else {
            return Ok(MapMode::Trinary);
        };
        let serde_yaml_ng::Value::String(s) = v else {
            return Err(self.bad("mode", "\"trinary\", \"scale\" or \"raw\"", &describe(v)));
        };
        // ROS 1 compares case-sensitively; Nav2 lower-cases first.
        let word = if semantics == Semantics::Ros1 {
            s.clone()
        } else {
            s.to_lowercase()
        };
        match word.as_str() {
            "trinary" => Ok(MapMode::Trinary),
            "scale" => Ok(MapMode::Scale),
            "raw" => Ok(MapMode::Raw),
            _ => Err(self.bad("mode", "\"trinary\", \"scale\" or \"raw\"", &format!("\"{s}\""))),
        }
    }
}

fn describe(v: &serde_yaml_ng::Value) -> String {
    match v {
        serde_yaml_ng::Value::Null => "nothing (null)".into(),
        serde_yaml_ng::Value::Bool(b) => format!("{b}"),
        serde_yaml_ng::Value::Number(n) => format!("{n}"),
        serde_yaml_ng::Value::String(s) => format!("\"{s}\""),
        serde_yaml_ng::Value::Sequence(s) => format!("a list of {} items", s.len()),
        serde_yaml_ng::Value::Mapping(_) => "a mapping".into(),
        serde_yaml_ng::Value::Tagged(_) => "a tagged value".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAVER: &str = "image: office.pgm\nresolution: 0.050000\norigin: [-10.000000, -10.000000, 0.000000]\n\
                         negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn reads_a_map_saver_yaml() {
        let m = parse_metadata(SAVER, Path::new("maps/office.yaml"), Semantics::Ros1).unwrap();
        assert_eq!(m.image, PathBuf::from("maps/office.pgm"));
        assert_eq!(
            (m.resolution, m.origin, m.negate, m.mode),
            (0.05, [-10.0, -10.0, 0.0], false, MapMode::Trinary)
        );
        assert_eq!((m.occupied_thresh, m.free_thresh), (0.65, 0.196));
    }

    #[test]
    fn mode_case_differs_between_ros1_and_nav2() {
        let text = format!("{SAVER}mode: Scale\n");
        assert!(parse_metadata(&text, Path::new("m.yaml"), Semantics::Ros1).is_err());
        let m = parse_metadata(&text, Path::new("m.yaml"), Semantics::Nav2).unwrap();
        assert_eq!(m.mode, MapMode::Scale);
    }

    #[test]
    fn bad_metadata_is_rejected_with_the_key() {
        let cases = [
            (SAVER.replace("resolution: 0.050000", "resolution: -1"), "resolution"),
            (SAVER.replace("negate: 0", "negate: 2"), "negate"),
            (SAVER.replace(", 0.000000]", "]"), "origin"),
            (SAVER.replace("free_thresh: 0.196", "free_thresh: 0.9"), "free_thresh"),
            (SAVER.replace("image: office.pgm", "image: \"\""), "image"),
            (SAVER.replace("occupied_thresh: 0.65\n", ""), "occupied_thresh"),
            (SAVER.replace("origin: [-10.000000", "origin: [.nan"), "origin[0]"),
        ];
        for (text, key) in cases {
            let e = parse_metadata(&text, Path::new("m.yaml"), Semantics::Ros1).unwrap_err();
            assert!(e.to_string().starts_with("m.yaml: "), "{e}");
            assert!(e.to_string().contains(key), "{key}: {e}");
        }
        let e = parse_metadata("image: [unclosed", Path::new("m.yaml"), Semantics::Ros1).unwrap_err();
        assert!(matches!(e, RosMapError::Yaml { .. }), "{e}");
    }

    #[test]
    fn yaw_rotates_the_corners() {
        let grid = OccupancyGrid {
            width: 2,
            height: 1,
            resolution: 1.0,
            origin: [1.0, 0.0, std::f64::consts::FRAC_PI_2],
            cells: vec![100, 0],
        };
        let shapes = grid.obstacle_shapes();
        assert_eq!(shapes.len(), 1);
        let Shape::Polygon { points } = &shapes[0] else {
            panic!("a rotated map gives polygons")
        };
        // Cell (0, 0) spans u in [0, 1], v in [0, 1]; rotated by 90 degrees it spans x in [0, 1], y in [0, 1].
        assert!((points[2] - point(0.0, 1.0)).norm() < 1e-12, "{points:?}");
        let e = grid.extent();
        assert!(
            (e.min - point(0.0, 0.0)).norm() < 1e-12 && (e.max - point(1.0, 2.0)).norm() < 1e-12,
            "{e:?}"
        );
    }
}
