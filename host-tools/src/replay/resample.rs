//! Resampling the merged samples onto one time base.
//!
//! The time base is `t_k = k·dt` (s, capture time). Row `k` holds, per motor channel and for
//! speed, the **mean of the samples with time in (t_k − dt, t_k]** (their count, sum and sum of
//! squares are kept for the segment statistics); when a bin is empty the **last value is held**
//! if it is at most `max_age_s` old, else the value is missing. Rows where every quantity is
//! missing are not written (a gap in the capture gives a gap in the rows). Thrust, total
//! thrust and drag are computed per row from the row's RPMs ([`Calibration::thrust`],
//! [`drag_from_thrust`]); total thrust and drag only when every motor has an RPM.
//!
//! A sample whose time is earlier than the row being filled (an input going backwards) is
//! counted into that row.

use firmware_core::calibration::{Calibration, ThrustEstimate, drag_from_thrust};
use firmware_core::sample::Sample;

/// Time-base settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResampleConfig {
    /// Row spacing, s.
    pub dt_s: f64,
    /// Longest a value is held when no new sample arrives, s.
    pub max_age_s: f64,
}

impl Default for ResampleConfig {
    /// 0.1 s rows (10 Hz), values held up to 0.5 s.
    fn default() -> Self {
        ResampleConfig {
            dt_s: 0.1,
            max_age_s: 0.5,
        }
    }
}

/// One quantity in one row: the value and the raw samples that made it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Binned {
    /// Bin mean, or the held value, or `None`.
    pub value: Option<f64>,
    /// Samples in this bin (0 when the value is held).
    pub n: u32,
    /// Sum of the bin's samples.
    pub sum: f64,
    /// Sum of squares of the bin's samples.
    pub sumsq: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct Acc {
    bin: Binned,
    last: Option<(f64, f64)>,
}

impl Acc {
    fn add(&mut self, t: f64, v: f64) {
        self.bin.n += 1;
        self.bin.sum += v;
        self.bin.sumsq += v * v;
        self.last = Some((t, v));
    }

    fn take(&mut self, t_row: f64, max_age: f64) -> Binned {
        let mut b = std::mem::take(&mut self.bin);
        b.value = if b.n > 0 {
            Some(b.sum / f64::from(b.n))
        } else {
            self.last
                .filter(|(t, _)| t_row - t <= max_age)
                .map(|(_, v)| v)
        };
        if b.n > 0 {
            // Hold the bin mean, timed at the last sample.
            if let Some((t, _)) = self.last {
                self.last = Some((t, b.value.unwrap_or(0.0)));
            }
        }
        b
    }

    fn fresh(&self, t_row: f64, max_age: f64) -> bool {
        self.bin.n > 0 || self.last.is_some_and(|(t, _)| t_row - t <= max_age)
    }
}

/// One row of the time base.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Row time, s.
    pub time_s: f64,
    /// Mechanical RPM per motor (in motor order).
    pub rpm: Vec<Binned>,
    /// Speed, m/s.
    pub speed: Binned,
    /// Thrust per motor.
    pub thrust: Vec<Option<ThrustEstimate>>,
    /// Total thrust, N (every motor known).
    pub thrust_total_n: Option<f64>,
    /// Sum of the motors' 95 % prediction-interval half-widths, N (when the calibration has one).
    pub thrust_total_pi_n: Option<f64>,
    /// Drag = total thrust / Mfactor, N.
    pub drag_n: Option<f64>,
    /// Some motor's RPM is outside the calibrated range.
    pub extrapolated: bool,
}

/// Builds [`Row`]s from time-ordered samples.
pub struct Resampler {
    config: ResampleConfig,
    channels: Vec<u8>,
    motors: Vec<Acc>,
    speed: Acc,
    next_k: Option<i64>,
    calibration: Calibration,
    mfactor: f64,
}

impl Resampler {
    /// Rows for motors on `channels` (in that order), thrust from `calibration`.
    pub fn new(
        config: ResampleConfig,
        channels: Vec<u8>,
        calibration: Calibration,
        mfactor: f64,
    ) -> Self {
        Resampler {
            config,
            motors: vec![Acc::default(); channels.len()],
            channels,
            speed: Acc::default(),
            next_k: None,
            calibration,
            mfactor,
        }
    }

    fn tick(&self, k: i64) -> f64 {
        k as f64 * self.config.dt_s
    }

    fn any_fresh(&self, t: f64) -> bool {
        let a = self.config.max_age_s;
        self.speed.fresh(t, a) || self.motors.iter().any(|m| m.fresh(t, a))
    }

    fn make_row(&mut self, k: i64) -> Option<Row> {
        let t = self.tick(k);
        if !self.any_fresh(t) {
            return None;
        }
        let a = self.config.max_age_s;
        let rpm: Vec<Binned> = self.motors.iter_mut().map(|m| m.take(t, a)).collect();
        let speed = self.speed.take(t, a);
        let thrust: Vec<Option<ThrustEstimate>> = rpm
            .iter()
            .map(|b| b.value.and_then(|r| self.calibration.thrust(r)))
            .collect();
        let all = thrust.iter().all(Option::is_some) && !thrust.is_empty();
        let thrust_total_n = all.then(|| thrust.iter().flatten().map(|e| e.thrust_n).sum());
        let thrust_total_pi_n = if all {
            thrust
                .iter()
                .flatten()
                .map(|e| e.pi_half_width_n)
                .sum::<Option<f64>>()
        } else {
            None
        };
        let drag_n = thrust_total_n.and_then(|t| drag_from_thrust(t, self.mfactor));
        let extrapolated = thrust.iter().flatten().any(|e| e.flags.extrapolated);
        Some(Row {
            time_s: t,
            rpm,
            speed,
            thrust,
            thrust_total_n,
            thrust_total_pi_n,
            drag_n,
            extrapolated,
        })
    }

    /// Add a sample (time-ordered); rows completed before it are passed to `out`.
    pub fn push(&mut self, sample: &Sample, out: &mut dyn FnMut(Row)) {
        let Some(t) = sample.time_s.filter(|t| t.is_finite()) else {
            return;
        };
        let dt = self.config.dt_s;
        // Row index whose bin (t_k - dt, t_k] holds t.
        let k_of_t = (t / dt).ceil() as i64;
        let mut k = *self.next_k.get_or_insert(k_of_t);
        while k < k_of_t {
            if let Some(row) = self.make_row(k) {
                out(row);
                k += 1;
            } else {
                // Nothing fresh: jump over the gap.
                k = k_of_t;
            }
        }
        self.next_k = Some(k);
        if let Some(rpm) = sample.rpm.filter(|r| r.is_finite()) {
            if let Some(i) = self.channels.iter().position(|&c| c == sample.channel) {
                self.motors[i].add(t, rpm);
            }
        }
        if let Some(v) = sample.speed_mps.filter(|v| v.is_finite()) {
            self.speed.add(t, v);
        }
    }

    /// End of input: the last row.
    pub fn finish(&mut self, out: &mut dyn FnMut(Row)) {
        if let Some(k) = self.next_k {
            let pending = self.speed.bin.n > 0 || self.motors.iter().any(|m| m.bin.n > 0);
            if pending {
                if let Some(row) = self.make_row(k) {
                    out(row);
                }
            }
            self.next_k = Some(k + 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use firmware_core::sample::Protocol;
    use firmware_core::units::kgf_to_n;

    fn rpm(t: f64, ch: u8, v: f64) -> Sample {
        let mut s = Sample::new(Protocol::Kiss, ch);
        s.time_s = Some(t);
        s.rpm = Some(v);
        s
    }

    #[test]
    fn bins_hold_and_compute_drag() {
        let mut r = Resampler::new(
            ResampleConfig::default(),
            vec![0, 1],
            Calibration::thesis_line(),
            0.98,
        );
        let mut rows = Vec::new();
        let mut out = |row: Row| rows.push(row);
        // Thesis Table 6.39, 8 kn row: 4030 RPM on both motors -> drag 1.785714286 kgf.
        r.push(&rpm(0.01, 0, 4000.0), &mut out);
        r.push(&rpm(0.05, 0, 4060.0), &mut out);
        r.push(&rpm(0.06, 1, 4030.0), &mut out);
        r.push(&rpm(0.25, 0, 4030.0), &mut out);
        r.push(&rpm(2.0, 0, 4030.0), &mut out);
        r.finish(&mut out);
        // rows at 0.1 (bin mean 4030 / 4030), 0.2 (held), 0.3 (ch0 new; ch1 held, age 0.24),
        // then a gap: 0.6 has ch1 0.54 s old -> missing, ch0 0.35 s -> held; jump to 2.0.
        let times: Vec<f64> = rows
            .iter()
            .map(|r| (r.time_s * 10.0).round() / 10.0)
            .collect();
        assert_eq!(times, vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 2.0]);
        let first = &rows[0];
        assert_eq!(first.rpm[0].value, Some(4030.0));
        assert_eq!(first.rpm[0].n, 2);
        let drag = first.drag_n.unwrap();
        assert!((drag - kgf_to_n(1.785714286)).abs() < 1e-8);
        assert_eq!(rows[1].rpm[1].n, 0);
        assert_eq!(rows[1].rpm[1].value, Some(4030.0));
        assert_eq!(rows[5].rpm[1].value, None);
        assert_eq!(rows[5].drag_n, None);
        assert_eq!(rows[7].rpm[0].n, 1);
    }
}
