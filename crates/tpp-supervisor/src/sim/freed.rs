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

use super::Sim;

/// True when the boxes of `a` and `b` overlap in an area (sharing an edge is not enough).
fn overlap(a: &Shape, b: &Shape) -> bool {
    let ((a0, a1), (b0, b1)) = (a.bounding_box(), b.bounding_box());
    a0.x < b1.x && b0.x < a1.x && a0.y < b1.y && b0.y < a1.y
}

impl Sim<'_> {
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
        let layer = &mut self.layer;
        let fast = layer.space.fast();
        let repaired = self
            .global
            .as_mut()
            .is_some_and(|g| g.replan(&mut layer.planner, &fast, &layer.space, &changes, q).is_ok());
        if !repaired {
            // No repair state: the links are at least re-costed.
            layer.planner.space_changed(&fast, &layer.space);
        }
        let old = std::mem::replace(&mut self.pairs, self.layer.pair_paths());
        self.keep_valid_pairs(&old);
        self.monitor.reset(&self.pairs, &mut self.layer);
        removed
    }

    /// The trees' map brought up to the robot's where it freed space: the removals of the permanent
    /// rectangles that left the robot's map, then the additions of the rectangles on it that overlap them
    /// (made permanent), as one batch. Nothing when no permanent rectangle left.
    fn freed_changes(&mut self) -> Vec<ObstacleChange> {
        let mut changes = Vec::new();
        let mut gone: Vec<Shape> = Vec::new();
        for s in self.sensed.iter_mut().filter(|s| !s.alive) {
            if let Some(change) = s.layer.take().and_then(|id| remove_obstacle(&mut self.layer.space, id)) {
                gone.push(s.shape.clone());
                changes.push(change);
            }
        }
        if gone.is_empty() {
            return changes;
        }
        let kept: Vec<usize> = (0..self.sensed.len())
            .filter(|&k| {
                let s = &self.sensed[k];
                s.alive && s.layer.is_none() && gone.iter().any(|g| overlap(g, &s.shape))
            })
            .collect();
        let shapes: Vec<Shape> = kept.iter().map(|&k| self.sensed[k].shape.clone()).collect();
        for (&k, (id, change)) in kept.iter().zip(add_obstacles(&mut self.layer.space, &shapes)) {
            self.sensed[k].layer = Some(id);
            changes.push(change);
        }
        changes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::{BaseConfig, PlanBudget};
    use crate::sim::{setup, Sensed, SimConfig, SimHooks};
    use crate::solver::{TaskPlannerKind, TaskSolver};
    use tpp_geom::point;
    use tpp_trrt::PlannedPath;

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
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/small-obstacle.toml");
        let world = tpp_geom::load_world(&path).unwrap();
        let base = BaseConfig {
            budget: PlanBudget::Iterations(500),
            seed: 1,
        };
        let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
        let config = SimConfig::new(base);
        let (mut sim, _) = setup::start(&world, &config, &solver, SimHooks::default()).unwrap();
        let before = sim.layer.space.obstacle_count();
        let old = rect(10.0, 1.0, 10.8, 1.8);
        let (id, _) = add_obstacles(&mut sim.layer.space, std::slice::from_ref(&old))[0].clone();
        let sensed = |shape: Shape, alive: bool, layer| Sensed { shape, alive, layer };
        sim.sensed.push(sensed(old, false, Some(id)));
        sim.sensed.push(sensed(rect(10.0, 1.0, 10.8, 1.5), true, None));
        sim.sensed.push(sensed(rect(20.0, 1.0, 20.4, 1.4), true, None));
        let changes = sim.freed_changes();
        assert_eq!(changes.len(), 2, "one removal, one addition");
        assert!(sim.sensed[0].layer.is_none() && sim.sensed[1].layer.is_some());
        assert!(sim.sensed[2].layer.is_none(), "not where a permanent one was");
        assert_eq!(sim.layer.space.obstacle_count(), before + 1);
        assert!(
            !sim.layer.space.is_free(point(10.4, 1.2)),
            "still blocked in the trees' map"
        );
        assert!(sim.freed_changes().is_empty(), "nothing left to release");
    }

    /// A pair the repaired trees lost keeps its old path while that path is valid in the trees' map; the
    /// way through the robot's hold joins two paths from it (`dynamic_loop/pairs.rs`).
    #[test]
    fn lost_pairs_keep_valid_old_paths_and_get_the_way_through_the_hold() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/small-obstacle.toml");
        let world = tpp_geom::load_world(&path).unwrap();
        let base = BaseConfig {
            budget: PlanBudget::Iterations(2_000),
            seed: 1,
        };
        let solver = TaskSolver::new(TaskPlannerKind::Native, 1);
        let (mut sim, _) = setup::start(&world, &SimConfig::new(base), &solver, SimHooks::default()).unwrap();
        let old = sim.pairs.clone();
        let cost = old.cost(0, 1);
        assert!(cost.is_finite(), "the fixture's one pair is connected");
        sim.pairs = crate::mission::PairPaths::new(2);
        assert!(sim.keep_valid_pairs(&old) > 0, "scoring is work");
        assert_eq!(sim.pairs.cost(0, 1), cost, "still valid: kept, exactly scored");
        // A wall across the hall: the old path is no longer valid and is not kept.
        let (wall, _) = add_obstacles(&mut sim.layer.space, &[rect(60.0, 0.0, 60.5, 12.0)])[0].clone();
        sim.pairs = crate::mission::PairPaths::new(2);
        sim.keep_valid_pairs(&old);
        assert!(!sim.pairs.cost(0, 1).is_finite());
        sim.layer.space.remove_obstacle(wall);
        // The robot's hold at (30, 6) with straight paths to both landmarks: the pair goes through it.
        let q = point(30.0, 6.0);
        let to = |p: Point| PlannedPath::score(vec![q, p], &sim.layer.space);
        let paths = [to(point(3.0, 6.0)), to(point(77.0, 6.0))];
        sim.pairs_through(&paths);
        let joined = sim.pairs.points(0, 1).expect("joined at the hold");
        assert_eq!(joined, vec![point(3.0, 6.0), q, point(77.0, 6.0)]);
        assert_eq!(sim.pairs.cost(0, 1), sim.layer.space.score_path(&joined).cost);
        // A pair already connected is left alone (the way through another hold costs more).
        let kept = sim.pairs.cost(0, 1);
        let q2 = point(30.0, 8.0);
        let other = |p: Point| PlannedPath::score(vec![q2, p], &sim.layer.space);
        let via = [other(point(3.0, 6.0)), other(point(77.0, 6.0))];
        assert!(via.iter().all(Option::is_some));
        sim.pairs_through(&via);
        assert_eq!(sim.pairs.cost(0, 1), kept);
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
