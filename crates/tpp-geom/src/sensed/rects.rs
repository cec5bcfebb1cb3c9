//! Greedy run merge of a tile's occupied cells into few disjoint axis-aligned rectangles.

/// Cells per tile side: a tile is 16 x 16 cells, one `u16` bit row per cell row (bit `i` = column `i`).
pub const TILE: i64 = 16;

/// A rectangle of cells, half-open in cell units of the whole grid: columns `x0..x1`, rows `y0..y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CellRect {
    /// First column.
    pub x0: i64,
    /// First row.
    pub y0: i64,
    /// One past the last column.
    pub x1: i64,
    /// One past the last row.
    pub y1: i64,
}

impl CellRect {
    /// Number of cells it covers.
    pub fn cells(&self) -> u64 {
        ((self.x1 - self.x0) * (self.y1 - self.y0)) as u64
    }
}

/// The rectangles of one tile's bit rows (tile `(tx, ty)`), in row-major order of their first cell: each row's
/// runs of set bits, each run grown down over the following rows while they hold the same run. They are
/// disjoint and cover exactly the set bits.
pub fn tile_rects(rows: &[u16; 16], tx: i64, ty: i64, out: &mut Vec<CellRect>) {
    let mut left = *rows;
    for r in 0..16 {
        while left[r] != 0 {
            let start = left[r].trailing_zeros();
            let len = (left[r] >> start).trailing_ones();
            let mask = (((1u32 << len) - 1) << start) as u16;
            let mut end = r + 1;
            while end < 16 && left[end] & mask == mask {
                end += 1;
            }
            for row in &mut left[r..end] {
                *row &= !mask;
            }
            out.push(CellRect {
                x0: tx * TILE + i64::from(start),
                y0: ty * TILE + r as i64,
                x1: tx * TILE + i64::from(start + len),
                y1: ty * TILE + end as i64,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_block_and_a_line_merge_into_two_rectangles() {
        let mut rows = [0u16; 16];
        for row in &mut rows[2..6] {
            *row = 0b0111_1000;
        }
        rows[10] = 0xFFFF;
        let mut out = Vec::new();
        tile_rects(&rows, 1, -1, &mut out);
        assert_eq!(
            out,
            vec![
                CellRect {
                    x0: 19,
                    y0: -14,
                    x1: 23,
                    y1: -10
                },
                CellRect {
                    x0: 16,
                    y0: -6,
                    x1: 32,
                    y1: -5
                },
            ]
        );
    }

    proptest! {
        /// The rectangles are disjoint and cover exactly the set bits.
        #[test]
        fn rectangles_cover_exactly_the_cells(rows in prop::array::uniform16(any::<u16>())) {
            let mut out = Vec::new();
            tile_rects(&rows, 0, 0, &mut out);
            let mut cover = [0u16; 16];
            for r in &out {
                for y in r.y0..r.y1 {
                    for x in r.x0..r.x1 {
                        let bit = 1u16 << x;
                        prop_assert_eq!(cover[y as usize] & bit, 0, "overlap");
                        cover[y as usize] |= bit;
                    }
                }
            }
            prop_assert_eq!(cover, rows);
        }
    }
}
