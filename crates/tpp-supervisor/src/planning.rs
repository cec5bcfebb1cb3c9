//! The planning half of the paper's Fig. 2, behind one interface: the path layer (the multi-tree T-RRT*), the
//! global re-planner's repair states, the pair paths the task planner sees, the anytime monitor of eq. (2) and
//! the task planner.
//!
//! The executive ([`crate::executive`]) follows paths, senses and decides; everything it waits for that is not a
//! local correction goes through a [`Planning`]: a global re-plan is one [`ReplanRequest`] in and one
//! [`Replanned`] out, and anytime growth, the monitor's looks and task plans are methods on it. A request
//! carries by value what the executive knows (the hold, the sensed rectangles to add to the trees' map and
//! those to take out, the correction, the tasks done), and the answer carries everything the executive needs
//! (the plan, the trees' ids of the rectangles added, the work in units and the wall time), so the planning
//! can run on another thread: [`Planning`] is [`Send`], and a request answered on a thread gives the same
//! answer as in line (a test below). The simulator answers in line and charges the answer's time in
//! simulated time ([`crate::executive::Charge`]), which keeps `--iterations` runs reproducible byte for byte.
//!
//! The local correction stays with the executive: it takes milliseconds, and `T_new` is assembled at the
//! start of each move from [`Planning::layer`]'s trees.

use std::time::Instant;

use rayon::prelude::*;
use tpp_dynamic::{add_obstacles, remove_obstacle, GlobalReplan, GlobalReplanner, ObstacleChange};
use tpp_geom::{LandmarkId, ObstacleId, Point, Real, Shape, World};
use tpp_trrt::path::optimize_path;
use tpp_trrt::PlannedPath;

use crate::anytime::{AnytimeMonitor, Trigger};
use crate::base::PathLayer;
use crate::dynamic_loop::scoring_work;
use crate::mission::{expand, task_problem, PairPaths, RobotAt, TaskBook};
use crate::plan::ActionSequence;
use crate::solver::TaskSolver;

/// The planning state of a run; see the module docs.
#[derive(Clone, Debug)]
pub struct Planning<'w> {
    /// The world planned in.
    pub world: &'w World,
    /// The task planner.
    pub solver: &'w TaskSolver,
    /// The path layer: the trees and the trees' map (the static map plus the sensed rectangles made
    /// permanent).
    pub layer: PathLayer,
    /// The repair state of every landmark tree, built once the laser has found something (or at the first
    /// global re-plan, when that comes first).
    pub global: Option<GlobalReplanner>,
    /// The pair paths the task planner is given.
    pub pairs: PairPaths,
    /// The references of eq. (2).
    pub monitor: AnytimeMonitor,
}

/// What a global re-plan needs from the executive.
#[derive(Clone, Debug)]
pub struct ReplanRequest {
    /// The point the new plan starts from (the robot's hold).
    pub hold: Point,
    /// Sensed rectangles made permanent earlier that the scans cleared since: taken out of the trees' map.
    pub remove: Vec<ObstacleId>,
    /// Sensed rectangles to make permanent: added to the trees' map.
    pub add: Vec<Shape>,
    /// The local correction to the current move's goal, which the new plan may use.
    pub correction: Option<(LandmarkId, Vec<Point>)>,
    /// The tasks done so far.
    pub book: TaskBook,
}

/// What a global re-plan gives back.
#[derive(Clone, Debug)]
pub struct Replanned {
    /// The trees' ids of [`ReplanRequest::add`], in its order.
    pub added: Vec<ObstacleId>,
    /// The new plan from the hold (`None`: the task planner found nothing).
    pub plan: Option<ActionSequence>,
    /// Its visiting order by landmark names.
    pub order: Option<Vec<String>>,
    /// Its work in units ([`crate::executive::Charge::Work`]).
    pub work: u64,
    /// Its wall time, seconds.
    pub wall_s: Real,
    /// The wall time of its task planning alone, seconds.
    pub solve_wall_s: Real,
}

impl<'w> Planning<'w> {
    /// The planning state after the initial plan.
    pub fn new(
        world: &'w World,
        solver: &'w TaskSolver,
        layer: PathLayer,
        pairs: PairPaths,
        monitor: AnytimeMonitor,
    ) -> Self {
        Self {
            world,
            solver,
            layer,
            global: None,
            pairs,
            monitor,
        }
    }

    /// Grows the trees by `units` iterations (anytime growth).
    pub fn grow(&mut self, units: u64) {
        self.layer.grow(units);
    }

    /// Multi-tree iterations so far.
    pub fn iterations(&self) -> usize {
        self.layer.planner.iterations() as usize
    }

    /// A new action-motion sequence from `at` with the current pair paths and the tasks `book` says are done
    /// (the task problem, the task planner, closure moves expanded); `None` when any step fails.
    pub fn plan_from(&self, book: &TaskBook, at: &RobotAt) -> Option<ActionSequence> {
        let problem = task_problem(self.world, &self.pairs, book, at).ok()?;
        let solved = self.solver.solve(&problem, None).ok()?;
        expand(self.world, &solved.plan, &self.pairs, book, at, &self.layer.space).ok()
    }

    /// The anytime monitor's look (eq. 2): the pairs whose trees found a path cheap enough to re-plan for
    /// (taken into the pair paths).
    pub fn look(&mut self) -> Vec<Trigger> {
        self.monitor.look(&mut self.layer, &mut self.pairs)
    }

    /// Makes the current pair paths the references of eq. (2).
    pub fn reset_monitor(&mut self) {
        self.monitor.reset(&self.pairs, &mut self.layer);
    }

    /// Builds the repair state of every landmark tree, or brings it up to date with the trees' growth, so
    /// that a global re-plan is mostly the repair. Building renumbers the trees' vertices
    /// ([`GlobalReplanner::new`]); nothing outside keeps vertex ids across it.
    pub fn prepare_global(&mut self) {
        let fast = self.layer.space.fast();
        match self.global.as_mut() {
            Some(g) => {
                if g.sync(&mut self.layer.planner, &fast).is_err() {
                    self.global = None;
                }
            }
            None => {
                self.global = GlobalReplanner::new(&mut self.layer.planner, tpp_dynamic::defaults::EPSILON, &fast).ok();
            }
        }
    }

    /// A global re-plan (see [`crate::dynamic_loop`]): the request's rectangles leave and enter the trees' map
    /// (one add/remove event), every tree is repaired and the pairs re-linked, the hold gets a path to every
    /// landmark, and a new task plan is made from the hold.
    pub fn replan(&mut self, request: ReplanRequest) -> Replanned {
        let started = Instant::now();
        let (added, temporary, mut work) = self.make_permanent(&request.remove, &request.add, request.hold);
        let old = std::mem::replace(&mut self.pairs, self.layer.kept_pair_paths());
        work += self.keep_valid_pairs(&old);
        let at = self.robot_at(request.hold, temporary, request.correction);
        if let RobotAt::Temporary { paths, .. } = &at {
            work += self.pairs_through(paths);
        }
        let solve_start = Instant::now();
        let plan = self.plan_from(&request.book, &at);
        let n = self.world.landmarks.len() as u64 + 1;
        work += n * n + plan.as_ref().map_or(0, |p| p.steps.len() as u64);
        let solve_wall_s = solve_start.elapsed().as_secs_f64();
        self.reset_monitor();
        let order = plan.as_ref().map(|p| p.order_names(self.world, &at.place()));
        Replanned {
            added,
            plan,
            order,
            work,
            wall_s: started.elapsed().as_secs_f64(),
            solve_wall_s,
        }
    }

    /// Takes `remove` out of the trees' map and adds `add` (one add/remove event), repairs every tree and
    /// re-links the pairs (building the repair states when there are none), and returns the ids of `add`, the
    /// path from `q` to every world landmark (the temporary landmark's paths) post-processed and scored
    /// exactly in the new map, and the work it took in units.
    fn make_permanent(
        &mut self,
        remove: &[ObstacleId],
        add: &[Shape],
        q: Point,
    ) -> (Vec<ObstacleId>, Vec<Option<PlannedPath>>, u64) {
        let n = self.world.landmarks.len();
        if self.global.is_none() {
            self.prepare_global();
        }
        let mut changes: Vec<ObstacleChange> = remove
            .iter()
            .filter_map(|&id| remove_obstacle(&mut self.layer.space, id))
            .collect();
        // One influence flood for the whole batch (a flood per rectangle was about 1 ms each).
        let mut added = Vec::with_capacity(add.len());
        for (id, change) in add_obstacles(&mut self.layer.space, add) {
            changes.push(change);
            added.push(id);
        }
        let Some(replan) = self.repair_trees(&changes, q) else {
            return (added, vec![None; n], self.layer.planner.landmark_count() as u64);
        };
        let layer = &self.layer;
        let repair_work: u64 = replan.repairs.iter().map(|r| r.work_units()).sum();
        let config = layer.planner.config().path;
        let resolution = self.world.cost.resolution;
        // Each path from the robot is post-processed on its own, side by side.
        let done: Vec<(u64, Option<PlannedPath>)> = (0..n)
            .into_par_iter()
            .map(|i| {
                let Some(rp) = replan.temporary.paths.get(i) else {
                    return (0, None);
                };
                if rp.points.len() < 2 || !rp.cost.is_finite() {
                    return (0, None);
                }
                let mut points = rp.points.clone();
                points.reverse();
                let k = points.len() as u64;
                let work = k * k + 2 * scoring_work(&points, resolution);
                let path = PlannedPath::score(optimize_path(&points, &layer.space, &config), &layer.space);
                (work, path)
            })
            .collect();
        let work = repair_work + done.iter().map(|d| d.0).sum::<u64>();
        let paths = done.into_iter().map(|d| d.1).collect();
        (added, paths, work)
    }

    /// Repairs every tree for `changes` (already applied to the trees' map) and re-links the pairs, with the
    /// temporary landmark at `q`. Without a repair state, or when the repair refuses, the links are at least
    /// re-costed, so that no pair keeps a blocked path, and the answer is `None`.
    fn repair_trees(&mut self, changes: &[ObstacleChange], q: Point) -> Option<GlobalReplan> {
        let layer = &mut self.layer;
        let fast = layer.space.fast();
        let replan = self
            .global
            .as_mut()
            .and_then(|g| g.replan(&mut layer.planner, &fast, &layer.space, changes, q).ok());
        if replan.is_none() {
            layer.planner.space_changed(&fast, &layer.space);
        }
        replan
    }

    /// Repairs every tree for `changes` (already applied to the trees' map; the temporary landmark at `q`) and
    /// refreshes the pair paths, keeping lost pairs' old paths while they are valid: freed space going back
    /// into the trees (`sim/freed.rs`).
    pub fn repair_for(&mut self, changes: &[ObstacleChange], q: Point) {
        self.repair_trees(changes, q);
        let old = std::mem::replace(&mut self.pairs, self.layer.pair_paths());
        self.keep_valid_pairs(&old);
        self.reset_monitor();
    }
}

#[cfg(test)]
mod tests;
