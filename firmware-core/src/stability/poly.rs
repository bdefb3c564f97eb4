//! Real polynomials in `s` of degree up to [`MAX_DEGREE`], fixed-size storage.
//!
//! Coefficients are stored in **descending** powers, as written in the thesis tables
//! (`s^3 + 9.063 s^2 + 2.399 s + 7.599` is `[1, 9.063, 2.399, 7.599]`). Leading zeros are
//! stripped, so the first coefficient of a non-zero polynomial is non-zero.
//!
//! Text forms accepted by [`Poly::parse`]:
//! * an expression in `s`: terms `[coef][*]s[^n]` or a constant, joined by `+`/`-`, whitespace
//!   anywhere between tokens, implicit coefficient 1 (`s^2`, `-s`), numbers with an optional
//!   exponent (`1.09E-01`); repeated powers add up;
//! * a coefficient list in descending powers: `[1, 9.063, 2.399, 7.599]`, `1, 9.063, 2.399` or
//!   `1 9.063 2.399` (no `s` in the text).
//!
//! Every error carries the byte offset in the input at which it was found. No panics on input.

use core::fmt;

/// Highest degree a [`Poly`] can hold.
pub const MAX_DEGREE: usize = 10;
/// Coefficient capacity (`MAX_DEGREE + 1`).
pub const CAPACITY: usize = MAX_DEGREE + 1;

/// A real polynomial with descending coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly {
    c: [f64; CAPACITY],
    len: usize,
}

/// Why a coefficient slice cannot become a [`Poly`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolyError {
    /// No coefficients, or all of them zero.
    Zero,
    /// Degree above [`MAX_DEGREE`].
    DegreeTooHigh {
        /// The degree asked for.
        degree: usize,
    },
    /// A coefficient is NaN or infinite.
    NonFinite {
        /// Index in the slice (descending order).
        index: usize,
    },
}

impl fmt::Display for PolyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PolyError::Zero => write!(f, "the polynomial is zero (no non-zero coefficient)"),
            PolyError::DegreeTooHigh { degree } => {
                write!(f, "degree {degree} is above the maximum {MAX_DEGREE}")
            }
            PolyError::NonFinite { index } => {
                write!(f, "coefficient {index} is not a finite number")
            }
        }
    }
}

/// What went wrong while parsing polynomial text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParseErrorKind {
    /// Empty text.
    Empty,
    /// A character that fits nowhere.
    UnexpectedChar(char),
    /// A term (number or `s`) was expected here.
    ExpectedTerm,
    /// `^` must be followed by a non-negative integer.
    ExpectedExponent,
    /// A number that does not parse or is not finite.
    BadNumber,
    /// Power above [`MAX_DEGREE`].
    DegreeTooHigh,
    /// A `+` or `-` between terms was expected.
    ExpectedOperator,
    /// Every coefficient is zero.
    ZeroPolynomial,
}

/// A parse error with the byte offset into the input text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParseError {
    /// Byte offset of the offending character (input length for "unexpected end").
    pub offset: usize,
    /// What was wrong.
    pub kind: ParseErrorKind,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = self.offset;
        match self.kind {
            ParseErrorKind::Empty => write!(f, "offset {at}: empty polynomial"),
            ParseErrorKind::UnexpectedChar(c) => {
                write!(f, "offset {at}: unexpected character {c:?}")
            }
            ParseErrorKind::ExpectedTerm => {
                write!(f, "offset {at}: expected a number or `s`")
            }
            ParseErrorKind::ExpectedExponent => {
                write!(
                    f,
                    "offset {at}: expected a non-negative integer power after `^`"
                )
            }
            ParseErrorKind::BadNumber => write!(f, "offset {at}: not a finite number"),
            ParseErrorKind::DegreeTooHigh => {
                write!(
                    f,
                    "offset {at}: power above the maximum degree {MAX_DEGREE}"
                )
            }
            ParseErrorKind::ExpectedOperator => {
                write!(f, "offset {at}: expected `+` or `-` between terms")
            }
            ParseErrorKind::ZeroPolynomial => write!(f, "offset {at}: the polynomial is zero"),
        }
    }
}

impl Poly {
    /// From descending coefficients (leading zeros are dropped).
    pub fn from_descending(coeffs: &[f64]) -> Result<Poly, PolyError> {
        if let Some(index) = coeffs.iter().position(|c| !c.is_finite()) {
            return Err(PolyError::NonFinite { index });
        }
        let first = coeffs
            .iter()
            .position(|&c| c != 0.0)
            .ok_or(PolyError::Zero)?;
        let tail = &coeffs[first..];
        if tail.len() > CAPACITY {
            return Err(PolyError::DegreeTooHigh {
                degree: tail.len() - 1,
            });
        }
        let mut c = [0.0; CAPACITY];
        c[..tail.len()].copy_from_slice(tail);
        Ok(Poly { c, len: tail.len() })
    }

    /// From ascending coefficients (`a0, a1, ...`).
    pub fn from_ascending(coeffs: &[f64]) -> Result<Poly, PolyError> {
        let mut rev = [0.0; CAPACITY];
        let keep = coeffs.iter().rposition(|&c| c != 0.0).map_or(0, |i| i + 1);
        if keep > CAPACITY {
            return Err(PolyError::DegreeTooHigh { degree: keep - 1 });
        }
        for (i, &v) in coeffs[..keep].iter().enumerate() {
            rev[keep - 1 - i] = v;
        }
        Poly::from_descending(&rev[..keep])
    }

    /// Degree (0 for a non-zero constant).
    pub fn degree(&self) -> usize {
        self.len - 1
    }

    /// Descending coefficients, leading one non-zero.
    pub fn coeffs(&self) -> &[f64] {
        &self.c[..self.len]
    }

    /// Coefficient of `s^power` (0 above the degree).
    pub fn coeff(&self, power: usize) -> f64 {
        if power > self.degree() {
            0.0
        } else {
            self.c[self.degree() - power]
        }
    }

    /// Value at a real `s` (Horner).
    pub fn eval(&self, s: f64) -> f64 {
        self.coeffs().iter().fold(0.0, |acc, &a| acc * s + a)
    }

    /// Value at a complex `s` (Horner).
    pub fn eval_complex(&self, s: super::Complex) -> super::Complex {
        self.coeffs()
            .iter()
            .fold(super::Complex::default(), |acc, &a| {
                acc * s + super::Complex::real(a)
            })
    }

    /// Derivative `dP/ds`; `None` for a constant.
    pub fn derivative(&self) -> Option<Poly> {
        let n = self.degree();
        if n == 0 {
            return None;
        }
        let mut c = [0.0; CAPACITY];
        for (i, slot) in c.iter_mut().enumerate().take(n) {
            *slot = self.c[i] * (n - i) as f64;
        }
        Poly::from_descending(&c[..n]).ok()
    }

    /// Product, `None` when the degree would exceed [`MAX_DEGREE`].
    pub fn mul(&self, o: &Poly) -> Option<Poly> {
        let deg = self.degree() + o.degree();
        if deg > MAX_DEGREE {
            return None;
        }
        let mut c = [0.0; CAPACITY];
        for (i, &a) in self.coeffs().iter().enumerate() {
            for (j, &b) in o.coeffs().iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Poly::from_descending(&c[..=deg]).ok()
    }

    /// The terms of even (`odd = false`) or odd power; `None` when there are none.
    pub fn parity_part(&self, odd: bool) -> Option<Poly> {
        let mut asc = [0.0; CAPACITY];
        for (k, slot) in asc.iter_mut().enumerate().take(self.degree() + 1) {
            if (k % 2 == 1) == odd {
                *slot = self.coeff(k);
            }
        }
        Poly::from_ascending(&asc[..=self.degree()]).ok()
    }

    /// Largest coefficient magnitude.
    pub fn max_abs(&self) -> f64 {
        self.coeffs()
            .iter()
            .fold(0.0, |m, &c| libm::fmax(m, libm::fabs(c)))
    }

    /// Polynomial division `self = q·d + r`; remainder coefficients below
    /// `tol·max|self|` are dropped, and `r` is `None` when nothing is left.
    pub fn div_rem(&self, d: &Poly, tol: f64) -> (Option<Poly>, Option<Poly>) {
        let n = self.degree();
        let m = d.degree();
        if n < m {
            return (None, Some(*self));
        }
        let mut r = [0.0; CAPACITY];
        r[..=n].copy_from_slice(self.coeffs());
        let mut q = [0.0; CAPACITY];
        let lead = d.coeffs()[0];
        for i in 0..=n - m {
            let f = r[i] / lead;
            q[i] = f;
            for (j, &dc) in d.coeffs().iter().enumerate() {
                r[i + j] -= f * dc;
            }
            r[i] = 0.0;
        }
        let scale = tol * self.max_abs();
        for v in &mut r[n - m + 1..=n] {
            if libm::fabs(*v) <= scale {
                *v = 0.0;
            }
        }
        (
            Poly::from_descending(&q[..=n - m]).ok(),
            Poly::from_descending(&r[n - m + 1..=n]).ok(),
        )
    }

    /// Monic greatest common divisor by Euclid's algorithm with relative tolerance `tol`
    /// on the remainders (a constant `1` when the polynomials are coprime).
    pub fn gcd(&self, other: &Poly, tol: f64) -> Poly {
        let (mut a, mut b) = if self.degree() >= other.degree() {
            (self.monic(), other.monic())
        } else {
            (other.monic(), self.monic())
        };
        loop {
            if b.degree() == 0 {
                return Poly::one();
            }
            match a.div_rem(&b, tol).1 {
                None => return b,
                Some(r) => {
                    a = b;
                    b = r.monic();
                }
            }
        }
    }

    /// Divided by its leading coefficient.
    pub fn monic(&self) -> Poly {
        let mut p = *self;
        let lead = self.c[0];
        for v in &mut p.c[..p.len] {
            *v /= lead;
        }
        p.c[0] = 1.0;
        p
    }

    /// The constant polynomial 1.
    pub fn one() -> Poly {
        let mut c = [0.0; CAPACITY];
        c[0] = 1.0;
        Poly { c, len: 1 }
    }

    /// Number of roots at the origin (trailing zero coefficients) and the polynomial with
    /// those factors of `s` divided out.
    pub fn strip_origin_roots(&self) -> (usize, Poly) {
        let zeros = self
            .coeffs()
            .iter()
            .rev()
            .take_while(|&&c| c == 0.0)
            .count();
        let mut p = *self;
        p.len -= zeros;
        for v in &mut p.c[p.len..] {
            *v = 0.0;
        }
        (zeros, p)
    }

    /// Parse an expression in `s` or a coefficient list (see the module docs).
    pub fn parse(text: &str) -> Result<Poly, ParseError> {
        if text.trim().is_empty() {
            return Err(ParseError {
                offset: text.len(),
                kind: ParseErrorKind::Empty,
            });
        }
        if text.contains('s') || text.contains('S') {
            parse_expression(text)
        } else {
            parse_list(text)
        }
    }
}

impl fmt::Display for Poly {
    /// `s^3 + 9.063 s^2 + 2.399 s + 7.599` (shortest round-trip numbers).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.degree();
        let mut first = true;
        for (i, &a) in self.coeffs().iter().enumerate() {
            if a == 0.0 {
                continue;
            }
            let power = n - i;
            let mag = libm::fabs(a);
            if first {
                if a < 0.0 {
                    f.write_str("-")?;
                }
            } else if a < 0.0 {
                f.write_str(" - ")?;
            } else {
                f.write_str(" + ")?;
            }
            first = false;
            let show_coef = power == 0 || mag != 1.0;
            if show_coef {
                write!(f, "{mag}")?;
            }
            if power > 0 {
                if show_coef {
                    f.write_str(" ")?;
                }
                f.write_str("s")?;
                if power > 1 {
                    write!(f, "^{power}")?;
                }
            }
        }
        Ok(())
    }
}

fn err(offset: usize, kind: ParseErrorKind) -> ParseError {
    ParseError { offset, kind }
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// Scan a number (`12`, `1.5`, `.5`, `2e-3`) starting at `i`; returns its end.
fn scan_number(b: &[u8], start: usize) -> usize {
    let mut i = start;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i > start && i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    i
}

fn number_at(text: &str, start: usize, end: usize) -> Result<f64, ParseError> {
    let v: f64 = text[start..end]
        .parse()
        .map_err(|_| err(start, ParseErrorKind::BadNumber))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(start, ParseErrorKind::BadNumber))
    }
}

fn unexpected(text: &str, i: usize) -> ParseError {
    let c = text[i..].chars().next().unwrap_or('?');
    err(i, ParseErrorKind::UnexpectedChar(c))
}

fn parse_expression(text: &str) -> Result<Poly, ParseError> {
    let b = text.as_bytes();
    let mut asc = [0.0f64; CAPACITY];
    let mut i = skip_ws(b, 0);
    let mut first = true;
    while i < b.len() {
        // Sign (optional for the first term).
        let mut sign = 1.0;
        if b[i] == b'+' || b[i] == b'-' {
            if b[i] == b'-' {
                sign = -1.0;
            }
            i = skip_ws(b, i + 1);
        } else if !first {
            return Err(err(i, ParseErrorKind::ExpectedOperator));
        }
        first = false;
        if i >= b.len() {
            return Err(err(i, ParseErrorKind::ExpectedTerm));
        }
        // Coefficient.
        let mut coef = 1.0;
        let mut have_coef = false;
        let end = scan_number(b, i);
        if end > i {
            coef = number_at(text, i, end)?;
            have_coef = true;
            i = skip_ws(b, end);
            if i < b.len() && b[i] == b'*' {
                i = skip_ws(b, i + 1);
                if i >= b.len() || !(b[i] == b's' || b[i] == b'S') {
                    return Err(err(i, ParseErrorKind::ExpectedTerm));
                }
            }
        }
        // Power of s.
        let mut power = 0usize;
        if i < b.len() && (b[i] == b's' || b[i] == b'S') {
            power = 1;
            i = skip_ws(b, i + 1);
            if i < b.len() && b[i] == b'^' {
                i = skip_ws(b, i + 1);
                let start = i;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                if i == start {
                    return Err(err(start, ParseErrorKind::ExpectedExponent));
                }
                power = text[start..i]
                    .parse()
                    .map_err(|_| err(start, ParseErrorKind::DegreeTooHigh))?;
                if power > MAX_DEGREE {
                    return Err(err(start, ParseErrorKind::DegreeTooHigh));
                }
                i = skip_ws(b, i);
            }
        } else if !have_coef {
            return if i < b.len() {
                Err(unexpected(text, i))
            } else {
                Err(err(i, ParseErrorKind::ExpectedTerm))
            };
        }
        asc[power] += sign * coef;
        if i < b.len() && !(b[i] == b'+' || b[i] == b'-') {
            return Err(if b[i].is_ascii_digit() || b[i] == b's' || b[i] == b'.' {
                err(i, ParseErrorKind::ExpectedOperator)
            } else {
                unexpected(text, i)
            });
        }
    }
    Poly::from_ascending(&asc).map_err(|_| err(0, ParseErrorKind::ZeroPolynomial))
}

fn parse_list(text: &str) -> Result<Poly, ParseError> {
    let b = text.as_bytes();
    let mut i = skip_ws(b, 0);
    let bracket = i < b.len() && b[i] == b'[';
    if bracket {
        i = skip_ws(b, i + 1);
    }
    let mut c = [0.0f64; CAPACITY + 1];
    let mut n = 0usize;
    let mut closed = false;
    while i < b.len() {
        if bracket && b[i] == b']' {
            closed = true;
            i = skip_ws(b, i + 1);
            break;
        }
        let start = i;
        if b[i] == b'+' || b[i] == b'-' {
            i += 1;
        }
        let end = scan_number(b, i);
        if end == i {
            return Err(if i < b.len() {
                unexpected(text, i)
            } else {
                err(i, ParseErrorKind::ExpectedTerm)
            });
        }
        if n == CAPACITY + 1 {
            return Err(err(start, ParseErrorKind::DegreeTooHigh));
        }
        c[n] = number_at(text, start, end)?;
        n += 1;
        i = skip_ws(b, end);
        if i < b.len() && b[i] == b',' {
            i = skip_ws(b, i + 1);
        }
    }
    if bracket && !closed {
        return Err(err(text.len(), ParseErrorKind::UnexpectedChar(']')));
    }
    if i < b.len() {
        return Err(unexpected(text, i));
    }
    if n == 0 {
        return Err(err(text.len(), ParseErrorKind::Empty));
    }
    Poly::from_descending(&c[..n]).map_err(|e| match e {
        PolyError::DegreeTooHigh { .. } => err(0, ParseErrorKind::DegreeTooHigh),
        _ => err(0, ParseErrorKind::ZeroPolynomial),
    })
}

impl core::error::Error for PolyError {}

impl core::error::Error for ParseError {}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::ToString;

    fn p(t: &str) -> std::vec::Vec<f64> {
        Poly::parse(t).unwrap().coeffs().to_vec()
    }

    #[test]
    fn parses_thesis_polynomials() {
        // testdata/thesis/stability_modes.csv, table 6.44 row 1 and table 6.47 row 1.
        assert_eq!(
            p("s^3 + 9.063 s^2 + 2.399 s + 7.599"),
            [1.0, 9.063, 2.399, 7.599]
        );
        assert_eq!(
            p("0.8547 s^3 + 7.623 s^2 + 0.2402 s + 0.1387"),
            [0.8547, 7.623, 0.2402, 0.1387]
        );
        assert_eq!(p("-0.2989 s - 11.03"), [-0.2989, -11.03]);
        assert_eq!(p("11.03 s^2 + 3.207 s + 0.02067"), [11.03, 3.207, 0.02067]);
    }

    #[test]
    fn parses_variants() {
        assert_eq!(p("s"), [1.0, 0.0]);
        assert_eq!(p("-s"), [-1.0, 0.0]);
        assert_eq!(p("7"), [7.0]);
        assert_eq!(p("  2*s^2-3*s+1 "), [2.0, -3.0, 1.0]);
        assert_eq!(p("2s^2+s"), [2.0, 1.0, 0.0]);
        assert_eq!(p("s ^ 2 + s^2"), [2.0, 0.0, 0.0]);
        assert_eq!(p("1.09E-01 s + 1e2"), [0.109, 100.0]);
        assert_eq!(p("1 + s^2"), [1.0, 0.0, 1.0]);
        assert_eq!(p("[1, 9.063, 2.399, 7.599]"), [1.0, 9.063, 2.399, 7.599]);
        assert_eq!(p("1 2 3"), [1.0, 2.0, 3.0]);
        assert_eq!(p("0, 0, 1,-2"), [1.0, -2.0]);
        assert_eq!(p("s^10 + 1").len(), 11);
    }

    #[test]
    fn parse_errors_have_offsets() {
        let e = |t: &str| Poly::parse(t).unwrap_err();
        assert_eq!(e("").kind, ParseErrorKind::Empty);
        assert_eq!(
            e("s^3 + 9.063 x^2"),
            ParseError {
                offset: 12,
                kind: ParseErrorKind::UnexpectedChar('x')
            }
        );
        assert_eq!(e("s^ + 1").offset, 3);
        assert_eq!(e("s^ + 1").kind, ParseErrorKind::ExpectedExponent);
        assert_eq!(e("s^11").kind, ParseErrorKind::DegreeTooHigh);
        assert_eq!(e("s^3 +").kind, ParseErrorKind::ExpectedTerm);
        assert_eq!(e("s^2 s").kind, ParseErrorKind::ExpectedOperator);
        assert_eq!(e("s^2 s").offset, 4);
        assert_eq!(e("s - s").kind, ParseErrorKind::ZeroPolynomial);
        assert_eq!(e("[1, 2").kind, ParseErrorKind::UnexpectedChar(']'));
        assert_eq!(e("1, x").offset, 3);
        assert_eq!(
            e("1 2 3 4 5 6 7 8 9 10 11 12").kind,
            ParseErrorKind::DegreeTooHigh
        );
        assert!(e("s^3 + 9.063 x^2").to_string().starts_with("offset 12:"));
    }

    #[test]
    fn display_round_trips() {
        for t in [
            "s^3 + 9.063 s^2 + 2.399 s + 7.599",
            "-0.2989 s - 11.03",
            "0.8547 s^3 + 7.623 s^2 + 0.2402 s + 0.1387",
            "s^4 - 1",
        ] {
            let q = Poly::parse(t).unwrap();
            assert_eq!(q.to_string(), t);
        }
    }

    #[test]
    fn algebra() {
        let a = Poly::parse("s^2 + 1").unwrap();
        let b = Poly::parse("s + 1").unwrap();
        let sq = a.mul(&a).unwrap().mul(&b).unwrap();
        // (s^2+1)^2 (s+1) = s^5 + s^4 + 2s^3 + 2s^2 + s + 1
        assert_eq!(sq.coeffs(), [1.0, 1.0, 2.0, 2.0, 1.0, 1.0]);
        assert_eq!(a.derivative().unwrap().coeffs(), [2.0, 0.0]);
        assert_eq!(sq.eval(1.0), 8.0);
        let (z, q) = Poly::parse("s^3 + 2 s^2").unwrap().strip_origin_roots();
        assert_eq!((z, q.coeffs()), (2, &[1.0, 2.0][..]));
        assert_eq!(
            Poly::from_ascending(&[3.0, 2.0, 1.0, 0.0])
                .unwrap()
                .coeffs(),
            [1.0, 2.0, 3.0]
        );
        assert!(Poly::from_descending(&[f64::NAN]).is_err());
        assert!(Poly::parse("s^10").unwrap().mul(&b).is_none());
        // (s^2+1)^2 (s+1): even part s^4 + 2s^2 + 1, odd part s^5 + 2s^3 + s; gcd (s^2+1)^2.
        let e = sq.parity_part(false).unwrap();
        let o = sq.parity_part(true).unwrap();
        assert_eq!(e.coeffs(), [1.0, 0.0, 2.0, 0.0, 1.0]);
        assert_eq!(o.coeffs(), [1.0, 0.0, 2.0, 0.0, 1.0, 0.0]);
        assert_eq!(e.gcd(&o, 1e-9).coeffs(), [1.0, 0.0, 2.0, 0.0, 1.0]);
        let (q, r) = sq.div_rem(&a, 1e-12);
        assert_eq!(q.unwrap().coeffs(), [1.0, 1.0, 1.0, 1.0]);
        assert!(r.is_none());
        assert_eq!(b.gcd(&a, 1e-9).coeffs(), [1.0]);
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;
    use std::string::ToString;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]
        /// Display then parse gives the same coefficients (shortest round-trip numbers).
        #[test]
        fn display_parse_round_trip(c in proptest::collection::vec(-1e3f64..1e3, 1..=11)) {
            if let Ok(p) = Poly::from_descending(&c) {
                let q = Poly::parse(&p.to_string()).unwrap();
                prop_assert_eq!(p.coeffs(), q.coeffs());
            }
        }

        /// Any text gives a polynomial or an error whose offset lies inside the text.
        #[test]
        fn never_panics(t in "[ s0-9.eE^*+\\-,\\[\\]xS]{0,40}") {
            if let Err(e) = Poly::parse(&t) {
                prop_assert!(e.offset <= t.len());
            }
        }
    }
}
