//! The task planner alternating with the post-processing of the pairs its order uses (the parent module's
//! "Post-processing that does not grow with N^2"), and the last word when the deadline cut that short.

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use tpp_geom::{LandmarkId, Real, World};
use tpp_task::{Node, TaskPlan, TaskProblem};
use tpp_trrt::PlannedPath;

use super::{
    BaseError, Deadline, PathLayer, FIRST_SOLVE_SHARE, POST_ROUNDS, POST_SHARE, SETTLE_ROUNDS, SETTLE_SHARE,
    SPARE_MARGIN, SPARE_ROUNDS, TASK_MIN_MS,
};
use crate::mission::{task_problem, PairPaths, RobotAt, TaskBook};
use crate::solver::{Solved, TaskSolver};

/// The landmark pairs (lower index first) that the moves of `plan` use, in order, without repeats.
fn used_pairs(plan: &TaskPlan, n: usize) -> Vec<(usize, usize)> {
    let mut used: Vec<(usize, usize)> = Vec::new();
    for w in plan.order.windows(2) {
        let (a, b) = (w[0].index(), w[1].index());
        if a < n && b < n && a != b && !used.contains(&(a.min(b), a.max(b))) {
            used.push((a.min(b), a.max(b)));
        }
    }
    used
}

/// Task planning alternating with the post-processing of the pairs its order uses (see the module docs),
/// until the order uses only post-processed pairs, [`POST_ROUNDS`] rounds or the deadline's
/// [`POST_SHARE`]. The first solve, on raw search costs, is capped at [`FIRST_SOLVE_SHARE`] of the budget
/// (its order only picks the pairs to post-process); every later one starts warm from the order before.
pub(super) fn plan_tasks(
    world: &World,
    layer: &mut PathLayer,
    book: &TaskBook,
    at: &RobotAt,
    solver: &TaskSolver,
    deadline: &Deadline,
    warm: Option<&[Node]>,
) -> Result<(PairPaths, TaskProblem, Solved), BaseError> {
    let n = layer.landmark_count();
    let until = deadline.at(POST_SHARE);
    // Routes through other trees first: on a map of rooms they are most of what a short budget gains.
    layer
        .planner
        .refresh_roadmap(tpp_trrt::defaults::ROADMAP_NEAREST, until);
    let mut pairs = layer.pair_estimates();
    let min_end = || Instant::now() + Duration::from_millis(TASK_MIN_MS);
    let task_until = until.map(|u| u.max(min_end()));
    let mut warm: Option<Vec<Node>> = warm.map(<[Node]>::to_vec);
    let mut round = 0;
    loop {
        let began = Instant::now();
        let problem = task_problem(world, &pairs, book, at)?;
        // The task planner may use the time up to the final share; the first round at most its cap.
        let solve_until = match (round, deadline.after(began, FIRST_SOLVE_SHARE)) {
            (0, Some(cap)) => task_until.map(|u| u.min(cap.max(min_end()))),
            _ => task_until,
        };
        let solved = solver.solve_by(&problem, warm.as_deref(), solve_until)?;
        let used = used_pairs(&solved.plan, n);
        round += 1;
        // Another round needs time for post-processing and one more solve like this one.
        let solve_time = began.elapsed();
        let late = until.is_some_and(|u| Instant::now() + solve_time.mul_f64(2.0) >= u);
        let changed = layer.process_pairs(&used, &mut pairs, until);
        if changed == 0 || round >= POST_ROUNDS || late {
            return settle(world, layer, (book, at), solver, pairs, (problem, solved), deadline);
        }
        warm = Some(solved.plan.order.clone());
    }
}

/// [`plan_tasks`], then, with a wall-clock budget, while what is left before [`POST_SHARE`] exceeds
/// [`SPARE_MARGIN`] times what the last planning took by at least half of that: growth into the spare time
/// (when `may_grow`) and planning again, warm; at most [`SPARE_ROUNDS`] times. The plan that serves the
/// most landmarks, then the cheapest in exact costs, is kept. Returns it and the iterations grown.
pub(super) fn plan_with_spare_time(
    world: &World,
    layer: &mut PathLayer,
    (book, at): (&TaskBook, &RobotAt),
    solver: &TaskSolver,
    deadline: &Deadline,
    may_grow: bool,
) -> Result<((PairPaths, TaskProblem, Solved), u64), BaseError> {
    let began = Instant::now();
    let mut best = plan_tasks(world, layer, book, at, solver, deadline, None)?;
    let mut phase = began.elapsed();
    let mut grown = 0;
    let Some(post_end) = deadline.at(POST_SHARE).filter(|_| may_grow) else {
        return Ok((best, grown));
    };
    let n = layer.landmark_count();
    for _ in 0..SPARE_ROUNDS {
        let Some(grow_end) = post_end.checked_sub(phase.mul_f64(SPARE_MARGIN)) else {
            break;
        };
        if grow_end <= Instant::now() + phase.mul_f64(0.25) {
            break;
        }
        grown += layer.grow_for_plan(deadline.budget, Some(grow_end)).iterations;
        let again_began = Instant::now();
        let warm = best.2.plan.order.clone();
        let again = plan_tasks(world, layer, book, at, solver, deadline, Some(&warm))?;
        phase = again_began.elapsed();
        if plan_key(&again, n) < plan_key(&best, n) {
            best = again;
        }
    }
    Ok((best, grown))
}

/// (landmarks not served, cost of the order's pairs as `pairs` prices them): smaller is better.
fn plan_key((pairs, _, solved): &(PairPaths, TaskProblem, Solved), n: usize) -> (usize, Real) {
    (
        solved.plan.unreachable.len(),
        pairs_cost(pairs, &used_pairs(&solved.plan, n)),
    )
}

/// The cost of the pairs `used` as `pairs` prices them.
fn pairs_cost(pairs: &PairPaths, used: &[(usize, usize)]) -> Real {
    used.iter().map(|&(a, b)| pairs.cost(a, b)).sum()
}

/// The last word of [`plan_tasks`]: while the order uses pairs whose post-processing the deadline cut off
/// (their paths raw tree paths, their costs search costs, which a raw path near a wall exceeds many times
/// once scored exactly), those paths are scored exactly and the task planner runs again, warm, on what
/// would really leave the program; at most [`SETTLE_ROUNDS`] times, until [`SETTLE_SHARE`]. Of the orders
/// seen, the one cheapest in exact costs is kept.
fn settle(
    world: &World,
    layer: &mut PathLayer,
    (book, at): (&TaskBook, &RobotAt),
    solver: &TaskSolver,
    mut pairs: PairPaths,
    last: (TaskProblem, Solved),
    deadline: &Deadline,
) -> Result<(PairPaths, TaskProblem, Solved), BaseError> {
    let n = layer.landmark_count();
    let until = deadline.at(SETTLE_SHARE);
    let mut seen = vec![last];
    let mut exact = BTreeSet::new();
    for _ in 0..SETTLE_ROUNDS {
        let latest = &seen[seen.len() - 1].1.plan;
        let rescored = score_raw_pairs(layer, &mut pairs, &mut exact, &used_pairs(latest, n));
        if rescored == 0 || until.is_some_and(|u| Instant::now() >= u) {
            break;
        }
        let problem = task_problem(world, &pairs, book, at)?;
        let end = until.map(|u| u.max(Instant::now() + Duration::from_millis(TASK_MIN_MS)));
        let solved = solver.solve_by(&problem, Some(&latest.order), end)?;
        seen.push((problem, solved));
    }
    if seen.len() == 1 {
        let (problem, solved) = seen.pop().expect("one order");
        return Ok((pairs, problem, solved));
    }
    let mut best: Option<(Real, usize)> = None;
    for (k, (_, solved)) in seen.iter().enumerate() {
        let used = used_pairs(&solved.plan, n);
        score_raw_pairs(layer, &mut pairs, &mut exact, &used);
        let cost = pairs_cost(&pairs, &used);
        if best.is_none_or(|(c, _)| cost < c) {
            best = Some((cost, k));
        }
    }
    let (problem, solved) = seen.swap_remove(best.map_or(0, |(_, k)| k));
    Ok((pairs, problem, solved))
}

/// Scores exactly the paths of `used` pairs that are raw tree paths (not the pair's post-processed path),
/// in place in `pairs`, and adds them to `exact` (pairs in it are skipped); returns how many there were.
fn score_raw_pairs(
    layer: &PathLayer,
    pairs: &mut PairPaths,
    exact: &mut BTreeSet<(usize, usize)>,
    used: &[(usize, usize)],
) -> usize {
    let mut rescored = 0;
    for &(a, b) in used {
        if !exact.insert((a, b)) {
            continue;
        }
        let processed = layer
            .planner
            .processed_path(LandmarkId::from_index(a), LandmarkId::from_index(b));
        if processed.is_some_and(|p| p.cost == pairs.cost(a, b)) {
            continue;
        }
        let Some(raw) = pairs.stored(a, b).cloned() else {
            continue;
        };
        pairs.set(a, b, PlannedPath::score(raw.points, &layer.space));
        rescored += 1;
    }
    rescored
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::PlanBudget;
    use crate::solver::TaskPlannerKind;

    /// Four landmarks round a wall with a narrow gap: raw tree paths pass near obstacles, where the
    /// clearance field's search costs differ from the exact ones.
    const WORLD: &str = r#"
        name = "gap"
        [bounds]
        min = [0.0, 0.0]
        max = [30.0, 20.0]
        [[obstacles]]
        shape = "rect"
        min = [14.0, 0.0]
        max = [16.0, 9.0]
        [[obstacles]]
        shape = "rect"
        min = [14.0, 11.0]
        max = [16.0, 20.0]
        [[landmarks]]
        name = "base"
        at = [3.0, 15.0]
        [[landmarks]]
        name = "a"
        at = [27.0, 15.0]
        tasks = ["pick"]
        [[landmarks]]
        name = "b"
        at = [27.0, 3.0]
        tasks = ["drop"]
        [[landmarks]]
        name = "c"
        at = [3.0, 3.0]
        tasks = ["scan"]
        [mission]
        start = "base"
        goal = "base"
    "#;

    fn exact_cost(layer: &PathLayer, pairs: &PairPaths, (a, b): (usize, usize)) -> Real {
        layer.space.score_path(&pairs.stored(a, b).expect("a path").points).cost
    }

    /// Regression: when the deadline cut post-processing off, the order could use raw tree paths priced at
    /// their search costs, and the plan then cost several times what the task planner saw. Settled, every
    /// pair the order uses is priced at the exact cost of the path that leaves the program.
    #[test]
    fn a_settled_order_sees_the_exact_costs_of_its_raw_paths() {
        let world = tpp_geom::parse_world(WORLD, std::path::Path::new("gap.toml")).unwrap();
        let mut layer = PathLayer::new(&world, 3).unwrap();
        layer.grow(6000);
        let (book, at) = (TaskBook::new(&world), RobotAt::Landmark(world.mission.start));
        let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
        let pairs = layer.pair_estimates();
        let problem = task_problem(&world, &pairs, &book, &at).unwrap();
        let solved = solver.solve_by(&problem, None, None).unwrap();
        let n = layer.landmark_count();
        let used = used_pairs(&solved.plan, n);
        assert!(
            used.iter()
                .any(|&p| exact_cost(&layer, &pairs, p) != pairs.cost(p.0, p.1)),
            "raw paths are priced at search costs"
        );
        let deadline = Deadline::new(Instant::now(), PlanBudget::Iterations(6000));
        let settled = (book, at);
        let (pairs, _, solved) = settle(
            &world,
            &mut layer,
            (&settled.0, &settled.1),
            &solver,
            pairs,
            (problem, solved),
            &deadline,
        )
        .unwrap();
        for p in used_pairs(&solved.plan, n) {
            assert_eq!(exact_cost(&layer, &pairs, p), pairs.cost(p.0, p.1), "pair {p:?}");
        }
    }

    /// A wall-clock plan that planned in milliseconds grows into the rest of its budget and plans again,
    /// answering before the deadline; with a sealed landmark (`may_grow` false) it does not grow.
    #[test]
    fn spare_time_goes_into_growth() {
        let world = tpp_geom::parse_world(WORLD, std::path::Path::new("gap.toml")).unwrap();
        let (book, at) = (TaskBook::new(&world), RobotAt::Landmark(world.mission.start));
        let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
        for may_grow in [false, true] {
            let mut layer = PathLayer::new(&world, 3).unwrap();
            layer.grow(6000);
            let began = Instant::now();
            let deadline = Deadline::new(began, PlanBudget::from_secs(0.5));
            let (_, grown) =
                plan_with_spare_time(&world, &mut layer, (&book, &at), &solver, &deadline, may_grow).unwrap();
            assert!(began.elapsed() < Duration::from_millis(500), "{:?}", began.elapsed());
            assert_eq!(grown > 0, may_grow, "{grown}");
        }
    }
}
