//! The per-edge scan of an obstacle event (`events.rs` module docs, "Which edges change"): the region's
//! vertices, and the new cost of every edge whose bounding box meets a change's region.

use tpp_geom::{CostSpace, Point, Real};
use tpp_trrt::{Tree, VertexId};

use super::changes::Changes;
use super::events::ChangeKind;
use super::steps::Scan;
use super::Rrtx;
use crate::graph::{is_stale, stale, UNKNOWN};

/// How an edge `(a, b)` meets a batch of changes.
struct Near<'c> {
    changed: &'c Changes,
    a: Point,
    b: Point,
    /// Within the reach of an addition: its validity may change.
    added: bool,
    /// Within the reach of a removal.
    removed: bool,
}

impl<'c> Near<'c> {
    fn of(changed: &'c Changes, a: Point, b: Point) -> Self {
        Self {
            changed,
            a,
            b,
            added: changed.meets_reach(a, b, ChangeKind::Added),
            removed: changed.meets_reach(a, b, ChangeKind::Removed),
        }
    }

    /// True when a new obstacle blocks the edge (exact continuous test against the new shapes alone).
    fn blocked(&self) -> bool {
        self.added && self.changed.blocks(self.a, self.b)
    }
}

/// The new cached cost of a non-tree edge whose cost was `old` (`None`: it keeps `old`); `tighten` says the
/// batch holds additions only.
fn non_tree_cost(old: Real, near: &Near<'_>, tighten: bool) -> Option<Real> {
    Some(if old == Real::INFINITY {
        if !near.removed {
            return None;
        }
        UNKNOWN
    } else if old == UNKNOWN {
        if tighten && near.blocked() {
            Real::INFINITY
        } else {
            UNKNOWN
        }
    } else if tighten {
        // Valid before (a cost, or stale with a bound): additions only raise its cost, so the cost before
        // bounds the cost after.
        if near.blocked() {
            Real::INFINITY
        } else if is_stale(old) {
            old
        } else {
            stale(old)
        }
    } else if near.added {
        UNKNOWN
    } else {
        // A removal may lower the cost: no bound but 0.
        stale(0.0)
    })
}

impl Rrtx {
    /// The valid vertices whose edges may have a sample in some change's region (the region padded by the
    /// longest edge), each once, marked in `self.marks`.
    pub(super) fn region_vertices(&mut self, tree: &Tree, changed: &Changes) -> Vec<u32> {
        self.marks.clear();
        let pad = self.graph.max_length();
        let mut out = Vec::new();
        let mut inside = Vec::new();
        for (lo, hi) in changed.regions() {
            let (lo, hi) = (
                tpp_geom::point(lo.x - pad, lo.y - pad),
                tpp_geom::point(hi.x + pad, hi.y + pad),
            );
            tree.within_box(lo, hi, &mut inside);
            for &v in &inside {
                if self.marks.insert(v.0) {
                    out.push(v.0);
                }
            }
        }
        out
    }

    /// Records the new cost `new` of the tree edge above `child`: blocked, the child is an orphan root;
    /// changed, an update.
    fn tree_edge_changed(tree: &Tree, child: VertexId, new: Real, scan: &mut Scan) {
        if !new.is_finite() {
            scan.orphan_roots.push(child);
        } else if new != tree.edge_cost(child) {
            scan.updates.push((child, new));
        }
    }

    /// The tree edges of the per-edge pass, for a batch of additions (whose other edges are resolved
    /// lazily): each region vertex's parent edge, which covers every tree edge meeting a change's region
    /// (both ends of such an edge are region vertices, the region being padded by the longest edge).
    pub(super) fn scan_tree_edges(
        &mut self,
        tree: &Tree,
        space: &impl CostSpace,
        changed: &Changes,
        region: &[u32],
        scan: &mut Scan,
    ) {
        for &v in region {
            let vid = VertexId(v);
            let Some(p) = tree.parent(vid) else { continue };
            let (pv, pp) = (tree.point(vid), tree.point(p));
            if !changed.meets_region(pv, pp) {
                continue;
            }
            let new = if changed.blocks(pv, pp) {
                Real::INFINITY
            } else {
                space.segment_cost(pv, pp)
            };
            let e = self.graph.find_edge(v, p.0);
            debug_assert!(e.is_some(), "every parent edge is in the graph");
            if let Some(e) = e {
                self.graph.set_cost(e, new);
            }
            self.stats.edges_evaluated += 1;
            Self::tree_edge_changed(tree, vid, new, scan);
        }
    }

    /// The per-edge pass of the module docs over the edges of `region` (each edge once), for a batch with a
    /// removal or an exhaustive repair: every edge is updated at once.
    pub(super) fn scan_edges(
        &mut self,
        tree: &Tree,
        space: &impl CostSpace,
        changed: &Changes,
        region: &[u32],
        scan: &mut Scan,
    ) {
        let tighten = changed.all_added();
        for &v in region {
            let vid = VertexId(v);
            let pv = tree.point(vid);
            let parent_v = tree.parent(vid);
            for k in self.graph.entries(v) {
                let (u, e) = (VertexId(self.graph.id(k)), self.graph.entry_edge(k));
                if u.0 < v && self.marks.contains(u.0) {
                    continue;
                }
                let pu = tree.point(u);
                if !changed.meets_region(pv, pu) {
                    continue;
                }
                let near = Near::of(changed, pv, pu);
                let child = if parent_v == Some(u) {
                    Some(vid)
                } else if tree.parent(u) == Some(vid) {
                    Some(u)
                } else {
                    None
                };
                let old = self.graph.entry_cost_at(k, || (pv, pu));
                let new = if let Some(c) = child {
                    let new = if tighten && near.blocked() {
                        Real::INFINITY
                    } else if !tighten && near.added {
                        space.motion_cost(pv, pu)
                    } else {
                        space.segment_cost(pv, pu)
                    };
                    self.stats.edges_evaluated += 1;
                    Self::tree_edge_changed(tree, c, new, scan);
                    new
                } else {
                    match non_tree_cost(old, &near, tighten) {
                        Some(new) => new,
                        None => continue,
                    }
                };
                self.graph.set_cost(e, new);
                if !tighten {
                    scan.touched.push(v);
                    scan.touched.push(u.0);
                }
            }
        }
    }
}
