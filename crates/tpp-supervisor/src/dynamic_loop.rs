//! The dynamic loop of section III-B and IV (the paper's Fig. 2): local path correction, the eq. (3) test,
//! and global re-planning.
//!
//! Every step here is charged in simulated time ([`crate::executive::Charge`]): it starts from a *hold*, a point
//! a little ahead on the robot's path (the expected latency's travel plus a stopping distance, never past
//! the first blocked point), and its result is pending (`PendingFix`) until its charge has passed; the robot
//! drives to the hold meanwhile, braking when the result is late.
//!
//! # Local correction (temporary)
//! The move's `T_new` is assembled from the trees of its start and goal landmarks, rooted at the goal
//! ([`tpp_dynamic::LocalCorrector`]), at the start of every move, in the background (not charged), in a
//! *temporary* copy of the trees' map, and kept up to date beside the robot: after a scan that changes the
//! robot's map without blocking the path ahead, the new rectangles are added to the temporary map and `T_new`
//! is repaired for them (`LocalRepair::refresh`). When the path ahead is blocked, the scan's own rectangles
//! are added (one influence flood for the batch, [`tpp_dynamic::add_obstacles`]), those cleared since are
//! removed, and the robot gets at once either a detour (a tree path that already avoids them,
//! [`tpp_dynamic::LocalCorrector::detour`]; `T_new` is repaired beside the robot afterwards,
//! `LocalRepair::settle`) or the repaired tree's path (RRT^X, early stop at the robot), cut short by a quick
//! shortcut: no full post-processing sits between a scan and the robot. The background repairs are not
//! charged to a correction, but one that starts before their charge has passed waits for the rest. The
//! robot waits only for the path: its exact cost in the temporary map, `c_corr`, and `c_p'` are scored after
//! the hand-over, and that scoring is charged to the global re-plan eq. (3) may start.
//! [`crate::executive::ExecConfig::local_from_scratch`] replaces the repair by a new T-RRT* from the hold
//! (`scratch.rs`), the baseline of `cargo xtask realtime`.
//!
//! # Eq. (3)
//! `c_p'` is the exact cost, in the trees' map before the obstruction, of the rest of the move's original
//! path from the hold. When `c_corr > C_s^- = (1 + eta_d) c_p'` (an infinite `c_corr` always is) the loop
//! re-plans globally, but only when the robot's map changed since eq. (3) last fired; meanwhile the robot
//! follows the correction.
//!
//! # Global re-planning (permanent)
//! Every sensed rectangle not yet permanent is added to the trees' map, every permanent one the scans have
//! cleared since is removed from it (one add/remove event), and every landmark tree is
//! repaired (`tpp-dynamic`), pairs are re-linked, and a temporary landmark at the hold gets a path from every
//! landmark tree. A new task plan is made from there with the tasks already done; when it arrives the robot
//! drives to the hold and on along the new plan, even part-way through a move.

use std::collections::BTreeMap;
use std::time::Instant;

use tpp_dynamic::{add_obstacles, remove_obstacle, LocalCorrector, ObstacleChange, RrtxConfig};
use tpp_geom::{LandmarkId, ObstacleId, Point, Real, Shape, Space};

use crate::base::PathLayer;
use crate::executive::motion::{blocked_at, prefix, HOLD_MARGIN};
use crate::executive::path::{remainder_from, Follower};
use crate::executive::{Charge, Executive, Sensed};
use crate::plan::Place;
use crate::planning::ReplanRequest;

mod deliver;
mod pairs;
mod quick;
mod scratch;

use quick::quick_shortcut;
use scratch::SCRATCH_MAX_ITERATIONS;

pub(crate) use deliver::{FixKind, PendingFix};

/// The local repair state of one move: `T_new` and the temporary map it is repaired in.
#[derive(Clone, Debug)]
pub struct LocalRepair {
    corrector: LocalCorrector,
    /// The trees' map plus the sensed obstacles applied to `T_new` so far.
    temp: Space,
    /// The sensed rectangles in `temp` beyond the trees' map: number -> id in `temp`.
    applied: BTreeMap<usize, ObstacleId>,
    /// Simulated time until which the background repair of `T_new` ([`LocalRepair::settle`]) is busy: a
    /// correction starting earlier waits for it.
    busy_until: Real,
}

impl LocalRepair {
    /// `T_new` for the move from tree `from` to tree `to` of `layer` (a move from a temporary landmark that has
    /// no tree uses the goal tree alone). `None` when the repair layer refuses (a landmark index out of range).
    pub fn new(layer: &PathLayer, from: Option<usize>, to: usize) -> Option<Self> {
        let multi = &layer.planner;
        let to_index = LandmarkId::from_index(to);
        let from_index = from.map_or(to_index, LandmarkId::from_index);
        let vertices = multi.tree(from_index).len() + multi.tree(to_index).len();
        let config = RrtxConfig::for_tree(multi.config(), vertices);
        let fast = layer.space.fast();
        let corrector = LocalCorrector::new(multi, from_index, to_index, config, &fast).ok()?;
        Some(Self {
            corrector,
            temp: layer.space.clone(),
            applied: BTreeMap::new(),
            busy_until: 0.0,
        })
    }

    /// Brings the temporary map up to the robot's map: the sensed rectangles `sensed` that are on it and not
    /// in the trees' map are added, those applied earlier and cleared since are removed. Returns the changes
    /// (one add/remove event for RRT^X).
    /// With `repair` false (the from-scratch baseline) no change is made for RRT^X (nothing is returned).
    fn sync(&mut self, sensed: &[Sensed], repair: bool) -> Vec<ObstacleChange> {
        let mut changes: Vec<ObstacleChange> = Vec::new();
        let gone: Vec<usize> = self.applied.keys().copied().filter(|&k| !sensed[k].alive).collect();
        for id in gone.into_iter().filter_map(|k| self.applied.remove(&k)) {
            if !repair {
                self.temp.remove_obstacle(id);
            } else if let Some(change) = remove_obstacle(&mut self.temp, id) {
                changes.push(change);
            }
        }
        let new: Vec<usize> = (0..sensed.len())
            .filter(|&k| sensed[k].alive && sensed[k].layer.is_none() && !self.applied.contains_key(&k))
            .collect();
        if repair {
            // One flood of the grid for the batch's influence region (`tpp_dynamic::add_obstacles`).
            let shapes: Vec<Shape> = new.iter().map(|&k| sensed[k].shape.clone()).collect();
            for (&k, (id, change)) in new.iter().zip(add_obstacles(&mut self.temp, &shapes)) {
                changes.push(change);
                self.applied.insert(k, id);
            }
        } else {
            for k in new {
                self.applied.insert(k, self.temp.add_obstacle(&sensed[k].shape));
            }
        }
        changes
    }

    /// The background update of `T_new` after a scan that changed the robot's map without blocking the path
    /// ahead, at simulated time `now`: the temporary map is brought up to the robot's map and `T_new`
    /// repaired in it ([`LocalRepair::settle`]), so that the next correction repairs only for what its own
    /// scan found.
    pub(crate) fn refresh(&mut self, sensed: &[Sensed], now: Real, charge: Charge) {
        let changes = self.sync(sensed, true);
        self.corrector.extend_pending(&changes);
        self.settle(now, charge);
    }

    /// Repairs `T_new` for every pending change, to the end ([`LocalCorrector::apply_in_background`]),
    /// beside the robot: not on the robot's clock, but the next correction cannot start before its charge
    /// (from `now`) has passed ([`LocalRepair::busy_until`]).
    pub(crate) fn settle(&mut self, now: Real, charge: Charge) {
        self.corrector.take_work();
        let started = Instant::now();
        let fast = self.temp.fast();
        if self.corrector.apply_in_background(&fast, &[]).is_err() {
            // Out of sync (cannot happen through this API): the changes stay pending for the next repair.
        }
        let wall = started.elapsed().as_secs_f64();
        self.busy_until = self.busy_until.max(now) + charge.seconds(wall, self.corrector.take_work());
    }

    /// How long a correction starting at `now` waits for the background repair.
    pub(crate) fn wait_at(&self, now: Real) -> Real {
        (self.busy_until - now).max(0.0)
    }

    /// Brings the temporary map up to the robot's map ([`LocalRepair::sync`]) and finds the first valid path
    /// from `q_rob` (the hold, first point of `rest`, the followed path from there to the move's target):
    /// the remaining path when still free, else a detour in `T_new` ([`LocalCorrector::detour`]), else a
    /// quick detour, a short T-RRT* from `q_rob` back onto `rest` past the block (at most
    /// [`QUICK_GROWTH_ITERATIONS`], [`quick`]), else `T_new` repaired at once. A repair put off by the first
    /// three runs after the hand-over ([`LocalRepair::settle`]). Only the quick detour's short piece is
    /// post-processed before the hand-over. Returns the path, valid in the temporary map, or `None` when none
    /// exists, and its work in units beyond the corrector's ([`LocalRepair::take_work`]).
    pub(crate) fn correct(
        &mut self,
        sensed: &[Sensed],
        rest: &[Point],
        growth: (tpp_trrt::Config, u64),
    ) -> (Option<Vec<Point>>, u64) {
        let Some(&q_rob) = rest.first() else {
            return (None, 0);
        };
        let changes = self.sync(sensed, true);
        let fast = self.temp.fast();
        let valid =
            |path: &[Point], temp: &Space| path.len() >= 2 && path.windows(2).all(|w| temp.segment_valid(w[0], w[1]));
        if let Some(c) = self.corrector.detour(&fast, &changes, q_rob) {
            let Some(path) = valid(&c.path, &self.temp).then_some(c.path) else {
                return (None, 0);
            };
            let (path, work) = quick_shortcut(&path, &self.temp);
            return (Some(path), work);
        }
        let (config, seed) = growth;
        let (grown, work) = quick::quick_detour(config, &self.temp, rest, seed, QUICK_GROWTH_ITERATIONS);
        if let Some(path) = grown.filter(|p| valid(p, &self.temp)) {
            self.corrector.set_path(path.clone());
            return (Some(path), work);
        }
        let path = self.corrector.apply_obstacles(&fast, &[], q_rob).ok().map(|c| c.path);
        let (path, shortcut) = match path.filter(|p| valid(p, &self.temp)) {
            Some(p) => {
                let (p, w) = quick_shortcut(&p, &self.temp);
                (Some(p), w)
            }
            None => (None, 0),
        };
        (path, work + shortcut)
    }

    /// The from-scratch baseline ([`crate::executive::ExecConfig::local_from_scratch`]): brings the temporary map up
    /// to the robot's map and grows a new T-RRT* from `q_rob` to `goal` in it ([`scratch`]); `T_new` is left
    /// alone. Returns the path, valid in the temporary map, and the growth's work in units.
    pub(crate) fn correct_from_scratch(
        &mut self,
        sensed: &[Sensed],
        q_rob: Point,
        goal: Point,
        config: tpp_trrt::Config,
        seed: u64,
    ) -> (Option<Vec<Point>>, u64) {
        self.sync(sensed, false);
        let (path, work) = scratch::grow_from_scratch(config, &self.temp, q_rob, goal, seed, SCRATCH_MAX_ITERATIONS);
        let path = path.filter(|p| p.len() >= 2 && p.windows(2).all(|w| self.temp.segment_valid(w[0], w[1])));
        (path, work)
    }

    /// Units of work done since the last call (`docs/CONTRACTS.md`, "Units of work").
    pub fn take_work(&mut self) -> u64 {
        self.corrector.take_work()
    }

    /// The temporary map (for exact scoring of the correction).
    pub fn space(&self) -> &Space {
        &self.temp
    }
}

/// True when a correction of cost `c_corr` calls for global re-planning against the remaining original cost
/// `c_prime` (eq. 3): `c_corr > (1 + eta_d) c_prime`, always when `c_corr` is infinite.
pub fn needs_global_replan(c_corr: Real, c_prime: Real, eta_d: Real) -> bool {
    !c_corr.is_finite() || c_corr > (1.0 + eta_d) * c_prime
}

/// Joins `bridge` (the robot's way to the point a result was planned from) and `path` (planned from that
/// point) into one polyline.
pub(crate) fn splice(bridge: &[Point], path: &[Point]) -> Vec<Point> {
    let mut out = bridge.to_vec();
    let rest = if out.last() == path.first() {
        &path[1.min(path.len())..]
    } else {
        path
    };
    out.extend_from_slice(rest);
    out.dedup();
    out
}

/// The most T-RRT* iterations of a quick detour (`dynamic_loop/quick.rs`) when `T_new` offers no detour,
/// before `T_new` is repaired on the robot's clock. (Grown to the move's target, not back onto the followed
/// path, and not post-processed, the raw path cost more than `(1 + eta_d) c_p'` and fired eq. (3) on
/// `small-obstacle`; see `docs/PERFORMANCE.md`.)
pub const QUICK_GROWTH_ITERATIONS: u64 = 1_000;

/// Mixed into the run's seed, times the event count, for a from-scratch correction's growth.
const SCRATCH_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// Units of work of scoring `path` exactly: one per eq. (1) sample.
pub(crate) fn scoring_work(path: &[Point], resolution: Real) -> u64 {
    path.windows(2)
        .map(|w| ((w[1] - w[0]).norm() / resolution).ceil().max(1.0) as u64)
        .sum()
}

impl Executive<'_> {
    /// The sensed rectangles on the robot's map that the trees do not hold yet (numbers, in the order sensed).
    pub(crate) fn temporary_obstacles(&self) -> Vec<usize> {
        self.map
            .sensed
            .iter()
            .enumerate()
            .filter(|(_, s)| s.alive && s.layer.is_none())
            .map(|(k, _)| k)
            .collect()
    }

    /// The path ahead is blocked in the robot's map (found by the scan at `scan_t`): with a result pending,
    /// the robot's hold moves before the new block (the result is checked on delivery); otherwise a local
    /// correction starts.
    pub(crate) fn obstructed(&mut self, scan_t: Real) {
        if self.fixes.fix.is_some() {
            self.hold_at(0.0);
            return;
        }
        self.start_local(scan_t);
    }

    /// Cuts the robot's path at a hold `lookahead` metres ahead (but before the first point its map shows
    /// blocked, and no nearer than it can stop) and returns the hold point, from which the planner plans.
    pub(crate) fn hold_at(&mut self, lookahead: Real) -> Point {
        let stop = self.stopping_distance();
        let memory = &self.map.memory;
        let Some(active) = self.tasks.current.as_mut() else {
            return self.body.position;
        };
        let ahead = active.follower.remaining();
        let length = tpp_geom::math::polyline_length(&ahead);
        let blocked = blocked_at(&ahead, memory);
        let limit = blocked.map_or(length, |b| (b - HOLD_MARGIN).max(stop).min(length));
        let cut = lookahead.max(stop).min(limit);
        let was_held = active.held;
        if cut + 1e-9 < length || blocked.is_some() || was_held {
            active.follower = Follower::new(prefix(&ahead, cut));
            active.held = true;
        }
        *active.follower.path().last().unwrap_or(&self.body.position)
    }

    /// Starts a local correction for the scan at `scan_t`: holds the robot a little ahead, repairs `T_new`
    /// toward the move's goal from the hold (or, with [`crate::executive::ExecConfig::local_from_scratch`], grows a
    /// new T-RRT* there), and schedules the result after its charge. The robot waits only for the path: the
    /// exact scoring of eq. (3) (`c_p'` and `c_corr`) follows the hand-over and is charged to the global
    /// re-plan it may start ([`PendingFix`]).
    fn start_local(&mut self, scan_t: Real) {
        let (v, b) = (self.world.robot.speed, self.world.robot.deceleration());
        let q = self.hold_at(v * self.fixes.expect_local + v * v / (2.0 * b));
        let now = self.now();
        let waited = self
            .tasks
            .current
            .as_ref()
            .and_then(|a| a.repair.as_ref())
            .map_or(0.0, |r| r.wait_at(now));
        let started = Instant::now();
        let (path, work) = self.local_path(q);
        let wall = started.elapsed().as_secs_f64();
        let charge = self.charge;
        if let Some(repair) = self.tasks.current.as_mut().and_then(|a| a.repair.as_mut()) {
            // The repair a detour put off, beside the robot now that it has its path.
            repair.settle(now + waited + charge.seconds(wall, work), charge);
        }
        let scoring = Instant::now();
        let resolution = self.world.cost.resolution;
        let Some(active) = self.tasks.current.as_ref() else {
            return;
        };
        let remainder = remainder_from(&active.mv.path, q);
        let c_prime = self.planner.layer.space.score_path(&remainder).cost;
        let mut score_work = scoring_work(&remainder, resolution);
        let c_corr = match (&path, active.repair.as_ref()) {
            (Some(p), Some(repair)) => {
                score_work += scoring_work(p, resolution);
                repair.space().score_path(p).cost
            }
            _ => Real::INFINITY,
        };
        let score_wall = scoring.elapsed().as_secs_f64();
        let eta_d = self.world.planner.eta_d;
        self.fixes.fix = Some(PendingFix {
            ready_at: now + waited + self.charge.seconds(wall, work),
            scan_t,
            wall_s: wall,
            kind: FixKind::Local {
                path,
                c_prime,
                c_corr,
                threshold: (1.0 + eta_d) * c_prime,
                scoring: (score_wall, score_work),
            },
        });
    }

    /// The corrected path from the hold `q` to the move's goal (the repair of `T_new`, or the from-scratch
    /// baseline; a tree path cut short by the quick shortcut, a quick detour post-processed in its short
    /// piece), and its work in units; what the robot waits for.
    fn local_path(&mut self, q: Point) -> (Option<Vec<Point>>, u64) {
        let scratch = self.config.local_from_scratch;
        let seed = self.config.base.seed ^ (self.rec.events.len() as u64).wrapping_mul(SCRATCH_SEED_MIX);
        let config = *self.planner.layer.planner.config();
        let Some(active) = self.tasks.current.as_mut() else {
            return (None, 0);
        };
        let goal = self.world.landmark(active.mv.to).at;
        if active.repair.is_none() {
            let from = match &active.mv.from {
                Place::Landmark(a) => Some(a.index()),
                Place::Temporary { .. } => None,
            };
            active.repair = LocalRepair::new(&self.planner.layer, from, active.mv.to.index());
        }
        let Some(repair) = active.repair.as_mut() else {
            return (None, 0);
        };
        // Only what this correction does counts: `T_new`'s assembly and its background updates are not
        // charged.
        repair.take_work();
        if scratch {
            let (raw, mut work) = repair.correct_from_scratch(&self.map.sensed, q, goal, config, seed);
            let path = raw.map(|raw| {
                let (path, w) = quick_shortcut(&raw, repair.space());
                work += w;
                path
            });
            return (path, work);
        }
        // The followed path from the hold on, starting at the hold itself (not its projection).
        let mut rest = remainder_from(&active.given, q);
        match rest.first_mut() {
            Some(first) => *first = q,
            None => rest = vec![q, goal],
        }
        let (path, work) = repair.correct(&self.map.sensed, &rest, (config, seed));
        (path, work + repair.take_work())
    }

    /// After a scan that changed the robot's map without blocking the path ahead: `T_new` is brought up to
    /// the map in the background ([`LocalRepair::refresh`]; not with the from-scratch baseline, which does
    /// not use it).
    pub(crate) fn map_changed(&mut self) {
        if self.config.local_from_scratch {
            return;
        }
        let (now, charge) = (self.now(), self.charge);
        if let Some(repair) = self.tasks.current.as_mut().and_then(|a| a.repair.as_mut()) {
            repair.refresh(&self.map.sensed, now, charge);
        }
    }

    /// Starts a global re-plan (see the module docs) for the scan at `scan_t` (`prior_wall` seconds of wall
    /// time already spent on it): holds the robot ahead, hands the planning half the obstacles to make
    /// permanent and those to take out ([`crate::planning::Planning::replan`]), and schedules the new plan from the hold after
    /// its charge. `c_before` is the cost that called for it (`+inf`: none) and `correction` the corrected
    /// path to the current move's goal, which the new plan may use.
    pub(crate) fn start_global(
        &mut self,
        scan_t: Real,
        c_before: Real,
        correction: Option<(LandmarkId, Vec<Point>)>,
        prior_wall: Real,
    ) {
        let (v, b) = (self.world.robot.speed, self.world.robot.deceleration());
        let hold = self.hold_at(v * self.fixes.expect_global + v * v / (2.0 * b));
        let made_permanent = self.temporary_obstacles();
        let remove: Vec<ObstacleId> = self
            .map
            .sensed
            .iter_mut()
            .filter(|s| !s.alive)
            .filter_map(|s| s.layer.take())
            .collect();
        let add: Vec<Shape> = made_permanent
            .iter()
            .map(|&k| self.map.sensed[k].shape.clone())
            .collect();
        let request = ReplanRequest {
            hold,
            remove,
            add,
            correction,
            book: self.tasks.book.clone(),
        };
        let done = self.planner.replan(request);
        for (&k, &id) in made_permanent.iter().zip(&done.added) {
            self.map.sensed[k].layer = Some(id);
        }
        self.fixes.fix = Some(PendingFix {
            ready_at: self.now() + self.charge.seconds(done.wall_s, done.work),
            scan_t,
            wall_s: prior_wall + done.wall_s,
            kind: FixKind::Global {
                plan: done.plan,
                order: done.order,
                c_before,
                made_permanent,
                solve_wall: done.solve_wall_s,
            },
        });
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq3_threshold() {
        assert!(!needs_global_replan(10.4, 10.0, 0.05));
        assert!(needs_global_replan(10.6, 10.0, 0.05));
        assert!(needs_global_replan(Real::INFINITY, Real::INFINITY, 0.05));
        assert!(!needs_global_replan(10.0, Real::INFINITY, 0.05));
    }
}
