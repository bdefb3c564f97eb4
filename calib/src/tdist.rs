//! Student-t quantiles for confidence and prediction intervals (via `statrs`).

use statrs::distribution::{ContinuousCDF, StudentsT};

/// Two-sided 95 % quantile `t_{0.975, dof}`; `NaN` for `dof == 0`.
pub fn t975(dof: usize) -> f64 {
    t_quantile(0.975, dof)
}

/// Quantile `t_{p, dof}` of Student's t distribution; `NaN` when undefined.
pub fn t_quantile(p: f64, dof: usize) -> f64 {
    match StudentsT::new(0.0, 1.0, dof as f64) {
        Ok(d) if dof > 0 && p > 0.0 && p < 1.0 => d.inverse_cdf(p),
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_tables() {
        // scipy.stats.t.ppf(0.975, df) (scipy 1.x, printed with repr).
        let cases = [
            (1, 12.706_204_736_174_694),
            (13, 2.160_368_656_462_791_3),
            (60, 2.000_297_822_014_260_4),
            (10_000, 1.960_201_239_890_626),
        ];
        for (df, q) in cases {
            let t = t975(df);
            assert!(((t - q) / q).abs() < 1e-9, "df {df}: {t} vs {q}");
        }
        assert!(t975(0).is_nan());
    }
}
