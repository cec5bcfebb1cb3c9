//! Freed space back in the trees: a sensed rectangle that a global re-plan made permanent in the trees' map
//! and that the scans have since cleared from the robot's map (a pallet taken away, a door that reopened) is
//! taken out of the trees' map when the robot next starts a move from a landmark, as one RRT^X removal event
//! on every tree (the repair lets costs fall where edges became valid again). The move then takes the pair's
//! path when it is cheaper than the planned one (`begin_move`), so the robot uses that way again without
//! waiting for the next global re-plan.
//!
//! A rectangle leaves the robot's map whenever its tile of sensed cells is merged anew (one cell of the tile
//! cleared or marked is enough), and the cells still occupied come back as new rectangles. Those that lie
//! where a removed one was are made permanent in the same event: the trees keep what the robot still sees
//! there. (Without them the trees' map lost a standing obstacle every time its tile changed, the pair path
//! went back through it, and eq. (3) fired again at the next obstruction: a loop of global re-plans at one
//! landmark on the generated structured 100 m dynamic world.)

use tpp_dynamic::{add_obstacles, remove_obstacle, ObstacleChange};
use tpp_geom::{Point, Shape};

use super::Executive;

/// True when the boxes of `a` and `b` overlap in an area (sharing an edge is not enough).
fn overlap(a: &Shape, b: &Shape) -> bool {
    let ((a0, a1), (b0, b1)) = (a.bounding_box(), b.bounding_box());
    a0.x < b1.x && b0.x < a1.x && a0.y < b1.y && b0.y < a1.y
}

impl Executive<'_> {
    /// Removes from the trees' map every permanent sensed rectangle no longer on the robot's map, adds the
    /// sensed rectangles on it that overlap those (the cells still occupied there), repairs the trees (the
    /// temporary landmark at `q`), and refreshes the pair paths. Returns the number removed.
    pub(crate) fn release_freed_space(&mut self, q: Point) -> usize {
        let changes = self.freed_changes();
        let removed = changes
            .iter()
            .filter(|c| c.kind == tpp_dynamic::ChangeKind::Removed)
            .count();
        if removed == 0 {
            return 0;
        }
        self.planner.repair_for(&changes, q);
        removed
    }

    /// The trees' map brought up to the robot's where it freed space: the removals of the permanent
    /// rectangles that left the robot's map, then the additions of the rectangles on it that overlap them
    /// (made permanent), as one batch. Nothing when no permanent rectangle left.
    fn freed_changes(&mut self) -> Vec<ObstacleChange> {
        let mut changes = Vec::new();
        let mut gone: Vec<Shape> = Vec::new();
        for s in self.map.sensed.iter_mut().filter(|s| !s.alive) {
            if let Some(change) = s
                .layer
                .take()
                .and_then(|id| remove_obstacle(&mut self.planner.layer.space, id))
            {
                gone.push(s.shape.clone());
                changes.push(change);
            }
        }
        if gone.is_empty() {
            return changes;
        }
        let kept: Vec<usize> = (0..self.map.sensed.len())
            .filter(|&k| {
                let s = &self.map.sensed[k];
                s.alive && s.layer.is_none() && gone.iter().any(|g| overlap(g, &s.shape))
            })
            .collect();
        let shapes: Vec<Shape> = kept.iter().map(|&k| self.map.sensed[k].shape.clone()).collect();
        for (&k, (id, change)) in kept.iter().zip(add_obstacles(&mut self.planner.layer.space, &shapes)) {
            self.map.sensed[k].layer = Some(id);
            changes.push(change);
        }
        changes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::executive::{start, ExecConfig, Sensed};
    use crate::test_support::{fixture, iterations, native};
    use tpp_geom::point;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Shape {
        Shape::Rect {
            min: point(x0, y0),
            max: point(x1, y1),
        }
    }

    /// A permanent rectangle whose tile was merged anew (gone from the robot's map, its cells back as a new
    /// rectangle) is replaced in the trees' map by the new one; an unrelated new rectangle stays temporary.
    #[test]
    fn cells_still_seen_where_a_permanent_rectangle_was_stay_in_the_trees() {
        let (world, solver) = (fixture("small-obstacle.toml"), native());
        let config = ExecConfig::new(iterations(500));
        let (mut sim, _) = start(&world, &config, &solver, None, false).unwrap();
        let before = sim.planner.layer.space.obstacle_count();
        let old = rect(10.0, 1.0, 10.8, 1.8);
        let (id, _) = add_obstacles(&mut sim.planner.layer.space, std::slice::from_ref(&old))[0].clone();
        let sensed = |shape: Shape, alive: bool, layer| Sensed { shape, alive, layer };
        sim.map.sensed.push(sensed(old, false, Some(id)));
        sim.map.sensed.push(sensed(rect(10.0, 1.0, 10.8, 1.5), true, None));
        sim.map.sensed.push(sensed(rect(20.0, 1.0, 20.4, 1.4), true, None));
        let changes = sim.freed_changes();
        assert_eq!(changes.len(), 2, "one removal, one addition");
        assert!(sim.map.sensed[0].layer.is_none() && sim.map.sensed[1].layer.is_some());
        assert!(sim.map.sensed[2].layer.is_none(), "not where a permanent one was");
        assert_eq!(sim.planner.layer.space.obstacle_count(), before + 1);
        assert!(
            !sim.planner.layer.space.is_free(point(10.4, 1.2)),
            "still blocked in the trees' map"
        );
        assert!(sim.freed_changes().is_empty(), "nothing left to release");
    }

    #[test]
    fn boxes_overlap_only_in_an_area() {
        let a = rect(0.0, 0.0, 1.0, 1.0);
        assert!(overlap(&a, &rect(0.5, 0.5, 0.6, 0.6)), "inside");
        assert!(overlap(&a, &rect(0.9, -1.0, 2.0, 0.1)), "a corner");
        assert!(!overlap(&a, &rect(1.0, 0.0, 2.0, 1.0)), "an edge shared");
        assert!(!overlap(&a, &rect(3.0, 3.0, 4.0, 4.0)), "apart");
    }
}
