//! [`Rrtx::validate`]: the invariant checker of the side tables, after parry's `assert_well_formed`.
//!
//! It checks, after a complete operation (`ALGORITHMS.md` section 9):
//! - the tree itself ([`Tree::validate`]: I1-I4, I6, I10's edge validity and stored costs);
//! - alignment: the side tables cover exactly the tree's vertices;
//! - I10: every valid vertex is free, every invalid one is not, and the invalid list matches the tree;
//! - I12: the neighbour lists are symmetric and free of duplicates, every parent edge is in the graph with
//!   the tree's cost, and every known cached cost equals the space's `motion_cost` (`+inf` iff blocked);
//! - I13: the queue's entries match its flags, and no vertex outside the queue carries a flag;
//! - I7/I8: with an empty queue, `g = lmc` everywhere (every vertex whose cost moved was popped and
//!   committed), and with `epsilon = 0` Bellman's equation over the graph: no neighbour offers a cheaper path
//!   than the tree's (`cost(v) <= cost(u) + d(u, v)` within tolerance). With vertices still queued (an early
//!   stop, [`Rrtx::reduce_toward`]), I7 only: a vertex outside the queue has `g - lmc <= epsilon`, or its
//!   cost fell below `g` with a queued ancestor (the fall reaches it when that ancestor is popped).
//!
//! It evaluates every edge of the graph in the space: meant for tests, `O(E)` motion costs.

use tpp_geom::{CostSpace, Real};
use tpp_trrt::{Tree, TreeDefect, VertexId};

use super::Rrtx;
use crate::defaults::COST_TOLERANCE;
use crate::graph::{is_known, is_stale, stale_bound};

/// A broken invariant found by [`Rrtx::validate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RrtxDefect {
    /// The tree itself is malformed.
    #[error("the tree is malformed: {0}")]
    Tree(#[from] TreeDefect),
    /// The side tables do not cover the tree's vertices.
    #[error("the side tables cover {state} vertices but the tree has {tree}")]
    OutOfSync {
        /// Vertices in the tree.
        tree: usize,
        /// Vertices in the side tables.
        state: usize,
    },
    /// A vertex's validity disagrees with the space or with the invalid list.
    #[error("vertex {vertex}: {why}")]
    Validity {
        /// The vertex.
        vertex: VertexId,
        /// What is wrong.
        why: String,
    },
    /// The neighbour graph is malformed or a cached cost is wrong.
    #[error("neighbour graph at vertex {vertex}: {why}")]
    Graph {
        /// The vertex whose list is wrong.
        vertex: VertexId,
        /// What is wrong.
        why: String,
    },
    /// The queue is not empty or inconsistent with its flags.
    #[error("queue: {0}")]
    Queue(String),
    /// `g` and the tree's cost differ after a complete operation.
    #[error("vertex {vertex}: g = {g} but the tree's cost is {lmc}")]
    Inconsistent {
        /// The vertex.
        vertex: VertexId,
        /// Its `g`.
        g: Real,
        /// Its tree cost (`lmc`).
        lmc: Real,
    },
    /// A neighbour offers a cheaper path than the tree's (Bellman's equation fails).
    #[error("vertex {vertex} costs {cost} but its neighbour {via} offers {better}")]
    NotOptimal {
        /// The vertex.
        vertex: VertexId,
        /// Its tree cost.
        cost: Real,
        /// The neighbour.
        via: VertexId,
        /// `cost(via) + d(via, vertex)`.
        better: Real,
    },
}

/// True when `a` and `b` agree within the relative tolerance (both infinite counts as equal).
pub(crate) fn agree(a: Real, b: Real) -> bool {
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    (a - b).abs() <= COST_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

impl Rrtx {
    /// Checks every invariant of the module docs against `tree` and `space`; `Ok` or the first defect.
    pub fn validate(&self, tree: &Tree, space: &impl CostSpace) -> Result<(), RrtxDefect> {
        tree.validate(space)?;
        let n = tree.len();
        if n != self.g.len() || n != self.graph.len() {
            return Err(RrtxDefect::OutOfSync {
                tree: n,
                state: self.g.len(),
            });
        }
        self.check_validity(tree, space)?;
        self.check_graph(tree, space)?;
        self.queue.validate().map_err(RrtxDefect::Queue)?;
        if let Some(i) = (0..self.flags.len()).find(|&i| self.flags[i] != 0 && !self.queue.contains(i as u32)) {
            return Err(RrtxDefect::Queue(format!(
                "vertex {i} still carries flags {}",
                self.flags[i]
            )));
        }
        self.check_costs(tree, space)
    }

    fn check_validity(&self, tree: &Tree, space: &impl CostSpace) -> Result<(), RrtxDefect> {
        let mut listed = vec![false; tree.len()];
        for &w in &self.invalid {
            if !tree.contains(w) || tree.is_valid(w) || std::mem::replace(&mut listed[w.index()], true) {
                return Err(RrtxDefect::Validity {
                    vertex: w,
                    why: "listed as invalid but the tree disagrees".into(),
                });
            }
        }
        for v in tree.ids() {
            let p = tree.point(v);
            let free = space.segment_valid(p, p);
            if !tree.is_valid(v) && !listed[v.index()] {
                return Err(RrtxDefect::Validity {
                    vertex: v,
                    why: "invalid but not in the invalid list".into(),
                });
            }
            if v != VertexId::ROOT && tree.is_valid(v) && !free {
                let why = format!("valid (cost {}) but inside an obstacle", tree.cost(v));
                return Err(RrtxDefect::Validity { vertex: v, why });
            }
            if !tree.is_valid(v) && free {
                return Err(RrtxDefect::Validity {
                    vertex: v,
                    why: "invalid but free in the space".into(),
                });
            }
        }
        Ok(())
    }

    fn check_graph(&self, tree: &Tree, space: &impl CostSpace) -> Result<(), RrtxDefect> {
        let edges = self.graph.edges();
        let mut ids = Vec::new();
        for v in tree.ids() {
            let bad = |why: String| RrtxDefect::Graph { vertex: v, why };
            ids.clear();
            for n in self.graph.neighbours(v.0) {
                let Some(e) = edges.get(n.edge as usize) else {
                    return Err(bad(format!("edge {} does not exist", n.edge)));
                };
                if (e.a, e.b) != (v.0.min(n.vertex), v.0.max(n.vertex)) {
                    return Err(bad(format!(
                        "edge {} joins {} and {}, not {v} and {}",
                        n.edge, e.a, e.b, n.vertex
                    )));
                }
                if !self
                    .graph
                    .neighbours(n.vertex)
                    .any(|m| m.vertex == v.0 && m.edge == n.edge)
                {
                    return Err(bad(format!("{} does not list {v} back", n.vertex)));
                }
                ids.push(n.vertex);
            }
            ids.sort_unstable();
            if ids.windows(2).any(|w| w[0] == w[1]) {
                return Err(bad("a neighbour is listed twice".into()));
            }
            if let Some(p) = tree.parent(v) {
                let Some(e) = self.graph.find_edge(v.0, p.0) else {
                    return Err(bad(format!("the parent edge to {p} is not in the graph")));
                };
                let (c, stamp) = self.graph.stored(e);
                let c = self.graph.resolve(c, stamp, tree.point(v), tree.point(p));
                if !agree(c, tree.edge_cost(v)) {
                    return Err(bad(format!(
                        "parent edge cached at {c}, the tree says {}",
                        tree.edge_cost(v)
                    )));
                }
            }
        }
        for (k, e) in edges.iter().enumerate() {
            let ends = (tree.point(VertexId(e.a)), tree.point(VertexId(e.b)));
            if !self.graph.entries_agree(k as u32, ends) {
                return Err(RrtxDefect::Graph {
                    vertex: VertexId(e.a),
                    why: format!("the two entries of edge {k} disagree"),
                });
            }
            let (a, b) = (tree.point(VertexId(e.a)), tree.point(VertexId(e.b)));
            let actual = space.motion_cost(a, b);
            let (stored, stamp) = self.graph.stored(k as u32);
            let cost = self.graph.resolve(stored, stamp, a, b);
            let ok = if is_known(cost) {
                agree(cost, actual)
            } else if is_stale(cost) {
                // Valid, and the bound is one: never above the actual cost.
                space.segment_valid(a, b) && stale_bound(cost) <= actual
            } else {
                true
            };
            if !ok {
                let why = format!("edge to {} cached at {cost}, the space gives {actual}", e.b);
                return Err(RrtxDefect::Graph {
                    vertex: VertexId(e.a),
                    why,
                });
            }
        }
        Ok(())
    }

    /// I7 with vertices still queued; see the module docs.
    fn check_partial(&self, tree: &Tree) -> Result<(), RrtxDefect> {
        let eps = self.config.epsilon;
        for v in tree.ids().filter(|&v| tree.is_valid(v) && !self.queue.contains(v.0)) {
            let (g, lmc) = (self.g[v.index()], tree.cost(v));
            if g - lmc <= eps || agree(g, lmc) {
                continue;
            }
            let mut a = tree.parent(v);
            while let Some(p) = a {
                if self.queue.contains(p.0) {
                    break;
                }
                a = tree.parent(p);
            }
            if a.is_none() {
                return Err(RrtxDefect::Inconsistent { vertex: v, g, lmc });
            }
        }
        Ok(())
    }

    fn check_costs(&self, tree: &Tree, space: &impl CostSpace) -> Result<(), RrtxDefect> {
        if self.queue.len() != 0 {
            return self.check_partial(tree);
        }
        let eps = self.config.epsilon;
        for v in tree.ids() {
            let (g, lmc) = (self.g[v.index()], tree.cost(v));
            if tree.is_valid(v) && !agree(g, lmc) {
                return Err(RrtxDefect::Inconsistent { vertex: v, g, lmc });
            }
        }
        if eps > 0.0 {
            return Ok(());
        }
        for v in tree.ids().filter(|&v| v != VertexId::ROOT && tree.is_valid(v)) {
            let cost = tree.cost(v);
            for n in self.graph.neighbours(v.0) {
                let u = VertexId(n.vertex);
                if !tree.is_valid(u) || !tree.cost(u).is_finite() {
                    continue;
                }
                let better = tree.cost(u) + space.motion_cost(tree.point(u), tree.point(v));
                if better < cost && !agree(better, cost) {
                    return Err(RrtxDefect::NotOptimal {
                        vertex: v,
                        cost,
                        via: u,
                        better,
                    });
                }
            }
        }
        Ok(())
    }
}
