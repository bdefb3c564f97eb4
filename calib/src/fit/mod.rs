//! Fitting a thrust law to rig points: coefficients in SI (N per rev/minᵏ), their covariance,
//! confidence intervals, statistics, diagnostics and prediction intervals.
//!
//! Linear-in-parameters models are solved by QR on a design whose RPM is scaled by its maximum
//! (`linalg`); the power law by Levenberg–Marquardt from a log–log start (`power`); the Huber
//! refit by IRLS (`robust`). The fit converts to the core's
//! [`firmware_core::calibration::Calibration`] whose delta-method prediction interval equals
//! [`Fit::predict`] (tested). No panics: bad data come back as [`CalibError`].

mod linear;
mod power;
mod robust;

use std::path::Path;

use firmware_core::calibration::{Calibration, ThrustModel};
use serde::Serialize;

use crate::core_map::{self, LawShape, LawUncertainty};
use crate::error::CalibError;
use crate::input::RigData;
use crate::model::ModelKind;
use crate::stats::{self, FitStats, PointDiag};
use crate::tdist::t975;
pub use robust::{HUBER_T, RobustInfo};

/// Points to fit, in SI.
#[derive(Debug, Clone, Copy)]
pub struct FitInput<'a> {
    /// Names the data in errors.
    pub path: &'a Path,
    /// Speeds, rev/min.
    pub rpm: &'a [f64],
    /// Thrusts, N.
    pub thrust_n: &'a [f64],
    /// Source lines (same length), for diagnostics.
    pub lines: &'a [u64],
}

/// How to fit.
#[derive(Debug, Clone, Default)]
pub struct FitOptions {
    /// Prior weights (e.g. [`RigData::inverse_variance_weights`]), mean 1.
    pub weights: Option<Vec<f64>>,
    /// Huber IRLS refit.
    pub robust: bool,
}

/// A fitted thrust law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// Model family.
    pub model: ModelKind,
    /// Term names in parameter order.
    pub terms: Vec<String>,
    /// Coefficients, SI (N per rev/minᵏ; power law: c in N/(rev/min)ᵐ and m).
    pub coefficients: Vec<f64>,
    /// Parameter covariance (s²·(XᵀWX)⁻¹), same order.
    pub covariance: Vec<Vec<f64>>,
    /// Standard errors.
    pub std_errors: Vec<f64>,
    /// 95 % confidence intervals `[low, high]`.
    pub ci95: Vec<[f64; 2]>,
    /// `t_{0.975, dof}`.
    pub t_quantile: f64,
    /// Points.
    pub n: usize,
    /// Residual degrees of freedom n − p.
    pub dof: usize,
    /// s², N².
    pub residual_variance_n2: f64,
    /// Whether the fit was weighted (prior or robust weights).
    pub weighted: bool,
    /// Condition number of the scaled weighted design (or Jacobian).
    pub condition_number: f64,
    /// Statistics.
    pub stats: FitStats,
    /// Per-point diagnostics.
    pub points: Vec<PointDiag>,
    /// RPM range of the data, rev/min.
    pub rpm_range: [f64; 2],
    /// Huber refit details, when robust.
    pub robust: Option<RobustInfo>,
}

/// Thrust at one RPM with its intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Prediction {
    /// RPM, rev/min.
    pub rpm: f64,
    /// Model thrust, N (not clamped).
    pub thrust_n: f64,
    /// Half-width of the 95 % confidence interval of the mean, N.
    pub ci_half_n: f64,
    /// Half-width of the 95 % prediction interval of one new measurement, N.
    pub pi_half_n: f64,
    /// Outside the fitted RPM range.
    pub extrapolated: bool,
}

/// What a model-specific solver returns.
pub(crate) struct RawFit {
    pub coefficients: Vec<f64>,
    /// (XᵀWX)⁻¹ in SI parameterisation.
    pub xtwx_inv: Vec<Vec<f64>>,
    pub fitted: Vec<f64>,
    pub leverage: Vec<f64>,
    pub condition: f64,
}

/// Fits `model` to rig data.
pub fn fit_rig(data: &RigData, model: ModelKind, opts: &FitOptions) -> Result<Fit, CalibError> {
    let rpm = data.rpm();
    let t = data.thrust_n();
    let lines: Vec<u64> = data.points.iter().map(|p| p.line).collect();
    fit(
        &FitInput {
            path: &data.meta.path,
            rpm: &rpm,
            thrust_n: &t,
            lines: &lines,
        },
        model,
        opts,
    )
}

/// Fits `model` to points.
pub fn fit(inp: &FitInput<'_>, model: ModelKind, opts: &FitOptions) -> Result<Fit, CalibError> {
    let p = model.param_count();
    let n = inp.rpm.len();
    if n < p + 1 {
        return Err(CalibError::TooFewPoints {
            path: inp.path.to_path_buf(),
            model: model.name().into(),
            params: p,
            points: n,
        });
    }
    if opts.robust {
        robust::fit_huber(inp, model, opts.weights.as_deref())
    } else {
        fit_weighted(inp, model, opts.weights.as_deref(), None)
    }
}

pub(crate) fn solve(
    inp: &FitInput<'_>,
    model: ModelKind,
    weights: Option<&[f64]>,
) -> Result<RawFit, CalibError> {
    match model.powers() {
        Some(powers) => linear::solve(inp, model, powers, weights),
        None => power::solve(inp, weights),
    }
}

pub(crate) fn fit_weighted(
    inp: &FitInput<'_>,
    model: ModelKind,
    weights: Option<&[f64]>,
    robust: Option<RobustInfo>,
) -> Result<Fit, CalibError> {
    let raw = solve(inp, model, weights)?;
    Ok(finish(inp, model, weights, raw, robust))
}

fn finish(
    inp: &FitInput<'_>,
    model: ModelKind,
    weights: Option<&[f64]>,
    raw: RawFit,
    robust: Option<RobustInfo>,
) -> Fit {
    let p = model.param_count();
    let n = inp.rpm.len();
    let (st, points) = stats::compute(&stats::StatInput {
        rpm: inp.rpm,
        y: inp.thrust_n,
        fitted: &raw.fitted,
        weights,
        leverage: &raw.leverage,
        lines: inp.lines,
        p,
    });
    let dof = n - p;
    let s2 = st.sse_n2 / dof as f64;
    let covariance: Vec<Vec<f64>> = raw
        .xtwx_inv
        .iter()
        .map(|row| row.iter().map(|v| v * s2).collect())
        .collect();
    let std_errors: Vec<f64> = (0..p).map(|i| covariance[i][i].max(0.0).sqrt()).collect();
    let t = t975(dof);
    let ci95 = raw
        .coefficients
        .iter()
        .zip(&std_errors)
        .map(|(c, se)| [c - t * se, c + t * se])
        .collect();
    let (lo, hi) = inp
        .rpm
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
            (a.min(r), b.max(r))
        });
    Fit {
        model,
        terms: model.terms(),
        coefficients: raw.coefficients,
        covariance,
        std_errors,
        ci95,
        t_quantile: t,
        n,
        dof,
        residual_variance_n2: s2,
        weighted: weights.is_some(),
        condition_number: raw.condition,
        stats: st,
        points,
        rpm_range: [lo, hi],
        robust,
    }
}

impl Fit {
    /// Model value at `rpm`, N.
    pub fn eval(&self, rpm: f64) -> f64 {
        match self.model.powers() {
            Some(powers) => powers
                .iter()
                .zip(&self.coefficients)
                .map(|(&k, c)| c * rpm.powi(i32::from(k)))
                .sum(),
            None => {
                if rpm <= 0.0 {
                    0.0
                } else {
                    self.coefficients[0] * rpm.powf(self.coefficients[1])
                }
            }
        }
    }

    fn gradient(&self, rpm: f64) -> Vec<f64> {
        match self.model.powers() {
            Some(powers) => powers.iter().map(|&k| rpm.powi(i32::from(k))).collect(),
            None => {
                if rpm <= 0.0 {
                    vec![0.0, 0.0]
                } else {
                    let nm = rpm.powf(self.coefficients[1]);
                    vec![nm, self.coefficients[0] * nm * rpm.ln()]
                }
            }
        }
    }

    /// Thrust at `rpm` with 95 % confidence and prediction half-widths (delta method; a new
    /// measurement is taken to have weight 1).
    pub fn predict(&self, rpm: f64) -> Prediction {
        let g = self.gradient(rpm);
        let mut var_mean = 0.0;
        for (i, gi) in g.iter().enumerate() {
            for (j, gj) in g.iter().enumerate() {
                var_mean += gi * self.covariance[i][j] * gj;
            }
        }
        let var_mean = var_mean.max(0.0);
        Prediction {
            rpm,
            thrust_n: self.eval(rpm),
            ci_half_n: self.t_quantile * var_mean.sqrt(),
            pi_half_n: self.t_quantile * (var_mean + self.residual_variance_n2).sqrt(),
            extrapolated: rpm < self.rpm_range[0] || rpm > self.rpm_range[1],
        }
    }

    /// The core's calibration: same law, valid range and uncertainty.
    pub fn calibration(&self) -> Calibration {
        let unc = LawUncertainty {
            covariance: &self.covariance,
            residual_variance_n2: self.residual_variance_n2,
            t_quantile: self.t_quantile,
        };
        // A fitted family always fits the core (degree ≤ 2, matching lengths).
        core_map::build(
            &LawShape::of(self.model),
            &self.coefficients,
            Some(unc),
            self.rpm_range[0],
            self.rpm_range[1],
        )
        .unwrap_or(Calibration {
            model: ThrustModel::Square { k: f64::NAN },
            rpm_min: self.rpm_range[0],
            rpm_max: self.rpm_range[1],
            uncertainty: None,
        })
    }
}
