//! Blocked Floyd-Warshall with the deadline checked between its phases, and reachability by bit sets.

use crate::budget::Budget;

/// Side of the tiles of the blocked Floyd-Warshall: three 64 x 64 tiles of `f64` fit in L1/L2 caches.
const TILE: usize = 64;

/// All pairs shortest paths in place on the row-major `n x n` matrix `d`, blocked (Venkataraman, Sahni and
/// Mukhopadhyaya 2003) so that each pass over `k` works on cache-resident tiles instead of streaming the whole
/// matrix `n` times: for each diagonal tile, first the tile itself, then its row and column of tiles, then the
/// rest. Each step is the plain in-place update, so the result is Floyd-Warshall's.
///
/// The budget is checked before each of the `n / TILE` phases. After phase `kb` every entry is the cost of a
/// shortest path whose intermediate nodes are all below `(kb + 1) * TILE` (the invariant of the plain
/// algorithm), so an interrupted run leaves realisable upper bounds. Returns true when the run completed.
pub(super) fn floyd_warshall(d: &mut [f64], n: usize, budget: &Budget) -> bool {
    let tiles = n.div_ceil(TILE);
    let span = |t: usize| t * TILE..((t + 1) * TILE).min(n);
    let mut row_k = [0.0f64; TILE];
    for kb in 0..tiles {
        if kb > 0 && budget.is_exhausted() {
            return false;
        }
        update(d, n, span(kb), span(kb), span(kb), &mut row_k);
        for t in (0..tiles).filter(|&t| t != kb) {
            update(d, n, span(kb), span(t), span(kb), &mut row_k);
            update(d, n, span(t), span(kb), span(kb), &mut row_k);
        }
        for ib in (0..tiles).filter(|&t| t != kb) {
            for jb in (0..tiles).filter(|&t| t != kb) {
                update(d, n, span(ib), span(jb), span(kb), &mut row_k);
            }
        }
    }
    true
}

/// `d[i][j] = min(d[i][j], d[i][k] + d[k][j])` for `k` in `ks` (outermost), `i` in `is`, `j` in `js`.
fn update(
    d: &mut [f64],
    n: usize,
    is: std::ops::Range<usize>,
    js: std::ops::Range<usize>,
    ks: std::ops::Range<usize>,
    row_k: &mut [f64; TILE],
) {
    let w = js.len();
    for k in ks {
        // Row k does not change while k relaxes (d[k][k] = 0), so a copy is exact.
        row_k[..w].copy_from_slice(&d[k * n + js.start..k * n + js.end]);
        for i in is.clone() {
            let dik = d[i * n + k];
            if dik.is_finite() {
                relax(&mut d[i * n + js.start..i * n + js.end], &row_k[..w], dik);
            }
        }
    }
}

/// `row[j] = min(row[j], dik + row_k[j])`, branch-free so it vectorises.
#[inline]
fn relax(row: &mut [f64], row_k: &[f64], dik: f64) {
    for (x, &y) in row.iter_mut().zip(row_k) {
        let v = dik + y;
        *x = if v < *x { v } else { *x };
    }
}

/// Reachability over the finite entries of the row-major `n x n` matrix `direct` (the diagonal counts):
/// bit `j` of row `i` (`words` 64-bit words a row) is set when `j` can be reached from `i`. Warshall's algorithm
/// on bit rows, O(n^3 / 64), a few milliseconds at 1,000 nodes.
pub(super) fn reachability(direct: &[f64], n: usize) -> (Vec<u64>, usize) {
    let words = n.div_ceil(64);
    let mut bits = vec![0u64; n * words];
    for i in 0..n {
        for j in (0..n).filter(|&j| i == j || direct[i * n + j].is_finite()) {
            bits[i * words + j / 64] |= 1 << (j % 64);
        }
    }
    let mut row_k = vec![0u64; words];
    for k in 0..n {
        row_k.copy_from_slice(&bits[k * words..(k + 1) * words]);
        for i in 0..n {
            let row = &mut bits[i * words..(i + 1) * words];
            if row[k / 64] >> (k % 64) & 1 == 1 {
                row.iter_mut().zip(&row_k).for_each(|(x, &y)| *x |= y);
            }
        }
    }
    (bits, words)
}

/// Shortest-path costs from `src` over the direct moves by dense Dijkstra, O(n^2), and each node's predecessor
/// (`usize::MAX` for `src` and unreached nodes).
pub(super) fn dijkstra_row(direct: &[f64], n: usize, src: usize) -> (Vec<f64>, Vec<usize>) {
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    dist[src] = 0.0;
    while let Some(u) = (0..n)
        .filter(|&u| !done[u] && dist[u].is_finite())
        .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    {
        done[u] = true;
        for v in (0..n).filter(|&v| !done[v] && v != u) {
            let c = dist[u] + direct[u * n + v];
            if c < dist[v] {
                dist[v] = c;
                prev[v] = u;
            }
        }
    }
    (dist, prev)
}
