//! The robot's map of sensed cells (`CONTRACTS.md` section 1): what its laser taught it, on top of the static
//! map (known obstacles, occupancy maps), which is never changed.
//!
//! [`SensedMap`] keeps the occupied cells of side `sensor_cell`, sparsely: in tiles of 16 x 16 cells (one bit
//! each) that exist only while one of their cells is occupied, so memory grows with what was seen, not with the
//! world. [`SensedMap::integrate`] takes one scan:
//! 1. a return marks the cell holding its hit point occupied, unless the hit point lies within one cell
//!    diagonal of the static map or of a wall (then the return is the static map's);
//! 2. every cell a beam passes through before the cell of its return (or up to the range when it returns
//!    nothing) is seen free, by an exact grid traversal ([`traverse`]): of the beam's tiles first (looked up
//!    in a dense window of the tiles around the origin, so no hash lookup per tile), then of its cells only
//!    inside the few tiles that hold occupied cells; a sensed cell seen free is cleared,
//!    unless a return of the same scan marks it (a return wins over a pass-through);
//! 3. the changes come out as one [`MapChange`]: cell counts, and rectangles to remove from and add to the
//!    robot's [`Space`]. Each tile's occupied cells are covered by the greedy run merge of [`tile_rects`]; a
//!    tile that changed has its old cover replaced by its new one, rectangles common to both kept. So the
//!    rectangles in the space always cover exactly the sensed cells, even when a cleared cell lay inside a
//!    bigger rectangle.
//!
//! [`SensedObstacles`] applies such changes to a [`Space`] (and thereby to its [`crate::ClearanceField`]),
//! remembering which obstacle id holds which rectangle.

mod motion;
mod rects;
mod traverse;
mod window;

use std::collections::{BTreeMap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};

pub use motion::{Motion, MIN_APPEARED, TRACK_REACH};
pub use rects::{tile_rects, CellRect, TILE};
pub use traverse::traverse;
use window::{clip, Window};

use crate::ids::ObstacleId;
use crate::math::{point, Point, Real, Vector};
use crate::shape::Shape;
use crate::space::Space;
use crate::world::Bounds;

/// The changes one scan made to the robot's map.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MapChange {
    /// Cells newly marked occupied.
    pub added: usize,
    /// Sensed cells cleared.
    pub removed: usize,
    /// Rectangles to add to the robot's space (disjoint, in order).
    pub added_rects: Vec<CellRect>,
    /// Rectangles (added by earlier changes) to remove from it.
    pub removed_rects: Vec<CellRect>,
}

impl MapChange {
    /// True when the scan changed nothing.
    pub fn is_empty(&self) -> bool {
        self.added == 0 && self.removed == 0
    }
}

/// The sensed cells of the robot's map; see the module docs.
#[derive(Clone, Debug)]
pub struct SensedMap {
    origin: Point,
    bounds: Bounds,
    cell: Real,
    /// Occupied bits by tile; a tile with no occupied cell is dropped.
    tiles: Tiles,
    /// Scratch of one scan: the tiles around its origin.
    window: Window,
    /// Scratch of one scan: the cells returns mark, and the occupied cells seen free.
    hits: Vec<(i64, i64)>,
    seen_free: Vec<(i64, i64)>,
    /// Scratch of one scan: the cells it newly marked and those it cleared.
    marked: Vec<(i64, i64)>,
    cleared: Vec<(i64, i64)>,
    /// Which occupied cells move ([`Motion`]).
    motion: Motion,
}

/// A multiply-rotate hasher for tile keys (lookups only: no iteration order depends on it, since every
/// output is sorted). SipHash costs more than the rest of a tile visit.
#[derive(Default)]
struct TileHasher(u64);

impl Hasher for TileHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

// `split` relies on it.
const _: () = assert!(TILE == 16);

/// A tile's key: its column and row of tiles.
type TileKey = (i64, i64);
/// A tile's cells: one bit row per cell row.
type Rows = [u16; 16];
/// The occupied tiles.
type Tiles = HashMap<TileKey, Rows, BuildHasherDefault<TileHasher>>;

/// The tile of cell `(i, j)` and the cell's column and row in it.
#[inline]
fn split(i: i64, j: i64) -> ((i64, i64), usize, usize) {
    // TILE is 16: an arithmetic shift is the floor division, the mask the Euclidean remainder.
    ((i >> 4, j >> 4), (i & 15) as usize, (j & 15) as usize)
}

impl SensedMap {
    /// An empty map of cells of side `cell` over `bounds` (the grid is anchored at `bounds.min`).
    pub fn new(bounds: Bounds, cell: Real) -> Self {
        Self {
            origin: bounds.min,
            bounds,
            cell,
            tiles: HashMap::default(),
            window: Window::default(),
            hits: Vec::new(),
            seen_free: Vec::new(),
            marked: Vec::new(),
            cleared: Vec::new(),
            motion: Motion::new(cell, 0.0),
        }
    }

    /// The same map for a laser with range noise of standard deviation `noise` (the motion tags' seen-free
    /// tolerance grows with it, [`Motion`]).
    pub fn with_noise(mut self, noise: Real) -> Self {
        self.motion = Motion::new(self.cell, noise);
        self
    }

    /// The motion tags of the occupied cells.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// Drops the motion tags of `cells` ([`Motion::forget`]).
    pub fn forget_motion(&mut self, cells: &[(i64, i64)]) {
        self.motion.forget(cells);
    }

    /// The centre of cell `(i, j)`.
    pub fn cell_center(&self, i: i64, j: i64) -> Point {
        point(
            self.origin.x + (i as Real + 0.5) * self.cell,
            self.origin.y + (j as Real + 0.5) * self.cell,
        )
    }

    /// The side of a cell.
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// The cell holding `p`.
    #[inline]
    pub fn cell_of(&self, p: Point) -> (i64, i64) {
        cell_index(self.origin, self.cell, p)
    }

    /// True when cell `(i, j)` is sensed occupied.
    pub fn is_occupied(&self, i: i64, j: i64) -> bool {
        let (t, x, y) = split(i, j);
        self.tiles.get(&t).is_some_and(|rows| rows[y] >> x & 1 == 1)
    }

    /// Number of occupied cells.
    pub fn occupied_count(&self) -> usize {
        self.tiles.values().flatten().map(|r| r.count_ones() as usize).sum()
    }

    /// Every occupied cell, sorted.
    pub fn occupied_cells(&self) -> Vec<(i64, i64)> {
        let mut out = Vec::new();
        for (&(tx, ty), rows) in &self.tiles {
            for (y, row) in rows.iter().enumerate() {
                for x in 0..16 {
                    if row >> x & 1 == 1 {
                        out.push((tx * TILE + x, ty * TILE + y as i64));
                    }
                }
            }
        }
        out.sort_unstable();
        out
    }

    /// Bytes held by the tiles (memory grows with what was seen).
    pub fn memory_bytes(&self) -> usize {
        self.tiles.capacity() * (std::mem::size_of::<((i64, i64), [u16; 16])>() + 8)
    }

    /// The rectangles that cover the occupied cells now (the cover [`SensedObstacles`] keeps in a space), sorted.
    pub fn cover(&self) -> Vec<CellRect> {
        let mut out = Vec::new();
        for (&(tx, ty), rows) in &self.tiles {
            tile_rects(rows, tx, ty, &mut out);
        }
        out.sort_unstable();
        out
    }

    /// The rectangle `r` as a rect shape in world coordinates.
    pub fn rect_shape(&self, r: &CellRect) -> Shape {
        let at = |i: i64, j: i64| {
            point(
                self.origin.x + i as Real * self.cell,
                self.origin.y + j as Real * self.cell,
            )
        };
        Shape::Rect {
            min: at(r.x0, r.y0),
            max: at(r.x1, r.y1),
        }
    }

    /// Takes one scan from `origin`: `ranges[k]` is beam `k`'s measured range along `dirs[k]` (`None`: no
    /// return within `max_range`). `static_map` is the robot's static map (known obstacles only). Returns the
    /// scan's changes; see the module docs for the rules.
    pub fn integrate(
        &mut self,
        origin: Point,
        dirs: &[Vector],
        ranges: &[Option<Real>],
        max_range: Real,
        static_map: &Space,
    ) -> MapChange {
        let diag = self.cell * std::f64::consts::SQRT_2;
        self.hits.clear();
        self.seen_free.clear();
        for (dir, range) in dirs.iter().zip(ranges) {
            let Some(r) = *range else { continue };
            let p = origin + dir * r;
            let is_static = self.bounds.wall_distance(p) <= diag || static_map.obstacle_within(p, diag);
            if !is_static {
                self.hits.push(self.cell_of(p));
            }
        }
        self.hits.sort_unstable();
        self.hits.dedup();
        let side = self.cell * TILE as Real;
        let (ci, cj) = self.cell_of(origin);
        let (center, _, _) = split(ci, cj);
        let reach = (max_range / side).ceil() as i64 + 1;
        let mut window = std::mem::take(&mut self.window);
        window.fill(&self.tiles, center, reach);
        for (dir, range) in dirs.iter().zip(ranges) {
            let end = origin + dir * range.unwrap_or(max_range);
            self.pass_through(&window, origin, end, range.is_some());
        }
        self.window = window;
        self.seen_free.sort_unstable();
        self.seen_free.dedup();
        let change = self.apply_scan();
        let (marked, cleared) = (std::mem::take(&mut self.marked), std::mem::take(&mut self.cleared));
        let cells = motion::ScanCells {
            origin,
            dirs,
            ranges,
            max_range,
            added: &marked,
            removed: &cleared,
            grid: self.origin,
        };
        self.motion.update(&cells);
        (self.marked, self.cleared) = (marked, cleared);
        change
    }

    /// Records the occupied cells that the beam from `a` to `b` passes through (all but the cell of `b` when
    /// the beam returned there): the beam's tiles are walked first (a grid traversal at the tile's side,
    /// answered by `window`), and only a tile that holds occupied cells is walked cell by cell, along the part
    /// of the beam inside it.
    fn pass_through(&mut self, window: &Window, a: Point, b: Point, returned: bool) {
        let end = self.cell_of(b);
        let (origin, cell) = (self.origin, self.cell);
        let side = cell * TILE as Real;
        let seen_free = &mut self.seen_free;
        traverse(a, b, origin, side, |ti, tj| {
            let Some(rows) = window.get(&self.tiles, (ti, tj)) else {
                return;
            };
            let lo = point(origin.x + ti as Real * side, origin.y + tj as Real * side);
            let margin = cell * 1e-6;
            let Some((s0, s1)) = clip(a, b, lo, side, margin) else {
                return;
            };
            let (p, q) = (a + (b - a) * s0, a + (b - a) * s1);
            traverse(p, q, origin, cell, |i, j| {
                let (t, x, y) = split(i, j);
                if t == (ti, tj) && rows[y] >> x & 1 == 1 && !(returned && (i, j) == end) {
                    seen_free.push((i, j));
                }
            });
        });
    }

    /// Marks the scan's hits, clears the cells seen free that no hit marks, and re-derives the cover of every
    /// tile that changed.
    fn apply_scan(&mut self) -> MapChange {
        let mut before: BTreeMap<(i64, i64), [u16; 16]> = BTreeMap::new();
        let mut change = MapChange::default();
        self.marked.clear();
        self.cleared.clear();
        for &(i, j) in &self.hits {
            let (t, x, y) = split(i, j);
            let rows = self.tiles.entry(t).or_insert([0; 16]);
            if rows[y] >> x & 1 == 0 {
                before.entry(t).or_insert(*rows);
                rows[y] |= 1 << x;
                change.added += 1;
                self.marked.push((i, j));
            }
        }
        for &(i, j) in &self.seen_free {
            if self.hits.binary_search(&(i, j)).is_ok() {
                continue;
            }
            let (t, x, y) = split(i, j);
            if let Some(rows) = self.tiles.get_mut(&t) {
                if rows[y] >> x & 1 == 1 {
                    before.entry(t).or_insert(*rows);
                    rows[y] &= !(1 << x);
                    change.removed += 1;
                    self.cleared.push((i, j));
                }
            }
        }
        let (mut old, mut new) = (Vec::new(), Vec::new());
        for (&t, was) in &before {
            let now = self.tiles.get(&t).copied().unwrap_or([0; 16]);
            if now == [0; 16] {
                self.tiles.remove(&t);
            }
            old.clear();
            new.clear();
            tile_rects(was, t.0, t.1, &mut old);
            tile_rects(&now, t.0, t.1, &mut new);
            change.removed_rects.extend(old.iter().filter(|r| !new.contains(r)));
            change.added_rects.extend(new.iter().filter(|r| !old.contains(r)));
        }
        change
    }
}

/// The sensed rectangles held in a robot's [`Space`], by obstacle id.
#[derive(Clone, Debug, Default)]
pub struct SensedObstacles {
    ids: BTreeMap<CellRect, ObstacleId>,
}

impl SensedObstacles {
    /// Nothing added yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Applies `change` (made by `map`) to `space`: removes the obstacles of its removed rectangles, then adds
    /// its added ones as rect obstacles. The space's clearance field, when built, is patched by the space.
    /// Returns the ids removed and added, in that order.
    pub fn apply(
        &mut self,
        change: &MapChange,
        map: &SensedMap,
        space: &mut Space,
    ) -> (Vec<ObstacleId>, Vec<ObstacleId>) {
        let mut removed = Vec::with_capacity(change.removed_rects.len());
        for r in &change.removed_rects {
            if let Some(id) = self.ids.remove(r) {
                space.remove_obstacle(id);
                removed.push(id);
            }
        }
        let mut added = Vec::with_capacity(change.added_rects.len());
        for r in &change.added_rects {
            let id = space.add_obstacle(&map.rect_shape(r));
            self.ids.insert(*r, id);
            added.push(id);
        }
        (removed, added)
    }

    /// The rectangles held now, sorted.
    pub fn rects(&self) -> impl Iterator<Item = &CellRect> + '_ {
        self.ids.keys()
    }

    /// Number of rectangles held.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// True when none is held.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }
}

/// The cell holding `p` on the grid of side `cell` whose cell `(0, 0)` has its corner at `origin`.
#[inline]
pub(super) fn cell_index(origin: Point, cell: Real, p: Point) -> (i64, i64) {
    (
        ((p.x - origin.x) / cell).floor() as i64,
        ((p.y - origin.y) / cell).floor() as i64,
    )
}

#[cfg(test)]
mod tests;
