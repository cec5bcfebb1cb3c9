//! Starting routes: nearest neighbour, cheapest insertion, and the completion of a warm-start order.
//!
//! Both constructions respect the instance's ranks (see [`PathInstance::ranks`]): they take the nodes of the
//! lowest rank first, so on a reduced problem they always produce a finite route when one exists.

use crate::prepared::PathInstance;

/// Nearest neighbour from the start: repeatedly move to the cheapest unvisited node of the lowest rank left
/// (ties by index). O(m^2).
pub(crate) fn nearest_neighbour(inst: &PathInstance) -> Vec<u32> {
    let m = inst.interior();
    let ranks = inst.ranks();
    let mut left: Vec<u32> = (1..=m as u32).collect();
    let mut route = Vec::with_capacity(m + 2);
    route.push(0u32);
    let mut at = 0usize;
    while !left.is_empty() {
        let low = left.iter().map(|&v| ranks[v as usize]).min().unwrap_or(0);
        let mut best: Option<(f64, usize)> = None;
        for (pos, &v) in left.iter().enumerate() {
            if ranks[v as usize] != low {
                continue;
            }
            let c = inst.cost(at, v as usize);
            if best.is_none_or(|(bc, _)| c < bc) {
                best = Some((c, pos));
            }
        }
        // `left` is non-empty and holds a node of rank `low`, so `best` is set.
        let (_, pos) = best.unwrap_or((0.0, 0));
        let v = left.remove(pos);
        route.push(v);
        at = v as usize;
    }
    route.push(m as u32 + 1);
    route
}

/// Cheapest insertion: start from `[start, end]` and repeatedly insert, rank by rank, the node whose cheapest
/// insertion costs least (ties by index, then position). O(m^3).
pub(crate) fn cheapest_insertion(inst: &PathInstance) -> Vec<u32> {
    let m = inst.interior();
    let mut route = vec![0u32, m as u32 + 1];
    let mut left: Vec<u32> = (1..=m as u32).collect();
    insert_all(inst, &mut route, &mut left);
    route
}

/// Completes a partial route (a warm start) by cheapest insertion of the nodes it lacks, and returns it.
/// `partial` lists interior indices in the order wanted; unknown or repeated entries are dropped.
pub(crate) fn complete(inst: &PathInstance, partial: &[u32]) -> Vec<u32> {
    let m = inst.interior();
    let mut seen = vec![false; m + 2];
    let mut route = vec![0u32];
    for &v in partial {
        let i = v as usize;
        if (1..=m).contains(&i) && !std::mem::replace(&mut seen[i], true) {
            route.push(v);
        }
    }
    route.push(m as u32 + 1);
    let mut left: Vec<u32> = (1..=m as u32).filter(|&v| !seen[v as usize]).collect();
    insert_all(inst, &mut route, &mut left);
    route
}

fn insert_all(inst: &PathInstance, route: &mut Vec<u32>, left: &mut Vec<u32>) {
    let ranks = inst.ranks();
    while !left.is_empty() {
        let low = left.iter().map(|&v| ranks[v as usize]).min().unwrap_or(0);
        // (added cost, or infinity; position in `left`; edge index in `route`)
        let mut best: Option<(f64, usize, usize)> = None;
        for (pos, &v) in left.iter().enumerate() {
            if ranks[v as usize] != low {
                continue;
            }
            for e in 0..route.len() - 1 {
                let (a, b) = (route[e] as usize, route[e + 1] as usize);
                let old = inst.cost(a, b);
                let new = inst.cost(a, v as usize) + inst.cost(v as usize, b);
                // Compare without subtracting infinities: an infinite new pair is never better.
                let delta = if new.is_finite() && old.is_finite() {
                    new - old
                } else if new.is_finite() {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                };
                if best.is_none_or(|(bd, _, _)| delta < bd) {
                    best = Some((delta, pos, e));
                }
            }
        }
        // `left` holds a node of rank `low` and the route has an edge, so `best` is set.
        let (_, pos, e) = best.unwrap_or((0.0, 0, 0));
        let v = left.remove(pos);
        route.insert(e + 1, v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constructions_are_permutations() {
        let inst = PathInstance::new(5, |i, j| ((i * 13 + j * 7) % 11) as f64);
        for route in [
            nearest_neighbour(&inst),
            cheapest_insertion(&inst),
            complete(&inst, &[4, 9, 2, 4]),
        ] {
            assert_eq!(route.len(), 7);
            assert_eq!((route[0], route[6]), (0, 6));
            let mut s = route.clone();
            s.sort_unstable();
            assert_eq!(s, (0..7).collect::<Vec<u32>>());
        }
        let warm = complete(&inst, &[4, 2]);
        let pos = |v: u32| warm.iter().position(|&x| x == v).unwrap();
        assert!(pos(4) < pos(2));
    }
}
