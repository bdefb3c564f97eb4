//! Averaging of throttle steps and the monotonicity check.

use crate::error::CalibError;
use crate::input::columns::Raw;
use crate::input::{RigData, RigPoint};

/// Consecutive rows with equal step value become one point: mean RPM, mean thrust and the
/// standard error of the mean thrust (sample standard deviation / √k, for k ≥ 2).
pub(crate) fn average(raw: &[Raw]) -> Vec<RigPoint> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < raw.len() {
        let mut end = start + 1;
        while end < raw.len() && raw[end].step == raw[start].step {
            end += 1;
        }
        let g = &raw[start..end];
        let k = g.len() as f64;
        let rpm = g.iter().map(|r| r.rpm).sum::<f64>() / k;
        let t = g.iter().map(|r| r.thrust_n).sum::<f64>() / k;
        let se = (g.len() >= 2).then(|| {
            let var = g.iter().map(|r| (r.thrust_n - t).powi(2)).sum::<f64>() / (k - 1.0);
            (var / k).sqrt()
        });
        out.push(RigPoint {
            rpm,
            thrust_n: t,
            samples: g.len(),
            thrust_se_n: se,
            line: g[0].line,
        });
        start = end;
    }
    out
}

fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i + 1;
        while j < idx.len() && v[idx[j]] == v[idx[i]] {
            j += 1;
        }
        let mean_rank = (i + j - 1) as f64 / 2.0 + 1.0;
        for &k in &idx[i..j] {
            r[k] = mean_rank;
        }
        i = j;
    }
    r
}

/// Spearman rank correlation (Pearson correlation of mid-ranks); `None` for fewer than 2
/// points or a constant series.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() < 2 || x.len() != y.len() {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let mut sxy = 0.0;
    let mut sxx = 0.0;
    let mut syy = 0.0;
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// A sweep whose thrust falls as RPM rises (negative rank correlation over ≥ 3 points) has the
/// wrong sign convention, unit or column: refuse it rather than fit nonsense.
pub(crate) fn check_monotonic(d: &RigData) -> Result<(), CalibError> {
    if d.points.len() < 3 {
        return Ok(());
    }
    match spearman(&d.rpm(), &d.thrust_n()) {
        Some(rho) if rho < 0.0 => Err(CalibError::NotMonotonic {
            path: d.meta.path.clone(),
            column: d.meta.thrust_column.clone(),
            rho,
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_known_values() {
        // Perfect monotone: 1; reversed: -1; ties use mid-ranks:
        // x = [1,2,3,4], y = [1,1,2,3] -> ranks y = [1.5,1.5,3,4], rho = 0.9486832980505138
        // (scipy.stats.spearmanr gives 0.9486832980505138).
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[2.0, 5.0, 9.0]), Some(1.0));
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[9.0, 5.0, 2.0]), Some(-1.0));
        let r = spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 1.0, 2.0, 3.0]).unwrap();
        assert!((r - 0.948_683_298_050_513_8).abs() < 1e-12);
        assert_eq!(spearman(&[1.0, 1.0], &[1.0, 2.0]), None);
    }
}
