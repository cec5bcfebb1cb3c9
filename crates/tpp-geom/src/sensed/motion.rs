//! Motion seen in the sensed cells: which occupied cells belong to something that moves.
//!
//! The robot sees only cells, so motion is inferred, deterministically, from two consecutive scans:
//! - a return of this scan *appeared* when the previous scan saw free space at its hit point: both beams of
//!   the previous scan that bracket the hit point's direction (seen from the previous origin) passed within
//!   [`MAX_GAP_CELLS`] cells of it and went on past it by more than [`Motion::tolerance`] (or returned nothing).
//!   A standing face seen from a new angle never passes this test away from its ends: of the two bracketing
//!   beams, the one toward the face's nearest point meets the face before the hit point. (A test on cell
//!   centres does not have this property: a beam grazing a face passes within half a cell of the centres of
//!   cells that the face only partly fills.) A cell newly marked occupied appeared when a return that
//!   appeared lies in it;
//! - the cells marked by one scan are grouped into 8-connected clusters; a cluster *moves* when it holds at
//!   least [`MIN_APPEARED`] appeared cells (a lone one may be the end of a face), or when it comes within
//!   [`TRACK_REACH`] cells of a cell tagged moving before this scan (the same mover, scan after scan, even
//!   when it walks away and no cell appears in seen-free space).
//!
//! Every cell of a moving cluster is tagged with the number of the scan that tagged it; a tag goes with its
//! cell when the cell is cleared. [`Motion::moving_since`] lists the cells tagged at or after a scan, so the
//! caller decides how long a tag is believed (a mover that stopped becomes a standing obstacle).

use std::collections::{BTreeMap, BTreeSet};

use crate::math::{Point, Real, Vector};

/// Appeared cells a cluster needs to be a mover.
pub const MIN_APPEARED: usize = 3;
/// How near (in cells, Chebyshev) a new cluster must come to a cell tagged earlier to be the same mover.
pub const TRACK_REACH: i64 = 2;
/// How far (in cells) a bracketing beam of the previous scan may pass from a hit point for the point to count
/// as seen free: beyond it (far from the laser, where beams fan out) the scans cannot tell.
pub const MAX_GAP_CELLS: Real = 2.0;

/// The previous scan, for the appeared test.
#[derive(Clone, Debug)]
struct LastScan {
    origin: Point,
    dirs: Vec<Vector>,
    ranges: Vec<Option<Real>>,
    max_range: Real,
}

/// The motion tags of a [`super::SensedMap`]; see the module docs.
#[derive(Clone, Debug, Default)]
pub struct Motion {
    /// Scans taken so far.
    scans: u64,
    /// Moving cells and the scan that tagged each.
    tags: BTreeMap<(i64, i64), u64>,
    last: Option<LastScan>,
    /// How much farther than a hit point both bracketing beams of the previous scan must have returned for
    /// the point to count as seen free, metres (a quarter cell plus three standard deviations of the range
    /// noise).
    tolerance: Real,
    /// The cell side.
    cell: Real,
}

/// What one scan did to the cells, for [`Motion::update`].
pub(super) struct ScanCells<'a> {
    /// The scan's origin.
    pub origin: Point,
    /// Its beam directions.
    pub dirs: &'a [Vector],
    /// Each beam's range (`None`: no return).
    pub ranges: &'a [Option<Real>],
    /// The laser's range.
    pub max_range: Real,
    /// Cells newly marked occupied, sorted.
    pub added: &'a [(i64, i64)],
    /// Cells cleared, sorted.
    pub removed: &'a [(i64, i64)],
    /// The corner of cell `(0, 0)`.
    pub grid: Point,
}

impl Motion {
    /// No scan yet; `cell` the cell side, `noise` the standard deviation of the range noise.
    pub fn new(cell: Real, noise: Real) -> Self {
        Self {
            tolerance: 0.25 * cell + 3.0 * noise.max(0.0),
            cell,
            ..Self::default()
        }
    }

    /// Scans taken so far (the number the next scan's tags get is this one).
    pub fn scans(&self) -> u64 {
        self.scans
    }

    /// The seen-free tolerance, metres.
    pub fn tolerance(&self) -> Real {
        self.tolerance
    }

    /// True when cell `(i, j)` is tagged moving.
    pub fn is_moving(&self, i: i64, j: i64) -> bool {
        self.tags.contains_key(&(i, j))
    }

    /// Drops the tags of `cells`: they are believed standing from now on (a later scan tags them again only
    /// when they move again).
    pub fn forget(&mut self, cells: &[(i64, i64)]) {
        for c in cells {
            self.tags.remove(c);
        }
    }

    /// The cells tagged moving at scan `since` or later, sorted.
    pub fn moving_since(&self, since: u64) -> Vec<(i64, i64)> {
        self.tags.iter().filter(|(_, &s)| s >= since).map(|(&c, _)| c).collect()
    }

    /// Folds in one scan: drops the tags of cleared cells, tags the moving clusters among the added cells,
    /// and keeps the scan for the next appeared test.
    pub(super) fn update(&mut self, scan: &ScanCells<'_>) {
        let scan_no = self.scans;
        self.scans += 1;
        // Tags before this scan, cleared cells included (a mover's old cells are the track).
        let before: BTreeSet<(i64, i64)> = self.tags.keys().copied().collect();
        for c in scan.removed {
            self.tags.remove(c);
        }
        let added: BTreeSet<(i64, i64)> = scan.added.iter().copied().collect();
        let appeared = self.appeared_cells(scan, &added);
        let mut done: BTreeSet<(i64, i64)> = BTreeSet::new();
        for &start in scan.added {
            if done.contains(&start) {
                continue;
            }
            let cluster = flood(start, &added);
            done.extend(cluster.iter().copied());
            let seen_free = cluster.iter().filter(|c| appeared.contains(c)).count();
            let tracked = || cluster.iter().any(|&c| near_any(c, &before));
            if seen_free >= MIN_APPEARED || tracked() {
                for c in cluster {
                    self.tags.insert(c, scan_no);
                }
            }
        }
        self.last = Some(LastScan {
            origin: scan.origin,
            dirs: scan.dirs.to_vec(),
            ranges: scan.ranges.to_vec(),
            max_range: scan.max_range,
        });
    }

    /// The cells of `added` that hold a return of `scan` whose hit point the previous scan saw free.
    fn appeared_cells(&self, scan: &ScanCells<'_>, added: &BTreeSet<(i64, i64)>) -> BTreeSet<(i64, i64)> {
        let mut out = BTreeSet::new();
        if self.last.is_none() || added.is_empty() {
            return out;
        }
        for (dir, range) in scan.dirs.iter().zip(scan.ranges) {
            let Some(r) = *range else { continue };
            let p = scan.origin + dir * r;
            let c = super::cell_index(scan.grid, self.cell, p);
            if added.contains(&c) && !out.contains(&c) && self.seen_free(p) {
                out.insert(c);
            }
        }
        out
    }

    /// True when both beams of the previous scan that bracket the direction of `p` passed within
    /// [`MAX_GAP_CELLS`] cells of it and went on past it by more than the tolerance.
    fn seen_free(&self, p: Point) -> bool {
        let Some(last) = &self.last else {
            return false;
        };
        let n = last.dirs.len();
        if n == 0 {
            return false;
        }
        let d = p - last.origin;
        let angle = d.y.atan2(d.x).rem_euclid(std::f64::consts::TAU);
        let k = (angle / std::f64::consts::TAU * n as Real).floor() as usize;
        let gap = MAX_GAP_CELLS * self.cell;
        [k % n, (k + 1) % n].into_iter().all(|b| {
            let dir = last.dirs[b];
            let along = dir.dot(&d);
            let across = (dir.x * d.y - dir.y * d.x).abs();
            let reach = last.ranges[b].unwrap_or(last.max_range);
            along > 0.0 && across <= gap && reach > along + self.tolerance
        })
    }
}

/// The 8 cells around `(i, j)`.
fn neighbours(i: i64, j: i64) -> impl Iterator<Item = (i64, i64)> {
    (-1..=1)
        .flat_map(move |di| (-1..=1).map(move |dj| (i + di, j + dj)))
        .filter(move |&c| c != (i, j))
}

/// The 8-connected cluster of `start` within `cells`.
fn flood(start: (i64, i64), cells: &BTreeSet<(i64, i64)>) -> Vec<(i64, i64)> {
    let mut out = vec![start];
    let mut seen: BTreeSet<(i64, i64)> = BTreeSet::from([start]);
    let mut k = 0;
    while k < out.len() {
        let (i, j) = out[k];
        k += 1;
        for c in neighbours(i, j) {
            if cells.contains(&c) && seen.insert(c) {
                out.push(c);
            }
        }
    }
    out
}

/// True when a cell of `tagged` lies within [`TRACK_REACH`] cells of `c`.
fn near_any(c: (i64, i64), tagged: &BTreeSet<(i64, i64)>) -> bool {
    if tagged.is_empty() {
        return false;
    }
    let r = TRACK_REACH;
    (-r..=r).any(|di| tagged.range((c.0 + di, c.1 - r)..=(c.0 + di, c.1 + r)).next().is_some())
}

#[cfg(test)]
#[path = "motion_tests.rs"]
mod tests;
