//! Tests of the closure.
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

/// An interrupted closure: exact reachability, costs no lower than the shortest paths and realised by
/// `expand`, and no reachable pair left infinite.
#[test]
fn interrupted_closure_keeps_realisable_upper_bounds() {
    let n = 200;
    let mut seed = 3u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 33) as f64 / (1u64 << 31) as f64
    };
    // Sparse one-way moves: most pairs need intermediate nodes, some pairs are not connected at all.
    let cost: Vec<f64> = (0..n * n)
        .map(|_| {
            if next() < 0.97 {
                f64::INFINITY
            } else {
                (next() * 100.0).floor() + 1.0
            }
        })
        .collect();
    let exact = Closure::from_fn(n, |i, j| cost[i * n + j]);
    let cut = Closure::from_fn_within(
        n,
        |i, j| cost[i * n + j],
        &Budget::with_time_limit(std::time::Duration::ZERO),
    );
    assert!(exact.is_complete());
    assert!(!cut.is_complete());
    let mut looser = 0;
    for i in 0..n {
        for j in 0..n {
            let (a, b) = (Node::from_index(i), Node::from_index(j));
            assert_eq!(cut.reaches(a, b), exact.reaches(a, b), "{i} -> {j}");
            assert_eq!(cut.cost(a, b).is_finite(), exact.reaches(a, b), "{i} -> {j}");
            assert!(cut.cost(a, b) >= exact.cost(a, b), "{i} -> {j}");
            looser += usize::from(cut.cost(a, b) > exact.cost(a, b));
            if let Some(path) = cut.expand(a, b) {
                let walked: f64 = path.windows(2).map(|w| cost[w[0].index() * n + w[1].index()]).sum();
                assert!(
                    walked <= cut.cost(a, b) + 1e-9,
                    "{i} -> {j}: {walked} vs {}",
                    cut.cost(a, b)
                );
            }
        }
    }
    // Rows finished by Dijkstra are exact; the rest of the interrupted rows are looser somewhere.
    assert!(looser > 0 || (0..n).all(|i| exact.cost(Node::from_index(i), Node::from_index(0)).is_finite()));
}
