//! `wigbench stability routh`: the Routh table report (JSON and text).

use std::fmt::Write as _;

use firmware_core::stability::{Poly, Routh, SpecialCase, roots};
use serde::Serialize;

use super::{StabilityError, fmt_num, fmt_root};

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct RowReport {
    /// Power of `s` of the row.
    pub power: usize,
    /// Entries, left to right (trailing zeros kept to the table width).
    pub entries: Vec<f64>,
}

/// One special case met.
#[derive(Debug, Clone, Serialize)]
pub struct SpecialReport {
    /// `zero_first_element`, `zero_row`, `origin_roots`, `symmetric_factor`,
    /// `roots_disagree`, `epsilon_inconclusive`.
    pub kind: String,
    /// Power of the row concerned (zero first element, zero row).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power: Option<usize>,
    /// Auxiliary polynomial (zero row) or the split-off factor (symmetric factor).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aux_polynomial: Option<String>,
    /// Roots of the auxiliary polynomial as `[re, im]` (zero row).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aux_roots: Option<Vec<[f64; 2]>>,
    /// jω roots of the auxiliary polynomial (zero row) or at the origin (origin roots).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jw_roots: Option<usize>,
    /// Human-readable note.
    pub note: String,
}

/// The full report.
#[derive(Debug, Clone, Serialize)]
pub struct RouthReport {
    /// The polynomial as parsed.
    pub polynomial: String,
    /// Its degree.
    pub degree: usize,
    /// Table rows, `s^n` first (after dividing out roots at the origin).
    pub rows: Vec<RowReport>,
    /// First column of the table (ε entries hold the smallest ε used).
    pub first_column: Vec<f64>,
    /// Relative ε of the final table, when the ε method was used.
    pub epsilon: Option<f64>,
    /// Sign changes in the first column.
    pub sign_changes: usize,
    /// Right-half-plane roots (Routh).
    pub rhp_roots: usize,
    /// jω-axis roots with multiplicity (Routh: zero rows and the origin).
    pub jw_roots: usize,
    /// Some jω root is repeated.
    pub repeated_jw: bool,
    /// Special cases, in the order met.
    pub special_cases: Vec<SpecialReport>,
    /// Roots of the polynomial as `[re, im]` (root finder, cross-check).
    pub roots: Vec<[f64; 2]>,
    /// The roots' counts agree with the table's.
    pub roots_agree: bool,
    /// No RHP and no jω root.
    pub stable: bool,
    /// No RHP root and only simple jω roots.
    pub marginal: bool,
    /// `stable`, `marginally stable` or `unstable`.
    pub verdict: String,
    /// Warnings (ε method, disagreement).
    pub warnings: Vec<String>,
}

fn root_pairs(p: &Poly) -> Result<Vec<[f64; 2]>, StabilityError> {
    let r = roots(p).map_err(|e| StabilityError::Numeric {
        what: p.to_string(),
        message: e.to_string(),
    })?;
    Ok(r.as_slice().iter().map(|z| [z.re, z.im]).collect())
}

/// Build the report for `p`.
pub fn routh_report(p: &Poly) -> Result<RouthReport, StabilityError> {
    let t = Routh::new(p).map_err(|e| StabilityError::Numeric {
        what: p.to_string(),
        message: e.to_string(),
    })?;
    let mut warnings = Vec::new();
    let mut special_cases = Vec::new();
    for c in t.special_cases() {
        let mut s = SpecialReport {
            kind: c.name().to_owned(),
            power: None,
            aux_polynomial: None,
            aux_roots: None,
            jw_roots: None,
            note: String::new(),
        };
        match *c {
            SpecialCase::OriginRoots { count } => {
                s.jw_roots = Some(count);
                s.note = format!("s^{count} factored out: {count} root(s) at s = 0");
            }
            SpecialCase::ZeroFirstElement { power } => {
                s.power = Some(power);
                s.note = format!("first element of row s^{power} is 0: replaced by ε → 0⁺");
            }
            SpecialCase::ZeroRow {
                power,
                aux,
                jw_roots,
            } => {
                s.power = Some(power);
                s.aux_polynomial = Some(aux.to_string());
                s.aux_roots = Some(root_pairs(&aux)?);
                s.jw_roots = Some(jw_roots);
                s.note = format!(
                    "row s^{power} is zero: auxiliary polynomial {aux} (row s^{}), its \
                     derivative replaces the row; {jw_roots} of its roots on the jω axis",
                    power + 1
                );
            }
            SpecialCase::RootsDisagree {
                rhp_from_roots,
                jw_from_roots,
            } => {
                s.note = format!(
                    "the roots give {rhp_from_roots} RHP and {jw_from_roots} jω roots, the \
                     table {} and {}",
                    t.rhp_roots(),
                    t.jw_roots()
                );
                warnings.push(s.note.clone());
            }
            SpecialCase::SymmetricFactor {
                factor,
                rhp_roots,
                jw_roots,
            } => {
                s.aux_polynomial = Some(factor.to_string());
                s.aux_roots = Some(root_pairs(&factor)?);
                s.jw_roots = Some(jw_roots);
                s.note = format!(
                    "the ε table can hide roots in pairs z, −z: gcd(even, odd part) = {factor} \
                     split off ({rhp_roots} RHP, {jw_roots} jω roots); counts from the tables \
                     of the factor and the quotient, not from the ε table's {} sign changes",
                    t.sign_changes()
                );
            }
            SpecialCase::EpsilonInconclusive => {
                s.note = "the sign pattern changed between ε = 1e-6 and 1e-9".to_owned();
                warnings.push(s.note.clone());
            }
        }
        special_cases.push(s);
    }
    if t.epsilon().is_some() {
        warnings.push(format!(
            "ε method used (limit ε → 0⁺): it can hide jω roots; cross-check with the roots {}",
            if t.roots_agree() {
                "agrees"
            } else {
                "DISAGREES"
            }
        ));
    }
    let marginal = t.marginal();
    let stable = t.stable();
    let verdict = if stable {
        "stable"
    } else if marginal {
        "marginally stable (not asymptotically stable)"
    } else {
        "unstable"
    };
    let rows = t
        .rows()
        .iter()
        .enumerate()
        .map(|(i, r)| RowReport {
            power: t.row_power(i),
            entries: r[..t.rows().len().div_ceil(2).max(1)].to_vec(),
        })
        .collect();
    Ok(RouthReport {
        polynomial: p.to_string(),
        degree: p.degree(),
        rows,
        first_column: t.first_column().collect(),
        epsilon: t.epsilon(),
        sign_changes: t.sign_changes(),
        rhp_roots: t.rhp_roots(),
        jw_roots: t.jw_roots(),
        repeated_jw: t.repeated_jw(),
        special_cases,
        roots: t.roots().as_slice().iter().map(|z| [z.re, z.im]).collect(),
        roots_agree: t.roots_agree(),
        stable,
        marginal,
        verdict: verdict.to_owned(),
        warnings,
    })
}

/// The report as text: table, counts, roots, special cases.
pub fn format_routh(r: &RouthReport) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "polynomial: {}", r.polynomial);
    let _ = writeln!(o, "Routh table:");
    for row in &r.rows {
        let _ = write!(o, "  s^{:<3}", row.power);
        for v in &row.entries {
            let _ = write!(o, " {:>14}", fmt_num(*v));
        }
        let _ = writeln!(o);
    }
    if let Some(e) = r.epsilon {
        let _ = writeln!(o, "(ε entries shown at ε = {e:e} × row scale)");
    }
    let _ = writeln!(o, "sign changes in the first column: {}", r.sign_changes);
    let _ = writeln!(
        o,
        "right-half-plane roots: {}   jω-axis roots: {}{}",
        r.rhp_roots,
        r.jw_roots,
        if r.repeated_jw { " (repeated)" } else { "" }
    );
    for s in &r.special_cases {
        let _ = writeln!(o, "special case {}: {}", s.kind, s.note);
        if let Some(aux) = &s.aux_roots {
            let txt: Vec<String> = aux.iter().map(|z| fmt_root(z[0], z[1])).collect();
            let _ = writeln!(o, "  auxiliary roots: {}", txt.join(", "));
        }
    }
    let txt: Vec<String> = r.roots.iter().map(|z| fmt_root(z[0], z[1])).collect();
    let _ = writeln!(o, "roots: {}", txt.join(", "));
    for w in &r.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    let _ = writeln!(o, "verdict: {}", r.verdict);
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::parse_poly;

    #[test]
    fn nise_6_4_report_lists_the_auxiliary_roots() {
        // Nise, Control Systems Engineering, Example 6.4: auxiliary roots ±j√2, ±2j.
        let p = parse_poly("p", "s^5 + 7 s^4 + 6 s^3 + 42 s^2 + 8 s + 56").unwrap();
        let r = routh_report(&p).unwrap();
        let aux = r.special_cases[0].aux_roots.as_ref().unwrap();
        let mut im: Vec<f64> = aux.iter().map(|z| z[1].abs()).collect();
        im.sort_by(f64::total_cmp);
        for (got, want) in im.iter().zip([2f64.sqrt(), 2f64.sqrt(), 2.0, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{im:?}");
        }
        assert!(aux.iter().all(|z| z[0].abs() < 1e-12));
        assert_eq!((r.jw_roots, r.stable, r.marginal), (4, false, true));
        let text = format_routh(&r);
        assert!(text.contains("verdict: marginally stable"), "{text}");
        assert_eq!(r.rows.len(), 6);
        assert_eq!(r.rows[0].entries, [1.0, 6.0, 8.0]);
    }
}
