//! Paths out of trees, and their post-processing in the exact eq. (1) cost.
//!
//! A tree path is a polyline of vertices from the search. Before it leaves the program it is improved by
//! three moves, each accepted only when it keeps every segment valid (exact, continuous) and strictly lowers
//! the exact eq. (1) cost of the path, so post-processing never raises the cost and never breaks validity:
//!
//! - **cost-based shortcutting** (Wong et al. 2018, `ALGORITHMS.md` section 2c): a run of vertices `a..b` is
//!   replaced by the segment `ab` when that segment is valid and cheaper than the edges it replaces;
//! - **splitting**: a long segment `ab` gets a new vertex near its middle, placed by a local search, when the
//!   two new segments cost less than `ab` (a straight segment cannot bend away from an obstacle; this lets it);
//! - **relaxation**: each interior vertex moves by a pattern search (halving steps along the normal and the
//!   tangent of its neighbours' chord) to lower the cost of its two segments.
//!
//! The local searches run on a *screen* cost, the clearance field of the [`Space`] when one is built (cheap,
//! within its error bound of the exact cost), and every move is then confirmed with exact costs. The result
//! is re-scored with [`Space::score_path`].

use std::time::Instant;

use tpp_geom::{CostSpace, FastSpace, Point, Real, Space, Termination};

use crate::config::PathConfig;
use crate::tree::{Tree, VertexId};
use tpp_geom::cost::segment_cost_below;

/// Screen evaluations per local search (each costs two segments).
const MAX_EVALUATIONS: usize = 40;

/// Sweeps of relaxation per round (a sweep searches the vertices whose neighbours moved).
const RELAX_SWEEPS: usize = 3;

/// A round of splitting and relaxation that gains less than this fraction of the cost ends the
/// post-processing.
const MIN_ROUND_GAIN: Real = 1e-4;

/// A valid path with its exact eq. (1) cost and its length.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPath {
    /// The polyline of robot centres, from the first landmark (or start) to the second (or goal).
    pub points: Vec<Point>,
    /// Exact eq. (1) cost (`CONTRACTS.md` section 1), as [`Space::score_path`] computes it.
    pub cost: Real,
    /// Polyline length, metres.
    pub length: Real,
}

impl PlannedPath {
    /// Scores `points` exactly in `exact`; `None` when the path is not valid there or its cost is not finite.
    pub fn score(points: Vec<Point>, exact: &Space) -> Option<Self> {
        let score = exact.score_path(&points);
        (score.valid && score.cost.is_finite()).then_some(Self {
            points,
            cost: score.cost,
            length: score.length,
        })
    }
}

/// The points of the path root of `tree_a` ... `u`, `v` ... root of `tree_b`: two tree branches joined by the
/// link `u`-`v`. The root of `tree_a` comes first.
pub fn joined_path_points(tree_a: &Tree, u: VertexId, tree_b: &Tree, v: VertexId) -> Vec<Point> {
    let mut points = Vec::new();
    tree_a.extend_with_path_points(u, &mut points);
    points.reverse();
    tree_b.extend_with_path_points(v, &mut points);
    points
}

/// The clearance used by the local searches: the field when built, else none (the exact cost decides alone).
#[derive(Clone, Copy)]
enum Screen<'a> {
    Field(FastSpace<'a>),
    Exact(&'a Space),
}

impl Screen<'_> {
    fn of(exact: &Space) -> Screen<'_> {
        if exact.field().is_some() {
            Screen::Field(exact.fast())
        } else {
            Screen::Exact(exact)
        }
    }

    fn cost(&self, a: Point, b: Point) -> Real {
        match self {
            Screen::Field(f) => f.segment_cost(a, b),
            Screen::Exact(s) => s.segment_cost(a, b),
        }
    }

    /// The screen cost when below `limit`, else `+inf`.
    fn cost_below(&self, a: Point, b: Point, limit: Real) -> Real {
        match self {
            Screen::Field(f) => segment_cost_below(f, a, b, limit),
            Screen::Exact(s) => segment_cost_below(*s, a, b, limit),
        }
    }
}

/// A polyline with its per-segment exact and screen costs.
struct Polyline<'a> {
    points: Vec<Point>,
    exact_costs: Vec<Real>,
    screen_costs: Vec<Real>,
    exact: &'a Space,
    screen: Screen<'a>,
}

impl<'a> Polyline<'a> {
    fn new(points: &[Point], exact: &'a Space) -> Self {
        let screen = Screen::of(exact);
        let mut p = Self {
            points: Vec::new(),
            exact_costs: Vec::new(),
            screen_costs: Vec::new(),
            exact,
            screen,
        };
        p.reset(points.to_vec());
        p
    }

    fn reset(&mut self, points: Vec<Point>) {
        self.exact_costs = points.windows(2).map(|w| self.exact.segment_cost(w[0], w[1])).collect();
        self.screen_costs = match self.screen {
            Screen::Field(_) => points.windows(2).map(|w| self.screen.cost(w[0], w[1])).collect(),
            Screen::Exact(_) => self.exact_costs.clone(),
        };
        self.points = points;
    }

    fn valid(&self, a: Point, b: Point) -> bool {
        self.exact.segment_valid(a, b)
    }

    /// Cost-based shortcutting, farthest first within `window` vertices; true when something changed.
    fn shortcut_pass(&mut self, window: usize) -> bool {
        let n = self.points.len();
        if n < 3 {
            return false;
        }
        let mut points = vec![self.points[0]];
        let mut exact_costs = Vec::new();
        let mut screen_costs = Vec::new();
        let mut changed = false;
        let mut a = 0;
        while a + 1 < n {
            let hi = (a + window).min(n - 1);
            let mut chosen = None;
            for b in (a + 2..=hi).rev() {
                let replaced_screen: Real = self.screen_costs[a..b].iter().sum();
                // Screen first (stopping early when it cannot beat the replaced edges); the exact cost decides.
                let screen = self.screen.cost_below(self.points[a], self.points[b], replaced_screen);
                if screen == Real::INFINITY {
                    continue;
                }
                let replaced: Real = self.exact_costs[a..b].iter().sum();
                let c = segment_cost_below(self.exact, self.points[a], self.points[b], replaced);
                if c < replaced && self.valid(self.points[a], self.points[b]) {
                    chosen = Some((b, c, screen));
                    break;
                }
            }
            match chosen {
                Some((b, c, screen)) => {
                    points.push(self.points[b]);
                    exact_costs.push(c);
                    screen_costs.push(screen);
                    changed = true;
                    a = b;
                }
                None => {
                    points.push(self.points[a + 1]);
                    exact_costs.push(self.exact_costs[a]);
                    screen_costs.push(self.screen_costs[a]);
                    a += 1;
                }
            }
        }
        self.points = points;
        self.exact_costs = exact_costs;
        self.screen_costs = screen_costs;
        changed
    }

    /// Pattern search for the point `q` near `start` minimising the screen cost of `a-q-b`.
    fn local_search(&self, a: Point, start: Point, b: Point, config: &PathConfig) -> Point {
        // The screen cost of a-q-b when below `limit`, else +inf.
        let f = |q: Point, limit: Real| {
            let ca = self.screen.cost_below(a, q, limit);
            if ca == Real::INFINITY {
                return Real::INFINITY;
            }
            ca + self.screen.cost_below(q, b, limit - ca)
        };
        let chord = b - a;
        let len = chord.norm();
        if len == 0.0 {
            return start;
        }
        let t = chord / len;
        let normal = tpp_geom::Vector::new(-t.y, t.x);
        let directions = [normal, -normal, t, -t];
        let mut best = start;
        let mut best_f = f(start, Real::INFINITY);
        let mut step = config.relax_initial_step;
        let mut evaluations = 0;
        while step >= config.relax_min_step && evaluations < MAX_EVALUATIONS {
            let mut moved = false;
            for d in directions {
                let q = best + d * step;
                evaluations += 1;
                let fq = f(q, best_f);
                if fq < best_f {
                    best = q;
                    best_f = fq;
                    moved = true;
                    break;
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        best
    }

    /// Moves each interior vertex whose neighbourhood changed since its last search (`settled[k]` false) by a
    /// local search when the exact cost drops; true when something changed.
    fn relax_pass(&mut self, settled: &mut Vec<bool>, config: &PathConfig) -> bool {
        settled.resize(self.points.len(), false);
        let mut changed = false;
        for _sweep in 0..RELAX_SWEEPS {
            let before = changed;
            changed |= self.relax_sweep(settled, config);
            if changed == before && settled.iter().skip(1).all(|&s| s) {
                break;
            }
        }
        changed
    }

    /// One sweep of [`Polyline::relax_pass`] over the vertices in order.
    fn relax_sweep(&mut self, settled: &mut [bool], config: &PathConfig) -> bool {
        let mut changed = false;
        for k in 1..self.points.len().saturating_sub(1) {
            if settled[k] {
                continue;
            }
            settled[k] = true;
            let (a, p, b) = (self.points[k - 1], self.points[k], self.points[k + 1]);
            let q = self.local_search(a, p, b, config);
            if q == p {
                continue;
            }
            let current = self.exact_costs[k - 1] + self.exact_costs[k];
            let ca = segment_cost_below(self.exact, a, q, current);
            let cb = if ca < current {
                segment_cost_below(self.exact, q, b, current - ca)
            } else {
                Real::INFINITY
            };
            if ca + cb < current && self.valid(a, q) && self.valid(q, b) {
                self.points[k] = q;
                self.exact_costs[k - 1] = ca;
                self.exact_costs[k] = cb;
                self.screen_costs[k - 1] = self.screen.cost(a, q);
                self.screen_costs[k] = self.screen.cost(q, b);
                settled[k - 1] = false;
                if k + 1 < settled.len() {
                    settled[k + 1] = false;
                }
                changed = true;
            }
        }
        changed
    }

    /// Splits segments longer than `min_length` at a searched point when the exact cost drops.
    fn split_pass(&mut self, min_length: Real, config: &PathConfig) -> bool {
        let mut changed = false;
        let mut k = 0;
        while k + 1 < self.points.len() {
            let (a, b) = (self.points[k], self.points[k + 1]);
            if (b - a).norm() > min_length {
                let mid = a + (b - a) * 0.5;
                let q = self.local_search(a, mid, b, config);
                let current = self.exact_costs[k];
                let ca = segment_cost_below(self.exact, a, q, current);
                let cb = if ca < current {
                    segment_cost_below(self.exact, q, b, current - ca)
                } else {
                    Real::INFINITY
                };
                if ca + cb < current && self.valid(a, q) && self.valid(q, b) {
                    self.points.insert(k + 1, q);
                    self.exact_costs[k] = ca;
                    self.exact_costs.insert(k + 1, cb);
                    let (sa, sb) = (self.screen.cost(a, q), self.screen.cost(q, b));
                    self.screen_costs[k] = sa;
                    self.screen_costs.insert(k + 1, sb);
                    changed = true;
                    // Both halves wait for the next round.
                    k += 2;
                    continue;
                }
            }
            k += 1;
        }
        changed
    }
}

/// Cost-based shortcutting alone (see the module docs): never raises the exact cost, keeps validity, keeps
/// both endpoints. `window` (>= 2) bounds how many vertices one shortcut may skip.
pub fn shortcut(points: &[Point], exact: &Space, window: usize) -> Vec<Point> {
    let mut line = Polyline::new(points, exact);
    while line.shortcut_pass(window.max(2)) {}
    line.points
}

/// The full post-processing of the module docs: shortcutting, then `config.relax_rounds` rounds of
/// splitting, relaxation and shortcutting. The result keeps both endpoints, is valid wherever `points` was,
/// and its exact cost is never above that of `points` (the input is returned when nothing improves).
pub fn optimize_path(points: &[Point], exact: &Space, config: &PathConfig) -> Vec<Point> {
    optimize_path_until(points, exact, config, None)
}

/// [`optimize_path`] that stops at `deadline` (when given): the clock is read between passes, so it returns
/// at most one pass after the deadline, with what the finished passes gained (every pass keeps the path
/// valid and never raises its cost). Without a deadline it is [`optimize_path`], deterministic.
pub fn optimize_path_until(
    points: &[Point],
    exact: &Space,
    config: &PathConfig,
    deadline: Option<Instant>,
) -> Vec<Point> {
    let original = path_cost(points, exact);
    let mut line = Polyline::new(points, exact);
    while !Termination::is_past(deadline) && line.shortcut_pass(config.shortcut_window) {}
    let min_split = 2.0 * config.relax_initial_step;
    let mut cost = line.exact_costs.iter().sum::<Real>();
    for _ in 0..config.relax_rounds {
        if Termination::is_past(deadline) {
            break;
        }
        // Vertex counts change with splits and shortcuts: every vertex is searched again each round, but
        // only once unless a neighbour moves.
        let mut settled = Vec::new();
        line.split_pass(min_split, config);
        line.relax_pass(&mut settled, config);
        line.shortcut_pass(config.shortcut_window);
        let now = line.exact_costs.iter().sum::<Real>();
        if now >= cost * (1.0 - MIN_ROUND_GAIN) {
            break;
        }
        cost = now;
    }
    // Every move lowered the sum of exact segment costs; summed in one order the total can differ by a
    // rounding error, so keep the input when the result is not strictly cheaper.
    if path_cost(&line.points, exact) < original {
        line.points
    } else {
        points.to_vec()
    }
}

fn path_cost(points: &[Point], exact: &Space) -> Real {
    exact.score_path(points).cost
}

#[cfg(test)]
mod tests {
    use super::*;
    use tpp_geom::{point, Bounds, CostParams, Shape};

    fn space(field: bool) -> Space {
        let mut s = Space::new(
            Bounds::new(point(0.0, 0.0), point(30.0, 20.0)),
            0.5,
            CostParams::default(),
        );
        s.add_obstacle(&Shape::Rect {
            min: point(12.0, 0.0),
            max: point(16.0, 12.0),
        });
        s.add_obstacle(&Shape::Circle {
            center: point(22.0, 15.0),
            radius: 1.5,
        });
        if field {
            s.build_field(0.1);
        }
        s
    }

    /// A valid zig-zag path around the box.
    fn zigzag() -> Vec<Point> {
        vec![
            point(2.0, 2.0),
            point(4.0, 6.0),
            point(6.0, 5.0),
            point(8.0, 11.0),
            point(11.0, 14.0),
            point(14.0, 16.5),
            point(17.0, 14.0),
            point(19.0, 9.0),
            point(24.0, 6.0),
            point(28.0, 3.0),
        ]
    }

    #[test]
    fn shortcut_lowers_cost_and_keeps_validity() {
        for field in [false, true] {
            let s = space(field);
            let raw = zigzag();
            let before = s.score_path(&raw);
            assert!(before.valid);
            let out = shortcut(&raw, &s, 24);
            let after = s.score_path(&out);
            assert!(after.valid);
            assert!(after.cost < before.cost, "{} !< {}", after.cost, before.cost);
            assert!(out.len() < raw.len());
            assert_eq!(out[0], raw[0]);
            assert_eq!(out.last(), raw.last());
        }
    }

    #[test]
    fn optimize_beats_shortcut_and_never_raises() {
        let s = space(true);
        let raw = zigzag();
        let config = PathConfig {
            shortcut_window: 24,
            relax_rounds: 6,
            relax_initial_step: 0.75,
            relax_min_step: 0.01,
            reoptimize_gain: 0.0,
        };
        let short = s.score_path(&shortcut(&raw, &s, 24)).cost;
        let out = optimize_path(&raw, &s, &config);
        let score = s.score_path(&out);
        assert!(score.valid);
        assert!(score.cost < short, "{} !< {short}", score.cost);
        // Already optimised: a second run cannot raise it.
        let again = optimize_path(&out, &s, &config);
        assert!(s.score_path(&again).cost <= score.cost);
        // A two-point straight path stays as it is or improves.
        let line = vec![point(2.0, 18.0), point(28.0, 18.0)];
        let c0 = s.score_path(&line).cost;
        assert!(s.score_path(&optimize_path(&line, &s, &config)).cost <= c0);
    }

    #[test]
    fn scored_path_rejects_invalid() {
        let s = space(false);
        assert!(PlannedPath::score(vec![point(2.0, 5.0), point(20.0, 5.0)], &s).is_none());
        let p = PlannedPath::score(vec![point(2.0, 18.0), point(10.0, 18.0)], &s).unwrap();
        assert_eq!(p.length, 8.0);
    }
}
