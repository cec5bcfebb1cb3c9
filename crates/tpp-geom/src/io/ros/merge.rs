//! Merging the obstacle cells of a grid into few rectangles.
//!
//! Greedy: each row is cut into maximal runs of obstacle cells; a run that has exactly the same columns
//! as a rectangle still open from the row below extends it upwards, any other run opens a new rectangle,
//! and an open rectangle whose columns are not repeated is closed. The rectangles are disjoint and their
//! union is exactly the set of obstacle cells. A room or maze map of 2000 x 2000 cells gives thousands of
//! rectangles, not millions of cells. Time and memory are linear in the number of cells.

/// A block of cells, half-open: columns `i0..i1`, rows `j0..j1` (row 0 at the bottom).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct CellRect {
    /// First column.
    pub i0: usize,
    /// First row.
    pub j0: usize,
    /// One past the last column.
    pub i1: usize,
    /// One past the last row.
    pub j1: usize,
}

impl CellRect {
    /// Number of cells covered.
    pub fn cells(&self) -> usize {
        (self.i1 - self.i0) * (self.j1 - self.j0)
    }

    /// True when cell (`i`, `j`) is inside.
    pub fn contains(&self, i: usize, j: usize) -> bool {
        (self.i0..self.i1).contains(&i) && (self.j0..self.j1).contains(&j)
    }
}

/// Merges the cells of a `width` x `height` grid for which `is_obstacle(i, j)` holds into disjoint
/// rectangles whose union is exactly those cells. The result is sorted (by `i0`, then `j0`, ...), so it
/// does not depend on the merge order.
pub fn merge_cells(width: usize, height: usize, is_obstacle: impl FnMut(usize, usize) -> bool) -> Vec<CellRect> {
    match merge_cells_at_most(width, height, usize::MAX, is_obstacle) {
        Ok(rects) | Err(rects) => rects,
    }
}

/// Like [`merge_cells`], but gives up as soon as more than `max` rectangles are made (a checkerboard
/// defeats merging: one rectangle per occupied cell), so memory stays bounded by `max`. `Err` holds the
/// rectangles made so far (more than `max`, unsorted).
pub fn merge_cells_at_most(
    width: usize,
    height: usize,
    max: usize,
    mut is_obstacle: impl FnMut(usize, usize) -> bool,
) -> Result<Vec<CellRect>, Vec<CellRect>> {
    let mut done = Vec::new();
    // Rectangles open at the previous row, sorted by their first column (runs of a row are disjoint).
    let mut open: Vec<CellRect> = Vec::new();
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for j in 0..height {
        runs.clear();
        let mut i = 0;
        while i < width {
            if is_obstacle(i, j) {
                let start = i;
                while i < width && is_obstacle(i, j) {
                    i += 1;
                }
                runs.push((start, i));
            } else {
                i += 1;
            }
        }
        // Both lists are sorted by first column: walk them together.
        let mut next_open = Vec::with_capacity(runs.len());
        let mut k = 0;
        for &(a, b) in &runs {
            while k < open.len() && open[k].i0 < a {
                done.push(open[k]);
                k += 1;
            }
            if k < open.len() && open[k].i0 == a && open[k].i1 == b {
                let mut r = open[k];
                r.j1 = j + 1;
                next_open.push(r);
                k += 1;
            } else {
                next_open.push(CellRect {
                    i0: a,
                    j0: j,
                    i1: b,
                    j1: j + 1,
                });
            }
        }
        done.extend_from_slice(&open[k..]);
        open = next_open;
        if done.len().saturating_add(open.len()) > max {
            done.extend(open);
            return Err(done);
        }
    }
    done.extend(open);
    done.sort_unstable();
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_a_box_into_one_rectangle() {
        let rects = merge_cells(10, 10, |i, j| (2..5).contains(&i) && (3..8).contains(&j));
        assert_eq!(
            rects,
            vec![CellRect {
                i0: 2,
                j0: 3,
                i1: 5,
                j1: 8
            }]
        );
    }

    #[test]
    fn a_checkerboard_stops_at_the_cap() {
        let board = |i: usize, j: usize| (i + j) % 2 == 0;
        let over = merge_cells_at_most(100, 100, 1000, board).unwrap_err();
        assert!(over.len() > 1000 && over.len() <= 1000 + 100, "{}", over.len());
        assert_eq!(merge_cells_at_most(100, 100, 5000, board).unwrap().len(), 5000);
    }

    #[test]
    fn empty_and_full_grids() {
        assert!(merge_cells(7, 5, |_, _| false).is_empty());
        assert_eq!(
            merge_cells(7, 5, |_, _| true),
            vec![CellRect {
                i0: 0,
                j0: 0,
                i1: 7,
                j1: 5
            }]
        );
        assert!(merge_cells(0, 0, |_, _| true).is_empty());
    }

    #[test]
    fn union_is_exact_and_disjoint_on_a_pattern() {
        let occ = |i: usize, j: usize| (i * 7 + j * 3) % 5 < 2 || (i + j) % 11 == 0;
        let (w, h) = (37, 23);
        let rects = merge_cells(w, h, occ);
        for j in 0..h {
            for i in 0..w {
                let covering = rects.iter().filter(|r| r.contains(i, j)).count();
                assert_eq!(covering, usize::from(occ(i, j)), "cell ({i}, {j})");
            }
        }
    }
}
