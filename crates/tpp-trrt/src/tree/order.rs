//! [`Tree::spatially_ordered`]: renumbering a tree along a Hilbert curve.

use super::{index::PointIndex, Links, Tree, VertexId, NONE};

impl Tree {
    /// The same tree with its vertices numbered along a Hilbert curve ([`tpp_geom::order`]), the root still
    /// `VertexId(0)`, and the map from old ids to new (`map[old.index()]`). Points, parents, costs (bit for
    /// bit), edge costs and validity are kept; children are listed in id order. Vertices near each other in
    /// the plane then sit near each other in every per-vertex table, which a repair of the tree around an
    /// obstacle reads far faster (`tpp-dynamic` numbers the trees it assembles this way). A tree already in
    /// this order keeps its ids (the map is the identity).
    pub fn spatially_ordered(&self) -> (Tree, Vec<VertexId>) {
        let order = tpp_geom::order::hilbert_order(&self.points[1..]);
        let mut map = vec![VertexId::ROOT; self.len()];
        let mut old_of = Vec::with_capacity(self.len());
        old_of.push(0usize);
        for (k, &i) in order.iter().enumerate() {
            map[i + 1] = VertexId(k as u32 + 1);
            old_of.push(i + 1);
        }
        let n = self.len();
        let mut tree = Tree {
            points: old_of.iter().map(|&o| self.points[o]).collect(),
            costs: old_of.iter().map(|&o| self.costs[o]).collect(),
            edge_costs: old_of.iter().map(|&o| self.edge_costs[o]).collect(),
            links: vec![
                Links {
                    parent: NONE,
                    first_child: NONE,
                    next_sibling: NONE,
                };
                n
            ],
            invalid: vec![0; n.div_ceil(64)],
            invalid_count: self.invalid_count,
            index: PointIndex::new(self.points[0]),
            cost_epoch: self.cost_epoch,
            stack: Vec::new(),
        };
        // Children pushed on the front of their parent's list, highest id first: lists in id order.
        for new in (1..n).rev() {
            let old = old_of[new];
            if !self.is_valid(VertexId(old as u32)) {
                tree.invalid[new / 64] |= 1 << (new % 64);
            }
            let p = self.links[old].parent;
            if p != NONE {
                let np = map[p as usize].0;
                tree.links[new].parent = np;
                tree.links[new].next_sibling = tree.links[np as usize].first_child;
                tree.links[np as usize].first_child = new as u32;
            }
        }
        let valid = (0..n as u32).filter(|&i| tree.is_valid(VertexId(i)));
        tree.index = PointIndex::bulk(
            tree.points[0],
            valid.map(|i| (i, tree.points[i as usize])).collect::<Vec<_>>(),
        );
        (tree, map)
    }
}
