//! The blocks layout: a grid of solid blocks (shelves of a warehouse, buildings of a town) between
//! aisles or streets.
//!
//! Along each axis, blocks of `block_size` alternate with streets of `street_width` (both drawn uniformly
//! per block and per street), with a street along every side of the bounds; the pattern is centred. Each grid
//! cell then holds one block, except that some are left open (plazas, 8 %, half of them with a round fountain)
//! and some blocks span the street to their right or above (10 % each), which closes that street and makes
//! dead ends. A fifth of the blocks are L-shaped (a corner notch). Small clutter (parked cars, pallets) is
//! scattered in the streets, clear of the blocks, until it covers `obstacle_density` of the bounds.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::cluttered::random_shape;
use super::{snap_decimetre, snap_point, snap_shape, GeneratorConfig, StructureParams};
use crate::math::{point, Real};
use crate::shape::Shape;
use crate::world::Bounds;

/// Chance that a grid cell is left open.
const PLAZA_CHANCE: f64 = 0.08;
/// Chance that a block spans the street to its right (and, separately, above).
const MERGE_CHANCE: f64 = 0.10;
/// Chance that a block is L-shaped.
const NOTCH_CHANCE: f64 = 0.2;

/// Draws the blocks and clutter of a blocks world.
pub(super) fn obstacles(config: &GeneratorConfig, bounds: Bounds, rng: &mut ChaCha8Rng) -> Vec<Shape> {
    let p = &config.structure;
    let cols = lanes(bounds.min.x, bounds.max.x, p, rng);
    let rows = lanes(bounds.min.y, bounds.max.y, p, rng);
    let mut taken = vec![vec![false; cols.len()]; rows.len()];
    let mut blocks: Vec<(Real, Real, Real, Real)> = Vec::new();
    let mut shapes = Vec::new();
    for j in 0..rows.len() {
        for i in 0..cols.len() {
            if taken[j][i] {
                continue;
            }
            taken[j][i] = true;
            let (mut x1, mut y1) = (cols[i].1, rows[j].1);
            let (x0, y0) = (cols[i].0, rows[j].0);
            if rng.random_bool(PLAZA_CHANCE) {
                if rng.random_bool(0.5) {
                    let radius = snap_decimetre(0.2 * (x1 - x0).min(y1 - y0)).max(0.1);
                    let center = snap_point(point(0.5 * (x0 + x1), 0.5 * (y0 + y1)));
                    shapes.push(Shape::Circle { center, radius });
                }
                continue;
            }
            if i + 1 < cols.len() && !taken[j][i + 1] && rng.random_bool(MERGE_CHANCE) {
                taken[j][i + 1] = true;
                x1 = cols[i + 1].1;
            } else if j + 1 < rows.len() && !taken[j + 1][i] && rng.random_bool(MERGE_CHANCE) {
                taken[j + 1][i] = true;
                y1 = rows[j + 1].1;
            }
            blocks.push((x0, y0, x1, y1));
            shapes.push(block_shape(x0, y0, x1, y1, rng));
        }
    }
    shapes.extend(street_clutter(config, bounds, &blocks, rng));
    shapes
}

/// Block intervals along one axis: street, block, street, ..., block, street, centred in `lo..hi`.
fn lanes(lo: Real, hi: Real, p: &StructureParams, rng: &mut ChaCha8Rng) -> Vec<(Real, Real)> {
    let street = |rng: &mut ChaCha8Rng| snap_decimetre(rng.random_range(p.street_width[0]..=p.street_width[1]));
    let length = hi - lo;
    let mut spans = Vec::new();
    let mut x = street(rng);
    // Each block leaves room for at least the narrowest street after it; the last one may be cut short
    // (down to the smallest block size) to use the room that is left.
    while length - x >= p.block_size[0] + p.street_width[0] {
        let drawn = snap_decimetre(rng.random_range(p.block_size[0]..=p.block_size[1]));
        let room = ((length - x - p.street_width[0]) * 10.0).floor() / 10.0;
        let block = drawn.min(room).max(p.block_size[0]);
        spans.push((x, x + block));
        x += block + street(rng);
    }
    // Centre the pattern: share the slack between the first and the last street.
    let end = spans.last().map_or(0.0, |s| s.1 + p.street_width[0]);
    let shift = snap_decimetre(0.5 * (length - end).max(0.0));
    spans
        .iter()
        .map(|&(a, b)| (snap_decimetre(lo + a + shift), snap_decimetre(lo + b + shift)))
        .collect()
}

/// A block filling `x0..x1` by `y0..y1`: a box, or an L with one corner notched.
fn block_shape(x0: Real, y0: Real, x1: Real, y1: Real, rng: &mut ChaCha8Rng) -> Shape {
    if !rng.random_bool(NOTCH_CHANCE) {
        return snap_shape(&Shape::Rect {
            min: point(x0, y0),
            max: point(x1, y1),
        });
    }
    let nw = snap_decimetre((x1 - x0) * rng.random_range(0.35..0.6));
    let nh = snap_decimetre((y1 - y0) * rng.random_range(0.35..0.6));
    // The notch at the top-right corner, mirrored to a random corner.
    let (fx, fy) = (rng.random_bool(0.5), rng.random_bool(0.5));
    let (w, h) = (x1 - x0, y1 - y0);
    let corners = [
        (0.0, 0.0),
        (w, 0.0),
        (w, h - nh),
        (w - nw, h - nh),
        (w - nw, h),
        (0.0, h),
    ];
    let points = corners
        .iter()
        .map(|&(u, v)| {
            let x = if fx { x1 - u } else { x0 + u };
            let y = if fy { y1 - v } else { y0 + v };
            snap_point(point(x, y))
        })
        .collect();
    Shape::Polygon { points }
}

/// Clutter in the streets: shapes whose bounding boxes keep 0.5 m from every block's box.
fn street_clutter(
    config: &GeneratorConfig,
    bounds: Bounds,
    blocks: &[(Real, Real, Real, Real)],
    rng: &mut ChaCha8Rng,
) -> Vec<Shape> {
    let target = config.obstacle_density * bounds.area();
    let mut covered = 0.0;
    let mut out = Vec::new();
    if target <= 0.0 {
        return out;
    }
    let budget = 50 + 20 * (target / config.obstacle_size[0].powi(2)).ceil() as usize;
    for _ in 0..budget {
        if covered >= target || out.len() >= super::defaults::OBSTACLES_MAX {
            break;
        }
        let shape = random_shape(config.obstacle_size, bounds, rng);
        let (lo, hi) = shape.bounding_box();
        let clear = blocks
            .iter()
            .all(|&(x0, y0, x1, y1)| hi.x + 0.5 <= x0 || lo.x - 0.5 >= x1 || hi.y + 0.5 <= y0 || lo.y - 0.5 >= y1);
        if clear {
            covered += shape.area();
            out.push(shape);
        }
    }
    out
}
