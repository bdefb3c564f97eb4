//! Weighted least squares by Householder QR (never the normal equations).
//!
//! For `min Σ wᵢ (yᵢ − xᵢᵀβ)²` the rows are scaled by √wᵢ, `A = QR`, `β = R⁻¹Qᵀb`, the
//! unscaled covariance `(AᵀA)⁻¹ = R⁻¹R⁻ᵀ` comes from the triangular inverse, the leverages are
//! the squared row norms of the thin Q, and the condition number comes from the SVD of R.
//! Callers pass a design whose columns are already of order one (RPM scaled).

use nalgebra::{DMatrix, DVector};

/// Solution of one weighted least-squares problem.
pub(crate) struct LsSolution {
    /// Coefficients in the caller's (scaled) parameterisation.
    pub beta: DVector<f64>,
    /// `(XᵀWX)⁻¹` in the same parameterisation (multiply by s² for the covariance).
    pub xtwx_inv: DMatrix<f64>,
    /// Leverages `hᵢᵢ` of the weighted problem.
    pub leverage: Vec<f64>,
    /// Condition number of √W·X (2-norm).
    pub condition: f64,
}

/// Why a least-squares problem has no unique solution.
#[derive(Debug)]
pub(crate) struct RankDeficient {
    pub condition: f64,
}

/// Solves the weighted problem; `weights` of `None` means all 1.
pub(crate) fn weighted_ls(
    x: &DMatrix<f64>,
    y: &[f64],
    weights: Option<&[f64]>,
) -> Result<LsSolution, RankDeficient> {
    let (n, p) = x.shape();
    let mut a = x.clone();
    let mut b = DVector::from_column_slice(y);
    if let Some(w) = weights {
        for i in 0..n {
            let sw = w[i].sqrt();
            b[i] *= sw;
            for j in 0..p {
                a[(i, j)] *= sw;
            }
        }
    }
    let qr = a.qr();
    let q = qr.q();
    let r = qr.r();
    let sv = r.clone().singular_values();
    let smax = sv.max();
    let smin = sv.min();
    let condition = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    if !(condition.is_finite() && condition < 1e12) {
        return Err(RankDeficient { condition });
    }
    let qtb = q.tr_mul(&b);
    let beta = r
        .solve_upper_triangular(&qtb)
        .ok_or(RankDeficient { condition })?;
    let rinv = r
        .solve_upper_triangular(&DMatrix::identity(p, p))
        .ok_or(RankDeficient { condition })?;
    let xtwx_inv = &rinv * rinv.transpose();
    let leverage = (0..n)
        .map(|i| (0..p).map(|j| q[(i, j)] * q[(i, j)]).sum())
        .collect();
    Ok(LsSolution {
        beta,
        xtwx_inv,
        leverage,
        condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_line_and_leverage() {
        // y = 1 + 2x on x = 0,1,2,3: β = (1, 2); leverages of a line on equally spaced x are
        // 1/n + (x−x̄)²/Sxx = 0.7, 0.3, 0.3, 0.7; (XᵀX)⁻¹[1][1] = 1/Sxx = 0.2.
        let x = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0]);
        let s = weighted_ls(&x, &[1.0, 3.0, 5.0, 7.0], None).unwrap();
        assert!((s.beta[0] - 1.0).abs() < 1e-12 && (s.beta[1] - 2.0).abs() < 1e-12);
        for (h, e) in s.leverage.iter().zip([0.7, 0.3, 0.3, 0.7]) {
            assert!((h - e).abs() < 1e-12);
        }
        assert!((s.xtwx_inv[(1, 1)] - 0.2).abs() < 1e-12);
        let dup = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
        assert!(weighted_ls(&dup, &[1.0, 2.0, 3.0], None).is_err());
    }
}
