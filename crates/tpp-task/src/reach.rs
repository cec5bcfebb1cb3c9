//! Which task landmarks one route can serve.
//!
//! On a directed move graph it is not enough that every task landmark is reachable from the start: a route
//! visits nodes in an order, so the strongly connected components it touches must form a chain in the
//! component DAG. This module picks, among the task landmarks reachable from the origin (and reaching the goal),
//! the chain of components from the origin's to the goal's that serves the most task landmarks; the rest are
//! reported unreachable. In the usual case (every move reversible) that is simply "everything connected to the
//! start". Ties between chains are broken by node id, so the choice is deterministic.

use crate::closure::Closure;
use crate::ids::Node;

/// The outcome of [`select`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Selection {
    /// The task landmarks the route serves, in node order.
    pub required: Vec<Node>,
    /// For each of `required`, the position of its component along the chain: a route is feasible exactly when
    /// it visits them in non-decreasing rank.
    pub ranks: Vec<u32>,
    /// Task landmarks (and the goal, when the origin cannot reach it) left out, in node order.
    pub unreachable: Vec<Node>,
    /// The goal the route ends at: the problem's goal, unless the origin cannot reach it.
    pub goal: Option<Node>,
}

/// Picks the task landmarks one route from `origin` (to `goal`, when set) can serve. `candidates` are the task
/// landmarks, sorted, without the origin.
pub(crate) fn select(closure: &Closure, origin: Node, goal: Option<Node>, candidates: &[Node]) -> Selection {
    let mut unreachable = Vec::new();
    let goal = match goal {
        Some(g) if !closure.reaches(origin, g) => {
            unreachable.push(g);
            None
        }
        g => g,
    };
    let mut usable = Vec::with_capacity(candidates.len());
    for &c in candidates {
        let ok = closure.reaches(origin, c) && goal.is_none_or(|g| closure.reaches(c, g));
        if ok && Some(c) != goal {
            usable.push(c);
        } else if !ok {
            unreachable.push(c);
        }
    }
    let classes = Classes::new(closure, origin, &usable, goal);
    let chain = classes.longest_chain(closure, goal.is_some());
    let mut required = Vec::new();
    let mut ranks = Vec::new();
    for (i, &c) in usable.iter().enumerate() {
        match chain.iter().position(|&x| x == classes.class_of[i + 1]) {
            Some(rank) => {
                required.push(c);
                ranks.push(rank as u32);
            }
            None => unreachable.push(c),
        }
    }
    unreachable.sort_unstable();
    Selection {
        required,
        ranks,
        unreachable,
        goal,
    }
}

/// Mutual-reachability classes of the origin (member 0, class 0), the usable candidates and the goal (the last
/// member, when set), with the number of candidates in each class.
struct Classes {
    class_of: Vec<usize>,
    reps: Vec<Node>,
    weight: Vec<usize>,
}

impl Classes {
    fn new(closure: &Closure, origin: Node, usable: &[Node], goal: Option<Node>) -> Self {
        let mut members: Vec<Node> = vec![origin];
        members.extend(usable);
        members.extend(goal);
        let mutual = |a: Node, b: Node| closure.reaches(a, b) && closure.reaches(b, a);
        let mut class_of = vec![usize::MAX; members.len()];
        let mut reps: Vec<Node> = Vec::new();
        for (i, &m) in members.iter().enumerate() {
            class_of[i] = match reps.iter().position(|&r| mutual(r, m)) {
                Some(c) => c,
                None => {
                    reps.push(m);
                    reps.len() - 1
                }
            };
        }
        let mut weight = vec![0usize; reps.len()];
        for i in 1..=usable.len() {
            weight[class_of[i]] += 1;
        }
        Self { class_of, reps, weight }
    }

    /// The chain of classes from the origin's (to the goal's, when `to_goal`) that serves the most candidates.
    fn longest_chain(&self, closure: &Closure, to_goal: bool) -> Vec<usize> {
        let (reps, weight) = (&self.reps, &self.weight);
        let k = reps.len();
        // Reachability between classes is transitive, so "reaches more classes" is a topological order.
        let reach_count: Vec<usize> = (0..k)
            .map(|a| (0..k).filter(|&b| closure.reaches(reps[a], reps[b])).count())
            .collect();
        let mut topo: Vec<usize> = (0..k).collect();
        topo.sort_by(|&a, &b| reach_count[b].cmp(&reach_count[a]).then(reps[a].cmp(&reps[b])));
        let mut best: Vec<Option<usize>> = vec![None; k];
        let mut parent = vec![usize::MAX; k];
        best[0] = Some(weight[0]);
        for (pos, &c) in topo.iter().enumerate() {
            if c == 0 {
                continue;
            }
            for &p in &topo[..pos] {
                if let Some(bp) = best[p] {
                    if closure.reaches(reps[p], reps[c]) && best[c].is_none_or(|bc| bp + weight[c] > bc) {
                        best[c] = Some(bp + weight[c]);
                        parent[c] = p;
                    }
                }
            }
        }
        let end = if to_goal {
            self.class_of[self.class_of.len() - 1]
        } else {
            let mut end = 0;
            for &c in &topo {
                if best[c] > best[end] {
                    end = c;
                }
            }
            end
        };
        let mut chain = vec![end];
        while let Some(&last) = chain.last() {
            if last == 0 || parent[last] == usize::MAX {
                break;
            }
            chain.push(parent[last]);
        }
        chain.reverse();
        chain
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closure(rows: &[&[f64]]) -> Closure {
        Closure::from_fn(rows.len(), |i, j| rows[i][j])
    }

    const INF: f64 = f64::INFINITY;

    #[test]
    fn connected_problem_keeps_everything() {
        let c = closure(&[&[0.0, 1.0, 1.0], &[1.0, 0.0, 1.0], &[1.0, 1.0, 0.0]]);
        let s = select(&c, Node(0), Some(Node(0)), &[Node(1), Node(2)]);
        assert_eq!(s.required, vec![Node(1), Node(2)]);
        assert_eq!(s.ranks, vec![0, 0]);
        assert!(s.unreachable.is_empty());
        assert_eq!(s.goal, Some(Node(0)));
    }

    #[test]
    fn isolated_and_dead_end_landmarks() {
        // 0 <-> 1; 0 -> 2 one way (a dead end when the goal is 0); 3 isolated.
        let c = closure(&[
            &[0.0, 1.0, 1.0, INF],
            &[1.0, 0.0, INF, INF],
            &[INF, INF, 0.0, INF],
            &[INF; 4],
        ]);
        let s = select(&c, Node(0), Some(Node(0)), &[Node(1), Node(2), Node(3)]);
        assert_eq!(s.required, vec![Node(1)]);
        assert_eq!(s.unreachable, vec![Node(2), Node(3)]);
        // Without a goal the dead end can be served last.
        let s = select(&c, Node(0), None, &[Node(1), Node(2), Node(3)]);
        assert_eq!(s.required, vec![Node(1), Node(2)]);
        assert_eq!(s.ranks, vec![0, 1]);
        assert_eq!(s.unreachable, vec![Node(3)]);
    }

    #[test]
    fn branching_one_way_moves_keep_the_longer_branch() {
        // 0 -> 1, 0 -> 2 -> 3, no way back: serve 2 and 3, drop 1.
        let c = closure(&[
            &[0.0, 1.0, 1.0, INF],
            &[INF, 0.0, INF, INF],
            &[INF, INF, 0.0, 1.0],
            &[INF, INF, INF, 0.0],
        ]);
        let s = select(&c, Node(0), None, &[Node(1), Node(2), Node(3)]);
        assert_eq!(s.required, vec![Node(2), Node(3)]);
        assert_eq!(s.ranks, vec![1, 2]);
        assert_eq!(s.unreachable, vec![Node(1)]);
    }

    #[test]
    fn unreachable_goal_is_reported() {
        let c = closure(&[&[0.0, 1.0, INF], &[1.0, 0.0, INF], &[INF, INF, 0.0]]);
        let s = select(&c, Node(0), Some(Node(2)), &[Node(1)]);
        assert_eq!(s.goal, None);
        assert_eq!(s.required, vec![Node(1)]);
        assert_eq!(s.unreachable, vec![Node(2)]);
    }
}
