//! Roots of real polynomials: Aberth–Ehrlich simultaneous iteration, Newton polishing on the
//! original polynomial, exact roots at the origin, conjugate-pair clean-up.
//!
//! Accuracy: simple roots to a few ulps of the root modulus; a root of multiplicity m only to
//! about `eps^(1/m)` relative (≈ 1.5e-8 for a double root), which is why the stability verdict
//! comes from the Routh table and the roots are the cross-check.
//!
//! Tolerances (relative to `max(1, |z|)`):
//! * [`AXIS_TOL`] = 1e-6: a root with `|Re z| ≤ AXIS_TOL·max(1,|z|)` is "on the jω axis";
//! * [`CLUSTER_TOL`] = 1e-5: roots closer than this are counted as one repeated root;
//! * [`IMAG_TOL`] = 1e-7: smaller imaginary parts are set to zero (real roots).
//!
//! No panics; a polynomial whose iteration does not converge comes back as an error value.

use super::complex::Complex;
use super::poly::{MAX_DEGREE, Poly};

/// Relative tolerance for "on the imaginary axis" (see the module docs).
pub const AXIS_TOL: f64 = 1e-6;
/// Relative distance under which two roots count as one repeated root.
pub const CLUSTER_TOL: f64 = 1e-5;
/// Imaginary parts below `IMAG_TOL·max(1,|z|)` are set to zero: real roots, including a
/// double real root, which the iteration returns as a pair `x ± j·O(sqrt(eps))`.
pub const IMAG_TOL: f64 = 1e-7;

const MAX_ITER: usize = 800;

/// Where a root lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    /// `Re z < 0` beyond the axis tolerance.
    Left,
    /// On the jω axis within [`AXIS_TOL`].
    Axis,
    /// `Re z > 0` beyond the axis tolerance.
    Right,
}

/// Classify a root against [`AXIS_TOL`].
pub fn half_plane(z: Complex) -> Half {
    let tol = AXIS_TOL * libm::fmax(1.0, z.abs());
    if z.re > tol {
        Half::Right
    } else if z.re < -tol {
        Half::Left
    } else {
        Half::Axis
    }
}

/// The roots of a polynomial, sorted by real part then imaginary part (descending `im`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roots {
    z: [Complex; MAX_DEGREE],
    n: usize,
}

/// Root-finder failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RootError {
    /// The iteration did not converge in the iteration budget.
    NoConvergence,
}

impl core::fmt::Display for RootError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("the root finder did not converge")
    }
}

impl Roots {
    /// The roots.
    pub fn as_slice(&self) -> &[Complex] {
        &self.z[..self.n]
    }

    /// Number of roots (= degree).
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for a constant polynomial.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// How many roots (including `z` itself) lie within [`CLUSTER_TOL`] of root `i`.
    pub fn multiplicity(&self, i: usize) -> usize {
        let Some(&zi) = self.as_slice().get(i) else {
            return 0;
        };
        self.as_slice()
            .iter()
            .filter(|&&w| (w - zi).abs() <= CLUSTER_TOL * libm::fmax(1.0, zi.abs()))
            .count()
    }

    /// Counts `(left, axis, right)` half-plane roots.
    pub fn count_halves(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for &z in self.as_slice() {
            match half_plane(z) {
                Half::Left => c.0 += 1,
                Half::Axis => c.1 += 1,
                Half::Right => c.2 += 1,
            }
        }
        c
    }

    /// True when some axis root is repeated (a repeated jω root grows like `t·sin ωt`).
    pub fn has_repeated_axis_root(&self) -> bool {
        (0..self.n).any(|i| half_plane(self.z[i]) == Half::Axis && self.multiplicity(i) > 1)
    }
}

/// All roots of `p`.
pub fn roots(p: &Poly) -> Result<Roots, RootError> {
    let mut out = Roots {
        z: [Complex::default(); MAX_DEGREE],
        n: 0,
    };
    let (zeros, q) = p.strip_origin_roots();
    out.n = zeros;
    let deg = q.degree();
    let lead = q.coeffs()[0];
    let mut a = [0.0; MAX_DEGREE + 1];
    for (slot, &c) in a.iter_mut().zip(q.coeffs()) {
        *slot = c / lead;
    }
    let monic = &a[..=deg];
    match deg {
        0 => {}
        1 => {
            out.z[out.n] = Complex::real(-monic[1]);
            out.n += 1;
        }
        2 => {
            let (r1, r2) = quadratic(monic[1], monic[2]);
            out.z[out.n] = r1;
            out.z[out.n + 1] = r2;
            out.n += 2;
        }
        _ => {
            let mut z = [Complex::default(); MAX_DEGREE];
            aberth(monic, &mut z[..deg])?;
            for r in &mut z[..deg] {
                *r = polish(monic, *r);
            }
            clean_conjugates(&mut z[..deg]);
            out.z[out.n..out.n + deg].copy_from_slice(&z[..deg]);
            out.n += deg;
        }
    }
    sort(&mut out.z[..out.n]);
    Ok(out)
}

/// Roots of `s² + b s + c` without cancellation.
fn quadratic(b: f64, c: f64) -> (Complex, Complex) {
    let disc = b * b - 4.0 * c;
    if disc >= 0.0 {
        let sq = libm::sqrt(disc);
        let q = -0.5 * (b + libm::copysign(sq, b));
        if q == 0.0 {
            return (Complex::real(0.0), Complex::real(0.0));
        }
        (Complex::real(q), Complex::real(c / q))
    } else {
        let im = 0.5 * libm::sqrt(-disc);
        (Complex::new(-0.5 * b, im), Complex::new(-0.5 * b, -im))
    }
}

/// `(p(z), p'(z), error bound of p(z))` for monic descending coefficients.
fn eval_with_bound(a: &[f64], z: Complex) -> (Complex, Complex, f64) {
    let mut p = Complex::real(a[0]);
    let mut d = Complex::default();
    let r = z.abs();
    let mut bound = libm::fabs(a[0]);
    for &c in &a[1..] {
        d = d * z + p;
        p = p * z + Complex::real(c);
        bound = bound * r + libm::fabs(c);
    }
    (p, d, bound * 4.0 * f64::EPSILON)
}

fn aberth(a: &[f64], z: &mut [Complex]) -> Result<(), RootError> {
    let n = z.len();
    // Start on a circle of radius (|a_n|)^(1/n) (geometric mean of the root moduli), scaled
    // up to the Cauchy-type bound when that is smaller than 1e-3 of it.
    let mut radius = libm::pow(libm::fabs(a[n]), 1.0 / n as f64);
    let cauchy = 1.0
        + a[1..]
            .iter()
            .fold(0.0f64, |m, &c| libm::fmax(m, libm::fabs(c)));
    if !(radius.is_finite() && radius > 1e-3 * cauchy) {
        radius = cauchy * 0.5;
    }
    for (k, zk) in z.iter_mut().enumerate() {
        let ang = 0.4 + 2.0 * core::f64::consts::PI * k as f64 / n as f64;
        *zk = Complex::new(radius * libm::cos(ang), radius * libm::sin(ang));
    }
    let mut done = [false; MAX_DEGREE];
    for _ in 0..MAX_ITER {
        let mut all = true;
        for i in 0..n {
            if done[i] {
                continue;
            }
            let (p, d, bound) = eval_with_bound(a, z[i]);
            if p.abs() <= bound {
                done[i] = true;
                continue;
            }
            all = false;
            let ratio = p / d;
            let mut sum = Complex::default();
            for j in 0..n {
                if j != i {
                    sum = sum + (z[i] - z[j]).recip();
                }
            }
            let w = ratio / (Complex::real(1.0) - ratio * sum);
            if !w.is_finite() {
                // Perturb off a critical point and try again.
                z[i] = z[i] + Complex::new(1e-7 * libm::fmax(1.0, z[i].abs()), 1e-7);
                continue;
            }
            z[i] = z[i] - w;
            if w.abs() <= 2.0 * f64::EPSILON * libm::fmax(z[i].abs(), f64::MIN_POSITIVE) {
                done[i] = true;
            }
        }
        if all {
            return Ok(());
        }
    }
    if z.iter().all(|r| r.is_finite()) && done[..n].iter().all(|&d| d) {
        Ok(())
    } else {
        Err(RootError::NoConvergence)
    }
}

/// A few Newton steps on `p`, kept only while they reduce `|p(z)|`.
fn polish(a: &[f64], mut z: Complex) -> Complex {
    let (mut p, _, _) = eval_with_bound(a, z);
    for _ in 0..3 {
        let (_, d, _) = eval_with_bound(a, z);
        let step = p / d;
        if !step.is_finite() {
            break;
        }
        let trial = z - step;
        let (pt, _, _) = eval_with_bound(a, trial);
        if pt.abs() < p.abs() {
            z = trial;
            p = pt;
        } else {
            break;
        }
    }
    z
}

/// Real polynomial: snap tiny imaginary parts to zero and make pairs exact conjugates.
fn clean_conjugates(z: &mut [Complex]) {
    let n = z.len();
    for r in z.iter_mut() {
        if libm::fabs(r.im) <= IMAG_TOL * libm::fmax(1.0, r.abs()) {
            r.im = 0.0;
        }
    }
    let mut paired = [false; MAX_DEGREE];
    for i in 0..n {
        if paired[i] || z[i].im <= 0.0 {
            continue;
        }
        // Nearest unpaired root to conj(z_i) with negative imaginary part.
        let target = z[i].conj();
        let mut best: Option<usize> = None;
        for j in 0..n {
            if j == i || paired[j] || z[j].im >= 0.0 {
                continue;
            }
            if best.is_none_or(|b| (z[j] - target).abs() < (z[b] - target).abs()) {
                best = Some(j);
            }
        }
        if let Some(j) = best {
            let re = 0.5 * (z[i].re + z[j].re);
            let im = 0.5 * (z[i].im - z[j].im);
            z[i] = Complex::new(re, im);
            z[j] = Complex::new(re, -im);
            paired[i] = true;
            paired[j] = true;
        }
    }
}

fn sort(z: &mut [Complex]) {
    // Insertion sort (n <= 10): by real part ascending, then imaginary part descending.
    for i in 1..z.len() {
        let mut j = i;
        while j > 0 && before(z[j], z[j - 1]) {
            z.swap(j, j - 1);
            j -= 1;
        }
    }
}

fn before(a: Complex, b: Complex) -> bool {
    a.re < b.re || (a.re == b.re && a.im > b.im)
}

impl core::error::Error for RootError {}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Complex, re: f64, im: f64, tol: f64) -> bool {
        libm::fabs(a.re - re) <= tol && libm::fabs(a.im - im) <= tol
    }

    #[test]
    fn thesis_short_period_cubic() {
        // testdata/thesis/stability_modes.csv table 6.44 row h/c 0.06; reference roots
        // from testdata/reference/stability/roots.csv (numpy.roots).
        let p = Poly::parse("s^3 + 9.063 s^2 + 2.399 s + 7.599").unwrap();
        let r = roots(&p).unwrap();
        let z = r.as_slice();
        assert!(close(z[0], -8.889_290_85, 0.0, 1e-8), "{z:?}");
        assert!(close(z[1], -0.086_854_57, 0.920_491_78, 1e-8), "{z:?}");
        assert!(close(z[2], -0.086_854_57, -0.920_491_78, 1e-8), "{z:?}");
        assert_eq!(r.count_halves(), (3, 0, 0));
    }

    #[test]
    fn textbook_and_repeated_roots() {
        // Nise, Control Systems Engineering, Example 6.4: roots -7, ±2j, ±j√2.
        let p = Poly::parse("s^5 + 7 s^4 + 6 s^3 + 42 s^2 + 8 s + 56").unwrap();
        let r = roots(&p).unwrap();
        assert_eq!(r.count_halves(), (1, 4, 0));
        assert!(close(r.as_slice()[0], -7.0, 0.0, 1e-10));
        // (s^2+1)^2 (s+1): a double pair on the axis, found only to ~1e-8.
        let q = Poly::parse("s^5 + s^4 + 2 s^3 + 2 s^2 + s + 1").unwrap();
        let r = roots(&q).unwrap();
        assert_eq!(r.count_halves(), (1, 4, 0));
        assert!(r.has_repeated_axis_root());
        // Roots at the origin are exact.
        let r = roots(&Poly::parse("s^3 + s^2").unwrap()).unwrap();
        assert_eq!(r.as_slice()[1], Complex::real(0.0));
        assert_eq!(r.as_slice()[2], Complex::real(0.0));
        assert!(r.has_repeated_axis_root());
        // Wilkinson-like spread: (s+1)(s+2)...(s+10), degree 10.
        let mut w = Poly::parse("1").unwrap();
        for k in 1..=10 {
            w = w
                .mul(&Poly::from_descending(&[1.0, k as f64]).unwrap())
                .unwrap();
        }
        let r = roots(&w).unwrap();
        for (k, z) in r.as_slice().iter().enumerate() {
            assert!(close(*z, -((10 - k) as f64), 0.0, 1e-6), "{k}: {z:?}");
        }
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]
        /// Polynomials built from distinct known roots (real, and conjugate pairs spread on
        /// an annulus 0.1..10): every root is recovered to 1e-7·max(1, |z|).
        #[test]
        fn recovers_constructed_roots(
            reals in proptest::collection::vec(-10.0f64..10.0, 0..4),
            pairs in proptest::collection::vec((-10.0f64..10.0, 0.1f64..10.0), 0..4),
        ) {
            let mut want: std::vec::Vec<Complex> = std::vec::Vec::new();
            let mut p = Poly::from_descending(&[1.0]).unwrap();
            for &r in &reals {
                want.push(Complex::real(r));
                p = p.mul(&Poly::from_descending(&[1.0, -r]).unwrap()).unwrap();
            }
            for &(re, im) in &pairs {
                want.push(Complex::new(re, im));
                want.push(Complex::new(re, -im));
                let q = Poly::from_descending(&[1.0, -2.0 * re, re * re + im * im]).unwrap();
                p = p.mul(&q).unwrap();
            }
            // Keep the roots distinct (clusters are covered by the repeated-root tests).
            for i in 0..want.len() {
                for j in 0..i {
                    prop_assume!((want[i] - want[j]).abs() > 0.05);
                }
            }
            let got = roots(&p).unwrap();
            prop_assert_eq!(got.len(), want.len());
            for w in &want {
                let d = got.as_slice().iter().map(|g| (*g - *w).abs()).fold(f64::INFINITY, f64::min);
                prop_assert!(d <= 1e-7 * libm::fmax(1.0, w.abs()), "{} {:?}: {:?}", p, w, got);
            }
        }
    }
}
