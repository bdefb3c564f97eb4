//! Huber M-estimation by iteratively reweighted least squares, as statsmodels `RLM` with
//! `HuberT(t = 1.345)` and the MAD scale about zero (`median|eᵢ|/0.6745`), re-estimated every
//! iteration. Points are never dropped: a down-weighted point keeps its row with its Huber
//! weight (< 1), and every such point is listed in [`RobustInfo::downweighted`].

use serde::Serialize;

use crate::error::CalibError;
use crate::fit::{Fit, FitInput, fit_weighted, solve};
use crate::model::ModelKind;

/// Huber tuning constant (95 % efficiency at the normal).
pub const HUBER_T: f64 = 1.345;
/// Φ⁻¹(3/4), the MAD normalisation.
const MAD_C: f64 = 0.674_489_750_196_081_7;
const MAX_ITER: usize = 500;

/// A point whose Huber weight is below 1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Downweighted {
    /// Source line.
    pub line: u64,
    /// RPM, rev/min.
    pub rpm: f64,
    /// Huber weight in (0, 1).
    pub weight: f64,
}

/// Details of a Huber refit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustInfo {
    /// Tuning constant.
    pub tuning: f64,
    /// Final robust scale, N.
    pub scale_n: f64,
    /// IRLS iterations.
    pub iterations: usize,
    /// Whether the coefficients settled (relative change < 1e-10).
    pub converged: bool,
    /// The robust scale collapsed (below 1e-9 of the RMS thrust): part of the data lies
    /// exactly on one curve, typical of values computed from a line rather than measured.
    pub degenerate: bool,
    /// Final Huber weights, one per point.
    pub huber_weights: Vec<f64>,
    /// Points with weight < 1.
    pub downweighted: Vec<Downweighted>,
}

fn median_abs(v: &[f64]) -> f64 {
    let mut a: Vec<f64> = v.iter().map(|x| x.abs()).collect();
    a.sort_by(f64::total_cmp);
    let n = a.len();
    if n == 0 {
        0.0
    } else if n % 2 == 1 {
        a[n / 2]
    } else {
        0.5 * (a[n / 2 - 1] + a[n / 2])
    }
}

pub(crate) fn fit_huber(
    inp: &FitInput<'_>,
    model: ModelKind,
    prior: Option<&[f64]>,
) -> Result<Fit, CalibError> {
    let n = inp.rpm.len();
    let prior_w = |i: usize| prior.map_or(1.0, |w| w[i]);
    let resid = |fitted: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| prior_w(i).sqrt() * (inp.thrust_n[i] - fitted[i]))
            .collect::<Vec<_>>()
    };
    let mut raw = solve(inp, model, prior)?;
    let mut e = resid(&raw.fitted);
    let mut scale = median_abs(&e) / MAD_C;
    let mut hw = vec![1.0; n];
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_ITER && scale > 0.0 {
        hw = e
            .iter()
            .map(|&r| {
                let z = (r / scale).abs();
                if z <= HUBER_T { 1.0 } else { HUBER_T / z }
            })
            .collect();
        let w: Vec<f64> = (0..n).map(|i| prior_w(i) * hw[i]).collect();
        let next = solve(inp, model, Some(&w))?;
        iterations += 1;
        let change = next
            .coefficients
            .iter()
            .zip(&raw.coefficients)
            .map(|(a, b)| (a - b).abs() / b.abs().max(1e-300))
            .fold(0.0, f64::max);
        raw = next;
        e = resid(&raw.fitted);
        scale = median_abs(&e) / MAD_C;
        if change < 1e-10 {
            converged = true;
            break;
        }
    }
    let w: Vec<f64> = (0..n).map(|i| prior_w(i) * hw[i]).collect();
    let downweighted = (0..n)
        .filter(|&i| hw[i] < 1.0)
        .map(|i| Downweighted {
            line: inp.lines[i],
            rpm: inp.rpm[i],
            weight: hw[i],
        })
        .collect();
    let rms_y = (inp.thrust_n.iter().map(|y| y * y).sum::<f64>() / n.max(1) as f64).sqrt();
    let info = RobustInfo {
        degenerate: scale <= 1e-9 * rms_y,
        tuning: HUBER_T,
        scale_n: scale,
        iterations,
        converged,
        huber_weights: hw,
        downweighted,
    };
    fit_weighted(inp, model, Some(&w), Some(info))
}
