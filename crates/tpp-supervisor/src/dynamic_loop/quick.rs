//! The quick detour of a local correction when `T_new` offers none (`super::LocalRepair::correct`): a short
//! T-RRT* grows from the hold to a *rejoin* point on the path the robot was following, a little past the
//! last point the temporary map shows blocked, and only that short piece is post-processed
//! ([`optimize_path`]) before the rest of the followed path (already post-processed, nearly optimal) is
//! spliced on. The robot gets the path at once; `T_new` is repaired beside it afterwards. A short piece
//! keeps both the growth and its post-processing in milliseconds, and its cost close to the best way round
//! a small obstacle, so that eq. (3) judges the obstacle and not the search's first draft.

use tpp_geom::{Point, Real, Space};
use tpp_trrt::path::optimize_path;
use tpp_trrt::Config;

use super::scoring_work;
use super::scratch::grow_from_scratch;

/// Step of the search for the last blocked point along the followed path, metres.
const SAMPLE_STEP: Real = 0.05;

/// Distances past the last blocked point at which a rejoin point is tried, in order, metres.
const REJOIN_AFTER: [Real; 4] = [4.0, 10.0, 2.0, 20.0];

/// Rejoin points grown to (the first free ones of [`REJOIN_AFTER`]); the cheapest result is kept.
const CANDIDATES: usize = 2;

/// A quick detour from `rest[0]` (the hold) along `rest` (the followed path from the hold to the move's
/// target): a T-RRT* of at most `max_iterations` (seeded with `seed`) to a free rejoin point past the last
/// blocked point of `rest` in `space`, post-processed, then `rest` from the rejoin point on; of up to
/// [`CANDIDATES`] rejoin points, the cheapest result in exact eq. (1) cost. Returns the path (hold first,
/// valid in `space`) or `None` (nothing blocked, no free rejoin point, or the growth did not reach it), and
/// the work in units: the growths' iterations plus the post-processing's (`docs/CONTRACTS.md`, "Units of
/// work": the square of the piece's vertex count and two exact scorings) and one exact scoring of each
/// result.
pub(crate) fn quick_detour(
    config: Config,
    space: &Space,
    rest: &[Point],
    seed: u64,
    max_iterations: u64,
) -> (Option<Vec<Point>>, u64) {
    if max_iterations == 0 || rest.len() < 2 {
        return (None, 0);
    }
    let (Some(last_blocked), mut work) = last_blocked_at(rest, space) else {
        return (None, 0);
    };
    let length = tpp_geom::math::polyline_length(rest);
    let resolution = space.cost_params().resolution;
    let mut best: Option<(Real, Vec<Point>)> = None;
    let mut tried = 0;
    for after in REJOIN_AFTER {
        let along = (last_blocked + after).min(length);
        let (rejoin, tail) = split_at(rest, along);
        work += tail.len() as u64;
        if space.is_free(rejoin) && tail.windows(2).all(|w| space.segment_valid(w[0], w[1])) {
            let (grown, iterations) = grow_from_scratch(config, space, rest[0], rejoin, seed, max_iterations);
            work += iterations;
            // A growth that cannot reach one rejoin point will not reach a farther one cheaply.
            let Some(piece) = grown else {
                break;
            };
            // The tree path's zig-zag first (validity only, cheap), then the full post-processing of the
            // few vertices left.
            let (piece, shortcut) = quick_shortcut(&piece, space);
            let k = piece.len() as u64;
            work += shortcut + k * k + 2 * scoring_work(&piece, resolution);
            let mut path = optimize_path(&piece, space, &config.path);
            path.extend_from_slice(tail.get(1..).unwrap_or(&[]));
            path.dedup();
            work += scoring_work(&path, resolution);
            let cost = space.score_path(&path).cost;
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, path));
            }
            tried += 1;
        }
        if tried == CANDIDATES || along >= length {
            break;
        }
    }
    (best.map(|(_, p)| p), work)
}

/// A cheap shortcut of a fresh correction: from each vertex, the farthest of the next
/// [`SHORTCUT_WINDOW`] vertices it sees in `space`. Returns the path and its work in units (one per segment
/// tested).
pub(super) fn quick_shortcut(path: &[Point], space: &Space) -> (Vec<Point>, u64) {
    let mut out = Vec::with_capacity(path.len());
    let mut work = 0;
    let mut i = 0;
    if path.is_empty() {
        return (out, 0);
    }
    out.push(path[0]);
    while i + 1 < path.len() {
        let far = (i + SHORTCUT_WINDOW).min(path.len() - 1);
        let mut next = i + 1;
        for j in (i + 2..=far).rev() {
            work += 1;
            if space.segment_valid(path[i], path[j]) {
                next = j;
                break;
            }
        }
        out.push(path[next]);
        i = next;
    }
    (out, work)
}

/// Vertices ahead a fresh correction's shortcut looks at from each vertex.
const SHORTCUT_WINDOW: usize = 12;

/// Arc length along `path` to its last sample (every [`SAMPLE_STEP`] on each invalid segment, both ends
/// included) that is not free in `space`; for an invalid segment whose samples all look free, its end.
/// `None` when every segment is valid. Also returns the work in units (one per segment and per sample).
fn last_blocked_at(path: &[Point], space: &Space) -> (Option<Real>, u64) {
    let mut along = 0.0;
    let mut last = None;
    let mut work = 0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b - a).norm();
        work += 1;
        if !space.segment_valid(a, b) {
            let steps = (len / SAMPLE_STEP).ceil().max(1.0) as usize;
            let mut found = None;
            for k in (0..=steps).rev() {
                work += 1;
                let t = k as Real / steps as Real;
                if !space.is_free(a + (b - a) * t) {
                    found = Some(along + len * t);
                    break;
                }
            }
            last = Some(found.unwrap_or(along + len));
        }
        along += len;
    }
    (last, work)
}

/// The point at arc length `along` of `path` (clamped to it) and the rest of `path` from there: that point,
/// then the vertices after it.
fn split_at(path: &[Point], along: Real) -> (Point, Vec<Point>) {
    let mut left = along.max(0.0);
    for (i, w) in path.windows(2).enumerate() {
        let gap = (w[1] - w[0]).norm();
        if gap > 0.0 && left < gap {
            let p = w[0] + (w[1] - w[0]) * (left / gap);
            let mut tail = vec![p];
            tail.extend_from_slice(&path[i + 1..]);
            tail.dedup();
            return (p, tail);
        }
        left -= gap;
    }
    let end = *path.last().unwrap_or(&tpp_geom::point(0.0, 0.0));
    (end, vec![end])
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    /// A 40 m x 12 m hall, a 0.8 m box on its centre line at x = 20.
    fn hall() -> Space {
        let mut space = Space::new(
            Bounds::new(point(0.0, 0.0), point(40.0, 12.0)),
            0.3,
            CostParams::default(),
        );
        space.add_obstacle(&Shape::Rect {
            min: point(19.6, 5.6),
            max: point(20.4, 6.4),
        });
        space
    }

    #[test]
    fn goes_round_a_small_box_and_rejoins_the_path() {
        let space = hall();
        let rest = vec![point(17.0, 6.0), point(38.0, 6.0)];
        let (path, work) = quick_detour(Config::for_space(&space), &space, &rest, 3, 1_500);
        let path = path.expect("a way round the box");
        assert_eq!(path.first(), Some(&rest[0]));
        assert_eq!(path.last(), Some(&rest[1]));
        assert!(path.windows(2).all(|w| space.segment_valid(w[0], w[1])));
        assert!(work > 0);
        // Rejoined: the last stretch is the followed path's own.
        let n = path.len();
        assert!((path[n - 2].y - 6.0).abs() < 1e-9 && path[n - 2].x > 20.4);
        // Post-processed: no dearer (exact eq. (1) cost) than a hand-drawn way round the box a metre clear.
        let cost = space.score_path(&path).cost;
        let by_hand = [(17.0, 6.0), (19.0, 7.4), (21.0, 7.4), (24.0, 6.0), (38.0, 6.0)].map(|(x, y)| point(x, y));
        let by_hand = space.score_path(&by_hand).cost;
        assert!(cost <= by_hand, "{cost} > {by_hand}");
        // The same seed, the same path.
        assert_eq!(
            quick_detour(Config::for_space(&space), &space, &rest, 3, 1_500).0,
            Some(path)
        );
    }

    #[test]
    fn nothing_blocked_or_no_budget_gives_nothing() {
        let space = hall();
        let free = vec![point(2.0, 2.0), point(38.0, 2.0)];
        assert_eq!(quick_detour(Config::for_space(&space), &space, &free, 1, 1_500).0, None);
        let blocked = vec![point(17.0, 6.0), point(38.0, 6.0)];
        assert_eq!(
            quick_detour(Config::for_space(&space), &space, &blocked, 1, 0),
            (None, 0)
        );
    }

    #[test]
    fn a_sealed_hall_gives_nothing() {
        let mut space = hall();
        space.add_obstacle(&Shape::Rect {
            min: point(25.0, 0.0),
            max: point(26.0, 12.0),
        });
        let rest = vec![point(17.0, 6.0), point(38.0, 6.0)];
        let (path, work) = quick_detour(Config::for_space(&space), &space, &rest, 1, 300);
        assert_eq!(path, None);
        assert!(work >= 300);
    }

    #[test]
    fn split_at_cuts_inside_a_segment_and_clamps() {
        let path = vec![point(0.0, 0.0), point(2.0, 0.0), point(2.0, 2.0)];
        let (p, tail) = split_at(&path, 3.0);
        assert_eq!(p, point(2.0, 1.0));
        assert_eq!(tail, vec![point(2.0, 1.0), point(2.0, 2.0)]);
        assert_eq!(split_at(&path, 9.0), (point(2.0, 2.0), vec![point(2.0, 2.0)]));
        assert_eq!(split_at(&path, 0.0).1, path);
    }
}
