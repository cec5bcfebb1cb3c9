//! The cost matrix: `costs[i][j]` is the cost of the direct move from landmark `i` to landmark `j`,
//! `f64::INFINITY` where there is no direct move. Costs need not be symmetric; the diagonal is never used
//! (staying put costs nothing).

use crate::ids::Node;
use crate::problem::ProblemError;

/// A square matrix of non-negative move costs, stored row-major.
///
/// Invariant: every entry is `>= 0` and not NaN (`f64::INFINITY` means "no direct move").
#[derive(Debug, Clone, PartialEq)]
pub struct CostMatrix {
    n: usize,
    data: Vec<f64>,
}

impl CostMatrix {
    /// A matrix from its rows. Every row must have one entry per row (a square matrix) and every entry must be
    /// `>= 0` or `f64::INFINITY`.
    ///
    /// # Errors
    /// [`ProblemError::Ragged`] when a row has the wrong length, [`ProblemError::NanCost`] or
    /// [`ProblemError::NegativeCost`] for a bad entry.
    ///
    /// # Example
    /// ```
    /// use tpp_task::CostMatrix;
    /// let m = CostMatrix::from_rows(vec![vec![0.0, 2.0], vec![f64::INFINITY, 0.0]]).unwrap();
    /// assert_eq!(m.len(), 2);
    /// assert!(CostMatrix::from_rows(vec![vec![0.0, 1.0], vec![0.0]]).is_err());
    /// ```
    pub fn from_rows(rows: Vec<Vec<f64>>) -> Result<Self, ProblemError> {
        let n = rows.len();
        let mut data = Vec::with_capacity(n * n);
        for (i, row) in rows.into_iter().enumerate() {
            if row.len() != n {
                return Err(ProblemError::Ragged {
                    row: i,
                    len: row.len(),
                    expected: n,
                });
            }
            for (j, &c) in row.iter().enumerate() {
                check_cost(c, i, j)?;
            }
            data.extend(row);
        }
        Ok(Self { n, data })
    }

    /// An `n x n` matrix with entry `(i, j)` equal to `cost(i, j)`.
    ///
    /// # Errors
    /// As [`CostMatrix::from_rows`].
    pub fn from_fn(n: usize, mut cost: impl FnMut(usize, usize) -> f64) -> Result<Self, ProblemError> {
        let mut data = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let c = cost(i, j);
                check_cost(c, i, j)?;
                data.push(c);
            }
        }
        Ok(Self { n, data })
    }

    /// Number of rows (and of columns).
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for the 0 x 0 matrix.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The cost of the direct move `from -> to`; 0 on the diagonal, `f64::INFINITY` outside the matrix.
    pub fn get(&self, from: Node, to: Node) -> f64 {
        let (i, j) = (from.index(), to.index());
        if i == j {
            0.0
        } else if i < self.n && j < self.n {
            self.data[i * self.n + j]
        } else {
            f64::INFINITY
        }
    }

    /// Sets the cost of the direct move `from -> to`.
    ///
    /// # Errors
    /// [`ProblemError::NodeOutOfRange`] for a node outside the matrix, [`ProblemError::NanCost`] or
    /// [`ProblemError::NegativeCost`] for a bad cost.
    pub fn set(&mut self, from: Node, to: Node, cost: f64) -> Result<(), ProblemError> {
        let (i, j) = (from.index(), to.index());
        for k in [i, j] {
            if k >= self.n {
                return Err(ProblemError::NodeOutOfRange {
                    field: "costs",
                    index: k,
                    len: self.n,
                });
            }
        }
        check_cost(cost, i, j)?;
        self.data[i * self.n + j] = cost;
        Ok(())
    }

    /// The rows, `f64::INFINITY` for "no direct move".
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> + '_ {
        self.data.chunks(self.n.max(1)).take(self.n)
    }
}

/// Checks one entry of `costs`.
fn check_cost(c: f64, i: usize, j: usize) -> Result<(), ProblemError> {
    if c.is_nan() {
        Err(ProblemError::NanCost { row: i, col: j })
    } else if c < 0.0 {
        Err(ProblemError::NegativeCost {
            row: i,
            col: j,
            value: c,
        })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_entries() {
        let nan = CostMatrix::from_rows(vec![vec![0.0, f64::NAN], vec![1.0, 0.0]]);
        assert_eq!(nan, Err(ProblemError::NanCost { row: 0, col: 1 }));
        let neg = CostMatrix::from_rows(vec![vec![0.0, 1.0], vec![-1.0, 0.0]]);
        assert_eq!(
            neg,
            Err(ProblemError::NegativeCost {
                row: 1,
                col: 0,
                value: -1.0
            })
        );
        let ragged = CostMatrix::from_rows(vec![vec![0.0, 1.0, 2.0], vec![1.0, 0.0]]);
        assert_eq!(
            ragged,
            Err(ProblemError::Ragged {
                row: 0,
                len: 3,
                expected: 2
            })
        );
    }

    #[test]
    fn get_and_set() {
        let mut m = CostMatrix::from_fn(3, |i, j| (i * 3 + j) as f64).unwrap();
        assert_eq!(m.get(Node(1), Node(2)), 5.0);
        assert_eq!(m.get(Node(2), Node(2)), 0.0);
        assert_eq!(m.get(Node(5), Node(0)), f64::INFINITY);
        m.set(Node(1), Node(2), f64::INFINITY).unwrap();
        assert_eq!(m.get(Node(1), Node(2)), f64::INFINITY);
        assert!(m.set(Node(3), Node(0), 1.0).is_err());
        assert!(m.set(Node(0), Node(1), f64::NAN).is_err());
        assert_eq!(m.rows().count(), 3);
    }
}
