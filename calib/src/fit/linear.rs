//! Linear-in-parameters laws `T = Σ βⱼ·n^pⱼ`, solved on u = n/n_max so the design columns are
//! of order one, then unscaled: βⱼ = β̃ⱼ/n_maxᵖʲ, Cᵢⱼ = C̃ᵢⱼ/(n_maxᵖⁱ·n_maxᵖʲ).

use nalgebra::DMatrix;

use crate::error::CalibError;
use crate::fit::{FitInput, RawFit};
use crate::linalg::weighted_ls;
use crate::model::ModelKind;

pub(crate) fn solve(
    inp: &FitInput<'_>,
    model: ModelKind,
    powers: &[u8],
    weights: Option<&[f64]>,
) -> Result<RawFit, CalibError> {
    let n = inp.rpm.len();
    let p = powers.len();
    let scale = inp.rpm.iter().fold(0.0_f64, |a, &r| a.max(r.abs()));
    let singular = |message: String| CalibError::Singular {
        path: inp.path.to_path_buf(),
        model: model.name().into(),
        message,
    };
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(singular("every RPM is zero".into()));
    }
    let x = DMatrix::from_fn(n, p, |i, j| (inp.rpm[i] / scale).powi(i32::from(powers[j])));
    let ls = weighted_ls(&x, inp.thrust_n, weights).map_err(|e| {
        singular(format!(
            "the design is rank deficient (condition number {:.3e}); too few distinct RPM values?",
            e.condition
        ))
    })?;
    let fitted = (0..n)
        .map(|i| (0..p).map(|j| x[(i, j)] * ls.beta[j]).sum())
        .collect();
    let f: Vec<f64> = powers.iter().map(|&k| scale.powi(i32::from(k))).collect();
    let coefficients = (0..p).map(|j| ls.beta[j] / f[j]).collect();
    let xtwx_inv = (0..p)
        .map(|i| {
            (0..p)
                .map(|j| ls.xtwx_inv[(i, j)] / (f[i] * f[j]))
                .collect()
        })
        .collect();
    Ok(RawFit {
        coefficients,
        xtwx_inv,
        fitted,
        leverage: ls.leverage,
        condition: ls.condition,
    })
}
