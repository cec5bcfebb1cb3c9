//! Proximity queries of [`Tree`]: exact nearest, radius and k-nearest queries for everyone, and the
//! single-precision variants growth uses (see the index's docs in `index.rs`).

use tpp_geom::{Point, Real};

use super::{Neighbour, Tree, VertexId};

impl Tree {
    /// The valid vertex nearest to `q` (exact distance, ties by id).
    pub fn nearest(&self, q: Point) -> Option<Neighbour> {
        let pts = &self.points;
        self.index.nearest(q, |i| pts[i as usize]).map(|(i, d)| Neighbour {
            id: VertexId(i),
            distance: d,
        })
    }

    /// A valid vertex nearest to `q` up to the index's single-precision rounding (deterministic; for
    /// steering, where a micrometre does not matter).
    pub(crate) fn nearest_approx(&self, q: Point) -> Option<VertexId> {
        self.index.nearest_approx(q).map(VertexId)
    }

    /// The valid vertices within distance `radius` of `q` (closed ball), sorted by distance then id, into `out`
    /// (cleared first).
    pub fn within(&self, q: Point, radius: Real, out: &mut Vec<Neighbour>) {
        let mut raw = Vec::new();
        let pts = &self.points;
        self.index.within(q, radius, |i| pts[i as usize], &mut raw);
        raw.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        out.clear();
        out.extend(raw.into_iter().map(|(d, i)| Neighbour {
            id: VertexId(i),
            distance: d,
        }));
    }

    /// The ball query of growth: (distance, id) of valid vertices within exact distance `radius` of `q`,
    /// appended in index order; the distances are single-precision ones, within [`Tree::query_slack`] of the
    /// exact ones, and vertices within that slack of the sphere may be left out.
    pub(crate) fn within_approx(&self, q: Point, radius: Real, out: &mut Vec<(Real, u32)>) {
        self.index.within_approx(q, radius, out);
    }

    /// A bound on `|approximate - exact|` for the approximate queries around `q` up to distance `d`.
    pub(crate) fn query_slack(&self, q: Point, d: Real) -> Real {
        self.index.slack(q, d)
    }

    /// The `k` valid vertices nearest to `q`, sorted by distance then id, into `out` (cleared first).
    pub fn k_nearest(&self, q: Point, k: usize, out: &mut Vec<Neighbour>) {
        let mut raw = Vec::new();
        self.k_nearest_raw(q, k, &mut raw);
        out.clear();
        out.extend(raw.into_iter().map(|(d, i)| Neighbour {
            id: VertexId(i),
            distance: d,
        }));
    }

    /// [`Tree::k_nearest`] as (distance, id) pairs.
    pub(crate) fn k_nearest_raw(&self, q: Point, k: usize, out: &mut Vec<(Real, u32)>) {
        let pts = &self.points;
        self.index.k_nearest(q, k, |i| pts[i as usize], out);
    }
}
