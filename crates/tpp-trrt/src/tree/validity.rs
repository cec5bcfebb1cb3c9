//! Validity of vertices: invalidating those inside a new obstacle (one at a time or many with one pass over
//! the spatial index), box queries for them, and revalidating those an obstacle's removal freed.

use tpp_geom::Point;

use super::{Tree, TreeError, VertexId, NONE};

impl Tree {
    /// [`Tree::invalidate`] for many vertices at once, with one pass over the spatial index instead of one
    /// removal each (the index's removals dominate invalidating the vertices inside a new obstacle).
    /// Ids that are not vertices, the root, and vertices already invalid are skipped; returns how many
    /// were invalidated.
    pub fn invalidate_many(&mut self, vs: &[VertexId]) -> usize {
        let mut ids: Vec<u32> = vs
            .iter()
            .filter(|&&v| self.contains(v) && v != VertexId::ROOT && self.is_valid(v))
            .map(|v| v.0)
            .collect();
        ids.sort_unstable();
        ids.dedup();
        if ids.is_empty() {
            return 0;
        }
        let (mut lo, mut hi) = (self.points[ids[0] as usize], self.points[ids[0] as usize]);
        for &i in &ids {
            let v = VertexId(i);
            let p = self.points[v.index()];
            lo = tpp_geom::point(lo.x.min(p.x), lo.y.min(p.y));
            hi = tpp_geom::point(hi.x.max(p.x), hi.y.max(p.y));
            self.cut_out(v);
        }
        let removed = self.index.remove_sorted(&ids, lo, hi);
        debug_assert_eq!(removed, ids.len(), "every valid vertex is indexed");
        ids.len()
    }

    /// The valid vertices whose points lie in the box `[lo, hi]` (bounds included), into `out` (cleared
    /// first) in the index's order, which is deterministic but not sorted.
    pub fn within_box(&self, lo: Point, hi: Point, out: &mut Vec<VertexId>) {
        let mut raw = Vec::new();
        let pts = &self.points;
        self.index.in_box(lo, hi, |i| pts[i as usize], &mut raw);
        out.clear();
        out.extend(raw.into_iter().map(VertexId));
    }

    /// Marks `v` invalid (inside an obstacle): detaches it and each of its children (whose subtrees keep
    /// their shape with infinite costs) and removes it from the spatial index. Its id stays allocated.
    pub fn invalidate(&mut self, v: VertexId) -> Result<(), TreeError> {
        self.check(v)?;
        if v == VertexId::ROOT {
            return Err(TreeError::Root);
        }
        if !self.is_valid(v) {
            return Ok(());
        }
        self.cut_out(v);
        let removed = self.index.remove(v.0, self.points[v.index()]);
        debug_assert!(removed, "a valid vertex is indexed");
        Ok(())
    }

    /// The arena's part of invalidating the valid non-root vertex `v`: detached, its children detached,
    /// marked invalid (the caller takes it out of the index).
    fn cut_out(&mut self, v: VertexId) {
        let _ = self.detach(v);
        loop {
            let c = self.links[v.index()].first_child;
            if c == NONE {
                break;
            }
            let _ = self.detach(VertexId(c));
        }
        self.invalid[v.index() / 64] |= 1 << (v.index() % 64);
        self.invalid_count += 1;
    }

    /// Makes an invalid vertex valid again (its obstacle went away): back in the index, still detached.
    pub fn revalidate(&mut self, v: VertexId) -> Result<(), TreeError> {
        self.check(v)?;
        if self.is_valid(v) {
            return Ok(());
        }
        self.invalid[v.index() / 64] &= !(1 << (v.index() % 64));
        self.invalid_count -= 1;
        self.index.insert(v.0, self.points[v.index()]);
        Ok(())
    }
}
