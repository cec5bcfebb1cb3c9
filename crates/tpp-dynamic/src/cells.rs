//! [`CellIndex`]: a tree's vertices bucketed into square cells a little wider than the neighbour radius,
//! with the neighbour edges that join non-adjacent cells listed apart, so that the graph neighbours of a
//! set of vertices can be found around that set, without reading the row of every member.
//!
//! Every radius pair lies in the same or adjacent cells (a cell is wider than the radius); every other
//! edge (an `N0` edge longer than the radius: a tree edge made while the tree was small, a link between
//! trees) is in [`CellIndex::far_neighbours`]. So the neighbours of a set `S` are among the members of the
//! cells adjacent to `S`'s cells and the far neighbours of `S`'s members. `propagate_descendants` uses it to
//! find the attached neighbours of the orphans: reading the rows of the candidates around the orphans'
//! boundary, not those of thousands of orphans inside it.

use tpp_geom::{Point, Real};

/// Largest cell coordinate magnitude a key holds.
const MAX_CELL: i64 = (1 << 30) - 2;
/// "No occupied cell" in [`CellIndex`]'s blocks.
const EMPTY: u32 = u32::MAX;

/// The cell index of one tree; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct CellIndex {
    /// Sorted, distinct keys of the occupied cells.
    keys: Vec<u64>,
    /// Members of cell `keys[c]`: `members[starts[c]..starts[c + 1]]`, by id.
    starts: Vec<u32>,
    members: Vec<u32>,
    /// The slot (index into `keys`) of each vertex's cell.
    slot_of: Vec<u32>,
    /// The occupied cells of the 3 x 3 block centred on slot `s`, itself included:
    /// `around[9 s..9 s + 9]`, [`EMPTY`] where a cell is empty.
    around: Vec<u32>,
    /// Far neighbours of vertex `v`: `far[far_starts[v]..far_starts[v + 1]]`.
    far_starts: Vec<u32>,
    far: Vec<u32>,
    /// Edges it was built from: an index built before edges were added is out of date.
    edges: usize,
}

impl CellIndex {
    /// The index of vertices `0..points.len()` (at `points`) and the undirected `edges`, with cells of side
    /// `radius * (1 + 1e-9)`; `None` when some coordinate is too far out for a key (then callers read rows).
    pub(crate) fn build(points: &[Point], radius: Real, edges: impl Iterator<Item = (u32, u32)>) -> Option<Self> {
        let side = radius * (1.0 + 1e-9);
        let mut cells: Vec<(i64, i64)> = Vec::with_capacity(points.len());
        for &p in points {
            cells.push(cell(p, side)?);
        }
        let mut order: Vec<(u64, u32)> = cells.iter().enumerate().map(|(i, &c)| (key(c), i as u32)).collect();
        order.sort_unstable();
        let mut keys = Vec::new();
        let mut starts = Vec::new();
        for (k, &(key, _)) in order.iter().enumerate() {
            if keys.last() != Some(&key) {
                keys.push(key);
                starts.push(k as u32);
            }
        }
        starts.push(order.len() as u32);
        let mut slot_of = vec![0u32; points.len()];
        for (k, &(_, v)) in order.iter().enumerate() {
            // `starts` is sorted: the slot is the last start at or before `k`.
            slot_of[v as usize] = (starts.partition_point(|&st| st as usize <= k) - 1) as u32;
        }
        let mut around = Vec::with_capacity(keys.len() * 9);
        for &k in &keys {
            let (x, y) = unkey(k);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    let c = (x + dx, y + dy);
                    let found = (c.0.abs() <= MAX_CELL && c.1.abs() <= MAX_CELL)
                        .then(|| keys.binary_search(&key(c)).ok())
                        .flatten();
                    around.push(found.map_or(EMPTY, |i| i as u32));
                }
            }
        }
        let members = order.into_iter().map(|(_, v)| v).collect();
        let mut far_pairs: Vec<(u32, u32)> = Vec::new();
        let mut count = 0;
        for (a, b) in edges {
            count += 1;
            let (ca, cb) = (cells[a as usize], cells[b as usize]);
            if (ca.0 - cb.0).abs() > 1 || (ca.1 - cb.1).abs() > 1 {
                far_pairs.push((a, b));
                far_pairs.push((b, a));
            }
        }
        far_pairs.sort_unstable();
        let mut far_starts = vec![0u32; points.len() + 1];
        for &(a, _) in &far_pairs {
            far_starts[a as usize + 1] += 1;
        }
        for i in 0..points.len() {
            far_starts[i + 1] += far_starts[i];
        }
        let far = far_pairs.into_iter().map(|(_, b)| b).collect();
        Some(Self {
            keys,
            starts,
            members,
            slot_of,
            around,
            far_starts,
            far,
            edges: count,
        })
    }

    /// Vertices covered.
    pub(crate) fn len(&self) -> usize {
        self.far_starts.len() - 1
    }

    /// True when the index describes `vertices` vertices and `edges` edges, as built.
    pub(crate) fn covers(&self, vertices: usize, edges: usize) -> bool {
        self.len() == vertices && self.edges == edges
    }

    /// Occupied cells.
    pub(crate) fn cell_count(&self) -> usize {
        self.keys.len()
    }

    /// The slot of vertex `v`'s cell (in `0..cell_count()`).
    pub(crate) fn slot(&self, v: u32) -> usize {
        self.slot_of[v as usize] as usize
    }

    /// The occupied cells of the 3 x 3 block centred on slot `s`, `s` included.
    pub(crate) fn around(&self, s: usize) -> impl Iterator<Item = usize> + '_ {
        self.around[9 * s..9 * s + 9]
            .iter()
            .filter(|&&c| c != EMPTY)
            .map(|&c| c as usize)
    }

    /// The members of slot `s`, by id.
    pub(crate) fn members(&self, s: usize) -> &[u32] {
        &self.members[self.starts[s] as usize..self.starts[s + 1] as usize]
    }

    /// The neighbours of `v` over edges joining non-adjacent cells.
    pub(crate) fn far_neighbours(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.far[self.far_starts[v] as usize..self.far_starts[v + 1] as usize]
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.keys.capacity() * 8
            + (self.starts.capacity() + self.members.capacity()) * 4
            + (self.far_starts.capacity() + self.far.capacity()) * 4
            + (self.slot_of.capacity() + self.around.capacity()) * 4
    }
}

fn cell(p: Point, side: Real) -> Option<(i64, i64)> {
    let (x, y) = ((p.x / side).floor(), (p.y / side).floor());
    let ok = |c: Real| c.is_finite() && c.abs() <= MAX_CELL as Real;
    (ok(x) && ok(y)).then_some((x as i64, y as i64))
}

fn key((x, y): (i64, i64)) -> u64 {
    (((x + (1 << 31)) as u64) << 32) | ((y + (1 << 31)) as u64)
}

fn unkey(k: u64) -> (i64, i64) {
    ((k >> 32) as i64 - (1 << 31), (k & 0xffff_ffff) as i64 - (1 << 31))
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    #[test]
    fn members_and_far_neighbours() {
        let pts = [
            point(0.1, 0.1),
            point(0.9, 0.2),
            point(1.5, 0.5),
            point(5.0, 5.0),
            point(-0.5, 0.3),
        ];
        let edges = [(0u32, 1u32), (1, 2), (0, 3), (4, 0)];
        let idx = CellIndex::build(&pts, 1.0, edges.into_iter()).unwrap();
        assert_eq!(idx.len(), 5);
        assert!(idx.covers(5, 4) && !idx.covers(5, 5) && !idx.covers(6, 4));
        assert_eq!(idx.cell_count(), 4);
        let s0 = idx.slot(0);
        assert_eq!(idx.slot(1), s0);
        assert_eq!(idx.members(s0), &[0, 1]);
        assert_eq!(idx.members(idx.slot(2)), &[2]);
        assert_eq!(idx.members(idx.slot(4)), &[4]);
        // Around vertex 0's cell: itself, 2's cell to the right, 4's to the left; 3's is far.
        let mut block: Vec<usize> = idx.around(s0).collect();
        block.sort_unstable();
        let mut want = vec![s0, idx.slot(2), idx.slot(4)];
        want.sort_unstable();
        assert_eq!(block, want);
        assert_eq!(idx.around(idx.slot(3)).collect::<Vec<_>>(), vec![idx.slot(3)]);
        for (k, (x, y)) in [(0i64, 0i64), (-3, 7), (MAX_CELL, -MAX_CELL)].into_iter().enumerate() {
            assert_eq!(unkey(key((x, y))), (x, y), "case {k}");
        }
        // Only 0-3 joins cells that are not adjacent.
        assert_eq!(idx.far_neighbours(0), &[3]);
        assert_eq!(idx.far_neighbours(3), &[0]);
        assert!(idx.far_neighbours(1).is_empty() && idx.far_neighbours(4).is_empty());
        assert!(CellIndex::build(&[point(1e300, 0.0)], 1.0, std::iter::empty()).is_none());
        assert!(idx.memory_bytes() > 0);
    }
}
