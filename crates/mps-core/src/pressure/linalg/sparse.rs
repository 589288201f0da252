//! Compressed sparse rows and the kernels the pressure solve runs on them:
//! the matrix-vector product, the transpose and the matrix product. Every
//! row is summed in a fixed order and every reduction runs over fixed
//! chunks, so results do not depend on the number of threads.

use rayon::prelude::*;

/// Rows handed to one parallel task: large enough that a task outweighs
/// its scheduling, small enough to balance two to sixteen threads.
const ROWS_PER_TASK: usize = 512;

/// Entries of one chunk of a parallel reduction.
const REDUCTION_CHUNK: usize = 4096;

/// A sparse matrix in compressed rows with u32 indices; column indices are
/// sorted within each row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Csr {
    pub(crate) ncols: usize,
    pub(crate) row_ptr: Vec<u32>,
    pub(crate) col: Vec<u32>,
    pub(crate) val: Vec<f64>,
}

impl Csr {
    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.row_ptr.len().saturating_sub(1)
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.col.len()
    }

    /// Column indices and values of row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let (a, b) = (self.row_ptr[i] as usize, self.row_ptr[i + 1] as usize);
        (&self.col[a..b], &self.val[a..b])
    }

    /// The diagonal (zero where a row stores none).
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.nrows())
            .into_par_iter()
            .with_min_len(ROWS_PER_TASK)
            .map(|i| {
                let (cols, vals) = self.row(i);
                cols.binary_search(&(i as u32)).map_or(0.0, |k| vals[k])
            })
            .collect()
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.par_iter_mut().with_min_len(ROWS_PER_TASK).enumerate().for_each(|(i, y)| {
            let (cols, vals) = self.row(i);
            *y = row_dot(cols, vals, x, 0);
        });
    }

    /// r = b - A x.
    pub fn residual(&self, b: &[f64], x: &[f64], r: &mut [f64]) {
        r.par_iter_mut().with_min_len(ROWS_PER_TASK).zip(b).enumerate().for_each(|(i, (r, &b))| {
            let (cols, vals) = self.row(i);
            *r = b - row_dot(cols, vals, x, 0);
        });
    }

    /// y += A x.
    pub fn mul_vec_add(&self, x: &[f64], y: &mut [f64]) {
        y.par_iter_mut().with_min_len(ROWS_PER_TASK).enumerate().for_each(|(i, y)| {
            let (cols, vals) = self.row(i);
            *y += row_dot(cols, vals, x, 0);
        });
    }

    /// The transpose, by a counting sort of the entries by column; rows of
    /// the result come out sorted because the source rows are visited in
    /// order.
    pub fn transpose(&self) -> Csr {
        let mut row_ptr = vec![0u32; self.ncols + 1];
        for &j in &self.col {
            row_ptr[j as usize + 1] += 1;
        }
        for k in 0..self.ncols {
            row_ptr[k + 1] += row_ptr[k];
        }
        let mut fill: Vec<u32> = row_ptr[..self.ncols].to_vec();
        let mut col = vec![0u32; self.nnz()];
        let mut val = vec![0.0; self.nnz()];
        for i in 0..self.nrows() {
            let (cols, vals) = self.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                let slot = fill[j as usize] as usize;
                col[slot] = i as u32;
                val[slot] = v;
                fill[j as usize] += 1;
            }
        }
        Csr { ncols: self.nrows(), row_ptr, col, val }
    }

    /// The product A B, row by row (Gustavson 1978) with a dense
    /// accumulator per task.
    pub fn mul(&self, b: &Csr) -> Csr {
        assert_eq!(self.ncols, b.nrows(), "inner dimensions of a sparse product");
        Csr::from_rows(
            self.nrows(),
            b.ncols,
            || vec![u32::MAX; b.ncols],
            |i, slot_of, col, val| {
                let start = col.len();
                let (a_cols, a_vals) = self.row(i);
                for (&k, &a) in a_cols.iter().zip(a_vals) {
                    let (b_cols, b_vals) = b.row(k as usize);
                    for (&j, &v) in b_cols.iter().zip(b_vals) {
                        let slot = &mut slot_of[j as usize];
                        if *slot == u32::MAX {
                            *slot = col.len() as u32;
                            col.push(j);
                            val.push(a * v);
                        } else {
                            val[*slot as usize] += a * v;
                        }
                    }
                }
                for &j in &col[start..] {
                    slot_of[j as usize] = u32::MAX;
                }
            },
        )
    }

    /// A matrix built row by row in parallel: `row(i, scratch, col, val)`
    /// appends the entries of row i, in any column order and without
    /// repeats, with `scratch` made once per task by `scratch`. Rows are
    /// sorted afterwards.
    pub fn from_rows<S>(
        nrows: usize,
        ncols: usize,
        scratch: impl Fn() -> S + Sync,
        row: impl Fn(usize, &mut S, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    ) -> Csr {
        let chunks: Vec<(Vec<u32>, Vec<u32>, Vec<f64>)> = (0..nrows.div_ceil(ROWS_PER_TASK))
            .into_par_iter()
            .map(|task| {
                let rows = task * ROWS_PER_TASK..nrows.min((task + 1) * ROWS_PER_TASK);
                let mut state = scratch();
                let (mut len, mut col, mut val) = (Vec::with_capacity(rows.len()), Vec::new(), Vec::new());
                for i in rows {
                    let start = col.len();
                    row(i, &mut state, &mut col, &mut val);
                    sort_row(&mut col[start..], &mut val[start..]);
                    len.push((col.len() - start) as u32);
                }
                (len, col, val)
            })
            .collect();
        let nnz = chunks.iter().map(|c| c.1.len()).sum();
        let mut out = Csr { ncols, row_ptr: Vec::with_capacity(nrows + 1), col: Vec::with_capacity(nnz), val: Vec::with_capacity(nnz) };
        out.row_ptr.push(0);
        for (len, col, val) in chunks {
            for l in len {
                out.row_ptr.push(out.row_ptr.last().expect("starts at 0") + l);
            }
            out.col.extend_from_slice(&col);
            out.val.extend_from_slice(&val);
        }
        out
    }
}

/// Sorts one row's entries by column, by insertion: rows hold tens of
/// entries.
fn sort_row(col: &mut [u32], val: &mut [f64]) {
    for k in 1..col.len() {
        let (c, v) = (col[k], val[k]);
        let mut m = k;
        while m > 0 && col[m - 1] > c {
            col[m] = col[m - 1];
            val[m] = val[m - 1];
            m -= 1;
        }
        col[m] = c;
        val[m] = v;
    }
}

/// sum_k vals[k] x[cols[k] - offset]: one row of a product with a vector
/// whose first entry is column `offset`. Four partial sums, so that the
/// additions of one row do not wait on each other; their order is fixed.
#[inline]
pub fn row_dot(cols: &[u32], vals: &[f64], x: &[f64], offset: usize) -> f64 {
    let mut acc = [0.0; 4];
    let (c4, v4) = (cols.chunks_exact(4), vals.chunks_exact(4));
    let (c_rest, v_rest) = (c4.remainder(), v4.remainder());
    for (c, v) in c4.zip(v4) {
        for k in 0..4 {
            acc[k] += v[k] * x[c[k] as usize - offset];
        }
    }
    for (k, (&c, &v)) in c_rest.iter().zip(v_rest).enumerate() {
        acc[k] += v * x[c as usize - offset];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// x . y, summed over fixed chunks in order.
pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.par_chunks(REDUCTION_CHUNK)
        .zip(y.par_chunks(REDUCTION_CHUNK))
        .map(|(a, b)| a.iter().zip(b).map(|(xk, yk)| xk * yk).sum::<f64>())
        .collect::<Vec<f64>>()
        .iter()
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(a: &Csr) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; a.ncols()]; a.nrows()];
        for (i, row) in d.iter_mut().enumerate() {
            let (cols, vals) = a.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                row[j as usize] += v;
            }
        }
        d
    }

    /// A 3 x 4 and a 4 x 2 matrix with a few entries each.
    fn pair() -> (Csr, Csr) {
        let a = Csr { ncols: 4, row_ptr: vec![0, 2, 3, 5], col: vec![0, 3, 1, 0, 2], val: vec![1.0, 2.0, -1.0, 0.5, 4.0] };
        let b = Csr { ncols: 2, row_ptr: vec![0, 1, 3, 4, 5], col: vec![1, 0, 1, 0, 1], val: vec![3.0, 1.0, -2.0, 5.0, 7.0] };
        (a, b)
    }

    #[test]
    fn product_and_transpose_equal_their_dense_forms() {
        let (a, b) = pair();
        let (da, db) = (dense(&a), dense(&b));
        let ab = a.mul(&b);
        let dab = dense(&ab);
        for i in 0..3 {
            for j in 0..2 {
                let expected: f64 = (0..4).map(|k| da[i][k] * db[k][j]).sum();
                assert_eq!(dab[i][j], expected);
            }
        }
        let at = dense(&a.transpose());
        for i in 0..3 {
            for j in 0..4 {
                assert_eq!(at[j][i], da[i][j]);
            }
        }
        for i in 0..ab.nrows() {
            assert!(ab.row(i).0.windows(2).all(|w| w[0] < w[1]), "row {i} sorted");
        }
    }
}
