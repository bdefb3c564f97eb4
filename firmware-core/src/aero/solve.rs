//! Dense LU factorisation with partial pivoting over a caller buffer (row-major n × n), for
//! small on-board lattices; the host crate uses an optimised LU for large ones (and this one as
//! the plain-LU baseline of its benchmark).
//!
//! Doolittle elimination with row pivoting (Golub & Van Loan, *Matrix Computations*, Alg.
//! 3.4.1). A pivot below `1e-300` in magnitude is reported as [`AeroError::Singular`]; no
//! panics on short buffers (they are errors too).

use super::AeroError;

/// Factorise `a` (row-major, n × n) in place into L (unit lower, below the diagonal) and U;
/// `piv[k]` is the row swapped into row k at step k.
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> Result<(), AeroError> {
    if a.len() < n * n || piv.len() < n {
        return Err(AeroError::BufferTooSmall { needed: n * n });
    }
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for r in k + 1..n {
            let v = a[r * n + k].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best.is_nan() || best <= 1e-300 {
            return Err(AeroError::Singular);
        }
        piv[k] = p;
        if p != k {
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
        }
        let inv = 1.0 / a[k * n + k];
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let pivot_row = &top[k * n..];
        for row in bottom.chunks_exact_mut(n).take(n - k - 1) {
            let f = row[k] * inv;
            row[k] = f;
            if f != 0.0 {
                for (x, y) in row[k + 1..n].iter_mut().zip(&pivot_row[k + 1..n]) {
                    *x -= f * y;
                }
            }
        }
    }
    Ok(())
}

/// Solve A x = b with the factors of [`lu_factor`]; `b` is overwritten with x.
pub fn lu_solve(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) -> Result<(), AeroError> {
    if a.len() < n * n || piv.len() < n || b.len() < n {
        return Err(AeroError::BufferTooSmall { needed: n * n });
    }
    for (k, &p) in piv[..n].iter().enumerate() {
        if p >= n {
            return Err(AeroError::Singular);
        }
        b.swap(k, p);
    }
    for r in 0..n {
        let mut s = b[r];
        for c in 0..r {
            s -= a[r * n + c] * b[c];
        }
        b[r] = s;
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[r * n + c] * b[c];
        }
        b[r] = s / a[r * n + r];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // [[0, 2, 1], [1, 1, 1], [2, 1, 0]] x = [5, 6, 4] has x = (1, 2, 1) (check by hand).
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 3.0, 2.0, 1.0, 0.0];
        let mut b = [5.0, 6.0, 4.0];
        // Row 2 is [1,1,3]: 1 + 2 + 3 = 6.
        let mut piv = [0usize; 3];
        lu_factor(&mut a, 3, &mut piv).unwrap();
        lu_solve(&a, 3, &piv, &mut b).unwrap();
        for (x, e) in b.iter().zip([1.0, 2.0, 1.0]) {
            assert!((x - e).abs() < 1e-14, "{b:?}");
        }
        let mut s = [1.0, 2.0, 2.0, 4.0];
        assert_eq!(lu_factor(&mut s, 2, &mut piv), Err(AeroError::Singular));
        assert!(lu_factor(&mut s, 3, &mut piv).is_err());
    }
}
