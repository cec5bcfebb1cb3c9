//! Branch and bound: proven optimal orders beyond the reach of Held-Karp's table (up to about 25 task
//! landmarks within a second).
//!
//! The search extends the route from the start one node at a time, depth first, cheapest move first, and
//! prunes a partial route `start .. k` (cost `g`, unvisited set `U`) when `g + bound(k, U) >= best`, where
//! `best` starts at the heuristic's cost. Two bounds on the cheapest completion `k -> U -> end`:
//!
//! - **Symmetric costs** (every problem `plan` makes): the Held-Karp Lagrangian bound for a Hamiltonian path
//!   with fixed ends (Held and Karp 1970, 1971). For node penalties `pi`, the minimum spanning tree of
//!   `{k} + U + {end}` under `c(a, b) + pi(a) + pi(b)`, minus `sum pi(v) t(v)` (`t` = 1 at the two ends, 2
//!   elsewhere), is a lower bound, since every Hamiltonian path is such a tree. Subgradient ascent on `pi`
//!   (long at the root, a few steps from the root's penalties at every node) tightens it; when the tree is
//!   itself a path with the right ends, it is the optimal completion and becomes a candidate route. A goal that
//!   is absent (the instance's dummy end, reached from everywhere at cost 0) needs no special case: it is just
//!   the path's fixed end.
//! - **Asymmetric costs**: the Lagrangian 1-arborescence bound (see the `arbor` module): minimum arborescences
//!   rooted at `k` under out-degree penalties, with the same subgradient ascent (long at the root, a few steps
//!   per node), and the assignment bound (Hungarian method, O(s^3): every node of `{k} + U` gets a successor in
//!   `U + {end}` and every node there a predecessor) where the arborescence bound alone does not prune.
//!
//! A cache of the cheapest `g` seen for each `(U, k)` (bounded in size) prunes partial routes that another
//! order of the same nodes already beat (Held-Karp's dominance). Budget checks every 256 nodes.
//!
//! A route is returned as optimal when the search ends; pruning allows a relative slack of `1e-9` for rounding.

use std::collections::HashMap;

use crate::budget::Budget;
use crate::exact::{ExactError, Route};
use crate::prepared::PathInstance;

mod arbor;
mod assign;
mod lagrange;

/// The most interior nodes the search takes (the visited set is a `u32` bit mask).
pub const MAX_INTERIOR: usize = 31;

/// Entries of the dominance cache at most (about 40 bytes each).
const CACHE_LIMIT: usize = 1 << 21;

/// Relative slack of pruning.
const REL_TOL: f64 = 1e-9;

/// True when `d(i, j) == d(j, i)` for every pair of interior nodes: the moves out of the start and into the end
/// are used in one direction only, so they need not match.
pub fn is_symmetric(inst: &PathInstance) -> bool {
    let m = inst.interior();
    (1..=m).all(|i| (i + 1..=m).all(|j| inst.cost(i, j) == inst.cost(j, i)))
}

/// The proven cheapest route of `inst`, starting from the incumbent `upper` (a route found by a heuristic,
/// or `None`); `Ok(None)` when no route is finite.
///
/// # Errors
/// [`ExactError::TooLarge`] beyond [`MAX_INTERIOR`] interior nodes, [`ExactError::OutOfTime`] when `budget`
/// runs out first.
///
/// # Example
/// ```
/// use tpp_task::bnb::branch_and_bound;
/// use tpp_task::{Budget, PathInstance};
/// let d = [[0.0, 9.0, 1.0, 9.0], [9.0, 0.0, 9.0, 1.0], [9.0, 1.0, 0.0, 9.0], [9.0; 4]];
/// let inst = PathInstance::new(2, |i, j| d[i][j]);
/// let route = branch_and_bound(&inst, None, &Budget::unlimited()).unwrap().unwrap();
/// assert_eq!(route.interior, vec![2, 1]);
/// assert_eq!(route.cost, 3.0);
/// ```
pub fn branch_and_bound(
    inst: &PathInstance,
    upper: Option<&Route>,
    budget: &Budget,
) -> Result<Option<Route>, ExactError> {
    let m = inst.interior();
    if m > MAX_INTERIOR {
        return Err(ExactError::TooLarge {
            interior: m,
            bytes: u64::MAX,
            limit: u64::MAX,
        });
    }
    let mut search = Search::new(inst, upper, budget);
    let mut route = vec![0u32];
    search.visit(0, 0, 0.0, &mut route)?;
    Ok(search.best.map(|interior| {
        let mut full = vec![0];
        full.extend_from_slice(&interior);
        full.push(m as u32 + 1);
        Route {
            cost: inst.route_cost(&full),
            interior,
        }
    }))
}

/// The bound at the root (the full problem): a lower bound on the optimum, for tests and benchmarks.
pub fn root_bound(inst: &PathInstance) -> f64 {
    let budget = Budget::unlimited();
    let search = Search::new(inst, None, &budget);
    search.bound(0, search.full, f64::INFINITY).0
}

struct Search<'a> {
    inst: &'a PathInstance,
    m: usize,
    full: u32,
    symmetric: bool,
    /// Root penalties of the Lagrangian bound (symmetric case).
    pi: Vec<f64>,
    best_cost: f64,
    best: Option<Vec<u32>>,
    cache: HashMap<u64, f64>,
    budget: &'a Budget,
    nodes: u64,
    /// Children of each node, cheapest move first.
    order: Vec<Vec<u32>>,
}

impl<'a> Search<'a> {
    fn new(inst: &'a PathInstance, upper: Option<&Route>, budget: &'a Budget) -> Self {
        let m = inst.interior();
        let n = m + 2;
        let order = (0..n)
            .map(|k| {
                let mut c: Vec<u32> = (1..=m as u32).filter(|&j| j as usize != k).collect();
                c.sort_by(|&a, &b| {
                    inst.cost(k, a as usize)
                        .total_cmp(&inst.cost(k, b as usize))
                        .then(a.cmp(&b))
                });
                c
            })
            .collect();
        let mut s = Self {
            inst,
            m,
            full: if m == 0 { 0 } else { u32::MAX >> (32 - m) },
            symmetric: is_symmetric(inst),
            pi: vec![0.0; n],
            best_cost: f64::INFINITY,
            best: None,
            cache: HashMap::new(),
            budget,
            nodes: 0,
            order,
        };
        if let Some(r) = upper.filter(|r| r.cost.is_finite() && r.interior.len() == m) {
            s.best_cost = r.cost;
            s.best = Some(r.interior.clone());
        }
        if m >= 2 {
            let nodes: Vec<usize> = (0..n).collect();
            let mut pi = vec![0.0; n];
            if s.symmetric {
                lagrange::ascent(inst, &nodes, &mut pi, s.best_cost, 30 * n + 100);
            } else {
                arbor::ascent_with_path(inst, &nodes, &mut pi, s.best_cost, 30 * n + 100);
            }
            s.pi = pi;
        }
        s
    }

    fn tol(&self) -> f64 {
        if self.best_cost.is_finite() {
            REL_TOL * self.best_cost.abs().max(1.0)
        } else {
            0.0
        }
    }

    fn offer(&mut self, cost: f64, interior: &[u32]) {
        if cost < self.best_cost {
            self.best_cost = cost;
            self.best = Some(interior.to_vec());
        }
    }

    /// A lower bound on completing from `k` through the interior nodes in `left` to the end, and a completion
    /// that attains it when the bound found one. `room` is how much the completion may cost and still help.
    fn bound(&self, k: usize, left: u32, room: f64) -> (f64, Option<Vec<u32>>) {
        let mut nodes = vec![k];
        nodes.extend((1..=self.m).filter(|&j| left & (1 << (j - 1)) != 0));
        nodes.push(self.m + 1);
        let mut pi = self.pi.clone();
        if self.symmetric {
            return lagrange::ascent_with_path(self.inst, &nodes, &mut pi, room, 12);
        }
        let (lb, path) = arbor::ascent_with_path(self.inst, &nodes, &mut pi, room, 12);
        if path.is_some() || lb >= room {
            return (lb, path);
        }
        (lb.max(assign::assignment_bound(self.inst, &nodes)), None)
    }

    fn visit(&mut self, k: usize, visited: u32, g: f64, route: &mut Vec<u32>) -> Result<(), ExactError> {
        self.nodes += 1;
        if self.nodes % 256 == 0 && self.budget.is_exhausted() {
            return Err(ExactError::OutOfTime);
        }
        let end = self.m + 1;
        if visited == self.full {
            let total = g + self.inst.cost(k, end);
            if total.is_finite() {
                self.offer(total, &route[1..]);
            }
            return Ok(());
        }
        let key = u64::from(visited) | (k as u64) << 32;
        match self.cache.get(&key) {
            Some(&seen) if g >= seen => return Ok(()),
            _ if self.cache.len() < CACHE_LIMIT || self.cache.contains_key(&key) => {
                self.cache.insert(key, g);
            }
            _ => {}
        }
        let left = self.full & !visited;
        let room = self.best_cost - g;
        let (lb, path) = self.bound(k, left, room);
        if let Some(rest) = path {
            // The bound is attained by a completion: no other completion is cheaper.
            let mut whole = route[1..].to_vec();
            whole.extend_from_slice(&rest);
            let mut full_route = vec![0];
            full_route.extend_from_slice(&whole);
            full_route.push(end as u32);
            let cost = self.inst.route_cost(&full_route);
            self.offer(cost, &whole);
            return Ok(());
        }
        if g + lb >= self.best_cost - self.tol() || lb.is_nan() {
            return Ok(());
        }
        for idx in 0..self.order[k].len() {
            let j = self.order[k][idx];
            let bit = 1u32 << (j - 1);
            if visited & bit != 0 {
                continue;
            }
            let step = self.inst.cost(k, j as usize);
            if !step.is_finite() || g + step >= self.best_cost - self.tol() {
                continue;
            }
            route.push(j);
            let r = self.visit(j as usize, visited | bit, g + step, route);
            route.pop();
            r?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
