//! The one mapping from a fitted or fixed law (terms, coefficients, covariance) to the core's
//! [`Calibration`]; used by [`crate::fit::Fit::calibration`] and by the calib.toml loader.

use firmware_core::calibration::{
    Calibration, FitUncertainty, MAX_DEGREE, MAX_PARAMS, ThrustModel,
};

use crate::model::ModelKind;

/// The shape of a law in terms the core knows.
#[derive(Debug, Clone, PartialEq)]
pub enum LawShape {
    /// `Σ βⱼ·n^pⱼ` with the given powers (each ≤ [`MAX_DEGREE`]).
    Polynomial(Vec<u8>),
    /// `k·n²`.
    Square,
    /// `c·nᵐ`.
    Power,
}

impl LawShape {
    /// Shape of a model family.
    pub fn of(model: ModelKind) -> LawShape {
        match model {
            ModelKind::Square => LawShape::Square,
            ModelKind::Power => LawShape::Power,
            m => LawShape::Polynomial(m.powers().unwrap_or(&[]).to_vec()),
        }
    }

    /// Parameter count.
    pub fn param_count(&self) -> usize {
        match self {
            LawShape::Polynomial(p) => p.len(),
            LawShape::Square => 1,
            LawShape::Power => 2,
        }
    }
}

/// Uncertainty part of a law, in the law's parameter order.
#[derive(Debug, Clone, PartialEq)]
pub struct LawUncertainty<'a> {
    /// Covariance, p×p.
    pub covariance: &'a [Vec<f64>],
    /// s², N².
    pub residual_variance_n2: f64,
    /// t quantile.
    pub t_quantile: f64,
}

/// Builds the core calibration; `None` if the shape does not fit the core (power above
/// [`MAX_DEGREE`], wrong lengths).
pub fn build(
    shape: &LawShape,
    coefficients: &[f64],
    uncertainty: Option<LawUncertainty<'_>>,
    rpm_min: f64,
    rpm_max: f64,
) -> Option<Calibration> {
    let p = shape.param_count();
    if coefficients.len() != p {
        return None;
    }
    // Index of each parameter in the core's gradient order.
    let slots: Vec<usize> = match shape {
        LawShape::Polynomial(powers) => powers.iter().map(|&k| usize::from(k)).collect(),
        LawShape::Square => vec![0],
        LawShape::Power => vec![0, 1],
    };
    if slots.iter().any(|&s| s >= MAX_PARAMS) {
        return None;
    }
    let model = match shape {
        LawShape::Polynomial(powers) => {
            let mut coeffs = [0.0; MAX_PARAMS];
            for (&s, &c) in slots.iter().zip(coefficients) {
                coeffs[s] = c;
            }
            let degree = powers.iter().copied().max().unwrap_or(0);
            if usize::from(degree) > MAX_DEGREE {
                return None;
            }
            ThrustModel::Polynomial { coeffs, degree }
        }
        LawShape::Square => ThrustModel::Square { k: coefficients[0] },
        LawShape::Power => ThrustModel::Power {
            c: coefficients[0],
            m: coefficients[1],
        },
    };
    let uncertainty = match uncertainty {
        None => None,
        Some(u) => {
            if u.covariance.len() != p || u.covariance.iter().any(|r| r.len() != p) {
                return None;
            }
            let mut cov = [[0.0; MAX_PARAMS]; MAX_PARAMS];
            for (i, &si) in slots.iter().enumerate() {
                for (j, &sj) in slots.iter().enumerate() {
                    cov[si][sj] = u.covariance[i][j];
                }
            }
            Some(FitUncertainty {
                covariance: cov,
                residual_variance_n2: u.residual_variance_n2,
                t_quantile: u.t_quantile,
            })
        }
    };
    Some(Calibration {
        model,
        rpm_min,
        rpm_max,
        uncertainty,
    })
}
