//! Truncated Laurent series in a symbol ε → 0⁺, for the ε method of the Routh table.
//!
//! A value is `Σ c_i·ε^(v+i)` for `i < len` (at most [`TERMS`] coefficients); its sign in the
//! limit ε → 0⁺ is the sign of the leading coefficient. Products, differences and quotients
//! of such series are exact up to the truncation order, so the signs of the first column are
//! evaluated symbolically instead of at a small numerical ε (where `1/ε`-sized terms swamp the
//! `O(1)` differences in floating point). A coefficient that cancels to within [`CANCEL_TOL`]
//! of the terms that produced it is taken as exactly zero. No panics: a division by a zero
//! series gives the zero series and the caller checks for zero divisors first.

/// Coefficients kept per series.
pub const TERMS: usize = 16;
/// Relative cancellation under which a coefficient is taken as exactly zero.
pub const CANCEL_TOL: f64 = 1e-10;

/// `Σ c[i]·ε^(v+i)`, `i < len`; the zero series has `len == 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Laurent {
    v: i32,
    len: usize,
    c: [f64; TERMS],
}

fn cancel(sum: f64, abs_sum: f64) -> f64 {
    if libm::fabs(sum) <= CANCEL_TOL * abs_sum {
        0.0
    } else {
        sum
    }
}

impl Laurent {
    /// The zero series.
    pub const ZERO: Laurent = Laurent {
        v: 0,
        len: 0,
        c: [0.0; TERMS],
    };

    /// A constant (known to all orders).
    pub fn constant(x: f64) -> Laurent {
        let mut c = [0.0; TERMS];
        c[0] = x;
        Laurent {
            v: 0,
            len: TERMS,
            c,
        }
        .normalized()
    }

    /// `scale·ε`.
    pub fn epsilon(scale: f64) -> Laurent {
        let mut c = [0.0; TERMS];
        c[0] = scale;
        Laurent {
            v: 1,
            len: TERMS,
            c,
        }
        .normalized()
    }

    /// True for the zero series (or one whose known terms all vanished).
    pub fn is_zero(&self) -> bool {
        self.len == 0
    }

    /// Leading coefficient and its power of ε.
    pub fn leading(&self) -> Option<(f64, i32)> {
        (!self.is_zero()).then_some((self.c[0], self.v))
    }

    /// Sign in the limit ε → 0⁺ (0 for zero).
    pub fn sign(&self) -> i8 {
        match self.leading() {
            Some((c, _)) if c > 0.0 => 1,
            Some((c, _)) if c < 0.0 => -1,
            _ => 0,
        }
    }

    /// Limit as ε → 0⁺ when finite (`None` when it diverges).
    pub fn limit(&self) -> Option<f64> {
        match self.leading() {
            None => Some(0.0),
            Some((_, p)) if p > 0 => Some(0.0),
            Some((c, 0)) => Some(c),
            Some(_) => None,
        }
    }

    /// The value at a numerical ε (for display).
    pub fn value_at(&self, eps: f64) -> f64 {
        let mut s = 0.0;
        for (i, &c) in self.c[..self.len].iter().enumerate() {
            if c != 0.0 {
                s += c * libm::pow(eps, f64::from(self.v) + i as f64);
            }
        }
        s
    }

    fn coef_at(&self, power: i32) -> f64 {
        let idx = power - self.v;
        if idx >= 0 && (idx as usize) < self.len {
            self.c[idx as usize]
        } else {
            0.0
        }
    }

    /// Drop leading zero coefficients (raising the valuation).
    fn normalized(mut self) -> Laurent {
        match self.c[..self.len].iter().position(|&x| x != 0.0) {
            None => Laurent::ZERO,
            Some(0) => self,
            Some(k) => {
                self.c.copy_within(k..self.len, 0);
                for x in &mut self.c[self.len - k..] {
                    *x = 0.0;
                }
                self.len -= k;
                self.v += k as i32;
                self
            }
        }
    }

    /// `k·self` for a real `k`.
    pub fn scale(&self, k: f64) -> Laurent {
        let mut o = *self;
        for x in &mut o.c[..o.len] {
            *x *= k;
        }
        o.normalized()
    }

    /// Product.
    pub fn mul(&self, o: &Laurent) -> Laurent {
        if self.is_zero() || o.is_zero() {
            return Laurent::ZERO;
        }
        let len = self.len.min(o.len);
        let mut c = [0.0; TERMS];
        for (k, slot) in c.iter_mut().enumerate().take(len) {
            let (mut s, mut a) = (0.0, 0.0);
            for i in 0..=k {
                let t = self.c[i] * o.c[k - i];
                s += t;
                a += libm::fabs(t);
            }
            *slot = cancel(s, a);
        }
        Laurent {
            v: self.v + o.v,
            len,
            c,
        }
        .normalized()
    }

    /// Difference `self − o`.
    pub fn sub(&self, o: &Laurent) -> Laurent {
        if o.is_zero() {
            return *self;
        }
        if self.is_zero() {
            return o.scale(-1.0);
        }
        let v = self.v.min(o.v);
        // Known up to the first power either operand does not know.
        let top = (self.v + self.len as i32).min(o.v + o.len as i32);
        let len = ((top - v).max(0) as usize).min(TERMS);
        let mut c = [0.0; TERMS];
        for (k, slot) in c.iter_mut().enumerate().take(len) {
            let p = v + k as i32;
            let (x, y) = (self.coef_at(p), o.coef_at(p));
            *slot = cancel(x - y, libm::fabs(x) + libm::fabs(y));
        }
        Laurent { v, len, c }.normalized()
    }

    /// Quotient `self / o` (zero when `o` is zero).
    pub fn div(&self, o: &Laurent) -> Laurent {
        if self.is_zero() || o.is_zero() {
            return Laurent::ZERO;
        }
        let len = self.len.min(o.len);
        let mut q = [0.0; TERMS];
        for k in 0..len {
            let (mut s, mut a) = (self.c[k], libm::fabs(self.c[k]));
            for j in 1..=k {
                let t = o.c[j] * q[k - j];
                s -= t;
                a += libm::fabs(t);
            }
            q[k] = cancel(s, a) / o.c[0];
        }
        Laurent {
            v: self.v - o.v,
            len,
            c: q,
        }
        .normalized()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_arithmetic() {
        let e = Laurent::epsilon(1.0);
        let six = Laurent::constant(6.0);
        let seven = Laurent::constant(7.0);
        // (6ε − 7)/ε = −7/ε + 6: leading −7 at ε^−1 (Nise Example 6.2, row s^2).
        let x = six.mul(&e).sub(&seven).div(&e);
        assert_eq!(x.leading(), Some((-7.0, -1)));
        assert_eq!(x.sign(), -1);
        assert_eq!(x.limit(), None);
        assert!((x.value_at(1e-3) - (6.0 - 7000.0)).abs() < 1e-9);
        // 1/(1 − ε) = 1 + ε + ε² + ...
        let y = Laurent::constant(1.0).div(&Laurent::constant(1.0).sub(&e));
        assert_eq!(y.leading(), Some((1.0, 0)));
        assert!((y.value_at(0.5) - 2.0).abs() < 1e-4);
        // Exact cancellation: (2 + ε) − (2 + ε) = 0; (2 + ε) − 2 = ε.
        let a = Laurent::constant(2.0).sub(&e.scale(-1.0));
        assert!(a.sub(&a).is_zero());
        assert_eq!(a.sub(&Laurent::constant(2.0)).leading(), Some((1.0, 1)));
        assert_eq!(Laurent::ZERO.sign(), 0);
        assert!(Laurent::constant(1.0).div(&Laurent::ZERO).is_zero());
    }
}
