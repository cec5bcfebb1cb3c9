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

/// The cell index of one tree; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct CellIndex {
    side: Real,
    /// Sorted, distinct keys of the occupied cells.
    keys: Vec<u64>,
    /// Members of cell `keys[c]`: `members[starts[c]..starts[c + 1]]`, by id.
    starts: Vec<u32>,
    members: Vec<u32>,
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
            side,
            keys,
            starts,
            members,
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

    /// The cell of `p`, `None` when out of the keys' range.
    pub(crate) fn cell_of(&self, p: Point) -> Option<(i64, i64)> {
        cell(p, self.side)
    }

    /// The members of cell `c` (none when it is empty or out of range).
    pub(crate) fn members(&self, c: (i64, i64)) -> &[u32] {
        if c.0.abs() > MAX_CELL || c.1.abs() > MAX_CELL {
            return &[];
        }
        match self.keys.binary_search(&key(c)) {
            Ok(i) => &self.members[self.starts[i] as usize..self.starts[i + 1] as usize],
            Err(_) => &[],
        }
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
        let c0 = idx.cell_of(pts[0]).unwrap();
        assert_eq!(idx.members(c0), &[0, 1]);
        assert_eq!(idx.members(idx.cell_of(pts[2]).unwrap()), &[2]);
        assert_eq!(idx.members((c0.0 - 1, c0.1)), &[4]);
        assert!(idx.members((40, 40)).is_empty());
        // Only 0-3 joins cells that are not adjacent.
        assert_eq!(idx.far_neighbours(0), &[3]);
        assert_eq!(idx.far_neighbours(3), &[0]);
        assert!(idx.far_neighbours(1).is_empty() && idx.far_neighbours(4).is_empty());
        assert!(CellIndex::build(&[point(1e300, 0.0)], 1.0, std::iter::empty()).is_none());
        assert!(idx.memory_bytes() > 0);
    }
}
