//! Perception, behind one call: a scan from the robot's true position, what it changed in the robot's map,
//! and the reaction when the change blocks the path ahead.
//!
//! Today the laser's hits bring *whole* obstacles into the map ([`crate::sensor`]); the sensed-cell
//! perception of `CONTRACTS.md` section 1 replaces [`Sim::perceive`] alone: the loop only needs a
//! [`MapChange`] (what entered and left the map, and whether the path ahead is blocked).

use std::time::Instant;

use tpp_geom::{PlacedShape, Point};

use super::motion::blocked_at;
use super::trace::{Event, EventKind};
use super::Sim;

/// What one scan changed in the robot's map.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct MapChange {
    /// World indices of the obstacles that entered the map.
    pub added: Vec<usize>,
    /// World indices of the obstacles that left it.
    pub removed: Vec<usize>,
}

impl MapChange {
    /// True when the map changed.
    pub fn changed(&self) -> bool {
        !self.added.is_empty() || !self.removed.is_empty()
    }
}

impl Sim<'_> {
    /// One scan: perceives, writes an `obstacle_detected` event when the map changed, and starts a local
    /// correction when the path ahead is now blocked and none is pending.
    pub(crate) fn scan(&mut self) {
        let started = Instant::now();
        let change = self.perceive();
        if !change.changed() {
            return;
        }
        self.map_version += 1;
        let ahead = self.path_ahead();
        let blocks = blocked_at(&ahead, &self.memory).is_some();
        let mut e = Event::new(self.now(), EventKind::ObstacleDetected)
            .at_position(self.position)
            .latency(started.elapsed().as_secs_f64());
        e.added = Some(change.added.len());
        e.removed = Some(change.removed.len());
        e.blocks_path = Some(blocks);
        self.events.push(e);
        if blocks {
            self.obstructed(self.now());
        }
    }

    /// The laser's scan against the true world; every unknown obstacle a beam hits enters the map whole.
    pub(crate) fn perceive(&mut self) -> MapChange {
        let hits = self.laser.scan(&self.truth, self.position);
        if let Some(log) = self.log.as_mut() {
            let rays = self.laser.rays.max(1) as usize;
            let mut ranges = vec![f32::NAN; rays];
            for h in &hits {
                let k = (h.angle / std::f64::consts::TAU * rays as f64).round() as usize % rays;
                ranges[k] = h.distance as f32;
            }
            log.scans.push(super::log::ScanRecord {
                t: self.time,
                pose: self.position,
                ranges,
            });
        }
        let mut added: Vec<usize> = hits
            .iter()
            .map(|h| h.obstacle.index())
            .filter(|&k| !self.in_memory[k])
            .collect();
        added.sort_unstable();
        added.dedup();
        let mut rects = Vec::new();
        for &k in &added {
            let shape = &self.world.obstacles[k].shape;
            self.memory.add_obstacle(shape);
            self.in_memory[k] = true;
            self.discovered.push(k);
            let b = PlacedShape::new(shape).aabb();
            rects.push((b.mins, b.maxs));
        }
        if let (Some(log), false) = (self.log.as_mut(), added.is_empty()) {
            log.map_changes.push(super::log::MapChangeRecord {
                t: self.time,
                added: rects,
                removed: Vec::new(),
            });
        }
        MapChange {
            added,
            removed: Vec::new(),
        }
    }

    /// What the robot is about to drive: its follower's remaining path (just its position without a move).
    pub(crate) fn path_ahead(&self) -> Vec<Point> {
        self.current
            .as_ref()
            .map_or_else(|| vec![self.position], |a| a.follower.remaining())
    }
}
