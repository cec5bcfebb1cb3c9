//! From a parsed plan back to a [`TaskPlan`]: names mapped back to nodes and tasks, the plan simulated
//! against the problem (never trusting the planner), closed moves expanded, and costs recomputed from the
//! matrix.

use thiserror::Error;

use crate::ids::{Node, TaskId};
use crate::pddl::parse::RawAction;
use crate::pddl::write::{MoveGraph, PddlTask, TaskGrouping};
use crate::prepared::PreparedProblem;
use crate::task_plan::{TaskPlan, Visit};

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
    let mut replay = Replay {
        prepared,
        task,
        at: prepared.origin(),
        order: vec![prepared.origin()],
        visits: Vec::new(),
        done: vec![false; prepared.problem().tasks().len()],
    };
    for (step, action) in actions.iter().enumerate() {
        replay.step(action).map_err(|reason| DecodeError { step, reason })?;
    }
    replay.check_end().map_err(|reason| DecodeError {
        step: actions.len(),
        reason,
    })?;
    Ok(prepared.finish(replay.order, replay.visits, false, solver))
}

/// The simulation of a plan: where the robot is, the direct moves so far, the visits and the tasks done.
struct Replay<'a, 'p> {
    prepared: &'a PreparedProblem<'p>,
    task: &'a PddlTask,
    at: Node,
    order: Vec<Node>,
    visits: Vec<Visit>,
    done: Vec<bool>,
}

impl Replay<'_, '_> {
    fn node(&self, name: &str) -> Result<Node, String> {
        self.task
            .landmarks
            .key(name)
            .ok_or_else(|| format!("unknown landmark object {name:?}"))
    }

    fn name_of(&self, n: Node) -> String {
        self.prepared.problem().name(n).to_string()
    }

    /// One action; the error is the reason it is wrong.
    fn step(&mut self, action: &RawAction) -> Result<(), String> {
        let grouping = self.task.options.tasks;
        match (action.name.as_str(), action.args.as_slice()) {
            ("move", [from, to]) => self.move_to(from, to),
            ("do-tasks", [l]) if grouping == TaskGrouping::PerLandmark => self.do_tasks(l),
            ("do-task", [t, l]) if grouping == TaskGrouping::PerTask => self.do_task(t, l),
            (name, args) => Err(format!("unexpected action ({name} {}) for this domain", args.join(" "))),
        }
    }

    fn move_to(&mut self, from: &str, to: &str) -> Result<(), String> {
        let (from, to) = (self.node(from)?, self.node(to)?);
        if from != self.at {
            return Err(format!(
                "moves from \"{}\" but the robot is at \"{}\"",
                self.name_of(from),
                self.name_of(self.at)
            ));
        }
        if from == to {
            return Ok(());
        }
        let leg = match self.task.options.moves {
            MoveGraph::Closure => self.prepared.closure().expand(from, to),
            MoveGraph::Direct => self
                .prepared
                .problem()
                .cost(from, to)
                .is_finite()
                .then(|| vec![from, to]),
        };
        let leg = leg.ok_or_else(|| format!("no move from \"{}\" to \"{}\"", self.name_of(from), self.name_of(to)))?;
        self.order.extend_from_slice(&leg[1..]);
        self.at = to;
        Ok(())
    }

    fn do_tasks(&mut self, l: &str) -> Result<(), String> {
        let l = self.node(l)?;
        if l != self.at {
            return Err(format!(
                "does the tasks of \"{}\" at \"{}\"",
                self.name_of(l),
                self.name_of(self.at)
            ));
        }
        let problem = self.prepared.problem();
        let tasks: Vec<TaskId> = self
            .task
            .goal_tasks
            .iter()
            .copied()
            .filter(|t| problem.tasks()[t.index()].at == l && !self.done[t.index()])
            .collect();
        for t in &tasks {
            self.done[t.index()] = true;
        }
        push_visit(&mut self.visits, self.order.len() - 1, tasks);
        Ok(())
    }

    fn do_task(&mut self, t: &str, l: &str) -> Result<(), String> {
        let id = self
            .task
            .tasks
            .key(t)
            .ok_or_else(|| format!("unknown task object {t:?}"))?;
        let problem = self.prepared.problem();
        let (l, owner) = (self.node(l)?, problem.tasks()[id.index()].at);
        if l != owner || l != self.at {
            return Err(format!(
                "does task \"{}\" of \"{}\" at \"{}\"",
                problem.tasks()[id.index()].name,
                self.name_of(owner),
                self.name_of(self.at)
            ));
        }
        if !std::mem::replace(&mut self.done[id.index()], true) {
            push_visit(&mut self.visits, self.order.len() - 1, vec![id]);
        }
        Ok(())
    }

    /// Every task done and the robot at the goal.
    fn check_end(&self) -> Result<(), String> {
        let problem = self.prepared.problem();
        if let Some(&t) = self.task.goal_tasks.iter().find(|t| !self.done[t.index()]) {
            let task = &problem.tasks()[t.index()];
            return Err(format!(
                "task \"{}\" at \"{}\" is never done",
                task.name,
                problem.name(task.at)
            ));
        }
        match self.prepared.goal() {
            Some(goal) if self.at != goal => {
                Err(format!("the plan ends away from the goal \"{}\"", problem.name(goal)))
            }
            _ => Ok(()),
        }
    }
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
