//! Static stability of a WIG craft in pitch and height (equations.md §4, thesis §4.2).
//!
//! Inputs are the non-dimensional derivatives of lift and pitching moment with respect to
//! angle of attack (`C_Lα`, `C_mα`, same angle unit) and height (`C_Lh`, `C_mh`, per unit
//! `h/c`), moments about the CG, nose-up positive. They can come from the thesis tables, from
//! the aero core (finite differences of C_L and C_m in α and h/c), or from the user.
//!
//! * Centres in chords, positive **forward** of the CG: `X_α = C_mα/C_Lα`, `X_h = C_mh/C_Lh`.
//! * Irodov criterion: `SSM = X_h − X_α > 0` (the height centre ahead of the pitch centre).
//! * Convention-proof form: `D = C_Lh·C_mα − C_Lα·C_mh > 0`, the constant term of the
//!   heave–pitch characteristic polynomial. `D = −C_Lα·C_Lh·SSM`, so the two agree exactly
//!   when `C_Lα·C_Lh < 0` (lift rises with α and falls with height, the normal case in ground
//!   effect); otherwise the SSM sign is not a stability verdict and `D` is.
//! * Take-off (thesis §4.2, with the hydrodynamic centre in pitch `X_hp`, same convention):
//!   (1) `SSM > 0`; (2) the CG upstream of the hydrodynamic centre, `X_hp < 0`; (3) the
//!   aerodynamic centre in height upstream of the hydrodynamic centre, `X_h > X_hp`.
//!
//! Inputs that make a centre undefined (`C_Lα = 0`, `C_Lh = 0`, non-finite) give an error
//! value. No panics.

/// Lift and moment derivatives in angle of attack and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivatives {
    /// ∂C_L/∂α.
    pub cl_alpha: f64,
    /// ∂C_m/∂α (about the CG, nose-up positive).
    pub cm_alpha: f64,
    /// ∂C_L/∂(h/c).
    pub cl_h: f64,
    /// ∂C_m/∂(h/c).
    pub cm_h: f64,
}

/// Why a margin cannot be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarginError {
    /// A derivative is NaN or infinite.
    NonFinite,
    /// `C_Lα = 0`: no pitch centre.
    ZeroLiftSlopeAlpha,
    /// `C_Lh = 0`: no height centre.
    ZeroLiftSlopeHeight,
}

impl core::fmt::Display for MarginError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            MarginError::NonFinite => "a derivative is not a finite number",
            MarginError::ZeroLiftSlopeAlpha => "C_Lα is zero: the pitch centre is undefined",
            MarginError::ZeroLiftSlopeHeight => "C_Lh is zero: the height centre is undefined",
        })
    }
}

/// Centres, margin and the D test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticMargin {
    /// Aerodynamic centre in pitch, chords forward of the CG.
    pub x_alpha: f64,
    /// Aerodynamic centre in height, chords forward of the CG.
    pub x_h: f64,
    /// `X_h − X_α`, chords.
    pub ssm: f64,
    /// `C_Lh·C_mα − C_Lα·C_mh`.
    pub d: f64,
}

impl StaticMargin {
    /// Statically stable by the convention-proof test `D > 0`.
    pub fn stable(&self) -> bool {
        self.d > 0.0
    }

    /// Irodov: `SSM > 0`.
    pub fn ssm_positive(&self) -> bool {
        self.ssm > 0.0
    }

    /// The SSM sign and the D sign give the same verdict.
    pub fn conventions_agree(&self) -> bool {
        self.stable() == self.ssm_positive()
    }
}

impl Derivatives {
    /// `D = C_Lh·C_mα − C_Lα·C_mh` (defined even where the centres are not).
    pub fn d(&self) -> f64 {
        self.cl_h * self.cm_alpha - self.cl_alpha * self.cm_h
    }

    /// Centres, SSM and D.
    pub fn static_margin(&self) -> Result<StaticMargin, MarginError> {
        let v = [self.cl_alpha, self.cm_alpha, self.cl_h, self.cm_h];
        if v.iter().any(|x| !x.is_finite()) {
            return Err(MarginError::NonFinite);
        }
        if self.cl_alpha == 0.0 {
            return Err(MarginError::ZeroLiftSlopeAlpha);
        }
        if self.cl_h == 0.0 {
            return Err(MarginError::ZeroLiftSlopeHeight);
        }
        let x_alpha = self.cm_alpha / self.cl_alpha;
        let x_h = self.cm_h / self.cl_h;
        Ok(StaticMargin {
            x_alpha,
            x_h,
            ssm: x_h - x_alpha,
            d: self.d(),
        })
    }

    /// Central finite differences of an aerodynamic model `f(α_rad, h/c) -> (C_L, C_m)`
    /// (e.g. the aero core's lattice solver) about `(alpha_rad, h_over_c)` with steps
    /// `d_alpha_rad`, `d_h_over_c`: C_Lα and C_mα per rad, C_Lh and C_mh per unit h/c.
    /// Exact for quadratic `f`; truncation error O(step²) otherwise. Returns `None` when a
    /// step is not positive or the height step would reach h/c ≤ 0.
    pub fn from_finite_differences<F: FnMut(f64, f64) -> (f64, f64)>(
        mut f: F,
        alpha_rad: f64,
        h_over_c: f64,
        d_alpha_rad: f64,
        d_h_over_c: f64,
    ) -> Option<Derivatives> {
        if !(d_alpha_rad > 0.0 && d_h_over_c > 0.0 && h_over_c - d_h_over_c > 0.0) {
            return None;
        }
        let (la_p, ma_p) = f(alpha_rad + d_alpha_rad, h_over_c);
        let (la_m, ma_m) = f(alpha_rad - d_alpha_rad, h_over_c);
        let (lh_p, mh_p) = f(alpha_rad, h_over_c + d_h_over_c);
        let (lh_m, mh_m) = f(alpha_rad, h_over_c - d_h_over_c);
        let d = Derivatives {
            cl_alpha: (la_p - la_m) / (2.0 * d_alpha_rad),
            cm_alpha: (ma_p - ma_m) / (2.0 * d_alpha_rad),
            cl_h: (lh_p - lh_m) / (2.0 * d_h_over_c),
            cm_h: (mh_p - mh_m) / (2.0 * d_h_over_c),
        };
        let ok = [d.cl_alpha, d.cm_alpha, d.cl_h, d.cm_h]
            .iter()
            .all(|v| v.is_finite());
        ok.then_some(d)
    }

    /// Smallest and largest `D` when each derivative may be off by up to its entry in
    /// `half_width` (e.g. half a unit in the last printed digit). `D` is bilinear, so the
    /// extremes are at the corners of the box. A range that straddles 0 means the printed
    /// digits do not decide the verdict.
    pub fn d_range(&self, half_width: &Derivatives) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for k in 0..16u8 {
            let pick = |bit: u8, v: f64, h: f64| if k & (1 << bit) != 0 { v + h } else { v - h };
            let c = Derivatives {
                cl_alpha: pick(0, self.cl_alpha, half_width.cl_alpha),
                cm_alpha: pick(1, self.cm_alpha, half_width.cm_alpha),
                cl_h: pick(2, self.cl_h, half_width.cl_h),
                cm_h: pick(3, self.cm_h, half_width.cm_h),
            };
            let d = c.d();
            lo = libm::fmin(lo, d);
            hi = libm::fmax(hi, d);
        }
        (lo, hi)
    }
}

/// The thesis's three take-off criteria.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TakeoffCriteria {
    /// (1) `SSM > 0` (Irodov).
    pub ssm_positive: bool,
    /// (2) CG upstream of the hydrodynamic centre in pitch (`X_hp < 0`).
    pub cg_upstream_of_hcp: bool,
    /// (3) Aerodynamic centre in height upstream of the hydrodynamic centre (`X_h > X_hp`).
    pub ach_upstream_of_hcp: bool,
}

impl TakeoffCriteria {
    /// All three hold.
    pub fn all(&self) -> bool {
        self.ssm_positive && self.cg_upstream_of_hcp && self.ach_upstream_of_hcp
    }
}

/// Hydrodynamic centre in pitch, chords forward of the CG, from the hull's heave force and
/// pitch moment derivatives in trim (`C_mθ^h / C_Lθ^h`, same convention as [`Derivatives`]).
pub fn hydro_centre(cl_theta_hydro: f64, cm_theta_hydro: f64) -> Option<f64> {
    let x = cm_theta_hydro / cl_theta_hydro;
    x.is_finite().then_some(x)
}

/// Evaluate the take-off criteria for a margin and a hydrodynamic centre `x_hp`.
pub fn takeoff_criteria(m: &StaticMargin, x_hp: f64) -> TakeoffCriteria {
    TakeoffCriteria {
        ssm_positive: m.ssm > 0.0,
        cg_upstream_of_hcp: x_hp < 0.0,
        ach_upstream_of_hcp: m.x_h > x_hp,
    }
}

impl core::error::Error for MarginError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d_is_minus_cla_clh_ssm() {
        let d = Derivatives {
            cl_alpha: 0.0399,
            cm_alpha: -0.012,
            cl_h: -4.4708,
            cm_h: 1.3412,
        };
        let m = d.static_margin().unwrap();
        assert!((m.d + d.cl_alpha * d.cl_h * m.ssm).abs() < 1e-15);
        assert!(m.stable() && m.conventions_agree());
        // Lift rising with height (C_Lα·C_Lh > 0): the SSM sign flips meaning, D does not.
        let odd = Derivatives {
            cl_h: 4.4708,
            cm_h: -1.3412,
            ..d
        };
        let mo = odd.static_margin().unwrap();
        assert_eq!(mo.d, -m.d);
        assert_eq!(mo.ssm, m.ssm);
        assert!(!mo.conventions_agree());
    }

    #[test]
    fn finite_differences_of_a_quadratic_model_are_exact() {
        // C_L = 2.3α + 0.5α² − 4(h/c) + 6(h/c)², C_m = −0.7α + 1.3(h/c) − 2α(h/c):
        // at α = 0.05, h/c = 0.1 the derivatives are 2.35, −0.9, −2.8, 1.2.
        let f = |a: f64, h: f64| {
            (
                2.3 * a + 0.5 * a * a - 4.0 * h + 6.0 * h * h,
                -0.7 * a + 1.3 * h - 2.0 * a * h,
            )
        };
        let d = Derivatives::from_finite_differences(f, 0.05, 0.1, 1e-3, 1e-3).unwrap();
        assert!((d.cl_alpha - 2.35).abs() < 1e-9, "{d:?}");
        assert!((d.cm_alpha + 0.9).abs() < 1e-9, "{d:?}");
        assert!((d.cl_h + 2.8).abs() < 1e-9, "{d:?}");
        assert!((d.cm_h - 1.2).abs() < 1e-9, "{d:?}");
        assert!(Derivatives::from_finite_differences(f, 0.05, 0.1, 1e-3, 0.2).is_none());
    }

    #[test]
    fn errors_and_takeoff() {
        let z = Derivatives {
            cl_alpha: 0.0,
            cm_alpha: -0.01,
            cl_h: -1.0,
            cm_h: 0.3,
        };
        assert_eq!(z.static_margin(), Err(MarginError::ZeroLiftSlopeAlpha));
        let z = Derivatives {
            cl_alpha: 1.0,
            cm_alpha: -0.01,
            cl_h: 0.0,
            cm_h: 0.3,
        };
        assert_eq!(z.static_margin(), Err(MarginError::ZeroLiftSlopeHeight));
        let n = Derivatives {
            cl_alpha: f64::NAN,
            ..z
        };
        assert_eq!(n.static_margin(), Err(MarginError::NonFinite));
        // X_α = −0.3, X_h = −0.1 (SSM 0.2); hull centre at −0.2: all three hold;
        // at +0.05 (ahead of the CG) criterion 2 fails; at −0.05 criterion 3 fails.
        let d = Derivatives {
            cl_alpha: 1.0,
            cm_alpha: -0.3,
            cl_h: -2.0,
            cm_h: 0.2,
        };
        let m = d.static_margin().unwrap();
        assert!(takeoff_criteria(&m, -0.2).all());
        let t = takeoff_criteria(&m, 0.05);
        assert!(t.ssm_positive && !t.cg_upstream_of_hcp && !t.ach_upstream_of_hcp);
        let t = takeoff_criteria(&m, -0.05);
        assert!(t.cg_upstream_of_hcp && !t.ach_upstream_of_hcp);
        assert_eq!(hydro_centre(2.0, -0.4), Some(-0.2));
        assert_eq!(hydro_centre(0.0, -0.4), None);
    }
}
