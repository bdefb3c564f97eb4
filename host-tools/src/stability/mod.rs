//! `wigbench stability`: reports over `firmware_core::stability` (Routh–Hurwitz, modes and
//! MIL-F-8785C Levels, static margin, the linear longitudinal model).
//!
//! All physics lives in `firmware_core::stability`; this module turns its results into
//! serialisable reports (`--json`) and fixed-width tables. Units: SI (rad, s, rad/s); the
//! JSON field names carry the unit where there is one (`period_s`, `omega_n` in rad/s as the
//! issue names it). Errors name the flag (or file) and the byte offset at fault.

use firmware_core::stability::{ParseError, Poly};

pub mod margin;
pub mod model;

pub mod modes;
pub mod routh;

/// Errors of the stability reports.
#[derive(Debug, thiserror::Error)]
pub enum StabilityError {
    /// A polynomial argument does not parse.
    #[error("{what} {text:?}: {cause}")]
    Parse {
        /// Which argument (`--den`, `polynomial`, ...).
        what: String,
        /// The text given.
        text: String,
        /// Parser error with the byte offset.
        cause: ParseError,
    },
    /// The root finder did not converge.
    #[error("{what}: {message}")]
    Numeric {
        /// Which argument.
        what: String,
        /// What failed.
        message: String,
    },
    /// Bad derivative or model input.
    #[error("{0}")]
    Input(String),
    /// The vehicle file or its `[stability]` section.
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
}

/// Parse a polynomial argument, naming it in the error.
pub fn parse_poly(what: &str, text: &str) -> Result<Poly, StabilityError> {
    Poly::parse(text).map_err(|cause| StabilityError::Parse {
        what: what.to_owned(),
        text: text.to_owned(),
        cause,
    })
}

/// Format a number for the tables: 6 significant digits, exponent form when small/large.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    // Round to 6 significant digits first, so 0.99999999 prints as 1.00000.
    let a: f64 = format!("{:.5e}", v.abs()).parse().unwrap_or(v.abs());
    if (1e-3..1e6).contains(&a) {
        let digits = 5 - a.log10().floor() as i32;
        format!("{v:.*}", digits.max(0) as usize)
    } else {
        format!("{v:.5e}")
    }
}

/// A root as `re ± im j` text for the tables.
pub fn fmt_root(re: f64, im: f64) -> String {
    if im == 0.0 {
        fmt_num(re)
    } else if im > 0.0 {
        format!("{} + {}j", fmt_num(re), fmt_num(im))
    } else {
        format!("{} - {}j", fmt_num(re), fmt_num(-im))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_errors_name_the_argument_and_offset() {
        let e = parse_poly("--den", "s^3 + 9.063 x^2").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--den \"s^3 + 9.063 x^2\": offset 12: unexpected character 'x'"
        );
    }

    #[test]
    fn number_format() {
        assert_eq!(fmt_num(-8.889290850097298), "-8.88929");
        assert_eq!(fmt_num(0.9204917848637719), "0.920492");
        assert_eq!(fmt_num(-1.2e-7), "-1.20000e-7");
        assert_eq!(fmt_root(-0.0868545, -0.92049178), "-0.0868545 - 0.920492j");
    }
}

/// Cross-check of the no_std root finder against nalgebra's companion-matrix eigenvalues.
#[cfg(test)]
mod nalgebra_check {
    use firmware_core::stability::{Poly, roots};
    use nalgebra::DMatrix;

    /// Eigenvalues of the companion matrix of monic descending coefficients.
    fn companion_eigs(c: &[f64]) -> Vec<(f64, f64)> {
        let n = c.len() - 1;
        let mut m = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            m[(0, j)] = -c[j + 1] / c[0];
        }
        for i in 1..n {
            m[(i, i - 1)] = 1.0;
        }
        m.complex_eigenvalues()
            .iter()
            .map(|z| (z.re, z.im))
            .collect()
    }

    #[test]
    fn random_polynomials_agree_with_companion_eigenvalues() {
        // 300 polynomials of degree 1..=10 with coefficients in [-10, 10] (fixed LCG seed);
        // each nalgebra eigenvalue must have a root within 1e-6·max(1, |z|). Simple roots of
        // random polynomials are well separated, so this tolerance is generous for both.
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 20.0 - 10.0
        };
        let mut worst = 0.0f64;
        for case in 0..300 {
            let deg = 1 + case % 10;
            let mut c: Vec<f64> = (0..=deg).map(|_| next()).collect();
            if c[0].abs() < 0.5 {
                c[0] = 1.0;
            }
            if c[deg].abs() < 1e-3 {
                c[deg] = 1.0;
            }
            let p = Poly::from_descending(&c).unwrap();
            let got = roots(&p).unwrap();
            for (re, im) in companion_eigs(&c) {
                let d = got
                    .as_slice()
                    .iter()
                    .map(|z| ((z.re - re).powi(2) + (z.im - im).powi(2)).sqrt())
                    .fold(f64::INFINITY, f64::min);
                let rel = d / (re * re + im * im).sqrt().max(1.0);
                worst = worst.max(rel);
                assert!(rel < 1e-6, "case {case} {c:?}: ({re}, {im}) off by {d}");
            }
        }
        assert!(worst < 1e-6, "worst {worst}");
    }
}
