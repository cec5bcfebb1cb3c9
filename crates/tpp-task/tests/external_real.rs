//! The real LPG-td and ENHSP (from `TPP_LPG` / `TPP_ENHSP_JAR`, or the pip packages `up-lpg` / `up-enhsp`),
//! on tiny problems. These tests FAIL when a planner cannot be found, unless `TPP_SKIP_EXTERNAL=1`. The real
//! Metric-FF test runs only when `TPP_METRIC_FF` is set.

mod common;

use std::time::Duration;

use common::{small_problem, small_problem_in_progress};
use tpp_task::generate::{random_problem, GeneratorConfig};
use tpp_task::heuristic::rng_from_seed;
use tpp_task::pddl::{MoveGraph, PddlOptions, TaskGrouping};
use tpp_task::{
    Budget, Enhsp, EnhspConfig, Exact, Lpg, LpgConfig, LpgMode, MetricFf, MetricFfConfig, Node, TaskPlan, TaskPlanner,
    TaskProblem,
};

fn skip() -> bool {
    std::env::var("TPP_SKIP_EXTERNAL").is_ok_and(|v| v == "1")
}

fn budget() -> Budget {
    Budget::with_time_limit(Duration::from_secs(60))
}

/// Solves with `planner`, checks the plan, and compares it with the optimum.
fn solve_and_check(planner: &dyn TaskPlanner, problem: &TaskProblem) -> TaskPlan {
    let plan = planner
        .solve(problem, &budget())
        .unwrap_or_else(|e| panic!("{}: {e}", planner.name()));
    plan.check(problem).unwrap();
    let opt = Exact::default().solve(problem, &Budget::unlimited()).unwrap();
    assert_eq!(plan.unreachable, opt.unreachable);
    assert!(
        plan.move_cost >= opt.move_cost - 1e-9,
        "{} below the optimum {}",
        plan.move_cost,
        opt.move_cost
    );
    assert_eq!(plan.solver, planner.name());
    assert!(!plan.optimal);
    plan
}

#[test]
fn lpg_quality_and_speed() {
    if skip() {
        return;
    }
    let p = small_problem();
    let plan = solve_and_check(&Lpg::new(LpgConfig::default()), &p);
    assert_eq!(plan.unreachable, vec![Node(5)]);
    let speed = LpgConfig {
        mode: LpgMode::Speed,
        seed: 3,
        ..LpgConfig::default()
    };
    solve_and_check(&Lpg::new(speed), &p);
}

#[test]
fn lpg_incremental_direct_per_task_from_progress() {
    if skip() {
        return;
    }
    let config = LpgConfig {
        mode: LpgMode::Incremental { plans: 3 },
        time_limit: Duration::from_secs(6),
        pddl: PddlOptions {
            moves: MoveGraph::Direct,
            tasks: TaskGrouping::PerTask,
        },
        ..LpgConfig::default()
    };
    let plan = solve_and_check(&Lpg::new(config), &small_problem_in_progress());
    assert_eq!(plan.order[0], Node(6));
}

#[test]
fn enhsp_default_and_per_task() {
    if skip() {
        return;
    }
    let p = small_problem();
    solve_and_check(&Enhsp::new(EnhspConfig::default()), &p);
    let config = EnhspConfig {
        pddl: PddlOptions {
            moves: MoveGraph::Direct,
            tasks: TaskGrouping::PerTask,
        },
        ..EnhspConfig::default()
    };
    solve_and_check(&Enhsp::new(config), &small_problem_in_progress());
}

#[test]
fn enhsp_optimal_mode_finds_the_optimum() {
    if skip() {
        return;
    }
    let p = random_problem(&GeneratorConfig::new(5), &mut rng_from_seed(4));
    let config = EnhspConfig {
        planner: Some("opt-hrmax".into()),
        ..EnhspConfig::default()
    };
    let plan = solve_and_check(&Enhsp::new(config), &p);
    let opt = Exact::default().solve(&p, &Budget::unlimited()).unwrap();
    // ENHSP's optimal search is optimal up to its float arithmetic.
    assert!(
        (plan.move_cost - opt.move_cost).abs() <= 1e-3 * opt.move_cost,
        "{} vs {}",
        plan.move_cost,
        opt.move_cost
    );
}

#[test]
fn metric_ff_when_configured() {
    if std::env::var_os("TPP_METRIC_FF").is_none() {
        return;
    }
    solve_and_check(&MetricFf::new(MetricFfConfig::default()), &small_problem());
    solve_and_check(&MetricFf::new(MetricFfConfig::default()), &small_problem_in_progress());
}
