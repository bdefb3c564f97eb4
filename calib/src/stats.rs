//! Goodness-of-fit statistics and per-point diagnostics of a (weighted) least-squares fit.
//!
//! Definitions follow statsmodels (OLS/WLS results and `OLSInfluence`), which
//! `scripts/reference/calib_reference.py` uses for the reference values:
//! * log-likelihood `ℓ = −n/2·(ln 2π + ln(SSE/n) + 1) + ½·Σ ln wᵢ`;
//! * `AIC = −2ℓ + 2p`, `BIC = −2ℓ + p·ln n`, `AICc = AIC + 2p(p+1)/(n−p−1)` with p the number
//!   of regression parameters (σ² not counted, as statsmodels);
//! * centred `R² = 1 − SSE/Σwᵢ(yᵢ−ȳ_w)²`, uncentred `R² = 1 − SSE/Σwᵢyᵢ²`;
//! * `rmse = √(SSE/n)`, residual standard error `s = √(SSE/(n−p))`;
//! * `PRESS = Σ wᵢ (eᵢ/(1−hᵢ))²`, Durbin–Watson on √wᵢ·eᵢ in input order;
//! * internally studentised `rᵢ = √wᵢ·eᵢ/(s√(1−hᵢ))`, externally studentised with the
//!   leave-one-out s₍ᵢ₎, Cook's distance `Dᵢ = rᵢ²·hᵢ/(p(1−hᵢ))`.
//!
//! Flags: leverage > 2p/n, Cook's D > 4/n, |external studentised| > 2.

use serde::Serialize;

/// Fit-wide statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitStats {
    /// Weighted sum of squared residuals, N².
    pub sse_n2: f64,
    /// Centred R².
    pub r2_centred: f64,
    /// Uncentred R² (about zero).
    pub r2_uncentred: f64,
    /// √(SSE/n), N.
    pub rmse_n: f64,
    /// √(SSE/(n−p)), N.
    pub residual_std_error_n: f64,
    /// Gaussian log-likelihood.
    pub log_likelihood: f64,
    /// Akaike information criterion.
    pub aic: f64,
    /// Small-sample AIC (infinite when n ≤ p + 1).
    pub aicc: f64,
    /// Bayesian information criterion.
    pub bic: f64,
    /// Leave-one-out prediction error sum of squares, N².
    pub press_n2: f64,
    /// Durbin–Watson statistic (input order).
    pub durbin_watson: f64,
}

/// Diagnostics of one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointDiag {
    /// Source line of the point.
    pub line: u64,
    /// RPM, rev/min.
    pub rpm: f64,
    /// Measured thrust, N.
    pub thrust_n: f64,
    /// Fitted thrust, N.
    pub fitted_n: f64,
    /// Residual, N.
    pub residual_n: f64,
    /// Weight used (1 when unweighted).
    pub weight: f64,
    /// Leverage hᵢᵢ.
    pub leverage: f64,
    /// Internally studentised residual.
    pub studentized_internal: f64,
    /// Externally studentised residual.
    pub studentized_external: f64,
    /// Cook's distance.
    pub cooks_d: f64,
    /// Why the point is flagged (empty if not).
    pub flags: Vec<&'static str>,
}

/// Inputs of [`compute`].
pub(crate) struct StatInput<'a> {
    pub rpm: &'a [f64],
    pub y: &'a [f64],
    pub fitted: &'a [f64],
    pub weights: Option<&'a [f64]>,
    pub leverage: &'a [f64],
    pub lines: &'a [u64],
    pub p: usize,
}

pub(crate) fn compute(inp: &StatInput<'_>) -> (FitStats, Vec<PointDiag>) {
    let n = inp.y.len();
    let nf = n as f64;
    let pf = inp.p as f64;
    let w = |i: usize| inp.weights.map_or(1.0, |w| w[i]);
    let e: Vec<f64> = (0..n).map(|i| inp.y[i] - inp.fitted[i]).collect();
    let we: Vec<f64> = (0..n).map(|i| w(i).sqrt() * e[i]).collect();
    let sse: f64 = we.iter().map(|v| v * v).sum();
    let sw: f64 = (0..n).map(w).sum();
    let ybar = (0..n).map(|i| w(i) * inp.y[i]).sum::<f64>() / sw;
    let sst_c: f64 = (0..n).map(|i| w(i) * (inp.y[i] - ybar).powi(2)).sum();
    let sst_u: f64 = (0..n).map(|i| w(i) * inp.y[i] * inp.y[i]).sum();
    let dof = nf - pf;
    let s2 = sse / dof;
    let s = s2.sqrt();
    let sum_log_w: f64 = (0..n).map(|i| w(i).ln()).sum();
    let llf =
        -nf / 2.0 * ((2.0 * std::f64::consts::PI).ln() + (sse / nf).ln() + 1.0) + 0.5 * sum_log_w;
    let aic = -2.0 * llf + 2.0 * pf;
    let aicc = if nf - pf - 1.0 > 0.0 {
        aic + 2.0 * pf * (pf + 1.0) / (nf - pf - 1.0)
    } else {
        f64::INFINITY
    };
    let bic = -2.0 * llf + pf * nf.ln();
    let press: f64 = (0..n)
        .map(|i| w(i) * (e[i] / (1.0 - inp.leverage[i])).powi(2))
        .sum();
    let dw_num: f64 = we.windows(2).map(|p| (p[1] - p[0]).powi(2)).sum();
    let durbin_watson = dw_num / sse;
    let lev_limit = 2.0 * pf / nf;
    let cook_limit = 4.0 / nf;
    let points = (0..n)
        .map(|i| {
            let h = inp.leverage[i];
            let r = we[i] / (s * (1.0 - h).sqrt());
            let s_i2 = (dof * s2 - we[i] * we[i] / (1.0 - h)) / (dof - 1.0);
            let t = we[i] / (s_i2.sqrt() * (1.0 - h).sqrt());
            let d = r * r * h / (pf * (1.0 - h));
            let mut flags = Vec::new();
            if h > lev_limit {
                flags.push("leverage > 2p/n");
            }
            if d > cook_limit {
                flags.push("Cook's D > 4/n");
            }
            if t.abs() > 2.0 {
                flags.push("|studentised| > 2");
            }
            PointDiag {
                line: inp.lines[i],
                rpm: inp.rpm[i],
                thrust_n: inp.y[i],
                fitted_n: inp.fitted[i],
                residual_n: e[i],
                weight: w(i),
                leverage: h,
                studentized_internal: r,
                studentized_external: t,
                cooks_d: d,
                flags,
            }
        })
        .collect();
    (
        FitStats {
            sse_n2: sse,
            r2_centred: 1.0 - sse / sst_c,
            r2_uncentred: 1.0 - sse / sst_u,
            rmse_n: (sse / nf).sqrt(),
            residual_std_error_n: s,
            log_likelihood: llf,
            aic,
            aicc,
            bic,
            press_n2: press,
            durbin_watson,
        },
        points,
    )
}
