//! The dynamic loop of section III-B and IV (the paper's Fig. 2): local path correction, the eq. (3) test,
//! and global re-planning.
//!
//! # Local correction (temporary)
//! When the path ahead of the robot is no longer valid in its map, the move's `T_new` is assembled from the
//! trees of its start and goal landmarks, rooted at the goal ([`tpp_dynamic::LocalCorrector`]), in a
//! *temporary* copy of the trees' map to which the sensed obstacles not yet made permanent are added. It is
//! built at the first obstruction of the move (not at its start: the result is the same, and moves that meet
//! nothing pay nothing) and kept for the rest of the move, so later obstructions repair it further. The
//! corrected path runs from the robot to the goal; its exact cost in the temporary map is `c_corr`.
//! Corrections are per move: the next move starts from the landmark trees again, and meets (and corrects
//! around) the same obstruction again if its path crosses it.
//!
//! # Eq. (3)
//! `c_p'` is the exact cost, in the trees' map before the obstruction, of the rest of the move's original
//! path from the robot's projection onto it. When `c_corr > C_s^- = (1 + eta_d) c_p'` (an infinite `c_corr`
//! always is) the loop re-plans globally; otherwise the robot follows the correction.
//!
//! # Global re-planning (permanent)
//! Every discovered obstacle not yet permanent is added to the trees' map and every landmark tree is
//! repaired (`tpp-dynamic`), pairs are re-linked, and a temporary landmark at the robot's position gets a
//! path from every landmark tree (a lazy connection, no growth). A new task plan is made from there with the
//! tasks already done, and the robot follows it at once, even part-way through a move.

use std::time::Instant;

use tpp_dynamic::{add_obstacle, GlobalReplanner, LocalCorrector, ObstacleChange, RrtxConfig};
use tpp_geom::{LandmarkId, Point, Real, Space, World};
use tpp_trrt::path::optimize_path;
use tpp_trrt::{LandmarkIndex, PlannedPath};

use crate::base::PathLayer;
use crate::defaults::TEMPORARY_LANDMARK_NAME;
use crate::mission::{temporary_name, RobotAt};
use crate::plan::Place;
use crate::sim::robot::{remainder_from, Follower};
use crate::sim::trace::{Event, EventKind};
use crate::sim::{names, Sim};

/// The local repair state of one move: `T_new` and the temporary map it is repaired in.
#[derive(Clone, Debug)]
pub struct LocalRepair {
    corrector: LocalCorrector,
    /// The trees' map plus the sensed obstacles applied to `T_new` so far.
    temp: Space,
    /// World indices of the obstacles in `temp` beyond the trees' map.
    applied: Vec<usize>,
}

impl LocalRepair {
    /// `T_new` for the move from tree `from` to tree `to` of `layer` (a move from a temporary landmark that has
    /// no tree uses the goal tree alone). `None` when the repair layer refuses (a landmark index out of range).
    pub fn new(layer: &PathLayer, from: Option<usize>, to: usize) -> Option<Self> {
        let multi = &layer.planner;
        let to_index = LandmarkIndex::from_index(to);
        let from_index = from.map_or(to_index, LandmarkIndex::from_index);
        let vertices = multi.tree(from_index).len() + multi.tree(to_index).len();
        let config = RrtxConfig::for_tree(multi.config(), vertices);
        let fast = layer.space.fast();
        let corrector = LocalCorrector::new(multi, from_index, to_index, config, &fast).ok()?;
        Some(Self {
            corrector,
            temp: layer.space.clone(),
            applied: Vec::new(),
        })
    }

    /// Adds the obstacles `obstacles` (world indices; those already applied are skipped) to the temporary map
    /// and asks `T_new` for a path from `q_rob` to the goal, post-processed in the temporary map (exact costs,
    /// as every path that leaves the planner). Returns the corrected path, valid in the temporary map, or
    /// `None` when none exists.
    pub fn correct(
        &mut self,
        world: &World,
        obstacles: &[usize],
        q_rob: Point,
        layer: &PathLayer,
    ) -> Option<Vec<Point>> {
        let mut changes: Vec<ObstacleChange> = Vec::new();
        for &k in obstacles {
            if self.applied.contains(&k) {
                continue;
            }
            let (_, change) = add_obstacle(&mut self.temp, &world.obstacles[k].shape);
            changes.push(change);
            self.applied.push(k);
        }
        let fast = self.temp.fast();
        let correction = self.corrector.apply_obstacles(&fast, &changes, q_rob).ok()?;
        let path = correction.path;
        let valid = path.len() >= 2 && path.windows(2).all(|w| self.temp.segment_valid(w[0], w[1]));
        valid.then(|| optimize_path(&path, &self.temp, &layer.planner.config().path))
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

impl Sim<'_> {
    /// The obstacles on the robot's map that the trees do not hold yet (world indices, in the order found).
    pub(crate) fn temporary_obstacles(&self) -> Vec<usize> {
        self.discovered
            .iter()
            .copied()
            .filter(|&k| !self.permanent[k])
            .collect()
    }

    /// The path ahead is blocked in the robot's map: corrects it locally, then applies eq. (3).
    pub(crate) fn obstruction(&mut self) {
        let started = Instant::now();
        let q = self.position;
        let temporary = self.temporary_obstacles();
        let eta_d = self.world.planner.eta_d;
        let Some(active) = self.current.as_mut() else {
            return;
        };
        let c_prime = self.layer.space.score_path(&remainder_from(&active.mv.path, q)).cost;
        if active.repair.is_none() {
            let from = match &active.mv.from {
                Place::Landmark(a) => Some(a.index()),
                Place::Temporary { .. } => None,
            };
            active.repair = LocalRepair::new(&self.layer, from, active.mv.to.index());
        }
        let layer = &self.layer;
        let corrected = active
            .repair
            .as_mut()
            .and_then(|r| r.correct(self.world, &temporary, q, layer).map(|p| (p, r)));
        let (path, c_corr) = match corrected {
            Some((path, repair)) => {
                let cost = repair.space().score_path(&path).cost;
                (Some(path), cost)
            }
            None => (None, Real::INFINITY),
        };
        let threshold = (1.0 + eta_d) * c_prime;
        let from_name = active.mv.from.name(self.world).to_string();
        let to_name = self.world.landmark(active.mv.to).name.clone();
        let goal = active.mv.to;
        let mut e = Event::new(self.now(), EventKind::LocalCorrection)
            .between(&from_name, &to_name)
            .at_position(q)
            .costs(Some(c_prime), Some(c_corr))
            .latency(started.elapsed().as_secs_f64());
        e.threshold = Some(threshold);
        self.events.push(e);
        match path {
            Some(path) if !needs_global_replan(c_corr, c_prime, eta_d) => {
                self.followed.push((self.now(), path.clone()));
                if let Some(active) = self.current.as_mut() {
                    active.follower = Follower::new(path);
                }
                self.record(self.now(), q);
            }
            path => self.global_replan(c_corr, path.map(|p| (goal, p))),
        }
    }
}

impl Sim<'_> {
    /// Global re-planning (see the module docs) with the robot where it stands; `c_before` is the cost that
    /// called for it (the local correction's, `+inf` when there was none) and `correction` the corrected path
    /// to the current move's goal, if any, which the new plan may use when it is the cheapest way there.
    pub(crate) fn global_replan(&mut self, c_before: Real, correction: Option<(LandmarkId, Vec<Point>)>) {
        let started = Instant::now();
        let q = self.position;
        let made_permanent = self.temporary_obstacles();
        let mut temporary = self.make_permanent(&made_permanent, q);
        self.pairs = self.layer.pair_paths();
        let here = self.world.landmark_ids().find(|&id| self.world.landmark(id).at == q);
        if let Some((goal, path)) = correction {
            // The correction was planned with the obstacles just made permanent, so it is valid in the new map.
            if let Some(corrected) = PlannedPath::score(path, &self.layer.space) {
                match here {
                    Some(a) if corrected.cost < self.pairs.cost(a.index(), goal.index()) => {
                        self.pairs.set(a.index(), goal.index(), Some(corrected));
                    }
                    Some(_) => {}
                    None => {
                        let slot = &mut temporary[goal.index()];
                        if slot.as_ref().is_none_or(|p| corrected.cost < p.cost) {
                            *slot = Some(corrected);
                        }
                    }
                }
            }
        }
        let at = match here {
            Some(id) => RobotAt::Landmark(id),
            None => RobotAt::Temporary {
                name: temporary_name(self.world, TEMPORARY_LANDMARK_NAME),
                at: q,
                paths: temporary,
            },
        };
        let repaired = started.elapsed().as_secs_f64();
        let solve_start = Instant::now();
        let plan = self.plan_from(&at);
        let solve = solve_start.elapsed().as_secs_f64();
        self.monitor.reset(&self.pairs, &mut self.layer);
        let after = plan.as_ref().map_or(Real::INFINITY, |p| p.total_cost());
        let mut e = Event::new(self.now(), EventKind::GlobalReplan)
            .at_position(q)
            .costs(Some(c_before), Some(after))
            .latency(repaired + solve);
        e.obstacles = Some(made_permanent);
        self.events.push(e);
        self.pending = None;
        self.current = None;
        self.record(self.now(), q);
        let Some(plan) = plan else {
            self.start_waiting();
            return;
        };
        let mut e = Event::new(self.now(), EventKind::TaskReplan)
            .at_position(q)
            .costs(Some(c_before), Some(after))
            .latency(solve);
        e.reason = Some("global");
        e.order = Some(plan.order_names(self.world, &at.place()));
        e.unreachable = Some(names(self.world, &plan.unreachable));
        self.events.push(e);
        let lost = self.loses_work(&plan.unreachable);
        self.adopt(plan);
        if lost {
            // Something the mission needs has no path yet: wait while the trees grow (see `wait_tick`).
            self.start_waiting();
        } else {
            self.waiting_since = None;
            self.start_next_action();
        }
    }

    /// Starts waiting (or goes on waiting): the next re-plan is one period away.
    fn start_waiting(&mut self) {
        if self.waiting_since.is_none() {
            self.waiting_since = Some(self.now());
            self.next_retry = self.now() + crate::defaults::SIM_RETRY_PERIOD_S;
        }
    }

    /// True when `unreachable` holds a landmark with tasks still to do, or the goal.
    fn loses_work(&self, unreachable: &[LandmarkId]) -> bool {
        unreachable
            .iter()
            .any(|&id| !self.book.pending_at(id).is_empty() || Some(id) == self.world.mission.goal)
    }

    /// Adds the obstacles `obstacles` (world indices) to the trees' map, repairs every tree and re-links the
    /// pairs (building the repair states at the first call), and returns the path from `q` to every world
    /// landmark (the temporary landmark's paths), post-processed and scored exactly in the new map.
    fn make_permanent(&mut self, obstacles: &[usize], q: Point) -> Vec<Option<PlannedPath>> {
        let n = self.world.landmarks.len();
        if self.global.is_none() {
            let fast = self.layer.space.fast();
            self.global = GlobalReplanner::new(&mut self.layer.planner, tpp_dynamic::defaults::EPSILON, &fast).ok();
        }
        let mut changes = Vec::with_capacity(obstacles.len());
        for &k in obstacles {
            let (_, change) = add_obstacle(&mut self.layer.space, &self.world.obstacles[k].shape);
            changes.push(change);
            self.permanent[k] = true;
        }
        let layer = &mut self.layer;
        let fast = layer.space.fast();
        let replan = match self.global.as_mut() {
            Some(g) => g.replan(&mut layer.planner, &fast, &layer.space, &changes, q).ok(),
            None => {
                // No repair state: the links are at least re-costed, so no pair keeps a blocked path.
                layer.planner.space_changed(&fast, &layer.space);
                None
            }
        };
        let Some(replan) = replan else {
            return vec![None; n];
        };
        let config = layer.planner.config().path;
        (0..n)
            .map(|i| {
                let rp = replan.temporary.paths.get(i)?;
                if rp.points.len() < 2 || !rp.cost.is_finite() {
                    return None;
                }
                let mut points = rp.points.clone();
                points.reverse();
                PlannedPath::score(optimize_path(&points, &layer.space, &config), &layer.space)
            })
            .collect()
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
