//! Model comparison: fit every family, rank by AICc, with ΔAICc, Akaike weights and PRESS.

use serde::Serialize;

use crate::error::CalibError;
use crate::fit::{Fit, FitInput, FitOptions, fit};
use crate::model::ModelKind;

/// One row of the comparison table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelRow {
    /// Family.
    pub model: ModelKind,
    /// Parameters.
    pub params: usize,
    /// SSE, N².
    pub sse_n2: f64,
    /// √(SSE/n), N.
    pub rmse_n: f64,
    /// R² (centred with an intercept, uncentred without).
    pub r2: f64,
    /// AIC.
    pub aic: f64,
    /// AICc.
    pub aicc: f64,
    /// BIC.
    pub bic: f64,
    /// AICc − min AICc.
    pub delta_aicc: f64,
    /// exp(−Δ/2) normalised.
    pub akaike_weight: f64,
    /// Leave-one-out PRESS, N².
    pub press_n2: f64,
}

/// All fits, best (lowest AICc) first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Table rows, ascending AICc.
    pub rows: Vec<ModelRow>,
    /// Fits in the same order.
    #[serde(skip)]
    pub fits: Vec<Fit>,
    /// Families that could not be fitted, with why.
    pub failed: Vec<(ModelKind, String)>,
}

impl Comparison {
    /// The best fit.
    pub fn best(&self) -> Option<&Fit> {
        self.fits.first()
    }

    /// The fit of one family, if it succeeded.
    pub fn get(&self, model: ModelKind) -> Option<&Fit> {
        self.fits.iter().find(|f| f.model == model)
    }
}

/// Reported R²: centred with an intercept, uncentred without (labelled by the caller).
pub fn reported_r2(f: &Fit) -> f64 {
    if f.model.has_intercept() {
        f.stats.r2_centred
    } else {
        f.stats.r2_uncentred
    }
}

/// Fits every family; an error only if none could be fitted (the first family's error).
pub fn compare(inp: &FitInput<'_>, opts: &FitOptions) -> Result<Comparison, CalibError> {
    let mut fits = Vec::new();
    let mut failed = Vec::new();
    let mut first_err = None;
    for m in ModelKind::ALL {
        match fit(inp, m, opts) {
            Ok(f) => fits.push(f),
            Err(e) => {
                failed.push((m, e.to_string()));
                first_err.get_or_insert(e);
            }
        }
    }
    if fits.is_empty() {
        return Err(first_err.unwrap_or_else(|| CalibError::Usage("no model".into())));
    }
    fits.sort_by(|a, b| a.stats.aicc.total_cmp(&b.stats.aicc));
    let best = fits[0].stats.aicc;
    let raw: Vec<f64> = fits
        .iter()
        .map(|f| (-(f.stats.aicc - best) / 2.0).exp())
        .collect();
    let total: f64 = raw.iter().sum();
    let rows = fits
        .iter()
        .zip(&raw)
        .map(|(f, w)| ModelRow {
            model: f.model,
            params: f.coefficients.len(),
            sse_n2: f.stats.sse_n2,
            rmse_n: f.stats.rmse_n,
            r2: reported_r2(f),
            aic: f.stats.aic,
            aicc: f.stats.aicc,
            bic: f.stats.bic,
            delta_aicc: f.stats.aicc - best,
            akaike_weight: w / total,
            press_n2: f.stats.press_n2,
        })
        .collect();
    Ok(Comparison { rows, fits, failed })
}
