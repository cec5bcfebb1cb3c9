//! The parsers on real planner outputs (`tests/data/`, copied from `interop-samples/`): LPG-td 1.4, ENHSP
//! and Metric-FF 2.1 / 1.0 on the same 8-landmark problem (`prob.pddl`), including the unsolvable variants.
//! Each parsed plan is replayed on that problem and its recomputed cost compared with the printed metric;
//! the native exact solver must be no worse than any of them.

use tpp_task::pddl::parse::{
    lpg_says_unsolvable, parse_bare_plan, parse_enhsp_stdout, parse_lpg_plan, parse_metric_ff_stdout, PlannerOutput,
    RawAction,
};
use tpp_task::{Budget, CostMatrix, Exact, Node, TaskPlan, TaskPlanner, TaskProblem, Visit};

fn data(name: &str) -> String {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The sample problem: l0..l7, a task at l1..l7, round trip from l0, costs from `prob.pddl`.
fn sample_problem() -> TaskProblem {
    let text = data("prob.pddl");
    let mut rows = vec![vec![f64::INFINITY; 8]; 8];
    for (i, row) in rows.iter_mut().enumerate() {
        row[i] = 0.0;
    }
    for fact in text.split("(= (path-cost ").skip(1) {
        let mut it = fact
            .split(|c: char| c.is_whitespace() || c == ')')
            .filter(|s| !s.is_empty());
        let (a, b, c) = (it.next().unwrap(), it.next().unwrap(), it.next().unwrap());
        let idx = |s: &str| s.trim_start_matches('l').parse::<usize>().unwrap();
        rows[idx(a)][idx(b)] = c.parse().unwrap();
    }
    let names = (0..8).map(|i| format!("l{i}")).collect();
    let mut p = TaskProblem::new(names, CostMatrix::from_rows(rows).unwrap(), "l0").unwrap();
    p.set_goal(Some("l0")).unwrap();
    for i in 1..8 {
        p.add_task(&format!("l{i}"), "task", 0.0).unwrap();
    }
    p
}

/// Replays a sample plan (`move ?a ?b`, `do-task ?l`) as a checked [`TaskPlan`].
fn replay(problem: &TaskProblem, actions: &[RawAction]) -> TaskPlan {
    let node = |s: &str| problem.node(s).unwrap_or_else(|| panic!("unknown {s}"));
    let mut order = vec![problem.origin()];
    let mut visits: Vec<Visit> = Vec::new();
    let mut done = vec![false; problem.tasks().len()];
    for a in actions {
        match a.name.as_str() {
            "move" => {
                assert_eq!(node(&a.args[0]), *order.last().unwrap());
                order.push(node(&a.args[1]));
            }
            "do-task" => {
                let at = node(&a.args[0]);
                assert_eq!(at, *order.last().unwrap());
                // ENHSP's anytime plans may do useless tasks at l0, which has none: skip no-ops.
                let tasks: Vec<_> = problem
                    .pending_at(at)
                    .into_iter()
                    .filter(|t| !std::mem::replace(&mut done[t.index()], true))
                    .collect();
                if !tasks.is_empty() {
                    visits.push(Visit {
                        index: order.len() - 1,
                        tasks,
                    });
                }
            }
            other => panic!("unexpected action {other}"),
        }
    }
    let move_cost = order.windows(2).map(|w| problem.cost(w[0], w[1])).sum();
    let plan = TaskPlan {
        order,
        visits,
        move_cost,
        task_cost: 0.0,
        optimal: false,
        solver: "sample".into(),
        unreachable: vec![],
    };
    plan.check(problem).unwrap();
    plan
}

fn plan_of(out: PlannerOutput) -> Vec<RawAction> {
    match out {
        PlannerOutput::Plan(p) => p,
        PlannerOutput::Unsolvable => panic!("expected a plan"),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn lpg_plan_files() {
    let p = sample_problem();
    let quality = plan_of(parse_lpg_plan(&data("lpg_quality_p.SOL")).unwrap());
    assert_eq!(quality.len(), 15);
    assert_eq!(
        quality[0],
        RawAction {
            name: "move".into(),
            args: vec!["l0".into(), "l3".into()]
        }
    );
    // MetricValue 271.79 has two decimals: recompute.
    assert!(close(replay(&p, &quality).move_cost, 271.79, 0.005));
    let n3 = plan_of(parse_lpg_plan(&data("lpg_n3_p_1.SOL")).unwrap());
    assert_eq!(n3.len(), 17);
    assert!(close(replay(&p, &n3).move_cost, 571.34, 0.005));
    assert_eq!(
        parse_lpg_plan(&data("lpg_unsolvable_p_1.SOL")).unwrap(),
        PlannerOutput::Unsolvable
    );
}

#[test]
fn lpg_stdout_markers() {
    assert!(lpg_says_unsolvable(&data("lpg_unsolvable.stdout")));
    assert!(!lpg_says_unsolvable(&data("lpg_quality.stdout")));
    assert!(!lpg_says_unsolvable(&data("lpg_n3.stdout")));
}

#[test]
fn enhsp_outputs() {
    let p = sample_problem();
    let default = plan_of(parse_enhsp_stdout(&data("enhsp_default.stdout")).unwrap());
    assert_eq!(default.len(), 15);
    assert!(close(replay(&p, &default).move_cost, 487.768, 1e-3));
    let sp = parse_bare_plan(&data("enhsp_default_sp.txt")).unwrap();
    assert_eq!(sp, default);
    // Anytime: the last block is the best, even though the run ends with "Problem unsolvable".
    let anytime = plan_of(parse_enhsp_stdout(&data("enhsp_anytime.stdout")).unwrap());
    assert_eq!(
        anytime[0],
        RawAction {
            name: "do-task".into(),
            args: vec!["l0".into()]
        }
    );
    assert!(close(replay(&p, &anytime).move_cost, 271.78702, 1e-3));
    assert_eq!(
        parse_enhsp_stdout(&data("enhsp_unsolvable.stdout")).unwrap(),
        PlannerOutput::Unsolvable
    );
}

#[test]
fn metric_ff_outputs() {
    let p = sample_problem();
    let v21 = plan_of(parse_metric_ff_stdout(&data("metricff21_default.stdout")).unwrap());
    assert_eq!(v21.len(), 15);
    assert!(close(replay(&p, &v21).move_cost, 425.313019, 1e-3));
    let v10 = plan_of(parse_metric_ff_stdout(&data("metricff10_O.stdout")).unwrap());
    assert_eq!(v10.len(), 15);
    assert_eq!(
        v10[14],
        RawAction {
            name: "move".into(),
            args: vec!["l5".into(), "l0".into()]
        }
    );
    replay(&p, &v10);
    assert_eq!(
        parse_metric_ff_stdout(&data("metricff21_goal_false.stdout")).unwrap(),
        PlannerOutput::Unsolvable
    );
}

#[test]
fn exact_beats_every_sample_plan() {
    let p = sample_problem();
    let plan = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
    plan.check(&p).unwrap();
    assert_eq!(plan.order.first(), Some(&Node(0)));
    // The best plan any planner printed for this problem is ENHSP anytime's 271.78702.
    assert!(plan.move_cost <= 271.78702 + 1e-9, "{}", plan.move_cost);
}
