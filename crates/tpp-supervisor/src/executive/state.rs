//! The executive's state, one part per concern (see [`super::Executive`]).

use std::collections::VecDeque;

use tpp_geom::{LandmarkId, Point, Real, Space, Vector};

use super::robot::Scan;
use super::{Active, MemoryIds, Sensed};
use crate::dynamic_loop::PendingFix;
use crate::mission::TaskBook;
use crate::plan::{Action, ActionSequence};
use crate::sensor::Mapper;

/// The robot's map: the static map plus what its scans hold now, and what DA-TPP knows of the sensed
/// rectangles.
#[derive(Clone, Debug)]
pub(crate) struct RobotMap {
    /// The sensed cells and the rectangles held of them (the robot's side of perception).
    pub mapper: Mapper,
    /// The robot's map: the static map plus the sensed rectangles held now.
    pub memory: Space,
    /// Every sensed rectangle that ever entered the robot's map, in the order sensed (its index is the
    /// rectangle's number for the repair layer).
    pub sensed: Vec<Sensed>,
    /// Sensed rectangle number of each obstacle of `memory` beyond the static map, by its id's index.
    pub memory_ids: MemoryIds,
    /// Bumped at every change of the robot's map.
    pub version: u64,
    /// The map version when eq. (3) last fired (it fires again only on a newer map).
    pub eq3_version: Option<u64>,
    /// The moving cells believed now near the robot, and their centres (`guard.rs`).
    pub movers: Vec<((i64, i64), Point)>,
    /// The last scan found the path ahead blocked only by a mover's cells (no local correction started).
    pub mover_block: bool,
    /// The beam directions of the last scans' fan.
    pub beams: Beams,
}

/// The unit directions of a scan's beams, kept while the fan stays the same (a full turn of 720 beams is
/// 1,440 trigonometric calls).
#[derive(Clone, Debug, Default)]
pub(crate) struct Beams {
    key: (Real, Real, usize),
    directions: Vec<Vector>,
}

impl Beams {
    /// The directions of `scan`'s beams in the map frame ([`Scan::directions`]).
    pub fn directions(&mut self, scan: &Scan) -> &[Vector] {
        let key = (
            scan.pose.heading + scan.angle_min,
            scan.angle_increment,
            scan.ranges.len(),
        );
        if key != self.key || self.directions.len() != key.2 {
            self.key = key;
            self.directions = scan.directions();
        }
        &self.directions
    }
}

/// The task book and the plan being carried out.
#[derive(Clone, Debug)]
pub(crate) struct Tasks {
    /// Which tasks are done.
    pub book: TaskBook,
    /// The actions after the current one.
    pub steps: VecDeque<Action>,
    /// A plan made by the anytime loop, adopted when the current move ends.
    pub pending: Option<ActionSequence>,
    /// The robot's way to the point a delivered re-plan starts from (prepended to its first move).
    pub bridge: Option<Vec<Point>>,
    /// The move in progress.
    pub current: Option<Active>,
    /// The landmarks the current plan cannot reach.
    pub unreachable: Vec<LandmarkId>,
    /// Landmarks given up (`landmark_sealed`): the only tasks a completed run may leave undone.
    pub sealed: Vec<LandmarkId>,
}

/// The correction or re-plan being computed, and what past ones took.
#[derive(Clone, Debug)]
pub(crate) struct Fixes {
    /// A correction or re-plan being computed, and when it arrives.
    pub fix: Option<PendingFix>,
    /// Expected latency of a local correction (for the hold's look-ahead), seconds.
    pub expect_local: Real,
    /// Expected latency of a global re-plan, seconds.
    pub expect_global: Real,
}

/// The wait for a way forward.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Waiting {
    /// When the current wait began (`None`: not waiting).
    pub since: Option<Real>,
    /// Iterations grown on the waiting budget in the current wait (`u64::MAX`: none are, every landmark with
    /// work left is sealed off in the robot's map); `None` outside a wait.
    pub growth: Option<u64>,
    /// What the last wait retry saw: the map version and the path layer's iterations.
    pub retry_seen: (u64, usize),
    /// When the next retry may come.
    pub next_retry: Real,
    /// The wait limit passed once: what is left is given up.
    pub gave_up: bool,
}

/// The executive's clock: the tick, the time, and when the periodic work is due.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clock {
    /// Length of a tick, seconds.
    pub tick: Real,
    /// The start of the current tick, robot time.
    pub time: Real,
    /// Seconds between two scans of the laser.
    pub scan_period: Real,
    /// When the anytime loop looks next.
    pub next_anytime: Real,
    /// When execution began: the initial plan's time.
    pub exec_offset: Real,
    /// The exact moment of the arrival being handled (within the current tick).
    pub arrival: Option<Real>,
}

/// What the executive believes of the robot's body (from the robot's reports).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BodyState {
    /// Where the robot is.
    pub position: Point,
    /// Which way it faces, radians.
    pub heading: Real,
    /// Its forward speed, m/s.
    pub speed: Real,
}

/// How the run stands.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Status {
    /// The run is over.
    pub finished: bool,
    /// It ended with every task done (but at landmarks given up) at the goal.
    pub completed: bool,
    /// It was stopped from outside.
    pub interrupted: bool,
    /// Why it ended incomplete.
    pub end_reason: Option<String>,
}
