//! Thrust calibration (evaluation only) and the drag estimate of a free-running test.
//!
//! A [`Calibration`] turns mechanical fan RPM (rev/min, the telemetry quantity) into static
//! thrust in newtons, with the RPM range it is valid for and, when it came from a fit, the
//! parameter covariance needed for a prediction interval (delta method). Fitting lives in the
//! `calib` crate; this module only evaluates, so the same numbers come out on the model and on
//! the host.
//!
//! Conventions (equations.md §1):
//! * coefficients map rev/min to N (a calibration given in kgf is converted once, at load);
//! * a stopped fan (`rpm <= 0`) gives exactly 0 N, and a model value below zero is clamped to
//!   0 N (a fan does not pull backwards); both are reported through [`ThrustEstimate::flags`];
//! * RPM outside `[rpm_min, rpm_max]` is flagged as extrapolation, never silently accepted;
//! * measured drag `D = T_total / Mfactor` (thesis eq. l: T_T = R_T × Mfactor).
//!
//! No panics: invalid inputs (NaN, non-finite) give `None`.

/// Highest polynomial degree a calibration may use.
pub const MAX_DEGREE: usize = 4;
/// Number of parameters of the largest model.
pub const MAX_PARAMS: usize = MAX_DEGREE + 1;

/// Shape of the thrust law `T(n)`, n in rev/min, T in N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThrustModel {
    /// `T = Σ c[i]·nⁱ` for i ≤ `degree`; covers linear, quadratic and `b·n + k·n²`
    /// (with `c[0] = 0`).
    Polynomial {
        /// Coefficients, lowest power first, N/(rev/min)ⁱ. Entries above `degree` are ignored.
        coeffs: [f64; MAX_PARAMS],
        /// Polynomial degree, ≤ [`MAX_DEGREE`].
        degree: u8,
    },
    /// `T = k·n²` (momentum/propeller law), k in N/(rev/min)².
    Square {
        /// Thrust constant.
        k: f64,
    },
    /// `T = c·nᵐ`.
    Power {
        /// Scale, N/(rev/min)ᵐ.
        c: f64,
        /// Exponent.
        m: f64,
    },
}

impl ThrustModel {
    /// A straight line `T = intercept + slope·n`, N and N/(rev/min).
    pub const fn linear(intercept_n: f64, slope_n_per_rpm: f64) -> ThrustModel {
        ThrustModel::Polynomial {
            coeffs: [intercept_n, slope_n_per_rpm, 0.0, 0.0, 0.0],
            degree: 1,
        }
    }

    /// Number of free parameters (the order used by [`ThrustModel::gradient`]).
    pub fn param_count(&self) -> usize {
        match self {
            ThrustModel::Polynomial { degree, .. } => usize::from(*degree).min(MAX_DEGREE) + 1,
            ThrustModel::Square { .. } => 1,
            ThrustModel::Power { .. } => 2,
        }
    }

    /// Model value at `rpm` (no clamping).
    pub fn eval(&self, rpm: f64) -> f64 {
        match *self {
            ThrustModel::Polynomial { coeffs, degree } => {
                let d = usize::from(degree).min(MAX_DEGREE);
                // Horner
                let mut acc = 0.0;
                let mut i = d + 1;
                while i > 0 {
                    i -= 1;
                    acc = acc * rpm + coeffs[i];
                }
                acc
            }
            ThrustModel::Square { k } => k * rpm * rpm,
            ThrustModel::Power { c, m } => {
                if rpm <= 0.0 {
                    0.0
                } else {
                    c * libm::pow(rpm, m)
                }
            }
        }
    }

    /// ∂T/∂θ at `rpm`, parameters in the order of the covariance matrix:
    /// polynomial `c[0..=degree]`, square `[k]`, power `[c, m]`. Unused entries are 0.
    pub fn gradient(&self, rpm: f64) -> [f64; MAX_PARAMS] {
        let mut g = [0.0; MAX_PARAMS];
        match *self {
            ThrustModel::Polynomial { degree, .. } => {
                let mut p = 1.0;
                for gi in g.iter_mut().take(usize::from(degree).min(MAX_DEGREE) + 1) {
                    *gi = p;
                    p *= rpm;
                }
            }
            ThrustModel::Square { .. } => g[0] = rpm * rpm,
            ThrustModel::Power { c, m } => {
                if rpm > 0.0 {
                    let nm = libm::pow(rpm, m);
                    g[0] = nm;
                    g[1] = c * nm * libm::log(rpm);
                }
            }
        }
        g
    }
}

/// What the fit knows about its own uncertainty, for prediction intervals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitUncertainty {
    /// Parameter covariance, N² per parameter units (order of [`ThrustModel::gradient`]).
    pub covariance: [[f64; MAX_PARAMS]; MAX_PARAMS],
    /// Residual variance s², N².
    pub residual_variance_n2: f64,
    /// Two-sided 95 % Student-t quantile for the fit's degrees of freedom (precomputed by the
    /// fitter, so the core needs no special functions).
    pub t_quantile: f64,
}

/// Flags raised while converting RPM to thrust.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ThrustFlags {
    /// RPM outside the calibrated range (and the fan is running).
    pub extrapolated: bool,
    /// The model gave a negative thrust, clamped to 0 N.
    pub clamped_to_zero: bool,
}

/// Thrust of one fan at one RPM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustEstimate {
    /// Thrust, N.
    pub thrust_n: f64,
    /// Half-width of the 95 % prediction interval, N (`None` without fit uncertainty).
    pub pi_half_width_n: Option<f64>,
    /// Conversion flags.
    pub flags: ThrustFlags,
}

/// A thrust calibration: model, valid range and optional uncertainty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// The thrust law.
    pub model: ThrustModel,
    /// Lowest calibrated RPM, rev/min.
    pub rpm_min: f64,
    /// Highest calibrated RPM, rev/min.
    pub rpm_max: f64,
    /// Fit uncertainty, when the calibration came from a fit.
    pub uncertainty: Option<FitUncertainty>,
}

impl Calibration {
    /// The thesis line T = 0.0003·RPM − 0.334 kgf per motor (equations.md §1), valid over the
    /// rig table's range 2085–9900 RPM (`calibration_rig_rpm_thrust.csv`).
    pub fn thesis_line() -> Calibration {
        use crate::units::kgf_to_n;
        Calibration {
            model: ThrustModel::linear(kgf_to_n(-0.334), kgf_to_n(0.0003)),
            rpm_min: 2085.0,
            rpm_max: 9900.0,
            uncertainty: None,
        }
    }

    /// Thrust at `rpm` (mechanical rev/min). `None` for a non-finite input.
    pub fn thrust(&self, rpm: f64) -> Option<ThrustEstimate> {
        if !rpm.is_finite() {
            return None;
        }
        if rpm <= 0.0 {
            return Some(ThrustEstimate {
                thrust_n: 0.0,
                pi_half_width_n: None,
                flags: ThrustFlags::default(),
            });
        }
        let raw = self.model.eval(rpm);
        if !raw.is_finite() {
            return None;
        }
        let flags = ThrustFlags {
            extrapolated: rpm < self.rpm_min || rpm > self.rpm_max,
            clamped_to_zero: raw < 0.0,
        };
        let pi_half_width_n = self.uncertainty.map(|u| {
            let g = self.model.gradient(rpm);
            let n = self.model.param_count();
            let mut var = u.residual_variance_n2;
            for i in 0..n {
                for j in 0..n {
                    var += g[i] * u.covariance[i][j] * g[j];
                }
            }
            u.t_quantile * libm::sqrt(if var > 0.0 { var } else { 0.0 })
        });
        Some(ThrustEstimate {
            thrust_n: if raw < 0.0 { 0.0 } else { raw },
            pi_half_width_n,
            flags,
        })
    }
}

/// Measured drag from total thrust: `D = T_total / Mfactor` (thesis eq. l). `None` when
/// `mfactor` is not a positive finite number.
pub fn drag_from_thrust(total_thrust_n: f64, mfactor: f64) -> Option<f64> {
    if mfactor.is_finite() && mfactor > 0.0 {
        Some(total_thrust_n / mfactor)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{kgf_to_n, n_to_kgf};

    /// `testdata/thesis/free_running_telemetry.csv` (thesis Table 6.39): rpm, thrust per motor
    /// (kgf), total thrust of two motors (kgf), total drag (kgf).
    const FREE_RUNNING: [(f64, f64, f64, f64); 17] = [
        (0.0, 0.0, 0.0, 0.0),
        (2025.0, 0.2735, 0.547, 0.558163265),
        (2379.0, 0.3797, 0.7594, 0.774897959),
        (2445.0, 0.3995, 0.799, 0.815306122),
        (3045.0, 0.5795, 1.159, 1.182653061),
        (3165.0, 0.6155, 1.231, 1.256122449),
        (4030.0, 0.875, 1.75, 1.785714286),
        (3895.0, 0.8345, 1.669, 1.703061224),
        (4768.0, 1.0964, 2.1928, 2.23755102),
        (4788.0, 1.1024, 2.2048, 2.249795918),
        (5667.0, 1.3661, 2.7322, 2.787959184),
        (5789.0, 1.4027, 2.8054, 2.862653061),
        (5987.0, 1.4621, 2.9242, 2.983877551),
        (6103.0, 1.4969, 2.9938, 3.054897959),
        (6456.0, 1.6028, 3.2056, 3.271020408),
        (6678.0, 1.6694, 3.3388, 3.406938776),
        (6979.0, 1.7597, 3.5194, 3.59122449),
    ];

    #[test]
    fn thesis_pipeline_reproduces_every_row() {
        let cal = Calibration::thesis_line();
        for (rpm, t1_kgf, total_kgf, drag_kgf) in FREE_RUNNING {
            let t = cal.thrust(rpm).unwrap();
            let total_n = 2.0 * t.thrust_n;
            let drag_n = drag_from_thrust(total_n, 0.98).unwrap();
            // Table values are printed to 4 (thrust) and 9 (drag) significant digits.
            assert!((n_to_kgf(t.thrust_n) - t1_kgf).abs() < 1e-12, "rpm {rpm}");
            assert!((n_to_kgf(total_n) - total_kgf).abs() < 1e-12, "rpm {rpm}");
            assert!((n_to_kgf(drag_n) - drag_kgf).abs() < 5e-9, "rpm {rpm}");
        }
    }

    #[test]
    fn flags_and_clamping() {
        let cal = Calibration::thesis_line();
        // 2025 RPM is below the rig's lowest point (2085): extrapolated.
        assert!(cal.thrust(2025.0).unwrap().flags.extrapolated);
        assert!(!cal.thrust(5000.0).unwrap().flags.extrapolated);
        // The line crosses zero at 1113.3 RPM: below that it is clamped to 0 N.
        let low = cal.thrust(1000.0).unwrap();
        assert_eq!(low.thrust_n, 0.0);
        assert!(low.flags.clamped_to_zero);
        assert!(cal.thrust(f64::NAN).is_none());
        assert!(drag_from_thrust(1.0, 0.0).is_none());
    }

    #[test]
    fn prediction_interval_delta_method() {
        // T = k n², var(k) = 1e-20, s² = 0.01 N², t = 2: at n = 1e4, var = 1e-20·1e16 + 0.01.
        let cal = Calibration {
            model: ThrustModel::Square { k: 2.5e-7 },
            rpm_min: 0.0,
            rpm_max: 1e4,
            uncertainty: Some(FitUncertainty {
                covariance: {
                    let mut c = [[0.0; MAX_PARAMS]; MAX_PARAMS];
                    c[0][0] = 1e-20;
                    c
                },
                residual_variance_n2: 0.01,
                t_quantile: 2.0,
            }),
        };
        let t = cal.thrust(1e4).unwrap();
        assert!((t.thrust_n - 25.0).abs() < 1e-9);
        let expect = 2.0 * libm::sqrt(1e-4 + 0.01);
        assert!((t.pi_half_width_n.unwrap() - expect).abs() < 1e-12);
        let p = ThrustModel::Power { c: 2.0, m: 1.5 };
        assert!((p.eval(4.0) - 16.0).abs() < 1e-12);
        assert!((kgf_to_n(1.0) - 9.80665).abs() < 1e-15);
    }
}
