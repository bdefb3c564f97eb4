//! Transfer functions `N(s)/D(s)` of the thesis tables (e.g. `(-0.2989 s - 11.03) /
//! (s^3 + 9.063 s^2 + 2.399 s + 7.599)`, `stability_modes.csv`): poles, zeros, DC gain.
//!
//! Fixed-size storage; no panics (a zero `D(0)` gives an infinite DC gain).

use super::poly::Poly;
use super::roots::{RootError, Roots, roots};

/// `num(s) / den(s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferFunction {
    /// Numerator.
    pub num: Poly,
    /// Denominator (characteristic polynomial).
    pub den: Poly,
}

impl TransferFunction {
    /// From the two polynomials.
    pub fn new(num: Poly, den: Poly) -> TransferFunction {
        TransferFunction { num, den }
    }

    /// Roots of the denominator.
    pub fn poles(&self) -> Result<Roots, RootError> {
        roots(&self.den)
    }

    /// Roots of the numerator.
    pub fn zeros(&self) -> Result<Roots, RootError> {
        roots(&self.num)
    }

    /// `N(0)/D(0)` (steady-state gain for a step input).
    pub fn dc_gain(&self) -> f64 {
        self.num.eval(0.0) / self.den.eval(0.0)
    }

    /// True when the degree of the numerator does not exceed that of the denominator.
    pub fn is_proper(&self) -> bool {
        self.num.degree() <= self.den.degree()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_short_period_tf() {
        // stability_modes.csv table 6.44 row h/c 0.06.
        let tf = TransferFunction::new(
            Poly::parse("-0.2989 s - 11.03").unwrap(),
            Poly::parse("s^3 + 9.063 s^2 + 2.399 s + 7.599").unwrap(),
        );
        assert!((tf.dc_gain() - (-11.03 / 7.599)).abs() < 1e-15);
        let z = tf.zeros().unwrap();
        assert!((z.as_slice()[0].re - (-11.03 / 0.2989)).abs() < 1e-12);
        assert_eq!(tf.poles().unwrap().len(), 3);
        assert!(tf.is_proper());
    }
}
