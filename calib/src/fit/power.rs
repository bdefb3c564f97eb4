//! Power law `T = c·nᵐ` by Levenberg–Marquardt.
//!
//! Solved as `T = a·uᵐ` with u = n/n_max (a = c·n_maxᵐ, well scaled), started from the
//! least-squares line of ln T on ln u over the points with n > 0 and T > 0. Each step solves
//! the damped problem `[√W·J; √λ·D] δ = [√W·r; 0]` by QR (D² = diag(JᵀWJ), Marquardt
//! scaling). At the optimum the covariance of (a, m) comes from the QR of √W·J and is mapped
//! to (c, m) with the Jacobian of `c = a·n_max⁻ᵐ`. A stopped fan (n = 0) gives T = 0 and a
//! zero gradient, as the core's `ThrustModel::Power`.

use nalgebra::DMatrix;

use crate::error::CalibError;
use crate::fit::{FitInput, RawFit};
use crate::linalg::weighted_ls;

const MAX_ITER: usize = 200;

fn model(u: f64, a: f64, m: f64) -> (f64, f64, f64) {
    if u <= 0.0 {
        (0.0, 0.0, 0.0)
    } else {
        let um = u.powf(m);
        (a * um, um, a * um * u.ln())
    }
}

fn cost(u: &[f64], y: &[f64], w: Option<&[f64]>, a: f64, m: f64) -> f64 {
    u.iter()
        .zip(y)
        .enumerate()
        .map(|(i, (&ui, &yi))| {
            let r = yi - model(ui, a, m).0;
            w.map_or(1.0, |w| w[i]) * r * r
        })
        .sum()
}

pub(crate) fn solve(inp: &FitInput<'_>, weights: Option<&[f64]>) -> Result<RawFit, CalibError> {
    let singular = |message: String| CalibError::Singular {
        path: inp.path.to_path_buf(),
        model: "power".into(),
        message,
    };
    let n = inp.rpm.len();
    let scale = inp.rpm.iter().fold(0.0_f64, |a, &r| a.max(r.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(singular("every RPM is zero".into()));
    }
    let u: Vec<f64> = inp.rpm.iter().map(|r| r / scale).collect();
    let y = inp.thrust_n;
    // Log–log start.
    let pos: Vec<usize> = (0..n).filter(|&i| u[i] > 0.0 && y[i] > 0.0).collect();
    let xl = DMatrix::from_fn(
        pos.len(),
        2,
        |i, j| if j == 0 { 1.0 } else { u[pos[i]].ln() },
    );
    let yl: Vec<f64> = pos.iter().map(|&i| y[i].ln()).collect();
    let start = weighted_ls(&xl, &yl, None).map_err(|_| {
        singular("the log-log start needs at least two distinct RPM with positive thrust".into())
    })?;
    let (mut a, mut m) = (start.beta[0].exp(), start.beta[1]);
    let mut c0 = cost(&u, y, weights, a, m);
    let mut lambda = 1e-3;
    let sw = |i: usize| weights.map_or(1.0, |w| w[i]).sqrt();
    for _ in 0..MAX_ITER {
        // Jacobian and residuals, weighted.
        let mut jac = DMatrix::zeros(n + 2, 2);
        let mut rhs = vec![0.0; n + 2];
        let mut d2 = [0.0; 2];
        for i in 0..n {
            let (f, da, dm) = model(u[i], a, m);
            let s = sw(i);
            jac[(i, 0)] = s * da;
            jac[(i, 1)] = s * dm;
            rhs[i] = s * (y[i] - f);
            d2[0] += (s * da).powi(2);
            d2[1] += (s * dm).powi(2);
        }
        let mut accepted = false;
        let mut step_small = false;
        for _ in 0..30 {
            jac[(n, 0)] = (lambda * d2[0]).sqrt();
            jac[(n, 1)] = 0.0;
            jac[(n + 1, 0)] = 0.0;
            jac[(n + 1, 1)] = (lambda * d2[1]).sqrt();
            let step = weighted_ls(&jac, &rhs, None)
                .map_err(|_| singular("the Jacobian is rank deficient".into()))?;
            let (na, nm) = (a + step.beta[0], m + step.beta[1]);
            let c1 = cost(&u, y, weights, na, nm);
            step_small = step.beta[0].abs() <= 1e-13 * a.abs().max(1e-300)
                && step.beta[1].abs() <= 1e-13 * m.abs().max(1.0);
            if c1.is_finite() && c1 <= c0 {
                accepted = c1 < c0;
                a = na;
                m = nm;
                let improved = c0 - c1;
                c0 = c1;
                lambda = (lambda / 10.0).max(1e-12);
                if improved <= 1e-15 * c0 {
                    step_small = true;
                }
                break;
            }
            lambda *= 10.0;
        }
        if step_small || !accepted {
            break;
        }
    }
    if !(a.is_finite() && m.is_finite()) {
        return Err(singular("the iteration diverged".into()));
    }
    // Covariance and leverage at the optimum.
    let mut jac = DMatrix::zeros(n, 2);
    let mut fitted = vec![0.0; n];
    for i in 0..n {
        let (f, da, dm) = model(u[i], a, m);
        jac[(i, 0)] = da;
        jac[(i, 1)] = dm;
        fitted[i] = f;
    }
    let fin = weighted_ls(&jac, y, weights)
        .map_err(|_| singular("the Jacobian at the optimum is rank deficient".into()))?;
    let sm = scale.powf(-m);
    let c = a * sm;
    // G = ∂(c, m)/∂(a, m).
    let g = [[sm, -a * sm * scale.ln()], [0.0, 1.0]];
    let ainv = &fin.xtwx_inv;
    let mut cov = vec![vec![0.0; 2]; 2];
    for (i, row) in cov.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..2)
                .flat_map(|k| (0..2).map(move |l| (k, l)))
                .map(|(k, l)| g[i][k] * ainv[(k, l)] * g[j][l])
                .sum();
        }
    }
    Ok(RawFit {
        coefficients: vec![c, m],
        xtwx_inv: cov,
        fitted,
        leverage: fin.leverage,
        condition: fin.condition,
    })
}
