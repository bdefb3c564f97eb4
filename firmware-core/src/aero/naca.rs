//! NACA 4-digit mean (camber) line and thickness ratio.
//!
//! Source: Abbott & von Doenhoff, *Theory of Wing Sections* (1959), §6.4: for maximum camber
//! m (fraction of chord) at p (fraction of chord from the leading edge),
//! z/c = m/p² (2p x − x²) for x < p and z/c = m/(1−p)² ((1 − 2p) + 2p x − x²) for x ≥ p,
//! with x = x/c. The last two digits are the thickness in per cent of chord; the half-thickness
//! is y_t/c = 5 t (0.2969 √x − 0.1260 x − 0.3516 x² + 0.2843 x³ − 0.1015 x⁴) (same source,
//! eq. 6.2), used by the thickness sources of [`super::thickness`] and the profile-drag form
//! factor; the lattice itself is the thin mean surface. Dimensionless throughout.

use super::AeroError;

/// A NACA 4-digit section "MPTT".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Naca4 {
    /// Maximum camber, fraction of chord (first digit / 100).
    pub m: f64,
    /// Chordwise position of maximum camber, fraction of chord (second digit / 10).
    pub p: f64,
    /// Thickness ratio t/c (last two digits / 100).
    pub t: f64,
}

impl Naca4 {
    /// Parse four ASCII digits, e.g. `b"6409"`. A camber digit without a position digit
    /// (e.g. "6009") is rejected, as the mean line is then undefined.
    pub fn parse(digits: &[u8]) -> Result<Naca4, AeroError> {
        if digits.len() != 4 || !digits.iter().all(u8::is_ascii_digit) {
            return Err(AeroError::BadNaca);
        }
        let d = |i: usize| f64::from(digits[i] - b'0');
        let m = d(0) / 100.0;
        let p = d(1) / 10.0;
        let t = (d(2) * 10.0 + d(3)) / 100.0;
        if m > 0.0 && p == 0.0 {
            return Err(AeroError::BadNaca);
        }
        Ok(Naca4 { m, p, t })
    }

    /// Mean-line height z/c at chord fraction x (clamped to [0, 1]).
    pub fn camber(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        if self.m == 0.0 {
            0.0
        } else if x < self.p {
            self.m / (self.p * self.p) * (2.0 * self.p * x - x * x)
        } else {
            let q = 1.0 - self.p;
            self.m / (q * q) * ((1.0 - 2.0 * self.p) + 2.0 * self.p * x - x * x)
        }
    }

    /// Half-thickness y_t/c at chord fraction x (clamped to [0, 1]).
    pub fn half_thickness(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        5.0 * self.t
            * (0.2969 * libm::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x
                - 0.1015 * x * x * x * x)
    }

    /// Mean-line slope dz/dx at chord fraction x (clamped to [0, 1]).
    pub fn slope(&self, x: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        if self.m == 0.0 {
            0.0
        } else if x < self.p {
            2.0 * self.m / (self.p * self.p) * (self.p - x)
        } else {
            let q = 1.0 - self.p;
            2.0 * self.m / (q * q) * (self.p - x)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn naca_6409_mean_line() {
        let s = Naca4::parse(b"6409").unwrap();
        assert_eq!((s.m, s.p, s.t), (0.06, 0.4, 0.09));
        // Maximum camber m at x = p, zero at both ends, zero slope at p (Abbott & von Doenhoff).
        assert!((s.camber(0.4) - 0.06).abs() < 1e-15);
        assert!(s.camber(0.0).abs() < 1e-15 && s.camber(1.0).abs() < 1e-15);
        assert!(s.slope(0.4).abs() < 1e-15);
        // dz/dx at the LE = 2m/p = 0.3; at the TE = -2m p... = 2m(p-1)/(1-p)^2 = -0.2.
        assert!((s.slope(0.0) - 0.3).abs() < 1e-15);
        assert!((s.slope(1.0) + 0.2).abs() < 1e-15);
        assert_eq!(Naca4::parse(b"0012").unwrap().camber(0.3), 0.0);
        assert!(Naca4::parse(b"64a9").is_err() && Naca4::parse(b"6009").is_err());
    }
}
