//! Power law `T = c·nᵐ` by Levenberg–Marquardt.
//!
//! Solved as `T = a·uᵐ` with u = n/n_max (a = c·n_maxᵐ, well scaled), started from the
//! least-squares line of ln T on ln u over the points with n > 0 and T > 0. Each step solves
//! the damped problem `[√W·J; √λ·D] δ = [√W·r; 0]` by QR (D² = diag(JᵀWJ), Marquardt
//! scaling), reduced to `[R; √λ·D] δ = [Qᵀ√W·r; 0]` after one QR of √W·J per iteration. At the optimum the covariance of (a, m) comes from the QR of √W·J and is mapped
//! to (c, m) with the Jacobian of `c = a·n_max⁻ᵐ`. A stopped fan (n = 0) gives T = 0 and a
//! zero gradient, as the core's `ThrustModel::Power`.

use nalgebra::{DMatrix, DVector};

use crate::error::CalibError;
use crate::fit::{FitInput, RawFit};
use crate::linalg::weighted_ls;

const MAX_ITER: usize = 200;

/// Value and derivatives at one point, from ln u (`None` for u = 0, a stopped fan).
fn model(ln_u: Option<f64>, a: f64, m: f64) -> (f64, f64, f64) {
    match ln_u {
        None => (0.0, 0.0, 0.0),
        Some(l) => {
            let um = (m * l).exp();
            (a * um, um, a * um * l)
        }
    }
}

/// Weighted SSE at (a, m); fills `um` with uᵐ (0 for a stopped fan) for reuse in the Jacobian.
fn cost(
    ln_u: &[Option<f64>],
    y: &[f64],
    w: Option<&[f64]>,
    a: f64,
    m: f64,
    um: &mut Vec<f64>,
) -> f64 {
    um.clear();
    um.extend(ln_u.iter().map(|l| l.map_or(0.0, |l| (m * l).exp())));
    um.iter()
        .zip(y)
        .enumerate()
        .map(|(i, (&p, &yi))| {
            let r = yi - a * p;
            w.map_or(1.0, |w| w[i]) * r * r
        })
        .sum()
}

/// Levenberg–Marquardt from (a, m); returns the optimum.
fn lm(
    ln_u: &[Option<f64>],
    y: &[f64],
    weights: Option<&[f64]>,
    (mut a, mut m): (f64, f64),
) -> Result<(f64, f64), ()> {
    let n = y.len();
    let mut um = Vec::with_capacity(n);
    let mut um_trial = Vec::with_capacity(n);
    let mut c0 = cost(ln_u, y, weights, a, m, &mut um);
    let mut lambda = 1e-3;
    let sw = |i: usize| weights.map_or(1.0, |w| w[i]).sqrt();
    for _ in 0..MAX_ITER {
        // Weighted Jacobian and residuals; QR once per iteration. Every damped step for a new λ
        // is then the small problem [R; √λ·D] δ = [Qᵀr; 0] (the same least-squares solution as
        // the full augmented system, since Q is orthogonal), so trying λ costs O(1), not O(n).
        let mut jac = DMatrix::zeros(n, 2);
        let mut rhs = DVector::zeros(n);
        let mut d2 = [0.0; 2];
        for i in 0..n {
            let (da, dm) = (um[i], a * um[i] * ln_u[i].unwrap_or(0.0));
            let f = a * da;
            let s = sw(i);
            jac[(i, 0)] = s * da;
            jac[(i, 1)] = s * dm;
            rhs[i] = s * (y[i] - f);
            d2[0] += (s * da).powi(2);
            d2[1] += (s * dm).powi(2);
        }
        let qr = jac.qr();
        qr.q_tr_mul(&mut rhs);
        let r = qr.r();
        let mut accepted = false;
        let mut converged = false;
        for _ in 0..30 {
            let small = DMatrix::from_row_slice(
                4,
                2,
                &[
                    r[(0, 0)],
                    r[(0, 1)],
                    0.0,
                    r[(1, 1)],
                    (lambda * d2[0]).sqrt(),
                    0.0,
                    0.0,
                    (lambda * d2[1]).sqrt(),
                ],
            );
            let step =
                weighted_ls(&small, &[rhs[0], rhs[1], 0.0, 0.0], None, false).map_err(|_| ())?;
            let (da, dm) = (step.beta[0], step.beta[1]);
            // A step this small changes nothing that is reported: converged, without paying
            // for another pass over the data.
            if da.abs() <= 1e-10 * a.abs().max(1e-300) && dm.abs() <= 1e-10 * m.abs().max(1.0) {
                converged = true;
                break;
            }
            let (na, nm) = (a + da, m + dm);
            let c1 = cost(ln_u, y, weights, na, nm, &mut um_trial);
            if c1.is_finite() && c1 <= c0 {
                accepted = c1 < c0;
                converged = c0 - c1 <= 1e-13 * c1;
                std::mem::swap(&mut um, &mut um_trial);
                a = na;
                m = nm;
                c0 = c1;
                lambda = (lambda / 10.0).max(1e-12);
                break;
            }
            lambda *= 10.0;
        }
        if converged || !accepted {
            break;
        }
    }
    Ok((a, m))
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
    let ln_u: Vec<Option<f64>> = u.iter().map(|&v| (v > 0.0).then(|| v.ln())).collect();
    let y = inp.thrust_n;
    // Log–log start.
    let pos: Vec<usize> = (0..n).filter(|&i| u[i] > 0.0 && y[i] > 0.0).collect();
    let xl = DMatrix::from_fn(
        pos.len(),
        2,
        |i, j| if j == 0 { 1.0 } else { u[pos[i]].ln() },
    );
    let yl: Vec<f64> = pos.iter().map(|&i| y[i].ln()).collect();
    let start = weighted_ls(&xl, &yl, None, false).map_err(|_| {
        singular("the log-log start needs at least two distinct RPM with positive thrust".into())
    })?;
    let mut start = (start.beta[0].exp(), start.beta[1]);
    // Large sweeps: converge first on an evenly strided subsample (≤ 2000 points), then refine
    // on all points; the full-data iterations are then one or two.
    if n > 4000 {
        let stride = n / 2000;
        let idx: Vec<usize> = (0..n).step_by(stride).collect();
        let ls: Vec<Option<f64>> = idx.iter().map(|&i| ln_u[i]).collect();
        let ys: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
        let ws: Option<Vec<f64>> = weights.map(|w| idx.iter().map(|&i| w[i]).collect());
        if let Ok(s) = lm(&ls, &ys, ws.as_deref(), start) {
            start = s;
        }
    }
    let (a, m) = lm(&ln_u, y, weights, start)
        .map_err(|_| singular("the Jacobian is rank deficient".into()))?;
    if !(a.is_finite() && m.is_finite()) {
        return Err(singular("the iteration diverged".into()));
    }
    // Covariance and leverage at the optimum.
    let mut jac = DMatrix::zeros(n, 2);
    let mut fitted = vec![0.0; n];
    for i in 0..n {
        let (f, da, dm) = model(ln_u[i], a, m);
        jac[(i, 0)] = da;
        jac[(i, 1)] = dm;
        fitted[i] = f;
    }
    let fin = weighted_ls(&jac, y, weights, true)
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
