//! A brute-force oracle for tests: tries every order of the task landmarks. It shares no code with the
//! solvers (its own Floyd-Warshall, its own reachability), so agreeing with it means something.
//!
//! Complexity `O(n^3 + k! k)` for `k` task landmarks; it refuses more than [`MAX_BRUTE_FORCE`].

use crate::ids::Node;
use crate::problem::TaskProblem;

/// The most task landmarks [`brute_force`] accepts.
pub const MAX_BRUTE_FORCE: usize = 9;

/// The cheapest move cost of serving every pending task landmark that one route can serve, and how many
/// landmarks that is; `None` with more than [`MAX_BRUTE_FORCE`] task landmarks. Among orders serving the most
/// landmarks, the lowest cost wins; the origin's own tasks need no move; with a goal the route must end there
/// (when the goal is unreachable it is ignored).
pub fn brute_force(problem: &TaskProblem) -> Option<(usize, f64)> {
    let n = problem.node_count();
    let mut d = vec![f64::INFINITY; n * n];
    for i in 0..n {
        for j in 0..n {
            d[i * n + j] = problem.cost(Node::from_index(i), Node::from_index(j));
        }
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                let via = d[i * n + k] + d[k * n + j];
                if via < d[i * n + j] {
                    d[i * n + j] = via;
                }
            }
        }
    }
    let origin = problem.origin().index();
    let goal = problem
        .goal()
        .map(Node::index)
        .filter(|&g| d[origin * n + g].is_finite());
    let tasks: Vec<usize> = problem
        .pending_landmarks()
        .into_iter()
        .map(Node::index)
        .filter(|&l| l != origin && Some(l) != goal)
        .collect();
    if tasks.len() > MAX_BRUTE_FORCE {
        return None;
    }
    let mut best = (0usize, f64::INFINITY);
    // Every subset and every order of it.
    for mask in 0u32..(1 << tasks.len()) {
        let subset: Vec<usize> = (0..tasks.len())
            .filter(|&b| mask & (1 << b) != 0)
            .map(|b| tasks[b])
            .collect();
        let mut perm = subset.clone();
        let cost = best_order(&d, n, origin, goal, &mut perm, 0);
        if cost.is_finite() && (subset.len() > best.0 || (subset.len() == best.0 && cost < best.1)) {
            best = (subset.len(), cost);
        }
    }
    Some(best)
}

fn best_order(d: &[f64], n: usize, origin: usize, goal: Option<usize>, perm: &mut Vec<usize>, k: usize) -> f64 {
    if k == perm.len() {
        let mut at = origin;
        let mut cost = 0.0;
        for &v in perm.iter() {
            cost += d[at * n + v];
            at = v;
        }
        if let Some(g) = goal {
            cost += d[at * n + g];
        }
        return cost;
    }
    let mut best = f64::INFINITY;
    for i in k..perm.len() {
        perm.swap(k, i);
        best = best.min(best_order(d, n, origin, goal, perm, k + 1));
        perm.swap(k, i);
    }
    best
}
