//! Fault handling of the external-planner adapters, driven by fake planner scripts: a hang, a crash, garbage,
//! a wrong plan and a "no plan" answer, for LPG-td, ENHSP and Metric-FF; and fakes that print a correct plan
//! in each planner's own format.

#![cfg(unix)]

mod common;

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

use common::{enhsp_stdout, lpg_sol, metric_ff_stdout, render, small_problem};
use tpp_task::pddl::{PddlOptions, PddlWriter};
use tpp_task::{
    Budget, Enhsp, EnhspConfig, Exact, ExternalError, Invocation, Lpg, LpgConfig, MetricFf, MetricFfConfig,
    PreparedProblem, TaskError, TaskPlanner,
};

#[derive(Clone, Copy, Debug)]
enum Kind {
    Lpg,
    Enhsp,
    MetricFf,
}

const KINDS: [Kind; 3] = [Kind::Lpg, Kind::Enhsp, Kind::MetricFf];

/// Writes an executable shell script.
fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, format!("#!/bin/sh\n{body}")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

fn planner(kind: Kind, program: PathBuf, limit: Duration) -> Box<dyn TaskPlanner> {
    let inv = Invocation::program(program);
    match kind {
        Kind::Lpg => Box::new(Lpg::with_invocation(
            LpgConfig {
                time_limit: limit,
                ..LpgConfig::default()
            },
            inv,
        )),
        Kind::Enhsp => Box::new(Enhsp::with_invocation(
            EnhspConfig {
                time_limit: limit,
                ..EnhspConfig::default()
            },
            inv,
        )),
        Kind::MetricFf => Box::new(MetricFf::with_invocation(
            MetricFfConfig {
                time_limit: limit,
                ..MetricFfConfig::default()
            },
            inv,
        )),
    }
}

/// A script that prints `output` the way `kind` delivers plans (LPG-td writes `plan.SOL`).
fn printing(kind: Kind, output: &str) -> String {
    match kind {
        Kind::Lpg => format!("cat > plan.SOL <<'EOF'\n{output}EOF\necho 'Solution found:'\n"),
        Kind::Enhsp | Kind::MetricFf => format!("cat <<'EOF'\n{output}EOF\n"),
    }
}

fn solve(kind: Kind, body: &str, limit: Duration) -> Result<tpp_task::TaskPlan, TaskError> {
    let dir = tempfile::tempdir().unwrap();
    let program = script(dir.path(), "fake-planner", body);
    planner(kind, program, limit).solve(&small_problem(), &Budget::unlimited())
}

fn external(result: Result<tpp_task::TaskPlan, TaskError>) -> ExternalError {
    match result {
        Err(TaskError::External(e)) => e,
        other => panic!("expected an external error, got {other:?}"),
    }
}

#[test]
fn a_hang_is_killed() {
    for kind in KINDS {
        let e = external(solve(kind, "sleep 30\n", Duration::from_millis(300)));
        assert!(matches!(e, ExternalError::TimedOut { .. }), "{kind:?}: {e}");
    }
}

#[test]
fn a_crash_reports_status_and_stderr() {
    for kind in KINDS {
        let e = external(solve(
            kind,
            "echo 'Segmentation fault in search' >&2\nkill -SEGV $$\n",
            Duration::from_secs(20),
        ));
        match e {
            ExternalError::Crashed {
                status, stderr_tail, ..
            } => {
                assert!(status.contains("signal"), "{status}");
                assert!(stderr_tail.contains("Segmentation fault in search"), "{stderr_tail}");
            }
            other => panic!("{kind:?}: {other}"),
        }
        let e = external(solve(
            kind,
            "echo 'out of memory' >&2\nexit 3\n",
            Duration::from_secs(20),
        ));
        assert!(
            matches!(e, ExternalError::Crashed { ref status, .. } if status.contains('3')),
            "{kind:?}: {e}"
        );
    }
}

#[test]
fn garbage_is_unparsable() {
    for kind in KINDS {
        let body = match kind {
            Kind::Lpg => "echo 'zz (MOVE' > plan.SOL\n".to_string(),
            _ => printing(
                kind,
                "Found Plan:\nwhat is this\nPlan-Length:1\nfound legal plan as follows\nstep x: ?\n",
            ),
        };
        let e = external(solve(kind, &body, Duration::from_secs(20)));
        let ok = matches!(e, ExternalError::Unparsable { .. })
            || (matches!(kind, Kind::MetricFf) && matches!(e, ExternalError::PlanInvalid { .. }));
        assert!(ok, "{kind:?}: {e}");
        let e = external(solve(kind, "echo hello world\n", Duration::from_secs(20)));
        assert!(matches!(e, ExternalError::Unparsable { .. }), "{kind:?}: {e}");
    }
}

#[test]
fn a_wrong_plan_is_rejected() {
    let p = small_problem();
    let prepared = PreparedProblem::new(&p);
    let task = PddlWriter::new(PddlOptions::default()).write(&prepared);
    let plan = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
    let mut actions = render(&prepared, &task, &plan);
    // Drop the first task action: the plan no longer does every task.
    let first_task = actions.iter().position(|a| a.name == "do-tasks").unwrap();
    actions.remove(first_task);
    for kind in KINDS {
        let output = match kind {
            Kind::Lpg => lpg_sol(&actions),
            Kind::Enhsp => enhsp_stdout(&actions),
            Kind::MetricFf => metric_ff_stdout(&actions),
        };
        let e = external(solve(kind, &printing(kind, &output), Duration::from_secs(20)));
        assert!(matches!(e, ExternalError::PlanInvalid { .. }), "{kind:?}: {e}");
        assert!(e.to_string().contains("never done"), "{e}");
    }
    // A move through a wall (no such move) is rejected too.
    let wall = "0: (MOVE L-BASE L-E) [1]\n";
    let e = external(solve(Kind::Lpg, &printing(Kind::Lpg, wall), Duration::from_secs(20)));
    assert!(matches!(e, ExternalError::PlanInvalid { .. }), "{e}");
}

#[test]
fn a_correct_plan_is_used_and_its_cost_recomputed() {
    let p = small_problem();
    let prepared = PreparedProblem::new(&p);
    let task = PddlWriter::new(PddlOptions::default()).write(&prepared);
    let best = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
    let actions = render(&prepared, &task, &best);
    for kind in KINDS {
        let output = match kind {
            Kind::Lpg => lpg_sol(&actions),
            Kind::Enhsp => enhsp_stdout(&actions),
            Kind::MetricFf => metric_ff_stdout(&actions),
        };
        // The fake prints a metric of 1.0; the plan's cost comes from the matrix.
        let plan = solve(kind, &printing(kind, &output), Duration::from_secs(20)).unwrap();
        assert_eq!(plan.order, best.order);
        assert_eq!(plan.move_cost, best.move_cost);
        assert!(!plan.optimal);
    }
}

#[test]
fn no_plan_answers_are_unsolvable() {
    let outputs = [
        (
            Kind::Lpg,
            "echo 'The problem is unsolvable since at the fixpoint level the goals are mutex or not reachable'\n",
        ),
        (Kind::Enhsp, "echo 'Problem unsolvable'\necho 'Metric (Search):-1.0'\n"),
        (
            Kind::MetricFf,
            "echo 'ff: goal can be simplified to FALSE. No plan will solve it'\nexit 1\n",
        ),
    ];
    for (kind, body) in outputs {
        let e = external(solve(kind, body, Duration::from_secs(20)));
        assert!(matches!(e, ExternalError::Unsolvable { .. }), "{kind:?}: {e}");
    }
}

#[test]
fn missing_executable_and_trivial_problems() {
    let missing = Invocation::program("/nonexistent/planner");
    let lpg = Lpg::with_invocation(LpgConfig::default(), missing);
    let e = external(lpg.solve(&small_problem(), &Budget::unlimited()));
    assert!(matches!(e, ExternalError::Io { .. }), "{e}");
    // Nothing to do: answered without running the (missing) planner.
    let mut p = small_problem();
    let all = (0..p.tasks().len() as u32).map(tpp_task::TaskId).collect();
    p.set_progress(tpp_task::Progress { done: all, at: None }).unwrap();
    let plan = lpg.solve(&p, &Budget::unlimited()).unwrap();
    assert_eq!(plan.order.len(), 1);
    plan.check(&p).unwrap();
}
