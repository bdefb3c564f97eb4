//! A minimal complex number for the root finder and the eigenvalue reports (no_std, f64).
//!
//! Only the operations the stability core needs; maths by path (`libm`). Division by zero
//! gives non-finite parts (IEEE rules), never a panic.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number `re + im·j`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + im·j`.
    pub const fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }

    /// A real number.
    pub const fn real(re: f64) -> Complex {
        Complex { re, im: 0.0 }
    }

    /// Modulus `|z|` (overflow-safe `hypot`).
    pub fn abs(self) -> f64 {
        libm::hypot(self.re, self.im)
    }

    /// Complex conjugate.
    pub fn conj(self) -> Complex {
        Complex::new(self.re, -self.im)
    }

    /// `1 / z`.
    pub fn recip(self) -> Complex {
        Complex::real(1.0) / self
    }

    /// Both parts finite.
    pub fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }

    /// `z·k` for a real `k`.
    pub fn scale(self, k: f64) -> Complex {
        Complex::new(self.re * k, self.im * k)
    }
}

impl Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for Complex {
    type Output = Complex;
    /// Smith's algorithm (avoids overflow in the denominator).
    fn div(self, o: Complex) -> Complex {
        if libm::fabs(o.re) >= libm::fabs(o.im) {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Complex::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Complex::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}

impl Neg for Complex {
    type Output = Complex;
    fn neg(self) -> Complex {
        Complex::new(-self.re, -self.im)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic() {
        let a = Complex::new(1.0, 2.0);
        let b = Complex::new(3.0, -4.0);
        // (1+2j)(3-4j) = 3 - 4j + 6j + 8 = 11 + 2j
        assert_eq!(a * b, Complex::new(11.0, 2.0));
        // (11+2j)/(3-4j) = 1+2j
        let q = (a * b) / b;
        assert!((q - a).abs() < 1e-15);
        assert_eq!(Complex::new(3.0, 4.0).abs(), 5.0);
        assert!((Complex::new(0.0, 2.0).recip() - Complex::new(0.0, -0.5)).abs() < 1e-15);
    }
}
