//! Bracketed scalar root finding for the hydro core: Brent's method.
//!
//! Brent's method (R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall
//! 1973, chapter 4, procedure `zero`) keeps a bracket `[a, b]` with `f(a)·f(b) ≤ 0` and at each
//! step tries inverse quadratic interpolation (or the secant when only two distinct points are
//! known), falling back to bisection whenever the interpolated step would leave the bracket or
//! shrink it too slowly. It therefore never does worse than bisection and usually converges
//! superlinearly. This is an own implementation of that published algorithm.
//!
//! No heap, no panics: a missing bracket, a non-finite function value or running out of
//! iterations come back as [`RootError`].

/// Why a root was not found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RootError {
    /// `f(a)` and `f(b)` have the same sign (or the interval is empty/non-finite).
    NotBracketed,
    /// The function returned NaN or ±∞ inside the bracket.
    NonFinite,
    /// The iteration limit was reached before the tolerance.
    NoConvergence,
}

/// A root and how it was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The abscissa, within `tol` of a sign change of `f`.
    pub x: f64,
    /// `f(x)`.
    pub fx: f64,
    /// Function evaluations used (not counting the two end points).
    pub iterations: u32,
}

/// Find a root of `f` in `[a, b]` by Brent's method to absolute tolerance `tol` in `x`
/// (a relative term `2·ε·|x|` is added, as in Brent's procedure). `fa` and `fb` are `f(a)` and
/// `f(b)`, already known to the caller (the trim scan has them), so they are not re-evaluated.
pub fn brent_with_values<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
    max_iter: u32,
) -> Result<Root, RootError> {
    if !(a.is_finite() && b.is_finite() && fa.is_finite() && fb.is_finite()) {
        return Err(RootError::NotBracketed);
    }
    if fa == 0.0 {
        return Ok(Root {
            x: a,
            fx: fa,
            iterations: 0,
        });
    }
    if fb == 0.0 {
        return Ok(Root {
            x: b,
            fx: fb,
            iterations: 0,
        });
    }
    if (fa > 0.0) == (fb > 0.0) {
        return Err(RootError::NotBracketed);
    }
    // Brent's naming: b is the best estimate, a the previous one, c the contrapoint
    // (f(b) and f(c) of opposite signs).
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut iterations = 0u32;
    loop {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if libm::fabs(fc) < libm::fabs(fb) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * libm::fabs(b) + 0.5 * tol;
        let m = 0.5 * (c - b);
        if libm::fabs(m) <= tol1 || fb == 0.0 {
            return Ok(Root {
                x: b,
                fx: fb,
                iterations,
            });
        }
        if iterations >= max_iter {
            return Err(RootError::NoConvergence);
        }
        if libm::fabs(e) < tol1 || libm::fabs(fa) <= libm::fabs(fb) {
            // Bisection.
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // Secant (linear interpolation).
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                // Inverse quadratic interpolation.
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            // Accept the interpolation only if it stays inside the bracket and shrinks fast.
            if 2.0 * p < 3.0 * m * q - libm::fabs(tol1 * q) && p < libm::fabs(0.5 * e * q) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if libm::fabs(d) > tol1 {
            d
        } else if m > 0.0 {
            tol1
        } else {
            -tol1
        };
        fb = f(b);
        iterations += 1;
        if !fb.is_finite() {
            return Err(RootError::NonFinite);
        }
    }
}

/// [`brent_with_values`] evaluating the end points itself.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    tol: f64,
    max_iter: u32,
) -> Result<Root, RootError> {
    let fa = f(a);
    let fb = f(b);
    brent_with_values(f, a, b, fa, fb, tol, max_iter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_known_roots() {
        // x³ − 2x − 5 = 0: Wallis's example, root 2.0945514815423265 (Brent 1973, ch. 4).
        let r = brent(|x| x * x * x - 2.0 * x - 5.0, 2.0, 3.0, 1e-14, 100).unwrap();
        assert!((r.x - 2.094_551_481_542_326_5).abs() < 1e-13, "{r:?}");
        // cos x = x: Dottie number 0.7390851332151607.
        let r = brent(|x| libm::cos(x) - x, 0.0, 1.0, 1e-15, 100).unwrap();
        assert!((r.x - 0.739_085_133_215_160_7).abs() < 1e-14);
        assert!(r.iterations < 12, "{}", r.iterations);
        // Sign change without a zero (step): converges onto the jump.
        let r = brent(|x| if x < 0.3 { -1.0 } else { 1.0 }, 0.0, 1.0, 1e-12, 200).unwrap();
        assert!((r.x - 0.3).abs() < 1e-11);
    }

    #[test]
    fn errors_are_values() {
        assert_eq!(
            brent(|x| x * x + 1.0, -1.0, 1.0, 1e-12, 50),
            Err(RootError::NotBracketed)
        );
        assert_eq!(
            brent(|x| x, f64::NAN, 1.0, 1e-12, 50),
            Err(RootError::NotBracketed)
        );
        // NaN inside the bracket is reported, not iterated on.
        assert_eq!(
            brent(
                |x| if x > 0.0 && x < 1.0 {
                    f64::NAN
                } else {
                    x - 0.5
                },
                0.0,
                1.0,
                1e-12,
                50
            ),
            Err(RootError::NonFinite)
        );
        assert_eq!(
            brent(|x| x * x * x - 0.1, 0.0, 1.0, 1e-15, 2),
            Err(RootError::NoConvergence)
        );
    }
}
