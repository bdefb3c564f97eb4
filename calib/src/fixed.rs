//! A law given by hand, e.g. the thesis line `0.0003*rpm - 0.334` (kgf, equations.md §1), so
//! that a published calibration can be written as a calibration file and compared with a fit.
//!
//! Grammar: terms joined by `+`/`-`; a term is factors joined by `*`; a factor is a number,
//! `rpm`, or `rpm^k` (`rpm**k`). Integer powers 0..=4 make a polynomial; a single term with a
//! non-integer power makes the power law `c·rpm^m`. Coefficients are converted to N at parse.

use crate::core_map::LawShape;
use crate::error::CalibError;
use crate::units::ForceUnit;

/// A hand-given law in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedLaw {
    /// The expression as given.
    pub expression: String,
    /// The unit the expression's thrust was in.
    pub unit: ForceUnit,
    /// Shape.
    pub shape: LawShape,
    /// Coefficients in N per rev/minᵏ, order of the shape's terms.
    pub coefficients: Vec<f64>,
}

impl FixedLaw {
    /// Model value at `rpm`, N (no clamping).
    pub fn eval(&self, rpm: f64) -> f64 {
        match &self.shape {
            LawShape::Polynomial(p) => p
                .iter()
                .zip(&self.coefficients)
                .map(|(&k, c)| c * rpm.powi(i32::from(k)))
                .sum(),
            LawShape::Square => self.coefficients[0] * rpm * rpm,
            LawShape::Power => {
                if rpm <= 0.0 {
                    0.0
                } else {
                    self.coefficients[0] * rpm.powf(self.coefficients[1])
                }
            }
        }
    }

    /// Sum of squared residuals on points, N².
    pub fn sse(&self, rpm: &[f64], thrust_n: &[f64]) -> f64 {
        rpm.iter()
            .zip(thrust_n)
            .map(|(&r, &t)| (t - self.eval(r)).powi(2))
            .sum()
    }
}

fn bad(expr: &str, why: &str) -> CalibError {
    CalibError::Usage(format!(
        "cannot read law `{expr}`: {why} (example: \"0.0003*rpm - 0.334\")"
    ))
}

/// Parses `expr` with thrust in `unit`.
pub fn parse(expr: &str, unit: ForceUnit) -> Result<FixedLaw, CalibError> {
    // Split into signed terms (a sign right after `e`/`E` belongs to a number).
    let s: String = expr.chars().filter(|c| !c.is_whitespace()).collect();
    if s.is_empty() {
        return Err(bad(expr, "empty"));
    }
    let mut terms: Vec<(f64, &str)> = Vec::new();
    let bytes = s.as_bytes();
    let mut start = 0;
    let mut sign = 1.0;
    let mut i = 0;
    while i <= bytes.len() {
        let at_end = i == bytes.len();
        let is_sep = !at_end
            && (bytes[i] == b'+' || bytes[i] == b'-')
            && i > 0
            && !matches!(bytes[i - 1], b'e' | b'E' | b'*' | b'^');
        if at_end || is_sep {
            let body = &s[start..i];
            if body.is_empty() {
                return Err(bad(expr, "missing term"));
            }
            terms.push((sign, body));
            if !at_end {
                sign = if bytes[i] == b'-' { -1.0 } else { 1.0 };
            }
            start = i + 1;
        } else if i == 0 && (bytes[0] == b'-' || bytes[0] == b'+') {
            sign = if bytes[0] == b'-' { -1.0 } else { 1.0 };
            start = 1;
        }
        i += 1;
    }
    let mut poly = [0.0; 5];
    let mut used = [false; 5];
    let mut power_term: Option<(f64, f64)> = None;
    for (sign, body) in &terms {
        let mut coef = *sign;
        let mut power = 0.0;
        for f in body.split('*').filter(|f| !f.is_empty()) {
            let fl = f.to_ascii_lowercase();
            if let Some(rest) = fl.strip_prefix("rpm") {
                let k = if rest.is_empty() {
                    1.0
                } else if let Some(e) = rest.strip_prefix('^') {
                    e.parse::<f64>().map_err(|_| bad(expr, "bad exponent"))?
                } else {
                    return Err(bad(expr, &format!("unknown factor `{f}`")));
                };
                power += k;
            } else {
                coef *= fl
                    .parse::<f64>()
                    .map_err(|_| bad(expr, &format!("unknown factor `{f}`")))?;
            }
        }
        // `rpm**k` splits into `rpm`, `k`: handled by the `**` rewrite below.
        if power.fract() == 0.0 && (0.0..=4.0).contains(&power) {
            let k = power as usize;
            poly[k] += coef;
            used[k] = true;
        } else if terms.len() == 1 {
            power_term = Some((coef, power));
        } else {
            return Err(bad(expr, "a non-integer power must be the only term"));
        }
    }
    let to_n = unit.to_n_factor();
    if let Some((c, m)) = power_term {
        if !(c.is_finite() && m.is_finite()) {
            return Err(bad(expr, "not finite"));
        }
        return Ok(FixedLaw {
            expression: expr.to_string(),
            unit,
            shape: LawShape::Power,
            coefficients: vec![c * to_n, m],
        });
    }
    let powers: Vec<u8> = (0..5u8).filter(|&k| used[usize::from(k)]).collect();
    let coefficients: Vec<f64> = powers
        .iter()
        .map(|&k| poly[usize::from(k)] * to_n)
        .collect();
    if coefficients.iter().any(|c| !c.is_finite()) {
        return Err(bad(expr, "not finite"));
    }
    Ok(FixedLaw {
        expression: expr.to_string(),
        unit,
        shape: LawShape::Polynomial(powers),
        coefficients,
    })
}

/// Parses with `**` accepted as `^`.
pub fn parse_law(expr: &str, unit: ForceUnit) -> Result<FixedLaw, CalibError> {
    let mut law = parse(&expr.replace("**", "^"), unit)?;
    law.expression = expr.to_string();
    Ok(law)
}

#[cfg(test)]
mod tests {
    use super::*;
    use firmware_core::units::kgf_to_n;

    #[test]
    fn thesis_line_bit_exact() {
        // equations.md §1: T = 0.0003·RPM − 0.334 kgf; the core's Calibration::thesis_line
        // uses kgf_to_n(0.0003) and kgf_to_n(-0.334).
        let law = parse_law("0.0003*rpm - 0.334", ForceUnit::Kgf).unwrap();
        assert_eq!(law.shape, LawShape::Polynomial(vec![0, 1]));
        assert_eq!(law.coefficients, vec![kgf_to_n(-0.334), kgf_to_n(0.0003)]);
        let law = parse_law("-0.334 + 3e-4 * RPM", ForceUnit::Kgf).unwrap();
        assert_eq!(law.coefficients, vec![kgf_to_n(-0.334), kgf_to_n(0.0003)]);
    }

    #[test]
    fn other_shapes_and_errors() {
        let q = parse_law("2.5e-7*rpm^2", ForceUnit::Newton).unwrap();
        assert_eq!(q.shape, LawShape::Polynomial(vec![2]));
        assert!((q.eval(1e4) - 25.0).abs() < 1e-9);
        let p = parse_law("2*rpm**1.5", ForceUnit::Newton).unwrap();
        assert_eq!(p.shape, LawShape::Power);
        assert!((p.eval(4.0) - 16.0).abs() < 1e-12);
        assert!(parse_law("0.0003*rpm - ", ForceUnit::Kgf).is_err());
        assert!(parse_law("0.0003*omega", ForceUnit::Kgf).is_err());
        assert!(parse_law("rpm^1.5 + 1", ForceUnit::Kgf).is_err());
        assert!(parse_law("", ForceUnit::Kgf).is_err());
    }
}
