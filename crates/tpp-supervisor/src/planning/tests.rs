//! Tests of the planning half: requests answered the same on another thread, obstacles in and out of the
//! trees' map, lost pairs.

use tpp_dynamic::add_obstacles;
use tpp_geom::{point, Point, Shape, World};
use tpp_trrt::PlannedPath;

use super::*;
use crate::base::{plan, BaseConfig, BasePlan};
use crate::test_support::{fixture, iterations, native};

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
    Shape::Rect {
        min: point(x0, y0),
        max: point(x1, y1),
    }
}

/// The planning state after the initial plan under `base`.
fn planning<'w>(world: &'w World, solver: &'w TaskSolver, base: BaseConfig) -> Planning<'w> {
    let BasePlan { pairs, mut layer, .. } = plan(world, &base, solver).unwrap();
    let monitor = AnytimeMonitor::new(&pairs, &mut layer, world.planner.eta_a);
    Planning::new(world, solver, layer, pairs, monitor)
}

/// A box across the middle of the small-obstacle hall's way, from a hold near the start.
fn request(world: &World) -> ReplanRequest {
    ReplanRequest {
        hold: point(20.0, 6.0),
        remove: Vec::new(),
        add: vec![rect(40.0, 4.0, 41.0, 8.0)],
        correction: None,
        book: TaskBook::new(world),
    }
}

/// The planning half is `Send` and self-contained: a global re-plan answered on another thread is the same
/// answer as in line, and leaves the same state behind.
#[test]
fn a_replan_on_another_thread_answers_as_in_line() {
    let world = fixture("small-obstacle.toml");
    let (solver, base) = (native(), iterations(2_000));
    let mut here = planning(&world, &solver, base);
    let mut there = here.clone();
    let answer = here.replan(request(&world));
    let asked = request(&world);
    let (away, there) = std::thread::scope(|s| {
        s.spawn(move || {
            let answer = there.replan(asked);
            (answer, there)
        })
        .join()
        .unwrap()
    });
    let plan = answer.plan.as_ref().expect("the hall is still open below the box");
    assert!(plan.total_cost().is_finite());
    assert_eq!(answer.plan, away.plan);
    assert_eq!(answer.order, away.order);
    assert_eq!((answer.added, answer.work), (away.added, away.work));
    assert_eq!(here.pairs, there.pairs);
    assert_eq!(here.iterations(), there.iterations());
}

/// A re-plan adds its rectangles to the trees' map (ids in request order) and takes out what it is asked
/// to; the new plan avoids what was added.
#[test]
fn a_replan_moves_rectangles_in_and_out_of_the_trees_map() {
    let world = fixture("small-obstacle.toml");
    let (solver, base) = (native(), iterations(2_000));
    let mut planner = planning(&world, &solver, base);
    let before = planner.layer.space.obstacle_count();
    let first = planner.replan(request(&world));
    assert_eq!(first.added.len(), 1);
    assert_eq!(planner.layer.space.obstacle_count(), before + 1);
    assert!(!planner.layer.space.is_free(point(40.5, 6.0)));
    assert!(planner.global.is_some(), "built by the first re-plan");
    let plan = first.plan.expect("a plan round the box");
    for step in &plan.steps {
        if let crate::plan::Action::Move(m) = step {
            assert!(crate::executive::motion::blocked_at(&m.path, &planner.layer.space).is_none());
        }
    }
    let second = planner.replan(ReplanRequest {
        remove: first.added.clone(),
        add: Vec::new(),
        ..request(&world)
    });
    assert!(second.added.is_empty());
    assert_eq!(planner.layer.space.obstacle_count(), before);
    assert!(planner.layer.space.is_free(point(40.5, 6.0)));
}

/// A pair the repaired trees lost keeps its old path while that path is valid in the trees' map; the
/// way through the robot's hold joins two paths from it (`dynamic_loop/pairs.rs`).
#[test]
fn lost_pairs_keep_valid_old_paths_and_get_the_way_through_the_hold() {
    let (world, solver) = (fixture("small-obstacle.toml"), native());
    let mut planner = planning(&world, &solver, iterations(2_000));
    let old = planner.pairs.clone();
    let cost = old.cost(0, 1);
    assert!(cost.is_finite(), "the fixture's one pair is connected");
    planner.pairs = crate::mission::PairPaths::new(2);
    assert!(planner.keep_valid_pairs(&old) > 0, "scoring is work");
    assert_eq!(planner.pairs.cost(0, 1), cost, "still valid: kept, exactly scored");
    // A wall across the hall: the old path is no longer valid and is not kept.
    let (wall, _) = add_obstacles(&mut planner.layer.space, &[rect(60.0, 0.0, 60.5, 12.0)])[0].clone();
    planner.pairs = crate::mission::PairPaths::new(2);
    planner.keep_valid_pairs(&old);
    assert!(!planner.pairs.cost(0, 1).is_finite());
    planner.layer.space.remove_obstacle(wall);
    // The robot's hold at (30, 6) with straight paths to both landmarks: the pair goes through it.
    let q = point(30.0, 6.0);
    let to = |p: Point| PlannedPath::score(vec![q, p], &planner.layer.space);
    let paths = [to(point(3.0, 6.0)), to(point(77.0, 6.0))];
    planner.pairs_through(&paths);
    let joined = planner.pairs.points(0, 1).expect("joined at the hold");
    assert_eq!(joined, vec![point(3.0, 6.0), q, point(77.0, 6.0)]);
    assert_eq!(planner.pairs.cost(0, 1), planner.layer.space.score_path(&joined).cost);
    // A pair already connected is left alone (the way through another hold costs more).
    let kept = planner.pairs.cost(0, 1);
    let q2 = point(30.0, 8.0);
    let other = |p: Point| PlannedPath::score(vec![q2, p], &planner.layer.space);
    let via = [other(point(3.0, 6.0)), other(point(77.0, 6.0))];
    assert!(via.iter().all(Option::is_some));
    planner.pairs_through(&via);
    assert_eq!(planner.pairs.cost(0, 1), kept);
}
