//! The executive on the scripted robot, without the simulator: eq. (3) fires once per new map, a sealed
//! landmark is given up once, and a global re-plan changes the task order part-way through a move.
//!
//! The scripted robot drives the paths it is sent as an ideal point; its scans are cast, on the spot,
//! against the world's obstacles (the script), with no noise.

use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tpp_geom::{Laser, Real, Space, TrueWorld, World};
use tpp_supervisor::base::{BaseConfig, PlanBudget};
use tpp_supervisor::executive::robot::{Pose, Robot, Scan};
use tpp_supervisor::executive::scripted::{ScanScript, ScriptedRobot};
use tpp_supervisor::executive::trace::{EventKind, Trace};
use tpp_supervisor::executive::{start, ExecConfig};
use tpp_supervisor::solver::{TaskPlannerKind, TaskSolver};

/// A script that casts a full turn of the world's laser against every obstacle of `world` at each moment.
fn laser_script(world: &World) -> ScanScript {
    let truth = TrueWorld::sharing(world, &Space::from_world(world, tpp_geom::ObstacleSet::Known));
    let laser = Laser::new(world.robot.sensor_rays, world.robot.sensor_range, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    ScanScript::Live(Box::new(move |t, pose: Pose| {
        let ranges = laser.scan(&truth, pose.position, t, &mut rng);
        let n = ranges.len();
        Some(Scan {
            stamp: t,
            pose,
            angle_min: -pose.heading,
            angle_increment: std::f64::consts::TAU / n as Real,
            range_min: 0.0,
            range_max: laser.range(),
            ranges: ranges.into_iter().map(|r| r.unwrap_or(Real::INFINITY)).collect(),
        })
    }))
}

/// Runs the executive on `text` with the scripted robot; returns the trace.
fn run(text: &str) -> Trace {
    let world = tpp_geom::parse_world(text, Path::new("scripted.toml")).expect("a valid world");
    let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
    let config = ExecConfig::new(BaseConfig {
        budget: PlanBudget::Iterations(3000),
        seed: 1,
    });
    let (mut exec, initial) = start(&world, &config, &solver, None, false).expect("an initial plan");
    let pose = Pose::new(exec.position(), exec.heading());
    let period = 1.0 / world.robot.scan_rate;
    let mut robot = ScriptedRobot::new(exec.now(), pose, world.robot.speed, period, laser_script(&world));
    exec.run(&mut robot);
    assert!(!robot.sent.is_empty() && robot.now() > 0.0);
    exec.trace(&initial, 0, 0.0)
}

const HALL: &str = "[bounds]\nmin = [0, 0]\nmax = [60, 30]\n[robot]\nspeed = 1.0\nsensor_range = 12.0\n";

/// A corridor sealed by an unknown wall: the correction is far dearer than the rest of the straight path,
/// so eq. (3) re-plans globally, once: the later corrections on the same map do not fire it again.
#[test]
fn eq3_fires_once_per_new_map() {
    let text = format!(
        "{HALL}[[obstacles]]\nshape = \"rect\"\nmin = [0, 12]\nmax = [40, 13]\n[[obstacles]]\nshape = \"rect\"\nmin = [0, 17]\nmax = [40, 18]\n\
         [[obstacles]]\nshape = \"rect\"\nmin = [24, 13]\nmax = [25, 17]\nknown = false\n\
         [[landmarks]]\nname = \"base\"\nat = [3, 15]\n[[landmarks]]\nname = \"end\"\nat = [37, 15]\ntasks = [\"inspect\"]\n\
         [mission]\nstart = \"base\"\ngoal = \"base\"\n"
    );
    let trace = run(&text);
    assert!(trace.completed, "{:?}", trace.end_reason);
    let global = trace.events_of(EventKind::GlobalReplan).count();
    assert!(global >= 1, "the seal of the corridor is re-planned for");
    // Each global re-plan of eq. (3) answers a map that changed since the one before it.
    let mut detections_since = 0;
    for e in &trace.events {
        match e.kind {
            EventKind::ObstacleDetected => detections_since += 1,
            EventKind::GlobalReplan => {
                assert!(
                    detections_since > 0,
                    "a global re-plan at t = {} on a map eq. (3) fired on already",
                    e.t
                );
                detections_since = 0;
            }
            _ => {}
        }
    }
}

/// A vault whose one door (unknown) is shut: once the robot's map shows the door, the vault is sealed off
/// and given up, exactly once, and the rest of the mission completes.
#[test]
fn a_sealed_landmark_is_given_up_once() {
    let text = format!(
        "{HALL}[[obstacles]]\nshape = \"rect\"\nmin = [40, 5]\nmax = [41, 13]\n[[obstacles]]\nshape = \"rect\"\nmin = [40, 17]\nmax = [41, 25]\n\
         [[obstacles]]\nshape = \"rect\"\nmin = [40, 24]\nmax = [55, 25]\n[[obstacles]]\nshape = \"rect\"\nmin = [54, 5]\nmax = [55, 25]\n\
         [[obstacles]]\nshape = \"rect\"\nmin = [40, 5]\nmax = [55, 6]\n\
         [[obstacles]]\nshape = \"rect\"\nmin = [40, 13]\nmax = [41, 17]\nknown = false\n\
         [[landmarks]]\nname = \"base\"\nat = [5, 15]\n[[landmarks]]\nname = \"shelf\"\nat = [20, 25]\ntasks = [\"pick\"]\n\
         [[landmarks]]\nname = \"vault\"\nat = [47, 15]\ntasks = [\"drop\"]\n[mission]\nstart = \"base\"\ngoal = \"base\"\n"
    );
    let trace = run(&text);
    let sealed: Vec<_> = trace.events_of(EventKind::LandmarkSealed).collect();
    assert_eq!(sealed.len(), 1, "{sealed:?}");
    assert_eq!(sealed[0].landmark.as_deref(), Some("vault"));
    assert!(trace.completed, "{:?}", trace.end_reason);
    assert_eq!(trace.unreachable, vec!["vault".to_string()]);
}

/// Two landmarks, `a` a little nearer than `b`; `a` sits in a pocket against the south wall, open only on the
/// side of `b` (its walls unknown). The initial plan visits `a` first; when the laser finds the pocket on the way there,
/// the global re-plan from the robot's hold visits `b` first, part-way through the move to `a`.
#[test]
fn a_global_replan_changes_the_task_order_part_way_through_a_move() {
    let text = format!(
        "{HALL}[[obstacles]]\nshape = \"rect\"\nmin = [34, 0]\nmax = [35, 20]\nknown = false\n\
         [[obstacles]]\nshape = \"rect\"\nmin = [45, 0]\nmax = [46, 20]\nknown = false\n\
         [[landmarks]]\nname = \"base\"\nat = [5, 15]\n[[landmarks]]\nname = \"a\"\nat = [40, 8]\ntasks = [\"pick\"]\n\
         [[landmarks]]\nname = \"b\"\nat = [40, 28]\ntasks = [\"drop\"]\n[mission]\nstart = \"base\"\n"
    );
    let trace = run(&text);
    assert!(trace.completed, "{:?}", trace.end_reason);
    let initial = trace
        .events_of(EventKind::InitialPlan)
        .next()
        .and_then(|e| e.order.clone())
        .unwrap();
    assert_eq!(initial.get(1).map(String::as_str), Some("a"), "{initial:?}");
    // The global re-plans answer the pocket as the laser reveals it; the one that has seen enough of it
    // turns the order round.
    let replan = trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::TaskReplan && e.reason == Some("global"))
        .find(|e| e.order.as_ref().and_then(|o| o.get(1)).map(String::as_str) == Some("b"))
        .expect("a global re-plan that visits b first");
    // Part-way through the move to a: no move was done before the re-plan.
    let moved_before = trace
        .events_of(EventKind::ActionDone)
        .any(|e| e.action.as_deref() == Some("move") && e.t <= replan.t);
    assert!(!moved_before, "the re-plan came after a move ended");
    let first_move = trace
        .events_of(EventKind::ActionDone)
        .find(|e| e.action.as_deref() == Some("move"))
        .unwrap();
    assert_eq!(first_move.to.as_deref(), Some("b"), "the robot switched to b mid-move");
}
