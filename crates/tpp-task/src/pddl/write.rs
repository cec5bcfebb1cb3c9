//! The PDDL domain and problem for a task problem, as the paper hands it to LPG-td: typing and numeric fluents,
//! a `move` that increases `total-cost` by its `path-cost`, an action for the tasks, and
//! `:metric minimize (total-cost)`.
//!
//! Facts the encoding relies on (measured with LPG-td 1.4 and ENHSP, see `INTEROP.md` section 3):
//! - A missing move cannot simply leave `path-cost` undefined: LPG-td reads an undefined fluent as 0 and
//!   plans through walls at no cost, while ENHSP leaves such a move unused. So `move` is guarded by a static
//!   `(connected ?from ?to)` that is listed only for finite costs; every planner accepts that. When every
//!   move between the objects exists (the usual case with the closure) the guard is left out: LPG-td keeps
//!   initial facts in a fixed table of 10000 (`MAX_INITIAL`), which the guard alone overflows at 100
//!   landmarks.
//! - ENHSP's optimal modes blow up when every task is its own goal; the default groups a landmark's tasks
//!   ([`TaskGrouping::PerLandmark`]: one `do-tasks` action and one goal per landmark). [`TaskGrouping::PerTask`]
//!   gives one `do-task` action and one goal per task instead.
//! - The shortest-path closure ([`MoveGraph::Closure`], the default) helps LPG-td's plan quality and needs only
//!   the landmarks with tasks, the origin and the goal as objects; closed moves are expanded on the way back.
//!   [`MoveGraph::Direct`] offers the direct moves between all nodes instead.
//! - Only the task landmarks one route can serve become goals, so the planners never see an unsolvable
//!   problem for an unreachable landmark. The initial state comes from the progress: the robot's position
//!   (the temporary landmark is an object like the others) and only the tasks not yet done.

use std::fmt::Write as _;

use crate::ids::{Node, TaskId};
use crate::pddl::names::NameMap;
use crate::prepared::PreparedProblem;

/// Which moves the PDDL problem offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MoveGraph {
    /// Shortest-path moves between the task landmarks, origin and goal (expanded after planning).
    #[default]
    Closure,
    /// The direct moves between every pair of nodes.
    Direct,
}

/// How tasks become PDDL actions and goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TaskGrouping {
    /// One `do-tasks ?l` action per landmark does all its tasks; one goal `(served ?l)` per landmark.
    #[default]
    PerLandmark,
    /// One `do-task ?t ?l` action per task; one goal `(done ?t)` per task.
    PerTask,
}

/// Options of the PDDL encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PddlOptions {
    /// Which moves to offer.
    pub moves: MoveGraph,
    /// How to encode tasks.
    pub tasks: TaskGrouping,
}

/// A written domain and problem, with the names used in them.
#[derive(Debug, Clone, PartialEq)]
pub struct PddlTask {
    /// The domain file's text.
    pub domain: String,
    /// The problem file's text.
    pub problem: String,
    /// The encoding used.
    pub options: PddlOptions,
    /// PDDL objects of the nodes.
    pub landmarks: NameMap<Node>,
    /// PDDL objects of the tasks ([`TaskGrouping::PerTask`] only).
    pub tasks: NameMap<TaskId>,
    /// The tasks the problem asks for, in id order.
    pub goal_tasks: Vec<TaskId>,
}

/// Writes PDDL for prepared task problems.
///
/// # Example
/// ```
/// use tpp_task::pddl::{PddlOptions, PddlWriter};
/// use tpp_task::{CostMatrix, PreparedProblem, TaskProblem};
/// let costs = CostMatrix::from_rows(vec![vec![0.0, 2.5], vec![2.5, 0.0]]).unwrap();
/// let mut problem = TaskProblem::new(vec!["Base".into(), "shelf A".into()], costs, "Base").unwrap();
/// problem.set_goal(Some("Base")).unwrap();
/// problem.add_task("shelf A", "pick", 0.0).unwrap();
/// let task = PddlWriter::new(PddlOptions::default()).write(&PreparedProblem::new(&problem));
/// assert!(task.domain.contains("(increase (total-cost) (path-cost ?from ?to))"));
/// assert!(task.problem.contains("(= (path-cost l-base l-shelf_a) 2.5)"));
/// assert!(task.problem.contains("(:metric minimize (total-cost))"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PddlWriter {
    /// The encoding.
    pub options: PddlOptions,
}

impl PddlWriter {
    /// A writer with these options.
    pub fn new(options: PddlOptions) -> Self {
        Self { options }
    }

    /// The domain and problem for `prepared`.
    pub fn write(&self, prepared: &PreparedProblem<'_>) -> PddlTask {
        let problem = prepared.problem();
        let origin = prepared.origin();
        let mut served: Vec<Node> = prepared.required().to_vec();
        served.push(origin);
        served.extend(prepared.goal());
        served.sort_unstable();
        served.dedup();
        let goal_tasks: Vec<TaskId> = problem
            .pending()
            .filter(|&t| served.binary_search(&problem.tasks()[t.index()].at).is_ok())
            .collect();
        let served: Vec<Node> = served
            .into_iter()
            .filter(|&l| !problem.pending_at(l).is_empty())
            .collect();

        let objects: Vec<Node> = match self.options.moves {
            MoveGraph::Direct => (0..problem.node_count()).map(Node::from_index).collect(),
            MoveGraph::Closure => {
                let mut v = prepared.required().to_vec();
                v.push(origin);
                v.extend(prepared.goal());
                v.sort_unstable();
                v.dedup();
                v
            }
        };
        let mut landmarks = NameMap::new();
        for &node in &objects {
            landmarks.insert(node, "l-", problem.name(node));
        }
        let mut tasks = NameMap::new();
        if self.options.tasks == TaskGrouping::PerTask {
            for &t in &goal_tasks {
                let task = &problem.tasks()[t.index()];
                tasks.insert(t, "t-", &format!("{}-{}", problem.name(task.at), task.name));
            }
        }
        let task_costs = goal_tasks.iter().any(|t| problem.tasks()[t.index()].cost > 0.0);
        let guarded = objects.iter().any(|&a| {
            objects
                .iter()
                .any(|&b| a != b && !move_cost(prepared, self.options.moves, a, b).is_finite())
        });
        let domain = domain_text(self.options.tasks, task_costs, guarded);
        let mut task = PddlTask {
            domain,
            problem: String::new(),
            options: self.options,
            landmarks,
            tasks,
            goal_tasks,
        };
        task.problem = problem_text(prepared, &task, &objects, &served, task_costs, guarded);
        task
    }
}

/// The cost the encoding offers for the move `a -> b`.
fn move_cost(prepared: &PreparedProblem<'_>, moves: MoveGraph, a: Node, b: Node) -> f64 {
    match moves {
        MoveGraph::Closure => prepared.closure().cost(a, b),
        MoveGraph::Direct => prepared.problem().cost(a, b),
    }
}

fn domain_text(grouping: TaskGrouping, task_costs: bool, guarded: bool) -> String {
    let (types, task_preds, task_fn, action) = match grouping {
        TaskGrouping::PerLandmark => (
            "landmark",
            "(pending ?l - landmark) (served ?l - landmark)",
            "(task-cost ?l - landmark) ",
            " (:action do-tasks\n  :parameters (?l - landmark)\n  :precondition (and (at ?l) (pending ?l))\n  \
             :effect (and (not (pending ?l)) (served ?l)COST))\n",
        ),
        TaskGrouping::PerTask => (
            "landmark task",
            "(task-at ?t - task ?l - landmark) (pending ?t - task) (done ?t - task)",
            "(task-cost ?t - task) ",
            " (:action do-task\n  :parameters (?t - task ?l - landmark)\n  \
             :precondition (and (at ?l) (task-at ?t ?l) (pending ?t))\n  \
             :effect (and (not (pending ?t)) (done ?t)COST))\n",
        ),
    };
    let cost_var = if grouping == TaskGrouping::PerLandmark {
        "?l"
    } else {
        "?t"
    };
    let action = action.replace(
        "COST",
        &if task_costs {
            format!(" (increase (total-cost) (task-cost {cost_var}))")
        } else {
            String::new()
        },
    );
    let (connected, precondition) = if guarded {
        (
            "(connected ?from ?to - landmark) ",
            "(and (at ?from) (connected ?from ?to))",
        )
    } else {
        ("", "(at ?from)")
    };
    format!(
        "(define (domain da-tpp)\n (:requirements :typing :fluents)\n (:types {types})\n \
         (:predicates (at ?l - landmark) {connected}{task_preds})\n \
         (:functions (path-cost ?from ?to - landmark) {}(total-cost))\n \
         (:action move\n  :parameters (?from ?to - landmark)\n  :precondition {precondition}\n  \
         :effect (and (not (at ?from)) (at ?to) (increase (total-cost) (path-cost ?from ?to))))\n{action})\n",
        if task_costs { task_fn } else { "" },
    )
}

fn problem_text(
    prepared: &PreparedProblem<'_>,
    task: &PddlTask,
    objects: &[Node],
    served: &[Node],
    task_costs: bool,
    guarded: bool,
) -> String {
    let name = |n: Node| task.landmarks.pddl(n).unwrap_or("?");
    let mut s = String::from("(define (problem da-tpp-task) (:domain da-tpp)\n (:objects");
    for &n in objects {
        let _ = write!(s, " {}", name(n));
    }
    s.push_str(" - landmark");
    if task.options.tasks == TaskGrouping::PerTask {
        for (t, _) in task.tasks.iter() {
            let _ = write!(s, " {t}");
        }
        s.push_str(" - task");
    }
    let _ = write!(
        s,
        ")\n (:init\n  (at {})\n  (= (total-cost) 0)\n",
        name(prepared.origin())
    );
    init_tasks(&mut s, prepared, task, served, task_costs);
    init_moves(&mut s, prepared, task, objects, guarded);
    s.push_str(" )\n (:goal (and");
    match task.options.tasks {
        TaskGrouping::PerLandmark => {
            for &l in served {
                let _ = write!(s, " (served {})", name(l));
            }
        }
        TaskGrouping::PerTask => {
            for &t in &task.goal_tasks {
                let _ = write!(s, " (done {})", task.tasks.pddl(t).unwrap_or("?"));
            }
        }
    }
    if let Some(g) = prepared.goal() {
        let _ = write!(s, " (at {})", name(g));
    }
    s.push_str("))\n (:metric minimize (total-cost)))\n");
    s
}

/// The initial facts of the tasks: what is pending where, and the task costs.
fn init_tasks(s: &mut String, prepared: &PreparedProblem<'_>, task: &PddlTask, served: &[Node], task_costs: bool) {
    let problem = prepared.problem();
    let name = |n: Node| task.landmarks.pddl(n).unwrap_or("?");
    match task.options.tasks {
        TaskGrouping::PerLandmark => {
            for &l in served {
                let _ = writeln!(*s, "  (pending {})", name(l));
                if task_costs {
                    let cost: f64 = problem
                        .pending_at(l)
                        .iter()
                        .map(|t| problem.tasks()[t.index()].cost)
                        .sum();
                    let _ = writeln!(*s, "  (= (task-cost {}) {})", name(l), num(cost));
                }
            }
        }
        TaskGrouping::PerTask => {
            for &t in &task.goal_tasks {
                let (tn, at) = (task.tasks.pddl(t).unwrap_or("?"), problem.tasks()[t.index()].at);
                let _ = writeln!(*s, "  (task-at {tn} {})\n  (pending {tn})", name(at));
                if task_costs {
                    let _ = writeln!(*s, "  (= (task-cost {tn}) {})", num(problem.tasks()[t.index()].cost));
                }
            }
        }
    }
}

/// The initial facts of the moves: `connected` (when guarded) and `path-cost` of every finite move.
fn init_moves(s: &mut String, prepared: &PreparedProblem<'_>, task: &PddlTask, objects: &[Node], guarded: bool) {
    let name = |n: Node| task.landmarks.pddl(n).unwrap_or("?");
    for &a in objects {
        for &b in objects {
            let c = move_cost(prepared, task.options.moves, a, b);
            if a != b && c.is_finite() {
                let (na, nb) = (name(a), name(b));
                if guarded {
                    let _ = write!(*s, "  (connected {na} {nb})");
                }
                let _ = writeln!(*s, "  (= (path-cost {na} {nb}) {})", num(c));
            }
        }
    }
}

/// A cost as a PDDL number: plain decimal notation (no exponent, which not every planner reads).
fn num(c: f64) -> String {
    format!("{c}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::CostMatrix;
    use crate::problem::{Position, Progress, TaskProblem, TemporaryLandmark};

    fn problem() -> TaskProblem {
        let inf = f64::INFINITY;
        let rows = vec![vec![0.0, 1.0, inf], vec![1.0, 0.0, 2.0], vec![inf, 2.0, 0.0]];
        let names = ["base", "A", "a"].map(String::from).to_vec();
        let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), "base").unwrap();
        p.set_goal(Some("base")).unwrap();
        p.add_task("a", "pick", 0.0).unwrap();
        p.add_task("a", "scan", 1.5).unwrap();
        p
    }

    #[test]
    fn closure_encoding_lists_only_finite_moves_and_needed_objects() {
        let p = problem();
        let t = PddlWriter::default().write(&PreparedProblem::new(&p));
        assert!(t.problem.contains("(:objects l-base l-a - landmark)"), "{}", t.problem);
        // Every closed move exists, so there is no `connected` guard.
        assert!(t.problem.contains("  (= (path-cost l-base l-a) 3)\n"), "{}", t.problem);
        assert!(!t.problem.contains("connected") && !t.domain.contains("connected"));
        assert!(t.problem.contains("(= (task-cost l-a) 1.5)"));
        assert!(t.problem.contains("(:goal (and (served l-a) (at l-base)))"));
        assert!(t.domain.contains("(increase (total-cost) (task-cost ?l))"));
        assert_eq!(t.landmarks.key("L-A"), Some(Node(2)));
    }

    #[test]
    fn direct_per_task_encoding() {
        let p = problem();
        let options = PddlOptions {
            moves: MoveGraph::Direct,
            tasks: TaskGrouping::PerTask,
        };
        let t = PddlWriter::new(options).write(&PreparedProblem::new(&p));
        assert!(
            t.problem
                .contains("(:objects l-base l-a l-a-2 - landmark t-a-pick t-a-scan - task)"),
            "{}",
            t.problem
        );
        assert!(!t.problem.contains("(connected l-base l-a-2)"));
        assert!(t
            .problem
            .contains("(connected l-base l-a)  (= (path-cost l-base l-a) 1)"));
        assert!(t
            .domain
            .contains(":precondition (and (at ?from) (connected ?from ?to))"));
        assert!(t.problem.contains("(task-at t-a-pick l-a-2)"));
        assert!(t
            .problem
            .contains("(:goal (and (done t-a-pick) (done t-a-scan) (at l-base)))"));
        assert!(t.domain.contains("(:action do-task"));
    }

    #[test]
    fn progress_sets_the_initial_state() {
        let mut p = problem();
        p.set_progress(Progress {
            done: vec![TaskId(1)],
            at: Some(Position::Temporary(TemporaryLandmark {
                name: "robot".into(),
                to: vec![5.0, f64::INFINITY, 1.0],
                from: vec![5.0, 1.0, f64::INFINITY],
            })),
        })
        .unwrap();
        let t = PddlWriter::default().write(&PreparedProblem::new(&p));
        assert!(t.problem.contains("(at l-robot)"));
        assert!(t.problem.contains("(= (path-cost l-robot l-a) 1)"));
        // Only the pending task, which costs nothing, so no task-cost fluent at all.
        assert!(!t.domain.contains("task-cost"));
        assert_eq!(t.goal_tasks, vec![TaskId(0)]);
    }

    #[test]
    fn one_way_closure_keeps_the_guard() {
        let inf = f64::INFINITY;
        let rows = vec![vec![0.0, 1.0], vec![inf, 0.0]];
        let names = ["base", "a"].map(String::from).to_vec();
        let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), "base").unwrap();
        p.add_task("a", "pick", 0.0).unwrap();
        let t = PddlWriter::default().write(&PreparedProblem::new(&p));
        assert!(t
            .problem
            .contains("(connected l-base l-a)  (= (path-cost l-base l-a) 1)"));
        assert!(!t.problem.contains("(connected l-a l-base)"));
        assert!(t.domain.contains("(connected ?from ?to)"));
        assert!(t.problem.contains("(:goal (and (served l-a)))"));
    }
}
