//! The forest as one roadmap: every tree edge and every kept link is an edge of one graph, and the cheapest
//! route between two roots over it may run through other landmarks' trees (their branches, not their
//! roots). A pair's direct connection (its own two trees and one link) is one route of that graph, so the
//! roadmap route never costs more; on a map of rooms, where a tree rarely grows through more than one door
//! in a short budget, two neighbours' trees often meet only by way of a third tree near the door between
//! them.
//!
//! [`MultiTree::refresh_roadmap`] runs one Dijkstra search per landmark root over that graph (side by side
//! on rayon's pool; a search stops once it settled a given number of other roots: a tour uses near
//! pairs, and far ones are priced through near ones by the task layer's closure) and keeps, for each pair
//! whose roadmap route is cheaper than its direct connection, that route's points and search cost. Pair
//! paths then start from the cheaper of the two ([`MultiTree::search_path`], the post-processing of
//! [`MultiTree::best_paths_of`]). The pair's own search cost ([`MultiTree::pair_cost`], the improvement
//! stream of the anytime loop, the connectivity) stays the direct one. A kept route is a fixed polyline:
//! it stays valid and keeps its cost while the space does not change, and [`MultiTree::space_changed`]
//! drops every route.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

use rayon::prelude::*;
use tpp_geom::{Point, Real, Termination};

use super::report::SearchPath;
use super::MultiTree;
use crate::tree::VertexId;

/// Pops between two looks at the deadline in one search.
const CLOCK_EVERY: u32 = 4096;

/// The forest as a graph in compressed adjacency form: node `offsets[t] + v` is vertex `v` of tree `t`.
struct Graph {
    offsets: Vec<u32>,
    points: Vec<Point>,
    starts: Vec<u32>,
    edges: Vec<(u32, Real)>,
}

impl Graph {
    /// The graph of `planner`'s attached, valid vertices, tree edges and finite links.
    fn of(planner: &MultiTree) -> Self {
        let mut offsets = Vec::with_capacity(planner.trees.len() + 1);
        let mut total = 0u32;
        for t in &planner.trees {
            offsets.push(total);
            total += t.tree.len() as u32;
        }
        offsets.push(total);
        let mut points = Vec::with_capacity(total as usize);
        let mut pairs: Vec<(u32, u32, Real)> = Vec::with_capacity(total as usize + planner.link_count());
        for (t, g) in planner.trees.iter().enumerate() {
            let tree = &g.tree;
            for v in tree.ids() {
                points.push(tree.point(v));
                let usable = tree.is_valid(v) && tree.is_attached(v);
                if let (true, Some(p)) = (usable, tree.parent(v)) {
                    let base = offsets[t];
                    pairs.push((base + v.0, base + p.0, tree.edge_cost(v)));
                }
            }
        }
        for pair in &planner.pairs {
            let (lo, hi) = (&planner.trees[pair.lo].tree, &planner.trees[pair.hi].tree);
            for l in &pair.links {
                let usable = |t: &crate::Tree, v: VertexId| t.contains(v) && t.is_valid(v) && t.is_attached(v);
                if l.cost.is_finite() && usable(lo, l.u) && usable(hi, l.v) {
                    pairs.push((offsets[pair.lo] + l.u.0, offsets[pair.hi] + l.v.0, l.cost));
                }
            }
        }
        let mut degree = vec![0u32; total as usize + 1];
        for &(a, b, _) in &pairs {
            degree[a as usize] += 1;
            degree[b as usize] += 1;
        }
        let mut starts = Vec::with_capacity(total as usize + 1);
        let mut sum = 0u32;
        for d in &degree[..total as usize] {
            starts.push(sum);
            sum += d;
        }
        starts.push(sum);
        let mut fill = starts.clone();
        let mut edges = vec![(0u32, 0.0); sum as usize];
        for &(a, b, c) in &pairs {
            edges[fill[a as usize] as usize] = (b, c);
            fill[a as usize] += 1;
            edges[fill[b as usize] as usize] = (a, c);
            fill[b as usize] += 1;
        }
        Self {
            offsets,
            points,
            starts,
            edges,
        }
    }

    fn root(&self, tree: usize) -> u32 {
        self.offsets[tree] + VertexId::ROOT.0
    }

    /// Cheapest routes from root `source` to the `nearest` other roots it settles first, as (target tree,
    /// route); `None` when the deadline passed first.
    fn routes_from(
        &self,
        source: usize,
        nearest: usize,
        deadline: Option<Instant>,
    ) -> Option<Vec<(usize, SearchPath)>> {
        let trees = self.offsets.len() - 1;
        let n = self.points.len();
        let mut dist = vec![Real::INFINITY; n];
        let mut pred = vec![u32::MAX; n];
        let mut settled = Vec::new();
        let wanted = nearest.min(trees - 1);
        let mut heap = BinaryHeap::new();
        let start = self.root(source);
        dist[start as usize] = 0.0;
        heap.push(Entry(0.0, start));
        let mut pops = 0u32;
        while let Some(Entry(d, a)) = heap.pop() {
            if d > dist[a as usize] {
                continue;
            }
            if pops % CLOCK_EVERY == 0 && Termination::is_past(deadline) {
                return None;
            }
            pops += 1;
            if a != start {
                if let Some(t) = self.root_of(a) {
                    settled.push(t);
                    if settled.len() >= wanted {
                        break;
                    }
                }
            }
            for &(b, c) in &self.edges[self.starts[a as usize] as usize..self.starts[a as usize + 1] as usize] {
                let nd = d + c;
                if nd < dist[b as usize] {
                    dist[b as usize] = nd;
                    pred[b as usize] = a;
                    heap.push(Entry(nd, b));
                }
            }
        }
        let routes = settled
            .into_iter()
            .map(|t| {
                let end = self.root(t);
                let points = self.walk_back(&pred, start, end);
                (
                    t,
                    SearchPath {
                        points,
                        cost: dist[end as usize],
                    },
                )
            })
            .collect();
        Some(routes)
    }

    /// The tree whose root node `a` is, if it is one.
    fn root_of(&self, a: u32) -> Option<usize> {
        let t = self.offsets.partition_point(|&o| o <= a) - 1;
        (a == self.root(t)).then_some(t)
    }

    /// The points of the route to `end`, from `start`.
    fn walk_back(&self, pred: &[u32], start: u32, end: u32) -> Vec<Point> {
        let mut points = vec![self.points[end as usize]];
        let mut at = end;
        while at != start {
            at = pred[at as usize];
            points.push(self.points[at as usize]);
        }
        points.reverse();
        points
    }
}

/// A heap entry: (distance, node), smallest distance first, ties by node.
#[derive(Clone, Copy, PartialEq)]
struct Entry(Real, u32);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl MultiTree {
    /// Searches the forest as one roadmap (see the module docs) from every root until it settled the
    /// `nearest` other roots (`usize::MAX`: all), and keeps, for every pair whose cheapest route found is
    /// cheaper than its direct connection by more than the post-processing gain
    /// ([`crate::PathConfig::reoptimize_gain`]) and than the route it kept before, that route. A search
    /// the `deadline` cut short adds nothing. Returns how many pairs now have a roadmap route cheaper than
    /// their direct connection. The same forest gives the same routes on any number of threads.
    pub fn refresh_roadmap(&mut self, nearest: usize, deadline: Option<Instant>) -> usize {
        self.refresh();
        let graph = Graph::of(self);
        let trees = self.trees.len();
        let found: Vec<Option<Vec<(usize, SearchPath)>>> = (0..trees)
            .into_par_iter()
            .map(|s| graph.routes_from(s, nearest, deadline))
            .collect();
        let gain = self.config.path.reoptimize_gain;
        for (s, routes) in found.into_iter().enumerate() {
            for (t, mut route) in routes.into_iter().flatten() {
                let pair = &mut self.pairs[super::pairs::slot(s.min(t), s.max(t))];
                let kept = pair.via.as_ref().map_or(Real::INFINITY, |r| r.cost);
                if route.cost < pair.best * (1.0 - gain) && route.cost < kept {
                    if s > t {
                        route.points.reverse();
                    }
                    pair.via = Some(route);
                }
            }
        }
        self.pairs.iter().filter(|p| p.via_cheaper()).count()
    }
}

#[cfg(test)]
mod tests;
