//! Property tests of the tree arena alone: arbitrary sequences of insertions, re-parentings (legal and
//! cyclic), edge-cost changes, detachments, invalidations and revalidations keep every structural
//! invariant (`Tree::validate_structure`), and every finite cost equals the sum of edge costs along the
//! parent chain, recomputed from scratch.

use proptest::prelude::*;
use tpp_geom::{point, Real};
use tpp_trrt::{Tree, TreeError, VertexId};

#[derive(Clone, Debug)]
enum Op {
    Insert {
        x: Real,
        y: Real,
        parent: usize,
        cost: Real,
    },
    Reparent {
        v: usize,
        parent: usize,
        cost: Real,
    },
    SetEdgeCost {
        v: usize,
        cost: Real,
    },
    Detach {
        v: usize,
    },
    Invalidate {
        v: usize,
    },
    Revalidate {
        v: usize,
    },
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => (0.0..10.0, 0.0..10.0, 0usize..1000, 0.01..5.0).prop_map(|(x, y, parent, cost)| Op::Insert { x, y, parent, cost }),
        3 => (0usize..1000, 0usize..1000, 0.01..5.0).prop_map(|(v, parent, cost)| Op::Reparent { v, parent, cost }),
        1 => (0usize..1000, prop_oneof![Just(Real::INFINITY), 0.01..5.0]).prop_map(|(v, cost)| Op::SetEdgeCost { v, cost }),
        1 => (0usize..1000).prop_map(|v| Op::Detach { v }),
        1 => (0usize..1000).prop_map(|v| Op::Invalidate { v }),
        1 => (0usize..1000).prop_map(|v| Op::Revalidate { v }),
    ]
}

/// Cost of `v` recomputed by walking up to the root (`+inf` when the chain ends elsewhere).
fn chain_cost(t: &Tree, v: VertexId) -> Real {
    let mut sum = 0.0;
    let mut a = v;
    while let Some(p) = t.parent(a) {
        sum += t.edge_cost(a);
        a = p;
    }
    if a == VertexId::ROOT {
        sum
    } else {
        Real::INFINITY
    }
}

fn pick(t: &Tree, k: usize) -> VertexId {
    VertexId((k % t.len()) as u32)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn any_sequence_keeps_the_tree_well_formed(ops in prop::collection::vec(op(), 1..120)) {
        let mut t = Tree::new(point(5.0, 5.0));
        for op in ops {
            let before = t.clone();
            let result = match op {
                Op::Insert { x, y, parent, cost } => t.insert(point(x, y), pick(&t, parent), cost).map(|_| ()),
                Op::Reparent { v, parent, cost } => t.reparent(pick(&t, v), pick(&t, parent), cost),
                Op::SetEdgeCost { v, cost } => t.set_edge_cost(pick(&t, v), cost),
                Op::Detach { v } => t.detach(pick(&t, v)),
                Op::Invalidate { v } => t.invalidate(pick(&t, v)),
                Op::Revalidate { v } => t.revalidate(pick(&t, v)),
            };
            if let Err(e) = &result {
                // A refused change leaves the tree as it was.
                prop_assert!(matches!(e, TreeError::Cycle { .. } | TreeError::Root | TreeError::Invalid(_) | TreeError::NoParent(_)), "{e}");
                prop_assert_eq!(t.len(), before.len());
                for v in t.ids() {
                    prop_assert_eq!(t.parent(v), before.parent(v));
                    prop_assert_eq!(t.cost(v).to_bits(), before.cost(v).to_bits());
                }
            }
            prop_assert_eq!(t.validate_structure(), Ok(()));
            for v in t.ids() {
                let expected = chain_cost(&t, v);
                let c = t.cost(v);
                prop_assert!(
                    (c.is_infinite() && expected.is_infinite()) || (c - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                    "vertex {}: cost {} but the chain gives {}", v, c, expected
                );
                if !t.is_valid(v) {
                    prop_assert!(t.parent(v).is_none() && t.children(v).next().is_none());
                }
            }
        }
    }
}
