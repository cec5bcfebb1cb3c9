//! The shortest-path closure of a task problem's move graph, so that a planned move may pass other landmarks,
//! and the expansion of a closed move back into the direct moves it stands for.
//!
//! All pairs shortest paths come from Floyd-Warshall on a dense row-major matrix, O(n^3) time and O(n^2)
//! memory over the problem's nodes (landmarks plus the temporary landmark), in cache-sized tiles, with a
//! branch-free inner loop `min(d[i][j], d[i][k] + d[k][j])` that the compiler vectorises (petgraph's version,
//! with a hash map per entry, took 8.8 s at n = 1,000). No predecessor table is kept: a closed move is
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
        floyd_warshall(&mut dist, n);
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
        let n = self.n;
        let mut dist = vec![f64::INFINITY; n];
        let mut prev = vec![usize::MAX; n];
        let mut done = vec![false; n];
        dist[i] = 0.0;
        loop {
            let u = (0..n)
                .filter(|&u| !done[u] && dist[u].is_finite())
                .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
            if u == j {
                break;
            }
            done[u] = true;
            for v in (0..n).filter(|&v| !done[v] && v != u) {
                let c = dist[u] + self.direct[u * n + v];
                if c < dist[v] {
                    dist[v] = c;
                    prev[v] = u;
                }
            }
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

/// Side of the tiles of the blocked Floyd-Warshall: three 64 x 64 tiles of `f64` fit in L1/L2 caches.
const TILE: usize = 64;

/// All pairs shortest paths in place on the row-major `n x n` matrix `d`, blocked (Venkataraman, Sahni and
/// Mukhopadhyaya 2003) so that each pass over `k` works on cache-resident tiles instead of streaming the whole
/// matrix `n` times: for each diagonal tile, first the tile itself, then its row and column of tiles, then the
/// rest. Each step is the plain in-place update, so the result is Floyd-Warshall's.
fn floyd_warshall(d: &mut [f64], n: usize) {
    let tiles = n.div_ceil(TILE);
    let span = |t: usize| t * TILE..((t + 1) * TILE).min(n);
    let mut row_k = [0.0f64; TILE];
    for kb in 0..tiles {
        update(d, n, span(kb), span(kb), span(kb), &mut row_k);
        for t in (0..tiles).filter(|&t| t != kb) {
            update(d, n, span(kb), span(t), span(kb), &mut row_k);
            update(d, n, span(t), span(kb), span(kb), &mut row_k);
        }
        for ib in (0..tiles).filter(|&t| t != kb) {
            for jb in (0..tiles).filter(|&t| t != kb) {
                update(d, n, span(ib), span(jb), span(kb), &mut row_k);
            }
        }
    }
}

/// `d[i][j] = min(d[i][j], d[i][k] + d[k][j])` for `k` in `ks` (outermost), `i` in `is`, `j` in `js`.
fn update(
    d: &mut [f64],
    n: usize,
    is: std::ops::Range<usize>,
    js: std::ops::Range<usize>,
    ks: std::ops::Range<usize>,
    row_k: &mut [f64; TILE],
) {
    let w = js.len();
    for k in ks {
        // Row k does not change while k relaxes (d[k][k] = 0), so a copy is exact.
        row_k[..w].copy_from_slice(&d[k * n + js.start..k * n + js.end]);
        for i in is.clone() {
            let dik = d[i * n + k];
            if dik.is_finite() {
                relax(&mut d[i * n + js.start..i * n + js.end], &row_k[..w], dik);
            }
        }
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

    #[test]
    fn blocked_floyd_warshall_matches_the_plain_one() {
        // 150 nodes span three tiles; a quarter of the moves missing, asymmetric costs.
        let n = 150;
        let mut seed = 11u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as f64 / (1u64 << 31) as f64
        };
        let cost: Vec<f64> = (0..n * n)
            .map(|_| {
                if next() < 0.25 {
                    f64::INFINITY
                } else {
                    (next() * 100.0).floor()
                }
            })
            .collect();
        let c = Closure::from_fn(n, |i, j| cost[i * n + j]);
        let mut plain: Vec<f64> = (0..n * n).map(|x| if x / n == x % n { 0.0 } else { cost[x] }).collect();
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    let v = plain[i * n + k] + plain[k * n + j];
                    if v < plain[i * n + j] {
                        plain[i * n + j] = v;
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (Node::from_index(i), Node::from_index(j));
                assert_eq!(c.cost(a, b), plain[i * n + j]);
                if let Some(path) = c.expand(a, b) {
                    let walked: f64 = path.windows(2).map(|w| cost[w[0].index() * n + w[1].index()]).sum();
                    assert_eq!(walked, plain[i * n + j], "{i} -> {j}");
                }
            }
        }
    }

    #[test]
    fn matches_petgraphs_shortest_paths() {
        use petgraph::graph::{DiGraph, NodeIndex};
        let n = 40;
        let mut seed = 5u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as f64 / (1u64 << 31) as f64
        };
        let cost: Vec<f64> = (0..n * n)
            .map(|_| {
                if next() < 0.6 {
                    f64::INFINITY
                } else {
                    (next() * 50.0).floor() + 1.0
                }
            })
            .collect();
        let mut g = DiGraph::<(), f64>::new();
        let nodes: Vec<NodeIndex> = (0..n).map(|_| g.add_node(())).collect();
        for i in 0..n {
            for j in 0..n {
                if i != j && cost[i * n + j].is_finite() {
                    g.add_edge(nodes[i], nodes[j], cost[i * n + j]);
                }
            }
        }
        let c = Closure::from_fn(n, |i, j| cost[i * n + j]);
        for i in 0..n {
            let reference = petgraph::algo::dijkstra(&g, nodes[i], None, |e| *e.weight());
            for (j, node) in nodes.iter().enumerate() {
                let expected = reference.get(node).copied().unwrap_or(f64::INFINITY);
                assert_eq!(c.cost(Node::from_index(i), Node::from_index(j)), expected, "{i} -> {j}");
            }
        }
    }
}
