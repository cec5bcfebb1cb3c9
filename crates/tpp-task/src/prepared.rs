//! The reduction every solver shares: close the move graph, pick the task landmarks one route can serve, and
//! state what is left as a shortest Hamiltonian path problem on a small dense matrix ([`PathInstance`]). A
//! solution of that (an order of the task landmarks) becomes a [`TaskPlan`] by expanding each closed move into
//! direct moves and putting each landmark's tasks where the robot stops.

use crate::budget::Budget;
use crate::closure::Closure;
use crate::ids::Node;
use crate::problem::TaskProblem;
use crate::reach;
use crate::task_plan::{TaskPlan, Visit};

/// A shortest Hamiltonian path problem on a dense, possibly asymmetric matrix: index 0 is the start, the last
/// index the end, and every index in between must be visited once. Infinite entries are missing moves. When the
/// task problem has no goal, the end is a dummy that every node reaches at cost 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PathInstance {
    n: usize,
    d: Vec<f64>,
    ranks: Vec<u32>,
}

impl PathInstance {
    /// An instance with `interior` nodes to visit (indices `1..=interior`), start 0 and end `interior + 1`, where
    /// a move from `i` to `j` costs `cost(i, j)`. All ranks are 0 (every order may be feasible).
    pub fn new(interior: usize, cost: impl Fn(usize, usize) -> f64) -> Self {
        let n = interior + 2;
        let mut d = vec![f64::INFINITY; n * n];
        for i in 0..n {
            for j in 0..n {
                d[i * n + j] = if i == j { 0.0 } else { cost(i, j) };
            }
        }
        Self {
            n,
            d,
            ranks: vec![0; n],
        }
    }

    /// Number of nodes, start and end included.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Never true: an instance always has a start and an end.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of nodes to visit between start and end.
    pub fn interior(&self) -> usize {
        self.n - 2
    }

    /// The cost of moving from index `i` to index `j`.
    #[inline]
    pub fn cost(&self, i: usize, j: usize) -> f64 {
        self.d[i * self.n + j]
    }

    /// The row-major matrix.
    pub fn matrix(&self) -> &[f64] {
        &self.d
    }

    /// The feasibility rank of each index: on the reduced problems that [`PreparedProblem`] builds, a route is
    /// finite only if it visits interior nodes in non-decreasing rank (start 0, end the largest).
    pub fn ranks(&self) -> &[u32] {
        &self.ranks
    }

    /// The cost of a full route `[0, ..., n - 1]`, summed left to right.
    pub fn route_cost(&self, route: &[u32]) -> f64 {
        route.windows(2).map(|w| self.cost(w[0] as usize, w[1] as usize)).sum()
    }
}

/// A task problem reduced for solving: its closure, the task landmarks one route can serve, and the rest.
#[derive(Debug, Clone)]
pub struct PreparedProblem<'p> {
    problem: &'p TaskProblem,
    closure: Closure,
    origin: Node,
    goal: Option<Node>,
    required: Vec<Node>,
    ranks: Vec<u32>,
    unreachable: Vec<Node>,
}

impl<'p> PreparedProblem<'p> {
    /// Closes the move graph (O(n^3)) and selects the task landmarks to serve.
    pub fn new(problem: &'p TaskProblem) -> Self {
        Self::within(problem, &Budget::unlimited())
    }

    /// [`Self::new`] with the closure's Floyd-Warshall stopped when `budget` runs out (see [`Closure::within`]):
    /// the selection is the same, the instance's costs may then be upper bounds.
    pub fn within(problem: &'p TaskProblem, budget: &Budget) -> Self {
        let closure = Closure::within(problem, budget);
        let origin = problem.origin();
        let candidates: Vec<Node> = problem
            .pending_landmarks()
            .into_iter()
            .filter(|&l| l != origin)
            .collect();
        let sel = reach::select(&closure, origin, problem.goal(), &candidates);
        Self {
            problem,
            closure,
            origin,
            goal: sel.goal,
            required: sel.required,
            ranks: sel.ranks,
            unreachable: sel.unreachable,
        }
    }

    /// The problem.
    pub fn problem(&self) -> &'p TaskProblem {
        self.problem
    }

    /// The shortest-path closure of its move graph.
    pub fn closure(&self) -> &Closure {
        &self.closure
    }

    /// Where the route starts.
    pub fn origin(&self) -> Node {
        self.origin
    }

    /// Where the route ends (the goal, unless the origin cannot reach it).
    pub fn goal(&self) -> Option<Node> {
        self.goal
    }

    /// The task landmarks to stop at between origin and goal, in node order (the origin's and the goal's own
    /// tasks are done there and are not listed).
    pub fn required(&self) -> &[Node] {
        &self.required
    }

    /// What the plan leaves out, in node order.
    pub fn unreachable(&self) -> &[Node] {
        &self.unreachable
    }

    /// The reduced instance: index 0 the origin, `1..=m` the required landmarks in [`Self::required`] order,
    /// `m + 1` the goal (or a free end), with closure costs.
    pub fn instance(&self) -> PathInstance {
        let m = self.required.len();
        let node = |i: usize| -> Option<Node> {
            match i {
                0 => Some(self.origin),
                i if i <= m => Some(self.required[i - 1]),
                _ => self.goal,
            }
        };
        let mut inst = PathInstance::new(m, |i, j| match (node(i), node(j), j == m + 1) {
            (_, _, true) if self.goal.is_none() => 0.0,
            (Some(a), Some(b), _) => self.closure.cost(a, b),
            _ => f64::INFINITY,
        });
        inst.ranks[1..=m].copy_from_slice(&self.ranks);
        inst.ranks[m + 1] = self.ranks.iter().copied().max().unwrap_or(0);
        inst
    }

    /// Maps a route of the reduced instance (interior indices `1..=m` in visiting order) back to nodes.
    pub fn stops_from_route(&self, interior: &[u32]) -> Vec<Node> {
        interior
            .iter()
            .filter_map(|&i| self.required.get((i as usize).wrapping_sub(1)).copied())
            .collect()
    }

    /// The plan that stops at the required landmarks in the order `stops` (a permutation of
    /// [`Self::required`]), with each closed move expanded into direct moves; `None` when some leg has no path.
    pub fn plan(&self, stops: &[Node], optimal: bool, solver: &str) -> Option<TaskPlan> {
        let mut route = Vec::with_capacity(stops.len() + 2);
        route.push(self.origin);
        route.extend_from_slice(stops);
        route.extend(self.goal);
        let mut order = vec![self.origin];
        let mut visits = Vec::new();
        let origin_tasks = self.problem.pending_at(self.origin);
        if !origin_tasks.is_empty() {
            visits.push(Visit {
                index: 0,
                tasks: origin_tasks,
            });
        }
        for pair in route.windows(2) {
            let path = self.closure.expand(pair[0], pair[1])?;
            order.extend_from_slice(&path[1..]);
            // The origin's tasks were done before the first move (this covers a goal equal to the origin).
            if pair[1] != self.origin {
                let tasks = self.problem.pending_at(pair[1]);
                if !tasks.is_empty() {
                    visits.push(Visit {
                        index: order.len() - 1,
                        tasks,
                    });
                }
            }
        }
        Some(self.finish(order, visits, optimal, solver))
    }

    /// Fills in costs and the unreachable list for a route already made of direct moves.
    pub(crate) fn finish(&self, order: Vec<Node>, visits: Vec<Visit>, optimal: bool, solver: &str) -> TaskPlan {
        let move_cost = order.windows(2).map(|w| self.problem.cost(w[0], w[1])).sum();
        let task_cost = visits
            .iter()
            .flat_map(|v| &v.tasks)
            .filter_map(|&t| self.problem.task(t))
            .map(|t| t.cost)
            .sum();
        TaskPlan {
            order,
            visits,
            move_cost,
            task_cost,
            optimal,
            solver: solver.to_string(),
            unreachable: self.unreachable.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::CostMatrix;

    fn problem() -> TaskProblem {
        let inf = f64::INFINITY;
        let rows = vec![
            vec![0.0, 3.0, inf, 4.0],
            vec![3.0, 0.0, 2.0, 5.0],
            vec![inf, 2.0, 0.0, 1.0],
            vec![4.0, 5.0, 1.0, 0.0],
        ];
        let names = ["base", "a", "b", "c"].map(String::from).to_vec();
        let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), "base").unwrap();
        p.set_goal(Some("base")).unwrap();
        p.add_task("a", "pick", 0.0).unwrap();
        p.add_task("c", "drop", 0.5).unwrap();
        p
    }

    #[test]
    fn reduces_and_maps_back() {
        let p = problem();
        let prep = PreparedProblem::new(&p);
        assert_eq!(prep.required(), &[Node(1), Node(3)]);
        let inst = prep.instance();
        assert_eq!(inst.len(), 4);
        // a -> c: direct 5, through b 3.
        assert_eq!(inst.cost(1, 2), 3.0);
        let plan = prep.plan(&[Node(1), Node(3)], false, "test").unwrap();
        assert_eq!(plan.order, vec![Node(0), Node(1), Node(2), Node(3), Node(0)]);
        assert_eq!(plan.move_cost, 10.0);
        assert_eq!(plan.task_cost, 0.5);
        assert_eq!(plan.visits.len(), 2);
        assert_eq!(plan.visits[1].index, 3);
        plan.check(&p).unwrap();
        assert_eq!(inst.route_cost(&[0, 1, 2, 3]), 10.0);
    }

    #[test]
    fn goal_and_origin_tasks() {
        let mut p = problem();
        p.add_task("base", "charge", 0.0).unwrap();
        p.set_goal(Some("c")).unwrap();
        let prep = PreparedProblem::new(&p);
        assert_eq!(prep.required(), &[Node(1)]);
        let plan = prep.plan(&[Node(1)], false, "test").unwrap();
        assert_eq!(plan.visits[0].index, 0);
        assert_eq!(plan.order.last(), Some(&Node(3)));
        plan.check(&p).unwrap();
        // No goal: free end.
        p.set_goal(None).unwrap();
        let prep = PreparedProblem::new(&p);
        let inst = prep.instance();
        assert_eq!(inst.cost(1, 3), 0.0);
        let plan = prep.plan(&[Node(1), Node(3)], false, "test").unwrap();
        plan.check(&p).unwrap();
    }
}
