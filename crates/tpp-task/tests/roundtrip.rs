//! Round trips through PDDL: write the problem, render the optimal plan as LPG-td, ENHSP and Metric-FF print
//! plans, parse it, decode it, and get the same plan back, for every encoding.

mod common;

use common::{enhsp_stdout, lpg_sol, metric_ff_stdout, render, small_problem, small_problem_in_progress};
use tpp_task::generate::{random_problem, GeneratorConfig};
use tpp_task::heuristic::rng_from_seed;
use tpp_task::pddl::parse::{parse_enhsp_stdout, parse_lpg_plan, parse_metric_ff_stdout, PlannerOutput};
use tpp_task::pddl::{decode, MoveGraph, PddlOptions, PddlWriter, TaskGrouping};
use tpp_task::{Budget, Exact, Node, PreparedProblem, TaskPlanner, TaskProblem};

fn encodings() -> Vec<PddlOptions> {
    let mut v = Vec::new();
    for moves in [MoveGraph::Closure, MoveGraph::Direct] {
        for tasks in [TaskGrouping::PerLandmark, TaskGrouping::PerTask] {
            v.push(PddlOptions { moves, tasks });
        }
    }
    v
}

fn round_trip(problem: &TaskProblem) {
    let plan = Exact::default().solve(problem, &Budget::unlimited()).unwrap();
    let prepared = PreparedProblem::new(problem);
    for options in encodings() {
        let task = PddlWriter::new(options).write(&prepared);
        let actions = render(&prepared, &task, &plan);
        let printed = [
            parse_lpg_plan(&lpg_sol(&actions)).unwrap(),
            parse_enhsp_stdout(&enhsp_stdout(&actions)).unwrap(),
            parse_metric_ff_stdout(&metric_ff_stdout(&actions)).unwrap(),
        ];
        for output in printed {
            let PlannerOutput::Plan(parsed) = output else {
                panic!("expected a plan")
            };
            assert_eq!(parsed, actions, "{options:?}");
            let back = decode(&prepared, &task, &parsed, "round-trip").unwrap();
            back.check(problem).unwrap();
            assert_eq!(back.order, plan.order, "{options:?}");
            assert_eq!(back.visits, plan.visits, "{options:?}");
            assert_eq!(back.move_cost, plan.move_cost);
            assert_eq!(back.task_cost, plan.task_cost);
            assert_eq!(back.unreachable, plan.unreachable);
        }
    }
}

#[test]
fn small_problem_round_trips() {
    let p = small_problem();
    let plan = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
    // `e` is a dead end on a round trip.
    assert_eq!(plan.unreachable, vec![Node(5)]);
    round_trip(&p);
}

#[test]
fn progress_round_trips() {
    let p = small_problem_in_progress();
    let plan = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
    assert_eq!(plan.order[0], Node(6));
    round_trip(&p);
}

#[test]
fn random_problems_round_trip() {
    for seed in 0..8 {
        let mut config = GeneratorConfig::new(2 + seed as usize);
        config.extra_landmarks = 2;
        config.missing = 0.3;
        config.round_trip = seed % 2 == 0;
        round_trip(&random_problem(&config, &mut rng_from_seed(seed)));
    }
}

#[test]
fn names_are_valid_pddl_and_map_back() {
    let p = small_problem_in_progress();
    let task = PddlWriter::default().write(&PreparedProblem::new(&p));
    for (id, node) in task.landmarks.iter() {
        assert!(id.starts_with("l-"));
        assert!(
            id.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_'),
            "{id}"
        );
        assert_eq!(task.landmarks.key(&id.to_uppercase()), Some(node));
    }
    assert_eq!(task.landmarks.pddl(Node(6)), Some("l-robot_position"));
}
