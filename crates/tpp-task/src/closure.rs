//! The shortest-path closure of a task problem's move graph, so that a planned move may pass other landmarks,
//! and the expansion of a closed move back into the direct moves it stands for.
//!
//! All pairs shortest paths come from Floyd-Warshall on a dense row-major matrix, O(n^3) time and O(n^2)
//! memory over the problem's nodes (landmarks plus the temporary landmark), in cache-sized tiles, with a
//! branch-free inner loop `min(d[i][j], d[i][k] + d[k][j])` that the compiler vectorises (petgraph's version,
//! with a hash map per entry, took 8.8 s at n = 1,000). No predecessor table is kept: a closed move is
//! expanded hop by hop, each hop the direct move `i -> k` that minimises `c(i, k) + dist(k, j)` (O(n) per
//! hop). Where the direct move is already a shortest path it is kept (ties favour the direct move).
//!
//! The O(n^3) step answers to a [`Budget`]: Floyd-Warshall checks it between its `n / 64` phases (about 1/16 of
//! the work each at n = 1,000). An interrupted closure keeps costs that are realisable upper bounds (paths
//! through the nodes processed so far), and every row that still misses a reachable node is finished by an
//! exact O(n^2) Dijkstra, so no reachable pair is left infinite. Reachability itself is always exact: bit-set
//! Warshall, O(n^3 / 64), independent of the budget.

mod floyd;

use crate::budget::Budget;
use crate::ids::Node;
use crate::problem::TaskProblem;
use floyd::{dijkstra_row, floyd_warshall, reachability};

/// Shortest-path costs between every pair of nodes, and the direct costs to expand them.
#[derive(Debug, Clone, PartialEq)]
pub struct Closure {
    n: usize,
    dist: Vec<f64>,
    /// The direct move costs (infinite where there is none, 0 on the diagonal).
    direct: Vec<f64>,
    /// Reachability bit rows, `words` words each.
    reach: Vec<u64>,
    words: usize,
    /// True when every cost is a shortest-path cost (Floyd-Warshall ran to the end).
    complete: bool,
}

impl Closure {
    /// The closure of a problem's move graph (landmarks and the temporary landmark).
    ///
    /// # Example
    /// ```
    /// use tpp_task::{Closure, CostMatrix, Node, TaskProblem};
    /// let inf = f64::INFINITY;
    /// let costs = CostMatrix::from_rows(vec![vec![0.0, 1.0, inf], vec![1.0, 0.0, 1.0], vec![inf, 1.0, 0.0]]).unwrap();
    /// let problem = TaskProblem::new(vec!["a".into(), "b".into(), "c".into()], costs, "a").unwrap();
    /// let closure = Closure::new(&problem);
    /// assert_eq!(closure.cost(Node(0), Node(2)), 2.0);
    /// assert_eq!(closure.expand(Node(0), Node(2)), Some(vec![Node(0), Node(1), Node(2)]));
    /// ```
    pub fn new(problem: &TaskProblem) -> Self {
        Self::within(problem, &Budget::unlimited())
    }

    /// [`Self::new`] with Floyd-Warshall stopped when `budget` runs out (see the module documentation).
    pub fn within(problem: &TaskProblem, budget: &Budget) -> Self {
        let n = problem.node_count();
        Self::from_fn_within(n, |i, j| problem.cost(Node::from_index(i), Node::from_index(j)), budget)
    }

    /// The closure of the directed graph on `n` nodes whose edge `i -> j` costs `cost(i, j)` (no edge where the
    /// cost is infinite; the diagonal is ignored). Costs must be `>= 0` and not NaN.
    pub fn from_fn(n: usize, cost: impl Fn(usize, usize) -> f64) -> Self {
        Self::from_fn_within(n, cost, &Budget::unlimited())
    }

    /// [`Self::from_fn`] with Floyd-Warshall stopped when `budget` runs out: then the costs are upper bounds
    /// that [`Self::expand`] still realises, and [`Self::is_complete`] is false.
    pub fn from_fn_within(n: usize, cost: impl Fn(usize, usize) -> f64, budget: &Budget) -> Self {
        let mut direct = vec![f64::INFINITY; n * n];
        for i in 0..n {
            for j in 0..n {
                direct[i * n + j] = if i == j { 0.0 } else { cost(i, j) };
            }
        }
        let (reach, words) = reachability(&direct, n);
        let mut dist = direct.clone();
        let complete = floyd_warshall(&mut dist, n, budget);
        let mut closure = Self {
            n,
            dist,
            direct,
            reach,
            words,
            complete,
        };
        if !complete {
            closure.fill_gaps();
        }
        closure
    }

    /// Exact Dijkstra rows for every row of an interrupted closure that misses a reachable node.
    fn fill_gaps(&mut self) {
        let n = self.n;
        for i in 0..n {
            let gap = (0..n).any(|j| self.dist[i * n + j].is_infinite() && self.reach_bit(i, j));
            if gap {
                let (row, _) = dijkstra_row(&self.direct, n, i);
                self.dist[i * n..(i + 1) * n].copy_from_slice(&row);
            }
        }
    }

    fn reach_bit(&self, i: usize, j: usize) -> bool {
        self.reach[i * self.words + j / 64] >> (j % 64) & 1 == 1
    }

    /// True when every cost is a shortest-path cost; false when the budget stopped Floyd-Warshall early (the
    /// costs are then realisable upper bounds, and reachability is still exact).
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for the closure of no nodes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The cheapest cost of getting from `from` to `to` through any nodes; `f64::INFINITY` when nothing
    /// connects them or a node is outside the closure.
    pub fn cost(&self, from: Node, to: Node) -> f64 {
        let (i, j) = (from.index(), to.index());
        if i < self.n && j < self.n {
            self.dist[i * self.n + j]
        } else {
            f64::INFINITY
        }
    }

    /// True when `to` can be reached from `from`.
    pub fn reaches(&self, from: Node, to: Node) -> bool {
        let (i, j) = (from.index(), to.index());
        i < self.n && j < self.n && self.reach_bit(i, j)
    }

    /// The direct moves behind the closed move `from -> to`: the nodes visited, from `from` to `to` inclusive
    /// (just `[from]` when they are equal); `None` when nothing connects them.
    pub fn expand(&self, from: Node, to: Node) -> Option<Vec<Node>> {
        let (i, j) = (from.index(), to.index());
        if i >= self.n || j >= self.n || !self.dist[i * self.n + j].is_finite() {
            return None;
        }
        let greedy = self.greedy_path(i, j);
        let want = self.dist[i * self.n + j];
        let walked = |p: &[usize]| -> f64 { p.windows(2).map(|w| self.direct[w[0] * self.n + w[1]]).sum() };
        let path = match greedy {
            Some(p) if walked(&p) <= want + 1e-9 * want.max(1.0) => p,
            // Zero-cost cycles can lead the greedy walk astray; Dijkstra is exact.
            _ => self.dijkstra_path(i, j)?,
        };
        Some(path.into_iter().map(Node::from_index).collect())
    }

    /// Hop by hop along [`Self::next_hop`], never revisiting a node.
    fn greedy_path(&self, mut i: usize, j: usize) -> Option<Vec<usize>> {
        let mut path = vec![i];
        let mut seen = vec![false; self.n];
        seen[i] = true;
        while i != j {
            let next = self.next_hop(i, j, &seen)?;
            seen[next] = true;
            path.push(next);
            i = next;
        }
        Some(path)
    }

    /// The first direct move of a shortest path `i -> j` among nodes not yet `seen`: `j` itself when the direct
    /// move is as cheap as any, else the `k` minimising `c(i, k) + dist(k, j)`, then `dist(k, j)` (progress),
    /// then the index.
    fn next_hop(&self, i: usize, j: usize, seen: &[bool]) -> Option<usize> {
        let n = self.n;
        let direct = self.direct[i * n + j];
        if direct.is_finite() && direct <= self.dist[i * n + j] {
            return Some(j);
        }
        let mut best: Option<(f64, f64, usize)> = None;
        for k in (0..n).filter(|&k| !seen[k]) {
            let rest = self.dist[k * n + j];
            let c = self.direct[i * n + k] + rest;
            if c.is_finite() && best.is_none_or(|(b, r, _)| c < b || (c == b && rest < r)) {
                best = Some((c, rest, k));
            }
        }
        best.map(|(_, _, k)| k)
    }

    /// A shortest path `i -> j` over direct moves by dense Dijkstra, O(n^2).
    fn dijkstra_path(&self, i: usize, j: usize) -> Option<Vec<usize>> {
        let (dist, prev) = dijkstra_row(&self.direct, self.n, i);
        if !dist[j].is_finite() {
            return None;
        }
        let mut path = vec![j];
        while let Some(&last) = path.last().filter(|&&x| x != i) {
            path.push(prev[last]);
        }
        path.reverse();
        Some(path)
    }

    /// Expands a sequence of closed moves (`stops[0] -> stops[1] -> ...`) into direct moves, appending to
    /// `order` without repeating each joint; `None` when some consecutive pair is not connected.
    pub fn expand_route(&self, stops: &[Node]) -> Option<Vec<Node>> {
        let mut order = Vec::with_capacity(stops.len());
        if let Some(&first) = stops.first() {
            order.push(first);
        }
        for pair in stops.windows(2) {
            let leg = self.expand(pair[0], pair[1])?;
            order.extend_from_slice(&leg[1..]);
        }
        Some(order)
    }
}

#[cfg(test)]
mod tests;
