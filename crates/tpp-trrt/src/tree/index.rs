//! The spatial index of a [`super::Tree`]: an rstar R-tree over single-precision copies of the vertex points,
//! refined to exact answers in `f64`.
//!
//! # Why single precision
//! An rstar leaf slot is as large as an inner node (`Vec` + envelope), so the index dominates the memory of a
//! tree. Storing `[f32; 2]` (relative to the tree's root, where precision is best) instead of `[f64; 2]`
//! shrinks every slot from 56 to 40 bytes. The index then only proposes candidates: every answer is decided on
//! the exact `f64` points of the arena, with a proven slack that makes the candidate set a superset of the
//! exact one, so results are exactly those of an `f64` index (ties broken by vertex id).
//!
//! # Slack
//! A coordinate `x` relative to the origin is stored as `f32(x)`, within `|x| * 2^-24` of `x`. For a stored
//! point `p` and a query `q` the `f32` distance therefore differs from the exact one by at most
//! `sqrt(2) * (m_p + m_q) * 2^-24` from the rounding of the coordinates (`m` the largest coordinate
//! magnitude) plus a relative `2^-22` from the `f32` arithmetic. [`PointIndex`] uses `2^-20` for both, a
//! margin of four or more.

use rstar::primitives::GeomWithData;
use rstar::{Envelope, RStarInsertionStrategy, RTree, RTreeNode, RTreeParams, SelectionFunction, AABB};
use tpp_geom::{Point, Real};

/// R-tree node sizes: larger than rstar's default (6) so fewer, fuller nodes hold the points; measured in
/// `docs/PERFORMANCE.md` (memory per vertex and query speed).
#[derive(Clone, Copy, Debug)]
pub(crate) struct IndexParams;

impl RTreeParams for IndexParams {
    const MIN_SIZE: usize = 10;
    const MAX_SIZE: usize = 24;
    const REINSERTION_COUNT: usize = 6;
    type DefaultInsertionStrategy = RStarInsertionStrategy;
}

/// One index entry: the rounded point and the vertex id.
type Entry = GeomWithData<[f32; 2], u32>;

/// Relative slack of the `f32` candidates; see the module docs.
const SLACK: Real = 1.0 / (1u64 << 20) as Real;

/// An R-tree of vertex ids by point; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct PointIndex {
    rtree: RTree<Entry, IndexParams>,
    origin: Point,
    /// The largest coordinate magnitude (relative to `origin`) ever stored.
    max_abs: Real,
}

impl PointIndex {
    /// An empty index whose coordinates are stored relative to `origin`.
    pub(crate) fn new(origin: Point) -> Self {
        Self {
            rtree: RTree::new_with_params(),
            origin,
            max_abs: 0.0,
        }
    }

    /// An index of `points` (id, point) built in one pass (rstar's bulk load, much faster than inserting
    /// one by one), coordinates relative to `origin`.
    pub(crate) fn bulk(origin: Point, points: impl IntoIterator<Item = (u32, Point)>) -> Self {
        let mut index = Self::new(origin);
        let entries: Vec<Entry> = points
            .into_iter()
            .map(|(id, p)| {
                index.max_abs = index.max_abs.max(index.magnitude(p));
                Entry::new(index.key(p), id)
            })
            .collect();
        index.rtree = RTree::bulk_load_with_params(entries);
        index
    }

    #[inline]
    fn key(&self, p: Point) -> [f32; 2] {
        [(p.x - self.origin.x) as f32, (p.y - self.origin.y) as f32]
    }

    #[inline]
    fn magnitude(&self, p: Point) -> Real {
        (p.x - self.origin.x).abs().max((p.y - self.origin.y).abs())
    }

    /// The absolute slack for a query at `q` and a distance `d`: a bound on the difference between the
    /// single-precision distance of any entry and the exact one.
    #[inline]
    pub(crate) fn slack(&self, q: Point, d: Real) -> Real {
        (self.max_abs + self.magnitude(q) + d) * SLACK
    }

    /// Number of entries.
    pub(crate) fn len(&self) -> usize {
        self.rtree.size()
    }

    /// Adds vertex `id` at `p`.
    pub(crate) fn insert(&mut self, id: u32, p: Point) {
        self.max_abs = self.max_abs.max(self.magnitude(p));
        self.rtree.insert(Entry::new(self.key(p), id));
    }

    /// Removes vertex `id` at `p`; false when it was not there.
    pub(crate) fn remove(&mut self, id: u32, p: Point) -> bool {
        self.rtree.remove(&Entry::new(self.key(p), id)).is_some()
    }

    /// The `f32` box that holds every stored key of a point in `[lo, hi]`: the keys of the corners
    /// grown by the slack.
    fn key_box(&self, lo: Point, hi: Point) -> AABB<[f32; 2]> {
        let pad = self.slack(lo, 0.0).max(self.slack(hi, 0.0)) as f32;
        let (a, b) = (self.key(lo), self.key(hi));
        AABB::from_corners([a[0] - pad, a[1] - pad], [b[0] + pad, b[1] + pad])
    }

    /// Appends to `out` the ids of the entries whose exact point (`point_of`) lies in the box `[lo, hi]`,
    /// in index order.
    pub(crate) fn in_box(&self, lo: Point, hi: Point, point_of: impl Fn(u32) -> Point, out: &mut Vec<u32>) {
        for e in self.rtree.locate_in_envelope(&self.key_box(lo, hi)) {
            let p = point_of(e.data);
            if p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y {
                out.push(e.data);
            }
        }
    }

    /// Removes the entries of `ids` (sorted, distinct), whose points lie in the box `[lo, hi]`, in one pass
    /// over the index; returns how many were removed.
    pub(crate) fn remove_sorted(&mut self, ids: &[u32], lo: Point, hi: Point) -> usize {
        struct Select<'a> {
            envelope: AABB<[f32; 2]>,
            ids: &'a [u32],
        }
        impl SelectionFunction<Entry> for Select<'_> {
            fn should_unpack_parent(&self, envelope: &AABB<[f32; 2]>) -> bool {
                self.envelope.intersects(envelope)
            }
            fn should_unpack_leaf(&self, leaf: &Entry) -> bool {
                self.ids.binary_search(&leaf.data).is_ok()
            }
        }
        let select = Select {
            envelope: self.key_box(lo, hi),
            ids,
        };
        self.rtree.drain_with_selection_function(select).count()
    }

    /// True when vertex `id` at `p` is indexed.
    pub(crate) fn contains(&self, id: u32, p: Point) -> bool {
        self.rtree.contains(&Entry::new(self.key(p), id))
    }

    /// The exact nearest entry to `q` by `f64` distance (ties by id), with that distance.
    pub(crate) fn nearest(&self, q: Point, point_of: impl Fn(u32) -> Point) -> Option<(u32, Real)> {
        let mut best: Option<(u32, Real)> = None;
        for (e, d2) in self.rtree.nearest_neighbor_iter_with_distance_2(&self.key(q)) {
            let d32 = Real::from(d2).sqrt();
            if let Some((_, bd)) = best {
                if d32 > bd + self.slack(q, bd) {
                    break;
                }
            }
            let d = (point_of(e.data) - q).norm();
            if best.is_none_or(|(bid, bd)| d < bd || (d == bd && e.data < bid)) {
                best = Some((e.data, d));
            }
        }
        best
    }

    /// A nearest entry to `q` by single-precision distance (rstar's branch-and-bound query).
    pub(crate) fn nearest_approx(&self, q: Point) -> Option<u32> {
        self.rtree.nearest_neighbor(&self.key(q)).map(|e| e.data)
    }

    /// Appends to `out` (distance, id) of entries near `q`: every entry whose single-precision distance is at
    /// most `radius - slack` (so every one returned lies within exact distance `radius`; entries in the outer
    /// rim of width `2 * slack` may be missed), the distance being the single-precision one (within
    /// [`PointIndex::slack`] of the exact).
    pub(crate) fn within_approx(&self, q: Point, radius: Real, out: &mut Vec<(Real, u32)>) {
        let inner = radius - self.slack(q, radius);
        if inner <= 0.0 {
            return;
        }
        let r2 = (inner * inner) as f32;
        let key = self.key(q);
        for e in self.rtree.locate_within_distance(key, r2) {
            let g = e.geom();
            let (dx, dy) = (g[0] - key[0], g[1] - key[1]);
            let d = Real::from(dx * dx + dy * dy).sqrt();
            // rstar's own test and this one round alike; re-check so the promise above holds exactly.
            if d <= inner {
                out.push((d, e.data));
            }
        }
    }

    /// Appends to `out` every entry within exact distance `radius` of `q` (closed ball), as (distance, id),
    /// in no particular order.
    pub(crate) fn within(&self, q: Point, radius: Real, point_of: impl Fn(u32) -> Point, out: &mut Vec<(Real, u32)>) {
        let r32 = radius + self.slack(q, radius);
        let r2 = (r32 * r32) as f32;
        // Rounding r2 to f32 may shrink it by one part in 2^24, far inside the slack.
        for e in self.rtree.locate_within_distance(self.key(q), r2) {
            let d = (point_of(e.data) - q).norm();
            if d <= radius {
                out.push((d, e.data));
            }
        }
    }

    /// The `k` exact nearest entries to `q`, as (distance, id) sorted by distance then id, into `out`
    /// (cleared first).
    pub(crate) fn k_nearest(&self, q: Point, k: usize, point_of: impl Fn(u32) -> Point, out: &mut Vec<(Real, u32)>) {
        out.clear();
        if k == 0 {
            return;
        }
        for (e, d2) in self.rtree.nearest_neighbor_iter_with_distance_2(&self.key(q)) {
            let d32 = Real::from(d2).sqrt();
            if out.len() >= k {
                // `out` is sorted: its k-th entry is the current k-th nearest.
                let kth = out[k - 1].0;
                if d32 > kth + self.slack(q, kth) {
                    break;
                }
            }
            let d = (point_of(e.data) - q).norm();
            let at = out.partition_point(|&(od, oid)| od < d || (od == d && oid < e.data));
            out.insert(at, (d, e.data));
            out.truncate(k);
        }
        out.truncate(k);
    }

    /// Bytes held by the R-tree nodes, counted by walking the tree at `MAX_SIZE + 1` slots per node: a lower
    /// bound, since rstar allocates new nodes that way but nodes made by a split start from `Vec::split_off`
    /// and grow by doubling (the counting allocator of `benches/growth.rs` measures the truth, about 10 bytes
    /// per vertex more). Excludes allocator headers.
    pub(crate) fn memory_bytes(&self) -> usize {
        fn nodes(children: &[RTreeNode<Entry>]) -> usize {
            children
                .iter()
                .map(|c| match c {
                    RTreeNode::Leaf(_) => 0,
                    RTreeNode::Parent(p) => 1 + nodes(p.children()),
                })
                .sum()
        }
        let count = 1 + nodes(self.rtree.root().children());
        count * (IndexParams::MAX_SIZE + 1) * std::mem::size_of::<RTreeNode<Entry>>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::point;

    fn lcg(state: &mut u64) -> Real {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as Real / (1u64 << 53) as Real
    }

    #[test]
    fn answers_equal_brute_force_even_far_from_the_origin() {
        for offset in [0.0, 5.0e5] {
            let mut s = 7;
            let pts: Vec<Point> = (0..500)
                .map(|_| point(offset + lcg(&mut s) * 50.0, -offset + lcg(&mut s) * 50.0))
                .collect();
            let mut index = PointIndex::new(pts[0]);
            for (i, p) in pts.iter().enumerate() {
                index.insert(i as u32, *p);
            }
            let of = |i: u32| pts[i as usize];
            let mut out = Vec::new();
            for _ in 0..200 {
                let q = point(offset + lcg(&mut s) * 60.0 - 5.0, -offset + lcg(&mut s) * 60.0 - 5.0);
                let mut brute: Vec<(Real, u32)> = pts
                    .iter()
                    .enumerate()
                    .map(|(i, p)| ((p - q).norm(), i as u32))
                    .collect();
                brute.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                assert_eq!(index.nearest(q, of), Some((brute[0].1, brute[0].0)));
                index.k_nearest(q, 7, of, &mut out);
                assert_eq!(out, brute[..7].to_vec());
                out.clear();
                let r = brute[20].0;
                index.within(q, r, of, &mut out);
                out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                assert_eq!(out, brute[..21].to_vec(), "closed ball of radius r");
            }
        }
    }

    #[test]
    fn remove_and_contains() {
        let mut index = PointIndex::new(point(0.0, 0.0));
        index.insert(0, point(1.0, 1.0));
        index.insert(1, point(2.0, 1.0));
        assert!(index.contains(1, point(2.0, 1.0)));
        assert!(index.remove(1, point(2.0, 1.0)));
        assert!(!index.remove(1, point(2.0, 1.0)));
        assert_eq!(index.len(), 1);
        assert_eq!(index.nearest(point(3.0, 1.0), |_| point(1.0, 1.0)), Some((0, 2.0)));
        assert!(index.memory_bytes() > 0);
    }
}
