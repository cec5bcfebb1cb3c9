//! The tiles around one scan's origin, in a dense array: a beam walks its tiles through [`Window::get`]
//! (an index, not a hash lookup), and only the few tiles that hold occupied cells are walked cell by cell.

use crate::math::{point, Point, Real};

use super::{Rows, TileKey, Tiles};

/// Copies of the occupied tiles within a square of tiles around a scan's origin.
#[derive(Clone, Debug, Default)]
pub(super) struct Window {
    x0: i64,
    y0: i64,
    side: i64,
    /// Per tile of the square (row-major), 0 for none or 1 + its index in `rows`.
    slots: Vec<u32>,
    rows: Vec<Rows>,
}

impl Window {
    /// Fills the window with the tiles of `tiles` within `reach` tiles of tile `center`.
    pub(super) fn fill(&mut self, tiles: &Tiles, center: TileKey, reach: i64) {
        self.side = 2 * reach + 1;
        self.x0 = center.0 - reach;
        self.y0 = center.1 - reach;
        self.slots.clear();
        self.slots.resize((self.side * self.side) as usize, 0);
        self.rows.clear();
        if (tiles.len() as i64) < self.side * self.side {
            for (&key, rows) in tiles {
                self.put(key, rows);
            }
        } else {
            for ty in self.y0..self.y0 + self.side {
                for tx in self.x0..self.x0 + self.side {
                    if let Some(rows) = tiles.get(&(tx, ty)) {
                        self.put((tx, ty), rows);
                    }
                }
            }
        }
    }

    fn slot(&self, (tx, ty): TileKey) -> Option<usize> {
        let (x, y) = (tx - self.x0, ty - self.y0);
        (x >= 0 && y >= 0 && x < self.side && y < self.side).then(|| (y * self.side + x) as usize)
    }

    fn put(&mut self, key: TileKey, rows: &Rows) {
        if let Some(s) = self.slot(key) {
            self.rows.push(*rows);
            self.slots[s] = self.rows.len() as u32;
        }
    }

    /// The occupied bits of tile `key`: from the window inside it, from `tiles` outside.
    #[inline]
    pub(super) fn get<'a>(&'a self, tiles: &'a Tiles, key: TileKey) -> Option<&'a Rows> {
        match self.slot(key) {
            Some(s) => match self.slots[s] {
                0 => None,
                k => Some(&self.rows[k as usize - 1]),
            },
            None => tiles.get(&key),
        }
    }
}

/// The parameters `(s0, s1)` in `[0, 1]` of the part of the segment `a`-`b` inside the square of side `side`
/// at `lo` widened by `margin` (Liang-Barsky), `None` when the segment misses it.
#[inline]
pub(super) fn clip(a: Point, b: Point, lo: Point, side: Real, margin: Real) -> Option<(Real, Real)> {
    let low = point(lo.x - margin, lo.y - margin);
    let high = point(low.x + side + 2.0 * margin, low.y + side + 2.0 * margin);
    crate::shape::clip_segment_to_box(a, b, low, high)
}
