//! The thrust-law families that can be fitted, named as on the command line.
//!
//! n is mechanical rev/min, T is N (equations.md §1: static thrust ∝ ρ·n²·D⁴·C_T, so the
//! thesis's straight line is the wrong shape; the other families test that).

use serde::{Deserialize, Serialize};

use crate::error::CalibError;

/// A model family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// `T = a + b·n` (the thesis's shape).
    Linear,
    /// `T = a + b·n + k·n²`.
    Quadratic,
    /// `T = b·n + k·n²` (through the origin).
    LinearSquare,
    /// `T = k·n²` (momentum/propeller law).
    Square,
    /// `T = c·nᵐ` (nonlinear least squares).
    Power,
}

impl ModelKind {
    /// Every family, in the order of the comparison table.
    pub const ALL: [ModelKind; 5] = [
        ModelKind::Linear,
        ModelKind::Quadratic,
        ModelKind::LinearSquare,
        ModelKind::Square,
        ModelKind::Power,
    ];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Quadratic => "quadratic",
            ModelKind::LinearSquare => "linear-square",
            ModelKind::Square => "square",
            ModelKind::Power => "power",
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Result<ModelKind, CalibError> {
        ModelKind::ALL
            .into_iter()
            .find(|m| m.name() == s.trim())
            .ok_or_else(|| {
                CalibError::Usage(format!(
                    "unknown model `{s}`; known: linear, quadratic, linear-square, square, power, auto"
                ))
            })
    }

    /// Powers of n of a linear-in-parameters model (`None` for the power law).
    pub fn powers(self) -> Option<&'static [u8]> {
        match self {
            ModelKind::Linear => Some(&[0, 1]),
            ModelKind::Quadratic => Some(&[0, 1, 2]),
            ModelKind::LinearSquare => Some(&[1, 2]),
            ModelKind::Square => Some(&[2]),
            ModelKind::Power => None,
        }
    }

    /// Number of fitted parameters.
    pub fn param_count(self) -> usize {
        self.powers().map_or(2, <[u8]>::len)
    }

    /// Whether the model has a free constant term (centred R² applies).
    pub fn has_intercept(self) -> bool {
        self.powers().is_some_and(|p| p.contains(&0))
    }

    /// Term names, in parameter order: `1`, `rpm`, `rpm^2`; power law `c`, `m`.
    pub fn terms(self) -> Vec<String> {
        match self.powers() {
            Some(p) => p.iter().map(|&k| term_name(k)).collect(),
            None => vec!["c".into(), "m".into()],
        }
    }

    /// Human formula.
    pub fn formula(self) -> &'static str {
        match self {
            ModelKind::Linear => "T = a + b·n",
            ModelKind::Quadratic => "T = a + b·n + k·n²",
            ModelKind::LinearSquare => "T = b·n + k·n²",
            ModelKind::Square => "T = k·n²",
            ModelKind::Power => "T = c·n^m",
        }
    }
}

/// Name of the term `rpmᵏ`.
pub fn term_name(k: u8) -> String {
    match k {
        0 => "1".into(),
        1 => "rpm".into(),
        _ => format!("rpm^{k}"),
    }
}

/// SI unit of the coefficient of `rpmᵏ`.
pub fn coeff_unit(k: u8) -> String {
    match k {
        0 => "N".into(),
        1 => "N/rpm".into(),
        _ => format!("N/rpm^{k}"),
    }
}
