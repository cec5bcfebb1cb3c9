//! The invariant checker of [`Tree`], after parry's `assert_well_formed`: tests call it after every change.
//!
//! Structure (`ALGORITHMS.md` section 9, I1-I4): the root has no parent and cost 0; every non-root vertex has
//! at most one parent, valid and distinct from itself; parent and children lists agree; no cycles; a vertex
//! without a parent has an infinite cost; invalid vertices have no edges; the index holds exactly the valid
//! vertices. Costs (I6): `cost(v) = cost(parent) + edge_cost(v)` within `1e-9 * max(1, |cost|)`, edge costs
//! positive. Geometry (I10), against a [`CostSpace`]: the root is free and every edge on an attached chain is
//! valid with its stored cost equal to the space's `motion_cost` within the same tolerance.

use tpp_geom::{CostSpace, Real};

use super::{Tree, VertexId, NONE};

/// Relative tolerance of the cost checks.
pub const COST_TOLERANCE: Real = 1e-9;

/// True when `a` and `b` agree within `COST_TOLERANCE * max(1, |a|)` (both infinite counts as equal).
pub(crate) fn costs_agree(a: Real, b: Real) -> bool {
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    (a - b).abs() <= COST_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// A broken invariant found by [`Tree::validate`] or [`Tree::validate_structure`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TreeDefect {
    /// The root has a parent, a non-zero cost, or is invalid.
    #[error("the root is malformed: {0}")]
    Root(String),
    /// A parent id outside the arena, the vertex itself, or an invalid vertex.
    #[error("vertex {vertex} has a bad parent {parent}")]
    BadParent {
        /// The child.
        vertex: VertexId,
        /// Its recorded parent.
        parent: u32,
    },
    /// Parent and children lists disagree.
    #[error("vertex {vertex} names {parent} as parent but is not in its children list exactly once")]
    NotAChild {
        /// The child.
        vertex: VertexId,
        /// Its recorded parent.
        parent: VertexId,
    },
    /// A children list holds a vertex whose parent is someone else, or runs on forever.
    #[error("the children list of {parent} is corrupt at {child}")]
    BadChildList {
        /// The vertex whose list is corrupt.
        parent: VertexId,
        /// The offending entry.
        child: u32,
    },
    /// Following parents from the vertex never ends.
    #[error("vertex {0} lies on a parent cycle")]
    Cycle(VertexId),
    /// The stored cost is not the parent's plus the edge's, or a parentless vertex has a finite cost.
    #[error("vertex {vertex}: cost {cost} but its parent chain gives {expected}")]
    Cost {
        /// The vertex.
        vertex: VertexId,
        /// Its stored cost-to-root.
        cost: Real,
        /// The cost its parent and edge imply.
        expected: Real,
    },
    /// An edge cost that is zero, negative or NaN.
    #[error("vertex {vertex}: edge cost {cost} must be > 0")]
    EdgeCost {
        /// The vertex.
        vertex: VertexId,
        /// Its stored edge cost.
        cost: Real,
    },
    /// An invalid vertex still has edges or an index entry, or a valid one is missing from the index.
    #[error("vertex {0}: validity flag, edges and index entry disagree")]
    Validity(VertexId),
    /// The index holds a different number of entries than there are valid vertices.
    #[error("the index holds {indexed} entries for {valid} valid vertices")]
    IndexSize {
        /// Entries in the index.
        indexed: usize,
        /// Valid vertices.
        valid: usize,
    },
    /// The root is not free in the space.
    #[error("the root is not free (clearance {0})")]
    RootNotFree(Real),
    /// An attached edge is invalid in the space, or its stored cost differs from the space's.
    #[error("edge to vertex {vertex}: stored cost {stored}, the space gives {actual}")]
    EdgeMismatch {
        /// The child end of the edge.
        vertex: VertexId,
        /// The stored edge cost.
        stored: Real,
        /// The space's `motion_cost` (`+inf` when invalid).
        actual: Real,
    },
}

impl Tree {
    /// Checks every structural and cost invariant (see the module docs); `Ok` or the first defect found.
    pub fn validate_structure(&self) -> Result<(), TreeDefect> {
        self.check_root()?;
        let mut with_parent = 0usize;
        for i in 1..self.points.len() {
            with_parent += usize::from(self.check_vertex(VertexId(i as u32))?);
        }
        self.check_child_lists(with_parent)?;
        self.check_acyclic()?;
        if self.index.len() != self.valid_count() {
            return Err(TreeDefect::IndexSize {
                indexed: self.index.len(),
                valid: self.valid_count(),
            });
        }
        Ok(())
    }

    /// I1: the root has no parent, cost 0, and is valid.
    fn check_root(&self) -> Result<(), TreeDefect> {
        if self.links[0].parent != NONE || self.costs[0] != 0.0 || !self.is_valid(VertexId::ROOT) {
            return Err(TreeDefect::Root(format!(
                "parent {}, cost {}",
                self.links[0].parent, self.costs[0]
            )));
        }
        Ok(())
    }

    /// The non-root vertex `v`: validity agrees with the index and its edges, a parentless vertex has an
    /// infinite cost, a parent is a valid other vertex, the edge cost is positive, the cost is the parent's plus
    /// the edge's (I6), and `v` is listed once among its parent's children (I3). True when `v` has a parent.
    fn check_vertex(&self, v: VertexId) -> Result<bool, TreeDefect> {
        let (n, i) = (self.points.len(), v.index());
        let (links, cost, edge_cost) = (self.links[i], self.costs[i], self.edge_costs[i]);
        let valid = self.is_valid(v);
        if valid != self.index.contains(v.0, self.points[i]) {
            return Err(TreeDefect::Validity(v));
        }
        if !valid && (links.parent != NONE || links.first_child != NONE || cost.is_finite()) {
            return Err(TreeDefect::Validity(v));
        }
        if links.parent == NONE {
            if cost.is_finite() {
                return Err(TreeDefect::Cost {
                    vertex: v,
                    cost,
                    expected: Real::INFINITY,
                });
            }
            return Ok(false);
        }
        let p = links.parent;
        if p as usize >= n || p as usize == i || !self.is_valid(VertexId(p)) {
            return Err(TreeDefect::BadParent { vertex: v, parent: p });
        }
        if edge_cost.is_nan() || edge_cost <= 0.0 {
            return Err(TreeDefect::EdgeCost {
                vertex: v,
                cost: edge_cost,
            });
        }
        let expected = self.costs[p as usize] + edge_cost;
        if !costs_agree(cost, expected) {
            return Err(TreeDefect::Cost {
                vertex: v,
                cost,
                expected,
            });
        }
        if self.children(VertexId(p)).take(n).filter(|&c| c == v).count() != 1 {
            return Err(TreeDefect::NotAChild {
                vertex: v,
                parent: VertexId(p),
            });
        }
        Ok(true)
    }

    /// I3 from the children's side: every listed child names the list's owner as parent, no list runs on
    /// forever, and the lists hold `with_parent` entries in all (one per vertex with a parent).
    fn check_child_lists(&self, with_parent: usize) -> Result<(), TreeDefect> {
        let n = self.points.len();
        let mut listed = 0usize;
        for i in 0..n {
            let mut c = self.links[i].first_child;
            let mut steps = 0;
            while c != NONE {
                if c as usize >= n || self.links[c as usize].parent != i as u32 || steps > n {
                    return Err(TreeDefect::BadChildList {
                        parent: VertexId(i as u32),
                        child: c,
                    });
                }
                listed += 1;
                steps += 1;
                c = self.links[c as usize].next_sibling;
            }
        }
        if listed != with_parent {
            return Err(TreeDefect::BadChildList {
                parent: VertexId::ROOT,
                child: NONE,
            });
        }
        Ok(())
    }

    /// Every parent chain ends within `len()` steps: colour vertices done once their chain is known to end.
    fn check_acyclic(&self) -> Result<(), TreeDefect> {
        let n = self.points.len();
        let mut done = vec![false; n];
        let mut chain = Vec::new();
        for start in 0..n {
            chain.clear();
            let mut a = start as u32;
            while a != NONE && !done[a as usize] {
                if chain.len() > n {
                    return Err(TreeDefect::Cycle(VertexId(start as u32)));
                }
                chain.push(a);
                a = self.links[a as usize].parent;
            }
            for &c in &chain {
                done[c as usize] = true;
            }
        }
        Ok(())
    }

    /// [`Tree::validate_structure`], then the geometry against `space`: the root is free, and every edge of an
    /// attached vertex is valid with its stored cost equal to `space.motion_cost` (see the module docs).
    pub fn validate(&self, space: &impl CostSpace) -> Result<(), TreeDefect> {
        self.validate_structure()?;
        let delta = space.clearance(self.points[0]);
        if delta.is_nan() || delta <= 0.0 {
            return Err(TreeDefect::RootNotFree(delta));
        }
        for i in 1..self.points.len() {
            let p = self.links[i].parent;
            if p == NONE || !self.costs[i].is_finite() {
                continue;
            }
            let actual = space.motion_cost(self.points[p as usize], self.points[i]);
            if !costs_agree(self.edge_costs[i], actual) {
                return Err(TreeDefect::EdgeMismatch {
                    vertex: VertexId(i as u32),
                    stored: self.edge_costs[i],
                    actual,
                });
            }
        }
        Ok(())
    }
}
