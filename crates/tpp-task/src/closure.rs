//! The shortest-path closure of a task problem's move graph, so that a planned move may pass other landmarks,
//! and the expansion of a closed move back into the direct moves it stands for.
//!
//! All pairs shortest paths come from petgraph's Floyd-Warshall (`floyd_warshall_path`), O(n^3) time and
//! O(n^2) memory over the problem's nodes (landmarks plus the temporary landmark). Where the direct move is
//! already a shortest path it is kept (ties favour the direct move).

use petgraph::algo::floyd_warshall::floyd_warshall_path;
use petgraph::graph::{DiGraph, NodeIndex};

use crate::ids::Node;
use crate::problem::TaskProblem;

/// Shortest-path costs between every pair of nodes, and the paths behind them.
#[derive(Debug, Clone, PartialEq)]
pub struct Closure {
    n: usize,
    dist: Vec<f64>,
    /// `prev[i * n + j]`: the node before `j` on the shortest path from `i` to `j` (`u32::MAX`: no path).
    prev: Vec<u32>,
}

const NO_PATH: u32 = u32::MAX;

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
        let mut graph: DiGraph<(), f64, u32> = DiGraph::with_capacity(n, n * n);
        let nodes: Vec<NodeIndex<u32>> = (0..n).map(|_| graph.add_node(())).collect();
        for i in 0..n {
            for j in 0..n {
                let c = cost(i, j);
                if i != j && c.is_finite() {
                    graph.add_edge(nodes[i], nodes[j], c);
                }
            }
        }
        let mut dist = vec![f64::INFINITY; n * n];
        let mut prev = vec![NO_PATH; n * n];
        // Costs are non-negative, so there is no negative cycle and Floyd-Warshall cannot fail.
        if let Ok((dist_map, prev_matrix)) = floyd_warshall_path(&graph, |e| *e.weight()) {
            for i in 0..n {
                for j in 0..n {
                    // `prev_matrix` is n x n and `dist_map` holds every ordered pair, so neither index fails.
                    if let Some(p) = prev_matrix[i][j] {
                        prev[i * n + j] = p as u32;
                        dist[i * n + j] = if i == j { 0.0 } else { dist_map[&(nodes[i], nodes[j])] };
                    }
                }
            }
        }
        Self { n, dist, prev }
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
        let (i, mut j) = (from.index(), to.index());
        if i >= self.n || j >= self.n || self.prev[i * self.n + j] == NO_PATH {
            return None;
        }
        let mut back = vec![to];
        // Each step moves to the predecessor on a shortest path; simple paths have fewer than n edges.
        while j != i && back.len() <= self.n {
            j = self.prev[i * self.n + j] as usize;
            back.push(Node::from_index(j));
        }
        back.reverse();
        Some(back)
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
