//! The shortest-path closure of a task problem's move graph, so that a planned move may pass other landmarks,
//! and the expansion of a closed move back into the direct moves it stands for.
//!
//! All pairs shortest paths come from Floyd-Warshall on a dense row-major matrix, O(n^3) time and O(n^2)
//! memory over the problem's nodes (landmarks plus the temporary landmark). The inner loop is a branch-free
//! `min(d[i][j], d[i][k] + d[k][j])` over whole rows, which the compiler vectorises (about 0.2 s at n = 1,000;
//! petgraph's version, with a hash map per entry, took 8.8 s). No predecessor table is kept: a closed move is
//! expanded hop by hop, each hop the direct move `i -> k` that minimises `c(i, k) + dist(k, j)` (O(n) per
//! hop). Where the direct move is already a shortest path it is kept (ties favour the direct move).

use crate::ids::Node;
use crate::problem::TaskProblem;

/// Shortest-path costs between every pair of nodes, and the direct costs to expand them.
#[derive(Debug, Clone, PartialEq)]
pub struct Closure {
    n: usize,
    dist: Vec<f64>,
    /// The direct move costs (infinite where there is none, 0 on the diagonal).
    direct: Vec<f64>,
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
        let n = problem.node_count();
        Self::from_fn(n, |i, j| problem.cost(Node::from_index(i), Node::from_index(j)))
    }

    /// The closure of the directed graph on `n` nodes whose edge `i -> j` costs `cost(i, j)` (no edge where the
    /// cost is infinite; the diagonal is ignored). Costs must be `>= 0` and not NaN.
    pub fn from_fn(n: usize, cost: impl Fn(usize, usize) -> f64) -> Self {
        let mut direct = vec![f64::INFINITY; n * n];
        for i in 0..n {
            for j in 0..n {
                direct[i * n + j] = if i == j { 0.0 } else { cost(i, j) };
            }
        }
        let mut dist = direct.clone();
        let mut row_k = vec![0.0; n];
        for k in 0..n {
            row_k.copy_from_slice(&dist[k * n..(k + 1) * n]);
            for row in dist.chunks_exact_mut(n.max(1)) {
                let dik = row[k];
                if dik.is_finite() {
                    relax(row, &row_k, dik);
                }
            }
        }
        Self { n, dist, direct }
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
        self.cost(from, to).is_finite()
    }

    /// The direct moves behind the closed move `from -> to`: the nodes visited, from `from` to `to` inclusive
    /// (just `[from]` when they are equal); `None` when nothing connects them.
    pub fn expand(&self, from: Node, to: Node) -> Option<Vec<Node>> {
        let (mut i, j) = (from.index(), to.index());
        if i >= self.n || j >= self.n || !self.dist[i * self.n + j].is_finite() {
            return None;
        }
        let mut path = vec![from];
        let mut seen = vec![false; self.n];
        seen[i] = true;
        while i != j {
            let next = self.next_hop(i, j, &seen)?;
            seen[next] = true;
            path.push(Node::from_index(next));
            i = next;
        }
        Some(path)
    }

    /// The first direct move of a shortest path `i -> j` among nodes not yet `seen`: `j` itself when the direct
    /// move is as cheap as any, else the lowest `k` minimising `c(i, k) + dist(k, j)`.
    fn next_hop(&self, i: usize, j: usize, seen: &[bool]) -> Option<usize> {
        let n = self.n;
        let direct = self.direct[i * n + j];
        if direct.is_finite() && direct <= self.dist[i * n + j] {
            return Some(j);
        }
        let mut best: Option<(f64, usize)> = None;
        for k in (0..n).filter(|&k| !seen[k]) {
            let c = self.direct[i * n + k] + self.dist[k * n + j];
            if c.is_finite() && best.is_none_or(|(b, _)| c < b) {
                best = Some((c, k));
            }
        }
        best.map(|(_, k)| k)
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

/// `row[j] = min(row[j], dik + row_k[j])`, branch-free so it vectorises.
#[inline]
fn relax(row: &mut [f64], row_k: &[f64], dik: f64) {
    for (x, &y) in row.iter_mut().zip(row_k) {
        let v = dik + y;
        *x = if v < *x { v } else { *x };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn asymmetric_and_disconnected() {
        let inf = f64::INFINITY;
        // 0 -> 1 -> 2 one way; 2 -> 0 direct; 3 isolated.
        let rows = [
            [0.0, 1.0, 5.0, inf],
            [inf, 0.0, 1.0, inf],
            [1.0, inf, 0.0, inf],
            [inf, inf, inf, 0.0],
        ];
        let c = Closure::from_fn(4, |i, j| rows[i][j]);
        assert_eq!(c.cost(Node(0), Node(2)), 2.0);
        assert_eq!(c.cost(Node(1), Node(0)), 2.0);
        assert_eq!(c.expand(Node(1), Node(0)), Some(vec![Node(1), Node(2), Node(0)]));
        assert_eq!(c.cost(Node(0), Node(3)), inf);
        assert_eq!(c.expand(Node(3), Node(0)), None);
        assert_eq!(c.expand(Node(3), Node(3)), Some(vec![Node(3)]));
        assert_eq!(
            c.expand_route(&[Node(0), Node(2), Node(0)]),
            Some(vec![Node(0), Node(1), Node(2), Node(0)])
        );
        assert_eq!(c.expand_route(&[Node(0), Node(3)]), None);
    }

    #[test]
    fn keeps_direct_move_on_ties() {
        let rows = [[0.0, 1.0, 2.0], [1.0, 0.0, 1.0], [2.0, 1.0, 0.0]];
        let c = Closure::from_fn(3, |i, j| rows[i][j]);
        assert_eq!(c.expand(Node(0), Node(2)), Some(vec![Node(0), Node(2)]));
    }
}
