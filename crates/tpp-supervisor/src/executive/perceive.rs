//! Perception, behind one call: a scan the robot took, what it changed in the robot's map, and the reaction
//! when the change blocks the path ahead.
//!
//! The sensed cells are those of `CONTRACTS.md` section 1 ([`crate::sensor::Mapper`]): each scan's batch of cleared and marked cells (merged into rectangles) is made in the robot's map at
//! once; the loop sees only a [`MapChange`] (cell counts) and whether the path ahead is now blocked. The
//! repair layer sees the rectangles through [`super::Sensed`] (added, and later cleared).

use std::time::Instant;

use tpp_geom::{PlacedShape, Point, Shape};

use super::log::{MapChangeRecord, ScanRecord};
use super::motion::blocked_at;
use super::robot::Scan;
use super::trace::{Event, EventKind};
use super::{Executive, Sensed};

/// What one scan changed in the robot's map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct MapChange {
    /// Sensed cells newly occupied.
    pub added: usize,
    /// Sensed cells cleared.
    pub removed: usize,
}

impl MapChange {
    /// True when the map changed.
    pub fn changed(&self) -> bool {
        self.added > 0 || self.removed > 0
    }
}

/// The corners `(min, max)` of a sensed rectangle (its bounding box for any other shape).
fn corners(shape: &Shape) -> (Point, Point) {
    match shape {
        Shape::Rect { min, max } => (*min, *max),
        other => {
            let b = PlacedShape::new(other).aabb();
            (b.mins, b.maxs)
        }
    }
}

impl Executive<'_> {
    /// One scan: perceives, writes an `obstacle_detected` event when the map changed, and starts a local
    /// correction when the path ahead is now blocked and none is pending.
    ///
    /// A path blocked only by a mover's cells starts no correction: the mover guard (`guard.rs`) holds the
    /// robot until the mover has gone; when its tags age out while the path stays blocked, the block is a
    /// standing obstacle and is corrected for at once, even by a scan that changed nothing.
    pub(crate) fn scan(&mut self, scan: &Scan) {
        let started = Instant::now();
        let change = self.perceive(scan);
        self.refresh_movers();
        let ahead = self.path_ahead();
        let block = blocked_at(&ahead, &self.map.memory);
        let by_mover = block.is_some_and(|s| self.blocked_by_mover(&ahead, s));
        let was_mover = std::mem::replace(&mut self.map.mover_block, by_mover);
        if !change.changed() {
            if was_mover && block.is_some() && !by_mover {
                self.obstructed(self.now());
            }
            return;
        }
        self.map.version += 1;
        let blocks = block.is_some();
        let mut e = Event::new(self.now(), EventKind::ObstacleDetected)
            .at_position(self.body.position)
            .latency(started.elapsed().as_secs_f64());
        e.added = Some(change.added);
        e.removed = Some(change.removed);
        e.blocks_path = Some(blocks);
        self.rec.event(e);
        if blocks && !by_mover {
            self.obstructed(self.now());
        } else {
            self.map_changed();
        }
    }

    /// Folds one scan into the robot's map ([`crate::sensor::Mapper`]): its batch of cleared and marked
    /// cells is made in the robot's map, and the rectangles are numbered for the repair layer.
    pub(crate) fn perceive(&mut self, scan: &Scan) -> MapChange {
        let t = self.now();
        let origin = scan.pose.position;
        let directions = self.map.beams.directions(scan);
        let update = self
            .map
            .mapper
            .integrate(t, origin, directions, scan.returns(), scan.range_max);
        if let Some(log) = self.rec.log.as_mut() {
            log.scans.push(ScanRecord {
                t,
                pose: origin,
                ranges: update.ranges.iter().map(|r| r.map_or(f32::NAN, |d| d as f32)).collect(),
            });
        }
        if !update.changed() {
            return MapChange::default();
        }
        let (removed_ids, added_ids) = self.map.mapper.apply(&update, &mut self.map.memory);
        for id in removed_ids {
            if let Some(k) = self.map.memory_ids.remove(&id.index()) {
                self.map.sensed[k].alive = false;
            }
        }
        for (id, shape) in added_ids.iter().zip(&update.added_rects) {
            self.map.memory_ids.insert(id.index(), self.map.sensed.len());
            self.map.sensed.push(Sensed {
                shape: shape.clone(),
                alive: true,
                layer: None,
            });
        }
        if let Some(log) = self.rec.log.as_mut() {
            log.map_changes.push(MapChangeRecord {
                t,
                added: update.added_rects.iter().map(corners).collect(),
                removed: update.removed_rects.iter().map(corners).collect(),
            });
        }
        MapChange {
            added: update.added,
            removed: update.removed,
        }
    }

    /// What the robot is about to drive: its follower's remaining path (just its position without a move).
    pub(crate) fn path_ahead(&self) -> Vec<Point> {
        self.tasks
            .current
            .as_ref()
            .map_or_else(|| vec![self.body.position], |a| a.follower.remaining())
    }
}
