//! A batch of obstacle changes prepared for one repair ([`Changes`]): each shape placed, its reach (the
//! bounding box grown by the robot radius: segments outside it keep their validity) and its region (the
//! influence region joined with the reach: segments outside it keep their cost), with both kinds of box
//! bucketed ([`BoxGrid`]) so that every question the repair asks of the batch per vertex or per edge ("does
//! this segment meet a region", "does a new shape block it") is a lookup of a few cells, not a scan of the
//! batch. The answers are exactly the scan's: the grids only skip boxes that cannot meet the query.

use tpp_geom::{point, PlacedShape, Point, Real};

use super::events::{ChangeKind, ObstacleChange};
use crate::boxes::BoxGrid;
use crate::graph::{segment_box, segment_meets_box, Aabb};

/// One change prepared for the edge scan.
pub(super) struct Changed {
    pub(super) kind: ChangeKind,
    pub(super) placed: PlacedShape,
    /// The shape's bounding box grown by the robot radius: segments outside it keep their validity.
    pub(super) reach: Aabb,
    /// The influence region joined with `reach`: segments outside it keep their cost.
    pub(super) region: Aabb,
}

/// A prepared batch; see the module docs.
pub(super) struct Changes {
    pub(super) list: Vec<Changed>,
    reach: BoxGrid,
    region: BoxGrid,
    rr: Real,
}

fn join((a_lo, a_hi): Aabb, (b_lo, b_hi): Aabb) -> Aabb {
    (
        point(a_lo.x.min(b_lo.x), a_lo.y.min(b_lo.y)),
        point(a_hi.x.max(b_hi.x), a_hi.y.max(b_hi.y)),
    )
}

impl Changes {
    /// The changes prepared for a robot of radius `rr`.
    pub(super) fn new(changes: &[ObstacleChange], rr: Real) -> Self {
        let list: Vec<Changed> = changes
            .iter()
            .map(|c| {
                let (lo, hi) = c.shape.bounding_box();
                let reach = (point(lo.x - rr, lo.y - rr), point(hi.x + rr, hi.y + rr));
                Changed {
                    kind: c.kind,
                    placed: PlacedShape::new(&c.shape),
                    reach,
                    region: join(c.region, reach),
                }
            })
            .collect();
        let reaches: Vec<Aabb> = list.iter().map(|c| c.reach).collect();
        let regions: Vec<Aabb> = list.iter().map(|c| c.region).collect();
        Self {
            reach: BoxGrid::new(&reaches, false),
            region: BoxGrid::new(&regions, true),
            list,
            rr,
        }
    }

    /// True when the batch holds additions only.
    pub(super) fn all_added(&self) -> bool {
        self.list.iter().all(|c| c.kind == ChangeKind::Added)
    }

    /// The distinct regions of the batch.
    pub(super) fn regions(&self) -> impl Iterator<Item = Aabb> + '_ {
        self.region.distinct_boxes().iter().map(|&(_, b)| b)
    }

    /// True when the segment's bounding box meets some change's region.
    pub(super) fn meets_region(&self, a: Point, b: Point) -> bool {
        self.region.any(segment_box(a, b), |i| {
            segment_meets_box(a, b, self.list[i as usize].region)
        })
    }

    /// True when the segment's bounding box meets the reach of some change of `kind`.
    pub(super) fn meets_reach(&self, a: Point, b: Point, kind: ChangeKind) -> bool {
        self.reach.any(segment_box(a, b), |i| {
            let c = &self.list[i as usize];
            c.kind == kind && segment_meets_box(a, b, c.reach)
        })
    }

    /// True when a new shape comes within the robot radius of the segment (exact continuous test against
    /// the new shapes alone; only shapes whose reach the segment meets can).
    pub(super) fn blocks(&self, a: Point, b: Point) -> bool {
        self.reach.any(segment_box(a, b), |i| {
            let c = &self.list[i as usize];
            c.kind == ChangeKind::Added
                && segment_meets_box(a, b, c.reach)
                && c.placed.distance_to_segment(a, b) <= self.rr
        })
    }
}
