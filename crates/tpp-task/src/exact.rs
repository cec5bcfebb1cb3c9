//! Held-Karp dynamic programming: the proven optimal order of the task landmarks.
//!
//! Held, M. and Karp, R. M., "A dynamic programming approach to sequencing problems", *J. SIAM* 10(1), 1962.
//! Bellman, R., "Dynamic programming treatment of the travelling salesman problem", *J. ACM* 9(1), 1962.
//!
//! On a [`PathInstance`] with `m` interior nodes, `g[S][k]` is the cheapest route that starts at `k` in `S`,
//! visits exactly the interior nodes of `S` and then reaches the end: `g[{k}][k] = d(k, end)` and
//! `g[S][k] = min over j in S \ {k} of d(k, j) + g[S \ {k}][j]`. The answer is
//! `min over k of d(start, k) + g[all][k]`. Subsets are visited in increasing numeric order, so every
//! `S \ {k}` is done before `S`. Each row `g[S]` holds `m` entries (infinite for `k` outside `S`), so the inner
//! minimum runs over the whole row in fixed-width lanes that the compiler vectorises, with no branch on
//! membership. No parent table is stored: the route is recovered forwards by taking, at each step, the lowest
//! `j` whose sum equals the stored value bit for bit (the same addition), so among optimal routes the
//! lexicographically smallest is returned.
//!
//! The table sums costs from the end backwards; [`Route::cost`] is then recomputed left to right, as
//! [`PathInstance::route_cost`] does, which may differ from the table's sum in the last bits.
//!
//! Complexity: `O(m^2 2^m)` time, `8 m' 2^m` bytes with `m'` the row length `m` padded to the lane width (about
//! 42 MB at `m = 18`, 168 MB at 20, 805 MB at 22). The memory is estimated, and checked against
//! [`ExactConfig::memory_limit_bytes`], before anything is allocated.

use thiserror::Error;

use crate::budget::Budget;
use crate::prepared::PathInstance;

/// Lanes of the inner minimum; rows are padded to a multiple of this.
const LANES: usize = 4;

/// How often (in subsets) the time limit is checked.
const BUDGET_CHECK_MASK: usize = (1 << 12) - 1;

/// Default memory limit of [`ExactConfig`]: 1 GiB.
pub const DEFAULT_MEMORY_LIMIT_BYTES: u64 = 1 << 30;

/// Settings of the exact solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExactConfig {
    /// The largest DP table to allocate, in bytes. Default [`DEFAULT_MEMORY_LIMIT_BYTES`] (1 GiB), which admits
    /// up to 22 task landmarks.
    pub memory_limit_bytes: u64,
}

impl Default for ExactConfig {
    fn default() -> Self {
        Self {
            memory_limit_bytes: DEFAULT_MEMORY_LIMIT_BYTES,
        }
    }
}

/// A route of a [`PathInstance`].
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// The interior indices (`1..=m`) in visiting order.
    pub interior: Vec<u32>,
    /// The route's cost from start to end, summed left to right.
    pub cost: f64,
}

/// Why the exact solver gave no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum ExactError {
    /// The DP table would exceed the memory limit.
    #[error(
        "the exact solver needs {bytes} bytes for {interior} task landmarks, more than its limit of {limit} bytes; \
         use the heuristic solver or raise the limit"
    )]
    TooLarge {
        /// Task landmarks to order.
        interior: usize,
        /// Bytes the table needs (saturated at `u64::MAX`).
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// The time limit passed before the table was complete.
    #[error("the exact solver ran out of time before proving an optimum")]
    OutOfTime,
}

/// Bytes of the DP table for `interior` task landmarks (saturated at `u64::MAX`).
///
/// # Example
/// ```
/// assert_eq!(tpp_task::exact::held_karp_memory_bytes(18), 20 * (1 << 18) * 8);
/// ```
pub fn held_karp_memory_bytes(interior: usize) -> u64 {
    if interior >= 64 {
        return u64::MAX;
    }
    let stride = interior.next_multiple_of(LANES) as u128;
    let bytes = (1u128 << interior) * stride * 8;
    u64::try_from(bytes).unwrap_or(u64::MAX)
}

/// The cheapest route of `instance`; `Ok(None)` when every route is infinite.
///
/// # Errors
/// [`ExactError::TooLarge`] when the table would pass `config.memory_limit_bytes` (checked before allocating),
/// [`ExactError::OutOfTime`] when `budget` runs out.
///
/// # Example
/// ```
/// use tpp_task::exact::{held_karp, ExactConfig};
/// use tpp_task::{Budget, PathInstance};
/// // Start 0, visit 1 and 2, end 3; 0 -> 2 -> 1 -> 3 is the only cheap way.
/// let d = [[0.0, 9.0, 1.0, 9.0], [9.0, 0.0, 9.0, 1.0], [9.0, 1.0, 0.0, 9.0], [9.0; 4]];
/// let inst = PathInstance::new(2, |i, j| d[i][j]);
/// let route = held_karp(&inst, &ExactConfig::default(), &Budget::unlimited()).unwrap().unwrap();
/// assert_eq!(route.interior, vec![2, 1]);
/// assert_eq!(route.cost, 3.0);
/// ```
pub fn held_karp(instance: &PathInstance, config: &ExactConfig, budget: &Budget) -> Result<Option<Route>, ExactError> {
    let m = instance.interior();
    let end = m + 1;
    let bytes = held_karp_memory_bytes(m);
    if bytes > config.memory_limit_bytes || m >= usize::BITS as usize - 1 {
        return Err(ExactError::TooLarge {
            interior: m,
            bytes,
            limit: config.memory_limit_bytes,
        });
    }
    if m == 0 {
        let cost = instance.cost(0, end);
        return Ok(cost.is_finite().then(|| Route {
            interior: Vec::new(),
            cost,
        }));
    }
    let stride = m.next_multiple_of(LANES);
    let subsets = 1usize << m;
    let too_large = ExactError::TooLarge {
        interior: m,
        bytes,
        limit: config.memory_limit_bytes,
    };
    let mut dp: Vec<f64> = Vec::new();
    dp.try_reserve_exact(subsets * stride).map_err(|_| too_large)?;
    dp.resize(subsets * stride, f64::INFINITY);

    // out[k * stride + j] = d(k, j): the moves out of k, padded to the stride.
    let mut out = vec![f64::INFINITY; m * stride];
    for k in 0..m {
        for j in (0..m).filter(|&j| j != k) {
            out[k * stride + j] = instance.cost(k + 1, j + 1);
        }
        dp[(1 << k) * stride + k] = instance.cost(k + 1, end);
    }

    for s in 1..subsets {
        if s & BUDGET_CHECK_MASK == 0 && budget.is_exhausted() {
            return Err(ExactError::OutOfTime);
        }
        if s.is_power_of_two() {
            continue;
        }
        let (done, current) = dp.split_at_mut(s * stride);
        let mut bits = s;
        while bits != 0 {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let rest = s ^ (1 << k);
            let row = &done[rest * stride..(rest + 1) * stride];
            current[k] = min_plus(row, &out[k * stride..(k + 1) * stride]);
        }
    }

    let full = subsets - 1;
    let mut best = (f64::INFINITY, usize::MAX);
    for k in 0..m {
        let c = instance.cost(0, k + 1) + dp[full * stride + k];
        if c < best.0 {
            best = (c, k);
        }
    }
    if !best.0.is_finite() {
        return Ok(None);
    }
    let interior = reconstruct(&dp, &out, stride, full, best.1);
    let mut route = Vec::with_capacity(m + 2);
    route.push(0);
    route.extend_from_slice(&interior);
    route.push(end as u32);
    Ok(Some(Route {
        cost: instance.route_cost(&route),
        interior,
    }))
}

/// `min over j of a[j] + b[j]`, in lanes so the loop vectorises.
#[inline]
fn min_plus(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [f64::INFINITY; LANES];
    for (x, y) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for l in 0..LANES {
            let v = x[l] + y[l];
            acc[l] = if v < acc[l] { v } else { acc[l] };
        }
    }
    acc.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Walks the table forwards from `(full, first)`, returning interior indices (1-based) in visiting order.
fn reconstruct(dp: &[f64], out: &[f64], stride: usize, full: usize, first: usize) -> Vec<u32> {
    let mut order = vec![first];
    let (mut s, mut k) = (full, first);
    while s.count_ones() > 1 {
        let rest = s ^ (1 << k);
        let target = dp[s * stride + k];
        let mut bits = rest;
        let mut found = None;
        while bits != 0 {
            let j = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            // The stored value is one of these sums, computed the same way, so equality is exact.
            if dp[rest * stride + j] + out[k * stride + j] == target {
                found = Some(j);
                break;
            }
        }
        let Some(j) = found else { break };
        order.push(j);
        s = rest;
        k = j;
    }
    order.into_iter().map(|k| k as u32 + 1).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(inst: &PathInstance) -> f64 {
        fn rec(inst: &PathInstance, route: &mut Vec<u32>, left: &mut Vec<u32>, best: &mut f64) {
            if left.is_empty() {
                route.push(inst.len() as u32 - 1);
                *best = best.min(inst.route_cost(route));
                route.pop();
                return;
            }
            for i in 0..left.len() {
                let x = left.remove(i);
                route.push(x);
                rec(inst, route, left, best);
                route.pop();
                left.insert(i, x);
            }
        }
        let mut best = f64::INFINITY;
        let mut left: Vec<u32> = (1..=inst.interior() as u32).collect();
        rec(inst, &mut vec![0], &mut left, &mut best);
        best
    }

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 33) as f64 / (1u64 << 31) as f64
    }

    #[test]
    fn matches_brute_force_on_asymmetric_instances() {
        let mut seed = 7;
        for m in 0..=6 {
            for _ in 0..5 {
                let d: Vec<f64> = (0..(m + 2) * (m + 2))
                    .map(|_| {
                        let x = lcg(&mut seed);
                        if x < 0.1 {
                            f64::INFINITY
                        } else {
                            (x * 100.0).floor()
                        }
                    })
                    .collect();
                let inst = PathInstance::new(m, |i, j| d[i * (m + 2) + j]);
                let route = held_karp(&inst, &ExactConfig::default(), &Budget::unlimited()).unwrap();
                let want = brute(&inst);
                match route {
                    Some(r) => {
                        assert_eq!(r.cost, want);
                        let mut full = vec![0];
                        full.extend(&r.interior);
                        full.push(m as u32 + 1);
                        assert_eq!(inst.route_cost(&full), r.cost);
                        let mut sorted = r.interior.clone();
                        sorted.sort_unstable();
                        assert_eq!(sorted, (1..=m as u32).collect::<Vec<_>>());
                    }
                    None => assert_eq!(want, f64::INFINITY),
                }
            }
        }
    }

    #[test]
    fn refuses_before_allocating() {
        let inst = PathInstance::new(30, |_, _| 1.0);
        let err = held_karp(&inst, &ExactConfig::default(), &Budget::unlimited()).unwrap_err();
        assert!(matches!(err, ExactError::TooLarge { interior: 30, .. }));
        let small = ExactConfig {
            memory_limit_bytes: 1000,
        };
        let inst = PathInstance::new(8, |_, _| 1.0);
        assert!(held_karp(&inst, &small, &Budget::unlimited()).is_err());
        assert_eq!(held_karp_memory_bytes(64), u64::MAX);
    }

    #[test]
    fn out_of_time() {
        let inst = PathInstance::new(14, |i, j| (i * 7 + j * 3) as f64);
        let budget = Budget::with_time_limit(std::time::Duration::ZERO);
        assert_eq!(
            held_karp(&inst, &ExactConfig::default(), &budget),
            Err(ExactError::OutOfTime)
        );
    }
}
