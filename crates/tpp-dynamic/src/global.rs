//! [`GlobalReplanner`]: DA-TPP's global re-planning (section IV-B of the paper, `ALGORITHMS.md` section 5).
//!
//! Triggered by eq. (3), it makes an obstruction permanent in every tree of a [`MultiTree`]:
//!
//! 1. every landmark tree is repaired with RRT^X ([`Rrtx::apply`]: invalidate, orphan, cascade), each with
//!    its own repair state, kept between calls and brought up to date with the trees' growth; the trees are
//!    independent, so they are repaired side by side on rayon's pool (the result does not depend on the
//!    number of threads);
//! 2. the planner re-costs its links ([`MultiTree::space_changed`]), links with a blocked segment or an
//!    invalid end are dropped, and for every pair whose cost rose (or, after a removal, every pair still
//!    unconnected: a removal only lowers costs, the kept links are re-costed, and cheaper new links come with
//!    the trees' growth) the link search is re-run over the vertices of the smaller tree
//!    ([`MultiTree::relink_pairs`]), which finds the new connecting vertices; pair costs are then recomputed;
//! 3. a temporary landmark `l_temp` at the robot's position gets, from every landmark tree, the cheapest
//!    connection `g_i(u) + c(u, q_rob)` over free segments to vertices `u` within `R` (R doubling up to the
//!    map's diagonal, [`crate::connect_point`]) with its path; `+inf` where none exists, which the task layer
//!    accepts (the anytime loop may find it later).
//!
//! Building the task problem from the new costs is the supervisor's job.
//!
//! Step 1 may also run in the background, a bounded piece at a time, as obstacles are sensed
//! ([`GlobalReplanner::begin_repair`], [`GlobalReplanner::repair_step`]: `rrtx/bounded.rs` per tree, the
//! trees in landmark order); a [`GlobalReplanner::replan`] then finishes what is left and compares the pair
//! costs against those before the first background piece, so its relinking is the one the whole batch at
//! once would have made.

use rayon::prelude::*;
use tpp_geom::{CostSpace, Point, Real, Space};
use tpp_trrt::{LandmarkId, MultiTree, PairCost};

use crate::config::RrtxConfig;
use crate::error::DynamicError;
use crate::reconnect::connect_point;
use crate::rrtx::{ChangeKind, ObstacleChange, RepairProgress, RepairStats, Rrtx, RrtxDefect};

/// A path from one landmark to the robot's position (the temporary landmark).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotPath {
    /// The landmark the path starts from.
    pub landmark: LandmarkId,
    /// The polyline from the landmark to the robot (empty when there is none); re-score it exactly before
    /// reporting it.
    pub points: Vec<Point>,
    /// Its search cost, `+inf` when there is none.
    pub cost: Real,
}

/// The temporary landmark `l_temp` at the robot's position.
#[derive(Clone, Debug, PartialEq)]
pub struct TemporaryLandmark {
    /// The robot's position.
    pub position: Point,
    /// One path per landmark, in landmark order.
    pub paths: Vec<RobotPath>,
}

impl TemporaryLandmark {
    /// The search cost from landmark `l` to the robot (`+inf` when unreachable or out of range).
    pub fn cost(&self, l: LandmarkId) -> Real {
        self.paths.get(l.index()).map_or(Real::INFINITY, |p| p.cost)
    }
}

/// What a global re-planning did and found.
#[derive(Clone, Debug, PartialEq)]
pub struct GlobalReplan {
    /// The repair of each landmark tree, in landmark order.
    pub repairs: Vec<RepairStats>,
    /// Links dropped because their segment is blocked or an end is invalid.
    pub links_dropped: usize,
    /// Links made by re-running the link search.
    pub links_added: usize,
    /// Every pair's best search cost afterwards ([`MultiTree::best_costs`]).
    pub pair_costs: Vec<PairCost>,
    /// Paths from every landmark to the robot.
    pub temporary: TemporaryLandmark,
}

/// The global re-planner: one RRT^X repair state per landmark tree; see the module docs.
#[derive(Clone, Debug)]
pub struct GlobalReplanner {
    epsilon: Real,
    states: Vec<Rrtx>,
    /// The pair costs before the first background repair since the last re-plan, and whether a removal was
    /// among its changes.
    pending: Option<(Vec<PairCost>, bool)>,
}

impl GlobalReplanner {
    /// Builds the repair state of every tree of `multi` (neighbour radius: RRT*'s ball at the tree's size,
    /// [`RrtxConfig::for_tree`]; change threshold `epsilon`), which makes every tree consistent over its
    /// neighbour graph (costs only drop). The trees must be consistent with `space`.
    ///
    /// First the trees are renumbered along a Hilbert curve ([`MultiTree::spatially_order`]), so repairs
    /// read compact ranges of memory: vertex ids of `multi` taken before the call are void after it.
    pub fn new(multi: &mut MultiTree, epsilon: Real, space: &impl CostSpace) -> Result<Self, DynamicError> {
        RrtxConfig {
            epsilon,
            ..RrtxConfig::new(1.0)
        }
        .validate()?;
        multi.spatially_order();
        let mut planner = Self {
            epsilon,
            states: Vec::new(),
            pending: None,
        };
        planner.sync(multi, space)?;
        Ok(planner)
    }

    /// Brings every repair state up to date with its tree's growth, and adds states for trees added to the
    /// planner since (for example a temporary landmark made permanent). The trees are independent, so they
    /// are handled side by side on rayon's pool (`RAYON_NUM_THREADS` sets its size; the result is the same
    /// with any number of threads).
    pub fn sync(&mut self, multi: &mut MultiTree, space: &impl CostSpace) -> Result<(), DynamicError> {
        let (epsilon, trrt) = (self.epsilon, *multi.config());
        let mut trees = multi.trees_mut();
        let fresh = trees.split_off(self.states.len().min(trees.len()));
        trees
            .into_par_iter()
            .zip(self.states.par_iter_mut())
            .for_each(|(tree, state)| {
                state.sync(tree, space);
            });
        let built: Vec<Result<Rrtx, DynamicError>> = fresh
            .into_par_iter()
            .map(|tree| {
                let config = RrtxConfig {
                    epsilon,
                    ..RrtxConfig::for_tree(&trrt, tree.valid_count())
                };
                Rrtx::new(tree, config, space)
            })
            .collect();
        for state in built {
            self.states.push(state?);
        }
        Ok(())
    }

    /// The repair state of landmark `l`'s tree.
    pub fn state(&self, l: LandmarkId) -> Option<&Rrtx> {
        self.states.get(l.index())
    }

    /// Makes `changes` (already applied to `space`, the permanent search space; `exact` is the exact space
    /// for re-scoring kept paths) permanent in every tree of `multi`, reconnects the pairs, and connects the
    /// robot at `q_rob` to every landmark; see the module docs.
    pub fn replan(
        &mut self,
        multi: &mut MultiTree,
        space: &impl CostSpace,
        exact: &Space,
        changes: &[ObstacleChange],
        q_rob: Point,
    ) -> Result<GlobalReplan, DynamicError> {
        self.sync(multi, space)?;
        let (before, removal_before) = self.pending.take().unwrap_or_else(|| (multi.best_costs(), false));
        // Every tree on its own, side by side (each repair is deterministic, so the result is too).
        let repairs: Vec<RepairStats> = multi
            .trees_mut()
            .into_par_iter()
            .zip(self.states.par_iter_mut())
            .map(|(tree, state)| state.apply(tree, space, changes))
            .collect::<Result<_, _>>()?;
        multi.space_changed(space, exact);
        let links_dropped = multi.drop_broken_links();
        let removal = removal_before || changes.iter().any(|c| c.kind == ChangeKind::Removed);
        let after = multi.best_costs();
        let mut relink = Vec::new();
        for (old, new) in before.iter().zip(&after) {
            let rose = match (old.cost, new.cost) {
                (Some(a), Some(b)) => b > a,
                (_, None) => true,
                (None, Some(_)) => false,
            };
            // A removal only lowers costs: the kept links are re-costed already, cheaper new ones come with
            // the trees' growth; only a pair still unconnected is searched again at once.
            if rose || (removal && new.cost.is_none()) {
                relink.push(new.pair);
            }
        }
        // The pairs side by side (the same links as one after the other).
        let links_added = multi.relink_pairs(&relink, space);
        let temporary = self.temporary_landmark(multi, q_rob, space);
        Ok(GlobalReplan {
            repairs,
            links_dropped,
            links_added,
            pair_costs: multi.best_costs(),
            temporary,
        })
    }

    /// Begins repairing every tree for `changes` (already made in `space`) in the background, without
    /// reducing ([`Rrtx::begin_repair`]); [`GlobalReplanner::repair_step`] goes on with it. Returns the work
    /// done, in units.
    pub fn begin_repair(
        &mut self,
        multi: &mut MultiTree,
        space: &impl CostSpace,
        changes: &[ObstacleChange],
    ) -> Result<u64, DynamicError> {
        self.sync(multi, space)?;
        let removal = changes.iter().any(|c| c.kind == ChangeKind::Removed);
        match &mut self.pending {
            Some((_, r)) => *r |= removal,
            None => self.pending = Some((multi.best_costs(), removal)),
        }
        let done: Vec<RepairProgress> = multi
            .trees_mut()
            .into_par_iter()
            .zip(self.states.par_iter_mut())
            .map(|(tree, state)| state.begin_repair(tree, space, changes))
            .collect::<Result<_, _>>()?;
        Ok(done.iter().map(|p| p.stats.work_units()).sum())
    }

    /// Goes on with a begun background repair for at most about `budget` units of work, the trees in
    /// landmark order (the first unfinished one first); returns the units spent and whether every tree is
    /// done. Deterministic: the same calls give the same trees.
    pub fn repair_step(&mut self, multi: &mut MultiTree, space: &impl CostSpace, budget: u64) -> (u64, bool) {
        let mut spent = 0;
        for (tree, state) in multi.trees_mut().into_iter().zip(self.states.iter_mut()) {
            if spent >= budget {
                break;
            }
            if state.repair_unfinished() {
                spent += state.repair_step(tree, space, budget - spent).stats.work_units();
            }
        }
        (spent, self.states.iter().all(|s| !s.repair_unfinished()))
    }

    /// The temporary landmark at `q_rob`: for every landmark tree the cheapest connection of `q_rob` (R
    /// doubling from the tree's repair radius) with its path from the landmark; `+inf` where none exists.
    pub fn temporary_landmark(&self, multi: &MultiTree, q_rob: Point, space: &impl CostSpace) -> TemporaryLandmark {
        let paths = (0..multi.landmark_count())
            .map(|i| {
                let l = LandmarkId::from_index(i);
                let tree = multi.tree(l);
                let radius = self
                    .states
                    .get(i)
                    .map_or_else(|| multi.config().step_size, Rrtx::radius);
                match connect_point(tree, q_rob, radius, space) {
                    Some(c) => {
                        let mut points = Vec::new();
                        tree.extend_with_path_points(c.vertex, &mut points);
                        points.reverse();
                        if points.last() != Some(&q_rob) {
                            points.push(q_rob);
                        }
                        RobotPath {
                            landmark: l,
                            points,
                            cost: c.cost,
                        }
                    }
                    None => RobotPath {
                        landmark: l,
                        points: Vec::new(),
                        cost: Real::INFINITY,
                    },
                }
            })
            .collect();
        TemporaryLandmark { position: q_rob, paths }
    }

    /// Checks every tree against its repair state ([`Rrtx::validate`]); the first defect with its landmark.
    pub fn validate(&self, multi: &MultiTree, space: &impl CostSpace) -> Result<(), (LandmarkId, RrtxDefect)> {
        for (i, state) in self.states.iter().enumerate() {
            let l = LandmarkId::from_index(i);
            state.validate(multi.tree(l), space).map_err(|d| (l, d))?;
        }
        Ok(())
    }
}
