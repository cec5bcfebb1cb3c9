//! Helpers shared by the integration tests: small problems, and rendering a plan as each planner prints it.

#![allow(dead_code)]

use tpp_task::pddl::{MoveGraph, PddlTask, RawAction, TaskGrouping};
use tpp_task::{
    CostMatrix, Node, Position, PreparedProblem, Progress, TaskId, TaskPlan, TaskProblem, TemporaryLandmark,
};

/// Six landmarks with asymmetric costs and missing moves; tasks at `a` (two, one with a cost), `c` and `d`;
/// `e` is a dead end with a task (reachable, but nothing leads back); round trip from `base`.
pub fn small_problem() -> TaskProblem {
    let inf = f64::INFINITY;
    let rows = vec![
        vec![0.0, 3.0, inf, 4.0, 9.0, inf],
        vec![3.5, 0.0, 2.0, 5.0, inf, inf],
        vec![inf, 2.0, 0.0, 1.0, 6.0, 1.0],
        vec![4.0, 5.5, 1.0, 0.0, 7.0, inf],
        vec![9.0, inf, 6.0, 7.0, 0.0, inf],
        vec![inf, inf, inf, inf, inf, 0.0],
    ];
    let names = ["base", "a", "b", "c", "d", "e"].map(String::from).to_vec();
    let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), "base").unwrap();
    p.set_goal(Some("base")).unwrap();
    p.add_task("a", "pick", 0.0).unwrap();
    p.add_task("a", "scan", 1.25).unwrap();
    p.add_task("c", "drop", 0.0).unwrap();
    p.add_task("d", "charge", 0.0).unwrap();
    p.add_task("e", "inspect", 0.0).unwrap();
    p
}

/// [`small_problem`] re-planned from a temporary landmark between `a` and `b`, with `pick` done.
pub fn small_problem_in_progress() -> TaskProblem {
    let mut p = small_problem();
    let inf = f64::INFINITY;
    let temp = TemporaryLandmark {
        name: "robot position".into(),
        to: vec![inf, 1.0, 1.5, inf, inf, inf],
        from: vec![inf, 1.0, 1.5, inf, inf, inf],
    };
    p.set_progress(Progress {
        done: vec![TaskId(0)],
        at: Some(Position::Temporary(temp)),
    })
    .unwrap();
    p
}

/// The actions of `plan` in the encoding of `task` (closed moves between stops, or direct moves).
pub fn render(prepared: &PreparedProblem<'_>, task: &PddlTask, plan: &TaskPlan) -> Vec<RawAction> {
    let name = |n: Node| task.landmarks.pddl(n).unwrap().to_string();
    let mut actions = Vec::new();
    let do_tasks = |actions: &mut Vec<RawAction>, at: Node, tasks: &[TaskId]| match task.options.tasks {
        TaskGrouping::PerLandmark => actions.push(RawAction {
            name: "do-tasks".into(),
            args: vec![name(at)],
        }),
        TaskGrouping::PerTask => {
            for &t in tasks {
                actions.push(RawAction {
                    name: "do-task".into(),
                    args: vec![task.tasks.pddl(t).unwrap().into(), name(at)],
                });
            }
        }
    };
    let mut at = prepared.origin();
    let mut index = 0;
    for v in &plan.visits {
        let target = plan.order[v.index];
        match task.options.moves {
            MoveGraph::Closure => {
                if target != at {
                    actions.push(RawAction {
                        name: "move".into(),
                        args: vec![name(at), name(target)],
                    });
                }
            }
            MoveGraph::Direct => {
                for w in plan.order[index..=v.index].windows(2) {
                    actions.push(RawAction {
                        name: "move".into(),
                        args: vec![name(w[0]), name(w[1])],
                    });
                }
            }
        }
        do_tasks(&mut actions, target, &v.tasks);
        at = target;
        index = v.index;
    }
    let last = *plan.order.last().unwrap();
    match task.options.moves {
        MoveGraph::Closure if last != at => actions.push(RawAction {
            name: "move".into(),
            args: vec![name(at), name(last)],
        }),
        MoveGraph::Closure => {}
        MoveGraph::Direct => {
            for w in plan.order[index..].windows(2) {
                actions.push(RawAction {
                    name: "move".into(),
                    args: vec![name(w[0]), name(w[1])],
                });
            }
        }
    }
    actions
}

fn text(a: &RawAction) -> String {
    std::iter::once(a.name.as_str())
        .chain(a.args.iter().map(String::as_str))
        .collect::<Vec<_>>()
        .join(" ")
}

/// An LPG-td `.SOL` file (upper-case names).
pub fn lpg_sol(actions: &[RawAction]) -> String {
    let mut s = String::from("\n; Version LPG-td-1.4\n; Seed 7\n; MetricValue 1.00\n\n");
    for (i, a) in actions.iter().enumerate() {
        s += &format!("{i}:   ({}) [1]\n", text(a).to_uppercase());
    }
    s
}

/// ENHSP's standard output.
pub fn enhsp_stdout(actions: &[RawAction]) -> String {
    let mut s = String::from("Domain parsed\nProblem parsed\nProblem Solved\n\nFound Plan:\n");
    for (i, a) in actions.iter().enumerate() {
        s += &format!("{i}.0: ({})\n", text(a));
    }
    s += &format!("\nPlan-Length:{}\nMetric (Search):1.0\n", actions.len());
    s
}

/// Metric-FF 2.1's standard output (upper-case names).
pub fn metric_ff_stdout(actions: &[RawAction]) -> String {
    let mut s = String::from("\nff: found legal plan as follows\n");
    for (i, a) in actions.iter().enumerate() {
        let lead = if i == 0 { "step " } else { "     " };
        s += &format!("{lead}{i:4}: {}\n", text(a).to_uppercase());
    }
    s += "plan cost: 1.000000\n\ntime spent:    0.00 seconds total time\n";
    s
}
