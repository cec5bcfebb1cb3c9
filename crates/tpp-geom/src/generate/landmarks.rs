//! Landmark placement: free with a margin, spaced apart, and reachable from the base.
//!
//! Candidates are centres of cells of the largest connected component of the conservative
//! [`FreeGrid`](super::FreeGrid), so any two of them are joined by a valid polyline (see the grid's module
//! docs). A candidate is accepted when its exact clearance against every obstacle (known and unknown) is at
//! least `landmark_clearance` and it keeps the landmark spacing from those already placed.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{defaults, FreeGrid, GeneratorConfig, Shortfall};
use crate::math::Point;
use crate::space::Space;

/// Places `config.landmarks` points, the base first.
pub(super) fn place(
    config: &GeneratorConfig,
    grid: &FreeGrid,
    space: &Space,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Point>, Shortfall> {
    let cells = grid.largest_component();
    if cells.is_empty() {
        return Err(Shortfall::NoFreeSpace);
    }
    // Distinct cells at least: two landmarks never share a point.
    let spacing = config.effective_landmark_spacing().max(grid.cell_size());
    let mut placed: Vec<Point> = Vec::with_capacity(config.landmarks);
    while placed.len() < config.landmarks {
        let found = (0..defaults::LANDMARK_TRIES).find_map(|_| {
            let p = grid.centre(cells[rng.random_range(0..cells.len())]);
            let spaced = placed.iter().all(|q| (q - p).norm() >= spacing);
            (spaced && space.clearance(p) >= config.landmark_clearance).then_some(p)
        });
        match found {
            Some(p) => placed.push(p),
            None => {
                return Err(Shortfall::Landmarks {
                    placed: placed.len(),
                    wanted: config.landmarks,
                    clearance: config.landmark_clearance,
                    spacing,
                })
            }
        }
    }
    Ok(placed)
}
