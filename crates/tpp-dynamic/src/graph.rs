//! [`NeighbourGraph`]: the neighbour edges RRT^X rewires over, with a lazily filled cost cache.
//!
//! # Layout
//! Compressed sparse rows: vertex `v`'s entries are `offsets[v]..offsets[v + 1]` of three flat arrays, the
//! neighbour ids, the cached costs and the edge indices. Every undirected edge has one record naming its
//! two entries, and both entries carry the same cost, so the lists are symmetric by construction: RRT^X's
//! `N0+`/`N0-` and `Nr+`/`Nr-` collapse into one list because eq. (1) costs are symmetric and this repair
//! never culls (pitfall 7 of `ALGORITHMS.md`: asymmetric culling is the classic bug; with a fixed radius
//! there is nothing to cull). A repair scans lists far more often than it reads costs (most neighbours are
//! rejected on their tree cost alone), so ids sit in their own array: a scan of 40 neighbours reads three
//! cache lines. Edges are only added when the state is built or synced with a grown tree; the rows are then
//! rebuilt in one pass (edge indices stay, entry positions move).
//!
//! # Cached costs
//! - a number `> 0`: the search cost of the segment, known;
//! - `+inf`: the segment is blocked (known);
//! - stale, [`stale`]`(b)` (a number `<= -2`): the segment is known to be valid but its cost must be
//!   recomputed (an obstacle changed the clearance nearby); its cost is at least `b` ([`stale_bound`]), the
//!   cost it had before additions, which only raise costs (0 after a removal), so searches can prune it
//!   without evaluating it;
//! - [`UNKNOWN`] (-1): neither is known; the first use evaluates `CostSpace::motion_cost`.
//!
//! # Lazy staleness after additions
//! An added obstacle changes the cost of every edge whose bounding box meets its influence region: tens of
//! thousands of edges for a 5 m box on a 20k-vertex tree, of which a repair reads a few thousand. So an
//! addition is not written into the edges: it is logged ([`NeighbourGraph::log_additions`], the epoch
//! goes up by one), and every entry carries the epoch its cost was last current at. Reading an entry
//! whose stamp is older ([`NeighbourGraph::entry_cost_at`], [`NeighbourGraph::cost_at`]) resolves it
//! against the logged additions it meets, exactly as an eager pass would have (known -> stale, or
//! blocked when the logged shape is within the robot's radius of the segment; blocked and unknown stay
//! as they are: additions never free a segment), and stamps that entry current (its twin in the other row resolves to
//! the same when it is read). Resolving is compositional (blocked and unknown stay; else any logged shape
//! that blocks the segment gives blocked, any region met gives stale), so resolving late, or in steps, gives the
//! state an eager pass would have given, and the two entries of an edge always resolve alike.

use std::ops::Range;

use rayon::prelude::*;

use tpp_geom::{PlacedShape, Point, Real};

use crate::boxes::BoxGrid;

/// Cached state of an edge whose segment is valid but whose cost is out of date, and at least `bound`
/// (finite, `>= 0`). The bound is shaded by a relative and an absolute `1e-12` so that decoding it
/// ([`stale_bound`]) never gives more than `bound`.
#[inline]
pub(crate) fn stale(bound: Real) -> Real {
    debug_assert!(bound.is_finite() && bound >= 0.0);
    -2.0 - (bound * (1.0 - 1e-12) - 1e-12).max(0.0)
}

/// True when the cached state `c` is stale.
#[inline]
pub(crate) fn is_stale(c: Real) -> bool {
    c <= -2.0
}

/// A lower bound of the cost of an edge in cached state `c` that is not known: the stale bound, 0 when
/// unknown.
#[inline]
pub(crate) fn stale_bound(c: Real) -> Real {
    if is_stale(c) {
        (-2.0 - c).max(0.0)
    } else {
        0.0
    }
}

/// Cached cost of an edge about which nothing is known.
pub(crate) const UNKNOWN: Real = -1.0;

/// One entry of a vertex's row, gathered from the flat arrays (for code off the hot paths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Adjacent {
    /// The neighbouring vertex.
    pub(crate) vertex: u32,
    /// Index of the shared edge record.
    pub(crate) edge: u32,
}

/// One undirected edge: its ends (`a < b`) and the positions of its two entries.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    pub(crate) a: u32,
    pub(crate) b: u32,
    at_a: u32,
    at_b: u32,
}

/// Axis-aligned box `(min, max)`.
pub(crate) type Aabb = (Point, Point);

/// The bounding box of segment `a`-`b`.
#[inline]
pub(crate) fn segment_box(a: Point, b: Point) -> Aabb {
    (
        tpp_geom::point(a.x.min(b.x), a.y.min(b.y)),
        tpp_geom::point(a.x.max(b.x), a.y.max(b.y)),
    )
}

/// True when the bounding box of segment `a`-`b` meets the box `(lo, hi)`.
#[inline]
pub(crate) fn segment_meets_box(a: Point, b: Point, (lo, hi): Aabb) -> bool {
    a.x.min(b.x) <= hi.x && a.x.max(b.x) >= lo.x && a.y.min(b.y) <= hi.y && a.y.max(b.y) >= lo.y
}

/// Every pair of points `(v, u)` of `points` (id, position) with `u < v`, `v >= first`, and `|p_u - p_v| <=
/// r`, as `found(v, u, |p_u - p_v|)`: the pairs a radius query per new point would give, found by bucketing
/// the points into square cells a little wider than `r` (a pair within `r` lies in adjacent cells), sorted
/// by cell. `O(n log n)` with no spatial index; for building a graph over many points at once.
pub(crate) fn radius_pairs(points: &[(u32, Point)], first: u32, r: Real, mut found: impl FnMut(u32, u32, Real)) {
    // Slightly wider cells, so rounding in the division never puts a pair within `r` two cells apart.
    let side = r * (1.0 + 1e-9);
    let cell = |p: Point| ((p.x / side).floor() as i64, (p.y / side).floor() as i64);
    let mut sorted: Vec<((i64, i64), u32, Point)> = points.iter().map(|&(id, p)| (cell(p), id, p)).collect();
    sorted.sort_unstable_by_key(|&(c, id, _)| (c, id));
    for &((cx, cy), v, pv) in &sorted {
        if v < first {
            continue;
        }
        for x in cx - 1..=cx + 1 {
            // The cells (x, cy - 1..=cy + 1) are one run of the sorted list.
            let lo = sorted.partition_point(|&(c, _, _)| c < (x, cy - 1));
            for &(c, u, pu) in &sorted[lo..] {
                if c > (x, cy + 1) {
                    break;
                }
                if u < v {
                    let d = (pu - pv).norm();
                    if d <= r {
                        found(v, u, d);
                    }
                }
            }
        }
    }
}

/// One logged addition (its batch, [`LoggedBatch`], holds the epoch it created): the box outside which no segment's cost changed, the box
/// outside which no segment's validity changed, and the shape with the robot's radius (a segment within the
/// radius of it is blocked).
#[derive(Clone, Debug)]
pub(crate) struct Logged {
    pub(crate) region: Aabb,
    pub(crate) reach: Aabb,
    pub(crate) shape: PlacedShape,
    pub(crate) radius: Real,
}

/// The neighbour graph of one tree; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct NeighbourGraph {
    offsets: Vec<u32>,
    ids: Vec<u32>,
    costs: Vec<Real>,
    /// Per entry: the epoch at which its cached cost was last current.
    stamps: Vec<u32>,
    entry_edges: Vec<u32>,
    edges: Vec<Edge>,
    /// Edges waiting for the next rebuild, `(a, b, length, cost)` with `a < b`, in the order they were
    /// added (a later entry for the same pair wins). A flat list: building a graph adds millions.
    pending: Vec<(u32, u32, Real, Real)>,
    /// The longest edge ever added, metres.
    max_length: Real,
    /// The number of logged batches of additions.
    epoch: u32,
    /// The additions, oldest first.
    log: Vec<Logged>,
    /// The logged batches, oldest first: which entries of `log` each holds, with their boxes bucketed.
    batches: Vec<LoggedBatch>,
}

/// One batch of logged additions: its epoch, its entries `log[start..end]`, and grids of their reaches and
/// (distinct) regions, so that resolving an entry asks a few cells per batch, not every logged shape.
#[derive(Clone, Debug)]
struct LoggedBatch {
    epoch: u32,
    start: usize,
    end: usize,
    reach: BoxGrid,
    region: BoxGrid,
}

impl Default for NeighbourGraph {
    fn default() -> Self {
        Self {
            offsets: vec![0],
            ids: Vec::new(),
            costs: Vec::new(),
            stamps: Vec::new(),
            entry_edges: Vec::new(),
            edges: Vec::new(),
            pending: Vec::new(),
            max_length: 0.0,
            epoch: 0,
            log: Vec::new(),
            batches: Vec::new(),
        }
    }
}

impl NeighbourGraph {
    /// Vertices covered (ids `0..len()`).
    pub(crate) fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of undirected edges (not counting pending ones).
    pub(crate) fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The longest edge, metres (0 without edges).
    pub(crate) fn max_length(&self) -> Real {
        self.max_length
    }

    /// Queues the edge `a`-`b` (`a != b`) of length `length` with cached cost `cost` for the next
    /// [`NeighbourGraph::rebuild`]; the caller makes sure it is not in the graph yet. A second call for the
    /// same pair replaces the first.
    pub(crate) fn add_edge(&mut self, a: u32, b: u32, length: Real, cost: Real) {
        debug_assert!(a != b);
        self.pending.push((a.min(b), a.max(b), length, cost));
    }

    /// Pending edges queued so far (their positions, for [`NeighbourGraph::cost_pending_from`]).
    pub(crate) fn pending_len(&self) -> usize {
        self.pending.len()
    }

    /// Sets the cached cost of every pending edge from position `start` on to `cost(a, b)` (`a < b` its
    /// ends), the edges split over rayon's pool: the same costs as one loop, since `cost` is a pure function.
    pub(crate) fn cost_pending_from(&mut self, start: usize, cost: impl Fn(u32, u32) -> Real + Sync) {
        let start = start.min(self.pending.len());
        self.pending[start..]
            .par_iter_mut()
            .with_min_len(1 << 12)
            .for_each(|e| e.3 = cost(e.0, e.1));
    }

    /// Covers vertices `0..n` and puts the pending edges into the rows (one pass over every edge).
    pub(crate) fn rebuild(&mut self, n: usize) {
        let n = n.max(self.len());
        if n == self.len() && self.pending.is_empty() {
            return;
        }
        let mut costs: Vec<Real> = self.edges.iter().map(|e| self.costs[e.at_a as usize]).collect();
        let mut stamps: Vec<u32> = self.edges.iter().map(|e| self.stamps[e.at_a as usize]).collect();
        // By pair, the order of addition kept within a pair, so the last of a run wins: positions bucketed by
        // `a` (a counting sort, stable), then each bucket, a few dozen entries, sorted by `(b, position)`.
        // The order of one stable sort by `(a, b)`, without sorting millions of entries at once.
        let pending = std::mem::take(&mut self.pending);
        let mut start = vec![0u32; n + 1];
        for &(a, ..) in &pending {
            start[a as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut order = vec![0u32; pending.len()];
        let mut fill = start.clone();
        for (i, &(a, ..)) in pending.iter().enumerate() {
            order[fill[a as usize] as usize] = i as u32;
            fill[a as usize] += 1;
        }
        drop(fill);
        self.edges.reserve(pending.len());
        for a in 0..n {
            let bucket = &mut order[start[a] as usize..start[a + 1] as usize];
            bucket.sort_unstable_by_key(|&i| (pending[i as usize].1, i));
            for (j, &i) in bucket.iter().enumerate() {
                let (a, b, length, cost) = pending[i as usize];
                if bucket.get(j + 1).is_some_and(|&next| pending[next as usize].1 == b) {
                    continue;
                }
                self.edges.push(Edge { a, b, at_a: 0, at_b: 0 });
                costs.push(cost);
                stamps.push(self.epoch);
                self.max_length = self.max_length.max(length);
            }
        }
        drop(order);
        drop(pending);
        let mut degree = vec![0u32; n + 1];
        for e in &self.edges {
            degree[e.a as usize] += 1;
            degree[e.b as usize] += 1;
        }
        self.offsets.clear();
        self.offsets.push(0);
        let mut total = 0u32;
        for &d in &degree[..n] {
            total += d;
            self.offsets.push(total);
        }
        let m = total as usize;
        self.ids = vec![0; m];
        self.costs = vec![0.0; m];
        self.stamps = vec![0; m];
        self.entry_edges = vec![0; m];
        let mut fill: Vec<u32> = self.offsets[..n].to_vec();
        for (k, e) in self.edges.iter_mut().enumerate() {
            let (at_a, at_b) = (fill[e.a as usize], fill[e.b as usize]);
            fill[e.a as usize] += 1;
            fill[e.b as usize] += 1;
            e.at_a = at_a;
            e.at_b = at_b;
            for (at, other) in [(at_a, e.b), (at_b, e.a)] {
                self.ids[at as usize] = other;
                self.costs[at as usize] = costs[k];
                self.stamps[at as usize] = stamps[k];
                self.entry_edges[at as usize] = k as u32;
            }
        }
    }

    /// The edge `a`-`b`, if present in the rows (a scan of `a`'s ids; `None` for a vertex the rows do not
    /// cover yet).
    pub(crate) fn find_edge(&self, a: u32, b: u32) -> Option<u32> {
        if a as usize >= self.len() {
            return None;
        }
        self.entries(a).find(|&k| self.ids[k] == b).map(|k| self.entry_edges[k])
    }

    /// The entry positions of `v`'s row.
    #[inline]
    pub(crate) fn entries(&self, v: u32) -> Range<usize> {
        self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize
    }

    /// The neighbour at entry `k`.
    #[inline]
    pub(crate) fn id(&self, k: usize) -> u32 {
        self.ids[k]
    }

    /// The cached cost at entry `k` as stored, which a logged addition may have made out of date: see
    /// [`NeighbourGraph::entry_cost_at`].
    #[cfg(test)]
    pub(crate) fn entry_cost(&self, k: usize) -> Real {
        self.costs[k]
    }

    /// The cached cost at entry `k`, whose segment runs from `a` to `b`, brought up to date with the logged
    /// additions (see the module docs for its states).
    #[inline]
    pub(crate) fn entry_cost_at(&mut self, k: usize, ends: impl FnOnce() -> (Point, Point)) -> Real {
        let stamp = self.stamps[k];
        if stamp == self.epoch {
            return self.costs[k];
        }
        // Only this entry is brought up to date: its twin resolves to the same when it is read, and
        // touching it would cost a cache miss in another row.
        let (a, b) = ends();
        let c = self.resolve(self.costs[k], stamp, a, b);
        self.costs[k] = c;
        self.stamps[k] = self.epoch;
        c
    }

    /// The cached cost of edge `e`, whose segment runs between the two points `ends` gives, brought up to
    /// date with the logged additions.
    #[inline]
    pub(crate) fn cost_at(&mut self, e: u32, ends: impl FnOnce() -> (Point, Point)) -> Real {
        let at = self.edges[e as usize].at_a as usize;
        if self.stamps[at] == self.epoch {
            return self.costs[at];
        }
        self.refresh(e, ends)
    }

    /// Resolves edge `e` against the additions logged since its stamp and stamps it current.
    fn refresh(&mut self, e: u32, ends: impl FnOnce() -> (Point, Point)) -> Real {
        let (a, b) = ends();
        let at = self.edges[e as usize].at_a as usize;
        let c = self.resolve(self.costs[at], self.stamps[at], a, b);
        self.set_cost(e, c);
        c
    }

    /// What the cached cost `c`, current at epoch `stamp`, of the segment `a`-`b` is now.
    pub(crate) fn resolve(&self, c: Real, stamp: u32, a: Point, b: Point) -> Real {
        if stamp == self.epoch || c == Real::INFINITY || c == UNKNOWN {
            // Current, or blocked or unknown: additions change neither.
            return c;
        }
        // Known valid (a cost or stale): only the logged shapes can block it, and only shapes whose reach
        // the segment meets (the reach holds every point within the radius of the shape; the region holds
        // the reach).
        let mut out = c;
        let seg = segment_box(a, b);
        for batch in self.batches.iter().rev().take_while(|l| l.epoch > stamp) {
            let logged = &self.log[batch.start..batch.end];
            if !batch
                .region
                .any(seg, |i| segment_meets_box(a, b, logged[i as usize].region))
            {
                continue;
            }
            let blocked = batch.reach.any(seg, |i| {
                let l = &logged[i as usize];
                segment_meets_box(a, b, l.reach) && l.shape.distance_to_segment(a, b) <= l.radius
            });
            if blocked {
                return Real::INFINITY;
            }
            // The cost before the additions bounds the cost after them from below.
            if !is_stale(out) {
                out = stale(out);
            }
        }
        out
    }

    /// Logs one batch of additions under a new epoch. Entries are resolved when read.
    pub(crate) fn log_additions(&mut self, additions: impl IntoIterator<Item = Logged>) {
        self.epoch += 1;
        let epoch = self.epoch;
        let start = self.log.len();
        self.log.extend(additions);
        let logged = &self.log[start..];
        let reaches: Vec<Aabb> = logged.iter().map(|l| l.reach).collect();
        let regions: Vec<Aabb> = logged.iter().map(|l| l.region).collect();
        self.batches.push(LoggedBatch {
            epoch,
            start,
            end: self.log.len(),
            reach: BoxGrid::new(&reaches, false),
            region: BoxGrid::new(&regions, true),
        });
    }

    /// The cached cost of edge `e` as stored, with the epoch it was current at.
    pub(crate) fn stored(&self, e: u32) -> (Real, u32) {
        let at = self.edges[e as usize].at_a as usize;
        (self.costs[at], self.stamps[at])
    }

    /// The edge of entry `k`.
    #[inline]
    pub(crate) fn entry_edge(&self, k: usize) -> u32 {
        self.entry_edges[k]
    }

    /// The entries of `v`'s row.
    pub(crate) fn neighbours(&self, v: u32) -> impl Iterator<Item = Adjacent> + '_ {
        self.entries(v).map(|k| Adjacent {
            vertex: self.ids[k],
            edge: self.entry_edges[k],
        })
    }

    /// The neighbour ids of `v`.
    #[inline]
    pub(crate) fn neighbour_ids(&self, v: u32) -> &[u32] {
        &self.ids[self.entries(v)]
    }

    /// The cached cost of edge `e` as stored (see [`NeighbourGraph::cost_at`]).
    #[cfg(test)]
    pub(crate) fn cost(&self, e: u32) -> Real {
        self.costs[self.edges[e as usize].at_a as usize]
    }

    /// Sets the cached cost of edge `e` (in both of its entries), current now.
    #[inline]
    pub(crate) fn set_cost(&mut self, e: u32, cost: Real) {
        let r = self.edges[e as usize];
        self.costs[r.at_a as usize] = cost;
        self.costs[r.at_b as usize] = cost;
        self.stamps[r.at_a as usize] = self.epoch;
        self.stamps[r.at_b as usize] = self.epoch;
    }

    /// True when the two entries of edge `e` sit in the rows of its ends, name each other, and carry the
    /// same cost once brought up to date (`ends`: the points of its ends `a` and `b`).
    pub(crate) fn entries_agree(&self, e: u32, ends: (Point, Point)) -> bool {
        let r = self.edges[e as usize];
        let (x, y) = (r.at_a as usize, r.at_b as usize);
        self.entries(r.a).contains(&x)
            && self.entries(r.b).contains(&y)
            && self.ids[x] == r.b
            && self.ids[y] == r.a
            && self.entry_edges[x] == e
            && self.entry_edges[y] == e
            && {
                let (pa, pb) = ends;
                let cx = self.resolve(self.costs[x], self.stamps[x], pa, pb);
                let cy = self.resolve(self.costs[y], self.stamps[y], pa, pb);
                cx.to_bits() == cy.to_bits()
            }
    }

    /// Every edge record, in insertion order.
    pub(crate) fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Bytes held by the rows and edge records.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.offsets.capacity() * 4
            + self.ids.capacity() * 4
            + self.costs.capacity() * 8
            + self.stamps.capacity() * 4
            + self.entry_edges.capacity() * 4
            + self.log.capacity() * std::mem::size_of::<Logged>()
            + (self.batches.iter())
                .map(|b| b.reach.memory_bytes() + b.region.memory_bytes())
                .sum::<usize>()
            + self.edges.capacity() * std::mem::size_of::<Edge>()
    }
}

/// True when the cached cost `c` is usable as it is (known, possibly `+inf`).
#[inline]
pub(crate) fn is_known(c: Real) -> bool {
    c >= 0.0
}

#[cfg(test)]
mod tests;
