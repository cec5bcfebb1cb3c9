//! Freed space back in the trees: a sensed rectangle that a global re-plan made permanent in the trees' map
//! and that the scans have since cleared from the robot's map (a pallet taken away, a door that reopened) is
//! taken out of the trees' map when the robot next starts a move from a landmark, as one RRT^X removal event
//! on every tree (the repair lets costs fall where edges became valid again). The move then takes the pair's
//! path when it is cheaper than the planned one (`begin_move`), so the robot uses that way again without
//! waiting for the next global re-plan.

use tpp_dynamic::remove_obstacle;
use tpp_geom::Point;

use super::Sim;

impl Sim<'_> {
    /// Removes from the trees' map every permanent sensed rectangle no longer on the robot's map, repairs
    /// the trees (the temporary landmark at `q`), and refreshes the pair paths. Returns the number removed.
    pub(crate) fn release_freed_space(&mut self, q: Point) -> usize {
        let mut changes = Vec::new();
        for s in self.sensed.iter_mut().filter(|s| !s.alive) {
            if let Some(change) = s.layer.take().and_then(|id| remove_obstacle(&mut self.layer.space, id)) {
                changes.push(change);
            }
        }
        if changes.is_empty() {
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
        self.pairs = self.layer.pair_paths();
        self.monitor.reset(&self.pairs, &mut self.layer);
        changes.len()
    }
}
