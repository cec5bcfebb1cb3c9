//! One step of the Hungarian method in its shortest augmenting path form (Jonker and Volgenant 1987), shared
//! by the assignment bound of the branch and bound (`bnb/assign.rs`) and the assignment dive of the heuristic
//! (`heuristic/dive.rs`).

/// Assigns the free row `r` along a shortest augmenting path, keeping the reduced costs `cost - u - v`
/// non-negative. Rows and columns are 1-based (index 0 is the sentinel): `row[c]` is the row matched to column
/// `c` (0 = none), `u` and `v` the row and column potentials, all of length `n + 1`, and `cost(i, j)` the cost
/// of row `i` in column `j`.
pub(crate) fn augment(u: &mut [f64], v: &mut [f64], row: &mut [usize], r: usize, cost: impl Fn(usize, usize) -> f64) {
    let n = row.len() - 1;
    let (mut minv, mut used, mut way) = (vec![f64::INFINITY; n + 1], vec![false; n + 1], vec![0usize; n + 1]);
    row[0] = r;
    let mut j0 = 0;
    loop {
        used[j0] = true;
        let i0 = row[j0];
        let (mut delta, mut j1) = (f64::INFINITY, 0);
        let ui = u[i0];
        for j in 1..=n {
            if !used[j] {
                let cur = cost(i0, j) - ui - v[j];
                if cur < minv[j] {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if minv[j] < delta {
                    delta = minv[j];
                    j1 = j;
                }
            }
        }
        for j in 0..=n {
            if used[j] {
                u[row[j]] += delta;
                v[j] -= delta;
            } else {
                minv[j] -= delta;
            }
        }
        j0 = j1;
        if row[j0] == 0 {
            break;
        }
    }
    while j0 != 0 {
        let j1 = way[j0];
        row[j0] = row[j1];
        j0 = j1;
    }
}
