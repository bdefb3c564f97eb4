//! Throttle-step detection and averaging for a calibration-rig session.
//!
//! Input: points `(time_s, rpm, force_n)`, one per load-cell reading, with the RPM taken
//! hold-last from the ESC telemetry (the pairing is done by the recorder).
//!
//! Rules ([`StepConfig`], all user-settable):
//! 1. A new step starts when a point's RPM differs from the running mean of the current step
//!    by more than `max(rpm_rel_tol · mean, rpm_abs_tol)`.
//! 2. The first `settle_s` of every step are a transient and are not averaged, nor are its
//!    last `end_guard_s` (the ESC and load-cell receive times can be skewed by a few hundred
//!    ms, so a reading just before a change may already carry the next step's force).
//! 3. A step is kept when at least `min_samples` points remain after the settle time.
//! 4. Steps whose mean RPM is below `zero_rpm` are zero-throttle steps: the first and the last
//!    give the load-cell zero before and after the sweep; the drift between them is reported
//!    and removed linearly in time from every step (one zero step: constant offset).
//! 5. Hysteresis: the steps up to the highest-RPM step are the up sweep, the rest the down
//!    sweep; each down step is compared with the up sweep interpolated at its RPM (linearly
//!    in n², the static fan law).
//!
//! Each step reports mean, standard error (s/√n) and count of RPM and force, and the RPM
//! drift inside the step (last-third mean minus first-third mean).

use std::io::Write;

/// One paired rig reading: `(time_s, rpm, force_n)`.
pub type RigPoint = (f64, f64, f64);

/// Thresholds of the step detector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepConfig {
    /// Relative RPM change that starts a new step.
    pub rpm_rel_tol: f64,
    /// Absolute RPM change that starts a new step (for low RPM), rev/min.
    pub rpm_abs_tol: f64,
    /// Transient skipped at the start of each step, s.
    pub settle_s: f64,
    /// Trailing part of each step not averaged, s.
    pub end_guard_s: f64,
    /// Fewest averaged points for a step to count.
    pub min_samples: usize,
    /// Mean RPM below which a step is a zero-throttle step, rev/min.
    pub zero_rpm: f64,
}

impl Default for StepConfig {
    fn default() -> Self {
        StepConfig {
            rpm_rel_tol: 0.03,
            rpm_abs_tol: 60.0,
            settle_s: 1.0,
            end_guard_s: 0.3,
            min_samples: 5,
            zero_rpm: 100.0,
        }
    }
}

/// One averaged step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// First averaged point, s.
    pub start_s: f64,
    /// Last averaged point, s.
    pub end_s: f64,
    /// Averaged points.
    pub samples: usize,
    /// Mean RPM, rev/min.
    pub rpm: f64,
    /// Standard error of the mean RPM.
    pub rpm_se: f64,
    /// Mean force, N (zero-drift corrected once [`analyse`] ran).
    pub thrust_n: f64,
    /// Standard error of the mean force, N.
    pub thrust_se_n: f64,
    /// RPM drift inside the step (last third minus first third), rev/min.
    pub rpm_drift: f64,
    /// `up` or `down` (or `zero`).
    pub sweep: &'static str,
}

/// The whole analysis of a session.
#[derive(Debug, Clone, PartialEq)]
pub struct RigAnalysis {
    /// Non-zero steps, in time order, drift corrected.
    pub steps: Vec<Step>,
    /// Zero-throttle steps, uncorrected.
    pub zero_steps: Vec<Step>,
    /// Load-cell zero drift between the first and last zero step, N (`None` with < 2 zeros).
    pub zero_drift_n: Option<f64>,
    /// Largest |down − up| force at equal RPM, N (`None` without a down sweep).
    pub max_hysteresis_n: Option<f64>,
}

fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

fn close_step(points: &[(f64, f64, f64)], cfg: &StepConfig) -> Option<Step> {
    let t0 = points.first()?.0;
    let t1 = points.last()?.0;
    let kept: Vec<&(f64, f64, f64)> = points
        .iter()
        .filter(|p| p.0 - t0 >= cfg.settle_s && t1 - p.0 >= cfg.end_guard_s)
        .collect();
    if kept.len() < cfg.min_samples {
        return None;
    }
    let rpm: Vec<f64> = kept.iter().map(|p| p.1).collect();
    let f: Vec<f64> = kept.iter().map(|p| p.2).collect();
    let (rm, rse) = mean_se(&rpm);
    let (fm, fse) = mean_se(&f);
    let third = (rpm.len() / 3).max(1);
    let first = rpm[..third].iter().sum::<f64>() / third as f64;
    let last = rpm[rpm.len() - third..].iter().sum::<f64>() / third as f64;
    Some(Step {
        start_s: kept[0].0,
        end_s: kept[kept.len() - 1].0,
        samples: kept.len(),
        rpm: rm,
        rpm_se: rse,
        thrust_n: fm,
        thrust_se_n: fse,
        rpm_drift: last - first,
        sweep: if rm < cfg.zero_rpm { "zero" } else { "up" },
    })
}

/// Split `points` (time order) into averaged steps (rules 1–3).
pub fn detect_steps(points: &[(f64, f64, f64)], cfg: &StepConfig) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut start = 0;
    let mut sum = 0.0;
    for (i, p) in points.iter().enumerate() {
        let n = (i - start) as f64;
        if n > 0.0 {
            let mean = sum / n;
            if (p.1 - mean).abs() > (cfg.rpm_rel_tol * mean.abs()).max(cfg.rpm_abs_tol) {
                steps.extend(close_step(&points[start..i], cfg));
                start = i;
                sum = 0.0;
            }
        }
        sum += p.1;
    }
    steps.extend(close_step(&points[start..], cfg));
    steps
}

/// Full analysis: steps, zero drift correction (rule 4) and hysteresis (rule 5).
pub fn analyse(points: &[(f64, f64, f64)], cfg: &StepConfig) -> RigAnalysis {
    let all = detect_steps(points, cfg);
    let (zero_steps, mut steps): (Vec<Step>, Vec<Step>) =
        all.into_iter().partition(|s| s.sweep == "zero");
    let mid = |s: &Step| 0.5 * (s.start_s + s.end_s);
    let zero_at: Box<dyn Fn(f64) -> f64> = match (zero_steps.first(), zero_steps.last()) {
        (Some(a), Some(b)) if zero_steps.len() >= 2 && mid(b) > mid(a) => {
            let (ta, tb, fa, fb) = (mid(a), mid(b), a.thrust_n, b.thrust_n);
            Box::new(move |t| fa + (fb - fa) * ((t - ta) / (tb - ta)).clamp(0.0, 1.0))
        }
        (Some(a), _) => {
            let fa = a.thrust_n;
            Box::new(move |_| fa)
        }
        _ => Box::new(|_| 0.0),
    };
    for s in &mut steps {
        s.thrust_n -= zero_at(mid(s));
    }
    let zero_drift_n = match (zero_steps.first(), zero_steps.last()) {
        (Some(a), Some(b)) if zero_steps.len() >= 2 => Some(b.thrust_n - a.thrust_n),
        _ => None,
    };
    // Up sweep: up to and including the highest-RPM step.
    let top = steps
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.rpm.total_cmp(&b.1.rpm))
        .map(|(i, _)| i);
    let mut max_h: Option<f64> = None;
    if let Some(top) = top {
        for s in &mut steps[top + 1..] {
            s.sweep = "down";
        }
        let mut up: Vec<(f64, f64)> = steps[..=top].iter().map(|s| (s.rpm, s.thrust_n)).collect();
        up.sort_by(|a, b| a.0.total_cmp(&b.0));
        for s in &steps[top + 1..] {
            if let Some(w) = up.windows(2).find(|w| w[0].0 <= s.rpm && s.rpm <= w[1].0) {
                // Interpolate in n² (static thrust ∝ n²), so a fan law gives zero hysteresis.
                let (a2, b2, x2) = (w[0].0 * w[0].0, w[1].0 * w[1].0, s.rpm * s.rpm);
                let k = if b2 > a2 { (x2 - a2) / (b2 - a2) } else { 0.0 };
                let f_up = w[0].1 + k * (w[1].1 - w[0].1);
                let h = (s.thrust_n - f_up).abs();
                max_h = Some(max_h.map_or(h, |m: f64| m.max(h)));
            }
        }
    }
    RigAnalysis {
        steps,
        zero_steps,
        zero_drift_n,
        max_hysteresis_n: max_h,
    }
}

/// Write the rig table `calib fit` reads: `#` metadata lines, then
/// `rpm,thrust_n,rpm_stderr,stderr_thrust_n,samples,start_s,end_s,rpm_drift,sweep`.
pub fn write_rig_csv<W: Write>(
    w: &mut W,
    a: &RigAnalysis,
    metadata: &[(String, String)],
) -> std::io::Result<()> {
    for (k, v) in metadata {
        writeln!(w, "# {k}: {v}")?;
    }
    if let Some(d) = a.zero_drift_n {
        writeln!(w, "# zero_drift_n: {d}")?;
    }
    if let Some(h) = a.max_hysteresis_n {
        writeln!(w, "# max_hysteresis_n: {h}")?;
    }
    writeln!(
        w,
        "rpm,thrust_n,rpm_stderr,stderr_thrust_n,samples,start_s,end_s,rpm_drift,sweep"
    )?;
    for s in &a.steps {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            s.rpm,
            s.thrust_n,
            s.rpm_se,
            s.thrust_se_n,
            s.samples,
            s.start_s,
            s.end_s,
            s.rpm_drift,
            s.sweep
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A simulated sweep: zero, 3 steps up, 1 down, zero; 10 Hz; the load cell creeps by
    /// +0.05 N over the run; the fan law T = k·n² with k = 2.5e-8 N/rpm².
    fn sweep() -> Vec<(f64, f64, f64)> {
        let k = 2.5e-8;
        let plan = [0.0, 4000.0, 6000.0, 8000.0, 5000.0, 0.0];
        let mut pts = Vec::new();
        let total = plan.len() as f64 * 5.0;
        for (i, &rpm) in plan.iter().enumerate() {
            for j in 0..50 {
                let t = i as f64 * 5.0 + j as f64 * 0.1;
                // a 0.3 s ramp into the step, then steady
                let prev = if i == 0 { 0.0 } else { plan[i - 1] };
                let r = if j < 3 {
                    prev + (rpm - prev) * (j as f64 + 1.0) / 4.0
                } else {
                    rpm
                };
                let creep = 0.05 * t / total;
                pts.push((t, r, k * r * r + creep));
            }
        }
        pts
    }

    #[test]
    fn steps_means_and_drift() {
        let a = analyse(&sweep(), &StepConfig::default());
        assert_eq!(a.zero_steps.len(), 2);
        let rpms: Vec<f64> = a.steps.iter().map(|s| s.rpm).collect();
        assert_eq!(rpms, [4000.0, 6000.0, 8000.0, 5000.0]);
        // Settle 1 s and end guard 0.3 s at 10 Hz out of 5 s steps: about 37 points averaged (ramp points start new
        // steps and are dropped with the settle time).
        assert!(a.steps.iter().all(|s| s.samples >= 30), "{:?}", a.steps);
        // Creep 0.05 N over 30 s; zero steps averaged over [1, 4.9] s and [26, 29.9] s.
        let drift = a.zero_drift_n.unwrap();
        assert!((drift - 0.05 * 25.0 / 30.0).abs() < 1e-3, "{drift}");
        for s in &a.steps {
            let want = 2.5e-8 * s.rpm * s.rpm;
            assert!((s.thrust_n - want).abs() < 1e-3, "{s:?}");
        }
        assert_eq!(a.steps[3].sweep, "down");
        assert!(a.max_hysteresis_n.unwrap() < 1e-3, "{:?}", a);
        let mut out = Vec::new();
        write_rig_csv(&mut out, &a, &[("air_density_kg_m3".into(), "1.2".into())]).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("# air_density_kg_m3: 1.2\n# zero_drift_n:"));
        assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 5);
    }
}
