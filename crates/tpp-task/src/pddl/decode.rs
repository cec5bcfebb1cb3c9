//! From a parsed plan back to a [`TaskPlan`]: names mapped back to nodes and tasks, the plan simulated
//! against the problem (never trusting the planner), closed moves expanded, and costs recomputed from the
//! matrix.

use thiserror::Error;

use crate::ids::{Node, TaskId};
use crate::pddl::parse::RawAction;
use crate::pddl::write::{MoveGraph, PddlTask, TaskGrouping};
use crate::plan::{TaskPlan, Visit};
use crate::prepared::PreparedProblem;

/// Why a parsed plan is not a plan for the problem.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("step {step}: {reason}")]
pub struct DecodeError {
    /// The step (0-based; the plan's length for a problem at the end).
    pub step: usize,
    /// What is wrong.
    pub reason: String,
}

/// Simulates `actions` on the problem that `task` encodes and returns the plan as direct moves.
/// No-op steps are dropped: a move to where the robot already is, and a task action at a landmark whose tasks
/// are all done.
///
/// # Errors
/// [`DecodeError`] for an unknown action or object, a move from elsewhere or through a missing move, a task
/// done away from its landmark, or a plan that leaves a task undone or ends away from the goal.
pub fn decode(
    prepared: &PreparedProblem<'_>,
    task: &PddlTask,
    actions: &[RawAction],
    solver: &str,
) -> Result<TaskPlan, DecodeError> {
    let problem = prepared.problem();
    let mut at = prepared.origin();
    let mut order = vec![at];
    let mut visits: Vec<Visit> = Vec::new();
    let mut done = vec![false; problem.tasks().len()];
    for (step, action) in actions.iter().enumerate() {
        let fail = |reason: String| DecodeError { step, reason };
        let node = |name: &str| {
            task.landmarks
                .key(name)
                .ok_or_else(|| fail(format!("unknown landmark object {name:?}")))
        };
        let name_of = |n: Node| problem.name(n).to_string();
        match (action.name.as_str(), action.args.as_slice()) {
            ("move", [from, to]) => {
                let (from, to) = (node(from)?, node(to)?);
                if from != at {
                    return Err(fail(format!(
                        "moves from \"{}\" but the robot is at \"{}\"",
                        name_of(from),
                        name_of(at)
                    )));
                }
                if from == to {
                    continue;
                }
                let leg = match task.options.moves {
                    MoveGraph::Closure => prepared.closure().expand(from, to),
                    MoveGraph::Direct => problem.cost(from, to).is_finite().then(|| vec![from, to]),
                };
                let leg =
                    leg.ok_or_else(|| fail(format!("no move from \"{}\" to \"{}\"", name_of(from), name_of(to))))?;
                order.extend_from_slice(&leg[1..]);
                at = to;
            }
            ("do-tasks", [l]) if task.options.tasks == TaskGrouping::PerLandmark => {
                let l = node(l)?;
                if l != at {
                    return Err(fail(format!(
                        "does the tasks of \"{}\" at \"{}\"",
                        name_of(l),
                        name_of(at)
                    )));
                }
                let tasks: Vec<TaskId> = task
                    .goal_tasks
                    .iter()
                    .copied()
                    .filter(|t| problem.tasks()[t.index()].at == l && !done[t.index()])
                    .collect();
                for t in &tasks {
                    done[t.index()] = true;
                }
                push_visit(&mut visits, order.len() - 1, tasks);
            }
            ("do-task", [t, l]) if task.options.tasks == TaskGrouping::PerTask => {
                let id = task
                    .tasks
                    .key(t)
                    .ok_or_else(|| fail(format!("unknown task object {t:?}")))?;
                let (l, owner) = (node(l)?, problem.tasks()[id.index()].at);
                if l != owner || l != at {
                    return Err(fail(format!(
                        "does task \"{}\" of \"{}\" at \"{}\"",
                        problem.tasks()[id.index()].name,
                        name_of(owner),
                        name_of(at)
                    )));
                }
                if !std::mem::replace(&mut done[id.index()], true) {
                    push_visit(&mut visits, order.len() - 1, vec![id]);
                }
            }
            (name, args) => {
                return Err(fail(format!(
                    "unexpected action ({name} {}) for this domain",
                    args.join(" ")
                )));
            }
        }
    }
    let end = actions.len();
    if let Some(&t) = task.goal_tasks.iter().find(|t| !done[t.index()]) {
        let task = &problem.tasks()[t.index()];
        return Err(DecodeError {
            step: end,
            reason: format!("task \"{}\" at \"{}\" is never done", task.name, problem.name(task.at)),
        });
    }
    if let Some(goal) = prepared.goal() {
        if at != goal {
            return Err(DecodeError {
                step: end,
                reason: format!("the plan ends away from the goal \"{}\"", problem.name(goal)),
            });
        }
    }
    Ok(prepared.finish(order, visits, false, solver))
}

fn push_visit(visits: &mut Vec<Visit>, index: usize, tasks: Vec<TaskId>) {
    if tasks.is_empty() {
        return;
    }
    match visits.last_mut() {
        Some(last) if last.index == index => last.tasks.extend(tasks),
        _ => visits.push(Visit { index, tasks }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::CostMatrix;
    use crate::pddl::write::{PddlOptions, PddlWriter};
    use crate::problem::TaskProblem;

    fn act(name: &str, args: &[&str]) -> RawAction {
        RawAction {
            name: name.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
        }
    }

    fn problem() -> TaskProblem {
        let inf = f64::INFINITY;
        let rows = vec![vec![0.0, 1.0, inf], vec![1.0, 0.0, 2.0], vec![inf, 2.0, 0.0]];
        let names = ["base", "mid", "far"].map(String::from).to_vec();
        let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), "base").unwrap();
        p.set_goal(Some("base")).unwrap();
        p.add_task("far", "pick", 0.5).unwrap();
        p
    }

    #[test]
    fn closed_moves_expand_and_costs_are_recomputed() {
        let p = problem();
        let prep = PreparedProblem::new(&p);
        let task = PddlWriter::default().write(&prep);
        let plan = [
            act("move", &["l-base", "l-far"]),
            act("do-tasks", &["l-far"]),
            act("move", &["l-far", "l-base"]),
        ];
        let plan = decode(&prep, &task, &plan, "t").unwrap();
        assert_eq!(plan.order, vec![Node(0), Node(1), Node(2), Node(1), Node(0)]);
        assert_eq!(plan.move_cost, 6.0);
        assert_eq!(plan.task_cost, 0.5);
        plan.check(&p).unwrap();
    }

    #[test]
    fn rejects_bad_plans() {
        let p = problem();
        let prep = PreparedProblem::new(&p);
        let direct = PddlWriter::new(PddlOptions {
            moves: MoveGraph::Direct,
            tasks: TaskGrouping::PerLandmark,
        });
        let task = direct.write(&prep);
        let cases: [&[RawAction]; 5] = [
            &[act("move", &["l-base", "l-far"])],
            &[act("move", &["l-mid", "l-far"])],
            &[act("move", &["l-base", "l-mid"]), act("do-tasks", &["l-far"])],
            &[act("move", &["l-base", "l-mid"]), act("move", &["l-mid", "l-base"])],
            &[act("fly", &["l-base"])],
        ];
        for case in cases {
            assert!(decode(&prep, &task, case, "t").is_err(), "{case:?}");
        }
        let ok = [
            act("move", &["l-base", "l-mid"]),
            act("move", &["l-mid", "l-far"]),
            act("do-tasks", &["l-far"]),
            act("do-tasks", &["l-far"]),
            act("move", &["l-far", "l-mid"]),
            act("move", &["l-mid", "l-base"]),
        ];
        let plan = decode(&prep, &task, &ok, "t").unwrap();
        assert_eq!(plan.visits.len(), 1);
        plan.check(&p).unwrap();
    }
}
