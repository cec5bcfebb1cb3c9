//! Motion seen in the sensed cells: which occupied cells belong to something that moves.
//!
//! The robot sees only cells, so motion is inferred, deterministically, from two consecutive scans:
//! - a cell newly marked occupied *appeared* when a beam of the previous scan passed through it (its ray within
//!   half a cell of the cell's centre) and returned at least [`Motion::tolerance`] farther (or not at all):
//!   the previous scan saw free space there;
//! - the cells marked by one scan are grouped into 8-connected clusters; a cluster *moves* when it holds at
//!   least [`MIN_APPEARED`] appeared cells (a single appeared cell is no evidence: a beam grazing a standing
//!   face passes over a cell that the face only partly fills, and a later beam hits the face inside it), or
//!   when it comes within [`TRACK_REACH`] cells of a cell tagged moving before this scan (the same mover, scan after
//!   scan, even when it walks away and no cell appears in seen-free space).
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
    /// How much farther than a cell a beam of the previous scan must have returned for the cell to count
    /// as seen free, metres (one cell plus three standard deviations of the range noise).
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
}

impl Motion {
    /// No scan yet; `cell` the cell side, `noise` the standard deviation of the range noise.
    pub fn new(cell: Real, noise: Real) -> Self {
        Self {
            tolerance: cell + 3.0 * noise.max(0.0),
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

    /// Folds in one scan: drops the tags of cleared cells, tags the moving clusters among the added cells
    /// (`center` gives a cell's centre), and keeps the scan for the next appeared test.
    pub(super) fn update(&mut self, scan: &ScanCells<'_>, center: impl Fn(i64, i64) -> Point) {
        let scan_no = self.scans;
        self.scans += 1;
        // Tags before this scan, cleared cells included (a mover's old cells are the track).
        let before: BTreeSet<(i64, i64)> = self.tags.keys().copied().collect();
        for c in scan.removed {
            self.tags.remove(c);
        }
        let added: BTreeSet<(i64, i64)> = scan.added.iter().copied().collect();
        let mut done: BTreeSet<(i64, i64)> = BTreeSet::new();
        for &start in scan.added {
            if done.contains(&start) {
                continue;
            }
            let cluster = flood(start, &added);
            done.extend(cluster.iter().copied());
            let appeared = cluster.iter().filter(|&&(i, j)| self.appeared(center(i, j))).count();
            let tracked = || cluster.iter().any(|&c| near_any(c, &before));
            if appeared >= MIN_APPEARED || tracked() {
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

    /// True when a beam of the previous scan passed through the cell centred at `q` (within half a cell of
    /// its ray) and went on past it by more than the tolerance.
    fn appeared(&self, q: Point) -> bool {
        let Some(last) = &self.last else {
            return false;
        };
        let n = last.dirs.len();
        if n == 0 {
            return false;
        }
        let d = q - last.origin;
        let angle = d.y.atan2(d.x).rem_euclid(std::f64::consts::TAU);
        let k = (angle / std::f64::consts::TAU * n as Real).floor() as usize;
        let half = 0.5 * self.cell;
        [k % n, (k + 1) % n].into_iter().any(|b| {
            let dir = last.dirs[b];
            let along = dir.dot(&d);
            let across = (dir.x * d.y - dir.y * d.x).abs();
            let reach = last.ranges[b].unwrap_or(last.max_range);
            along > 0.0 && across <= half && reach > along + self.tolerance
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
