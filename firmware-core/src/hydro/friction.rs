//! Flat-plate skin-friction lines for the Savitsky friction drag (equations.md §2).
//!
//! * ITTC 1957 model–ship correlation line (8th ITTC, Madrid 1957; ITTC Recommended Procedure
//!   7.5-02-02-02): `C_f = 0.075 / (log10 Re − 2)²`. The thesis calls it "ITTC 1959".
//! * Schoenherr (1932, Trans. SNAME 40) mean line, implicit in `C_f`:
//!   `0.242 / sqrt(C_f) = log10(Re · C_f)`. Savitsky (1964) uses it plus a roughness allowance
//!   `ΔC_f = 0.0004` (applied by the caller, see [`super::Options::delta_cf`]).
//!
//! Re is dimensionless. Both lines are meant for turbulent flow (Re above about 1e5); below
//! `Re = 1000` (where the ITTC line has its pole at 100) they return `None` rather than a number.
//! No panics; non-finite input gives `None`.

/// Lowest Reynolds number accepted (below it neither line is meaningful).
pub const RE_MIN: f64 = 1.0e3;

/// Which friction line to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionLine {
    /// ITTC 1957 correlation line (the default).
    Ittc1957,
    /// Schoenherr mean line, solved iteratively.
    Schoenherr,
}

impl FrictionLine {
    /// `C_f` at Reynolds number `re`, or `None` outside `re ≥ RE_MIN` / for non-finite input.
    pub fn cf(self, re: f64) -> Option<f64> {
        match self {
            FrictionLine::Ittc1957 => ittc1957(re),
            FrictionLine::Schoenherr => schoenherr(re),
        }
    }

    /// Stable lower-case name (`ittc57`, `schoenherr`) used in CLI flags and reports.
    pub fn name(self) -> &'static str {
        match self {
            FrictionLine::Ittc1957 => "ittc57",
            FrictionLine::Schoenherr => "schoenherr",
        }
    }
}

/// ITTC 1957: `C_f = 0.075 / (log10 Re − 2)²`.
pub fn ittc1957(re: f64) -> Option<f64> {
    if !(re.is_finite() && re >= RE_MIN) {
        return None;
    }
    // log10 through ln (one libm call cheaper than log10 on the sweep's hot path).
    let d = libm::log(re) * core::f64::consts::LOG10_E - 2.0;
    Some(0.075 / (d * d))
}

/// Schoenherr: solve `0.242/sqrt(C_f) = log10(Re·C_f)` for `C_f`.
///
/// With `u = 1/sqrt(C_f)` the equation is `h(u) = 0.242·u + 2·log10(u) − log10(Re) = 0`,
/// strictly increasing in `u > 0`, so the root is unique. Newton's method from the ITTC value
/// (within a few per cent of the answer) converges in 3–4 steps; the step is kept inside the
/// bracket `[u_lo, u_hi]` maintained from the signs of `h`, so it cannot diverge.
pub fn schoenherr(re: f64) -> Option<f64> {
    let start = ittc1957(re)?;
    let log_re = libm::log10(re);
    let h = |u: f64| 0.242 * u + 2.0 * libm::log10(u) - log_re;
    // Bracket: at u = 1, h = 0.242 − log10 Re < 0 for Re ≥ 1000; at u = log_re / 0.242,
    // h = 2·log10(u) > 0 (u > 1).
    let mut lo = 1.0;
    let mut hi = log_re / 0.242;
    let mut u = 1.0 / libm::sqrt(start);
    if !(u > lo && u < hi) {
        u = 0.5 * (lo + hi);
    }
    for _ in 0..60 {
        let hu = h(u);
        if hu > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        let dh = 0.242 + 2.0 / (u * core::f64::consts::LN_10);
        let mut next = u - hu / dh;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if libm::fabs(next - u) <= 1e-14 * u {
            return Some(1.0 / (next * next));
        }
        u = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values from `scripts/reference/friction_reference.py` (double precision,
    /// Schoenherr solved by bisection to 1e-15 relative, formulas as cited in the module docs).
    const REFERENCE: [(f64, f64, f64); 6] = [
        // (Re, ITTC 1957, Schoenherr), printed with 15 significant digits
        (1.0e5, 8.33333333333333e-03, 7.17939196813541e-03),
        (1.0e6, 4.68750000000000e-03, 4.40943316216467e-03),
        (5.0e6, 3.39669004124115e-03, 3.29376760779481e-03),
        (1.0e7, 3.00000000000000e-03, 2.93427860890082e-03),
        (1.0e8, 2.08333333333333e-03, 2.07203016959569e-03),
        (1.0e9, 1.53061224489796e-03, 1.53093699569838e-03),
    ];

    #[test]
    fn matches_reference_script() {
        for (re, ittc, sch) in REFERENCE {
            let a = ittc1957(re).unwrap();
            let b = schoenherr(re).unwrap();
            assert!((a / ittc - 1.0).abs() < 1e-13, "ittc Re {re}: {a}");
            assert!((b / sch - 1.0).abs() < 1e-12, "schoenherr Re {re}: {b}");
            // The Schoenherr root satisfies its defining equation.
            assert!((0.242 / libm::sqrt(b) - libm::log10(re * b)).abs() < 1e-12);
        }
    }

    #[test]
    fn exact_and_crossover_values() {
        // ITTC 1957 at Re = 1e7 is 0.075/5² = 0.003 exactly; the two lines cross near Re = 1e9
        // (Schoenherr is below ITTC at model scale, equal at ship scale).
        assert!((ittc1957(1.0e7).unwrap() - 0.003).abs() < 1e-18);
        assert!(schoenherr(1.0e6).unwrap() < ittc1957(1.0e6).unwrap());
        assert!((schoenherr(1.0e9).unwrap() / ittc1957(1.0e9).unwrap() - 1.0).abs() < 1e-3);
    }

    #[test]
    fn out_of_domain_is_none() {
        assert_eq!(ittc1957(500.0), None);
        assert_eq!(schoenherr(f64::NAN), None);
        assert_eq!(FrictionLine::Schoenherr.cf(-1.0), None);
        assert_eq!(FrictionLine::Ittc1957.name(), "ittc57");
    }
}
