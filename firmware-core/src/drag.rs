//! Measured drag from fan telemetry: hold-last resampling of per-motor RPM onto one time
//! base, thrust per motor from the calibration, total thrust and `drag = T_total / Mfactor`.
//!
//! This is the single home of the drag estimate; replay, live ingest and the on-board checker
//! all use it. Time base: **hold-last with a maximum age**. [`DragEstimator::update`] keeps
//! the newest RPM of each motor and the newest speed; [`DragEstimator::point_at`] evaluates
//! the estimate at any time `t` from the values no older than `max_age_s` (a motor with no
//! fresh RPM makes the point unavailable, so a dropped ESC stream never silently halves the
//! thrust). Values newer than `t` are not used (no look-ahead).
//!
//! Uncertainty: the 95 % prediction half-widths of the motors are added linearly (the
//! calibration error is common to the motors, so they are not independent; linear addition
//! is the conservative bound) and divided by Mfactor.
//!
//! Units: s, rev/min, N, m/s. No heap, no panics.

use crate::calibration::{Calibration, ThrustFlags, drag_from_thrust};
use crate::sample::Sample;

/// Most motors one estimator handles.
pub const MAX_MOTORS: usize = 8;

/// Configuration of a drag estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragConfig {
    /// Number of motors (≤ [`MAX_MOTORS`]).
    pub motors: usize,
    /// Telemetry channel of each motor.
    pub channels: [u8; MAX_MOTORS],
    /// Thrust-to-resistance factor (thesis eq. l).
    pub mfactor: f64,
    /// Oldest RPM or speed value still used, s.
    pub max_age_s: f64,
}

impl DragConfig {
    /// `motors` motors on channels 0, 1, ..., with the given Mfactor and max age.
    /// `None` if `motors` is 0 or above [`MAX_MOTORS`] or `mfactor` is not positive.
    pub fn sequential(motors: usize, mfactor: f64, max_age_s: f64) -> Option<DragConfig> {
        if motors == 0 || motors > MAX_MOTORS || !(mfactor.is_finite() && mfactor > 0.0) {
            return None;
        }
        let mut channels = [0u8; MAX_MOTORS];
        for (i, c) in channels.iter_mut().enumerate() {
            *c = i as u8;
        }
        Some(DragConfig {
            motors,
            channels,
            mfactor,
            max_age_s,
        })
    }
}

/// One evaluated drag point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragPoint {
    /// Evaluation time, s.
    pub time_s: f64,
    /// Mechanical RPM per motor (first `motors` entries valid).
    pub rpm: [f64; MAX_MOTORS],
    /// Thrust per motor, N.
    pub thrust_n: [f64; MAX_MOTORS],
    /// Total thrust, N.
    pub total_thrust_n: f64,
    /// Drag, N.
    pub drag_n: f64,
    /// 95 % half-width of the drag from the calibration, N (`None` without fit uncertainty).
    pub drag_pi_n: Option<f64>,
    /// Speed, m/s, when a fresh speed value exists.
    pub speed_mps: Option<f64>,
    /// Union of the motors' thrust flags (extrapolation, clamping).
    pub flags: ThrustFlags,
}

#[derive(Debug, Clone, Copy)]
struct Held {
    time_s: f64,
    value: f64,
}

/// Hold-last drag estimator (see the module docs).
#[derive(Debug, Clone)]
pub struct DragEstimator {
    config: DragConfig,
    calibration: Calibration,
    rpm: [Option<Held>; MAX_MOTORS],
    speed: Option<Held>,
}

impl DragEstimator {
    /// A new estimator; every motor uses `calibration`.
    pub fn new(config: DragConfig, calibration: Calibration) -> DragEstimator {
        DragEstimator {
            config,
            calibration,
            rpm: [None; MAX_MOTORS],
            speed: None,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &DragConfig {
        &self.config
    }

    /// Take the RPM and/or speed a sample carries. Samples without a time are ignored
    /// (a time base needs times). Returns `true` if the sample changed the state.
    pub fn update(&mut self, s: &Sample) -> bool {
        let Some(t) = s.time_s else { return false };
        let mut used = false;
        if let Some(rpm) = s.rpm {
            let n = self.config.motors.min(MAX_MOTORS);
            if let Some(i) = self.config.channels[..n]
                .iter()
                .position(|&c| c == s.channel)
            {
                if rpm.is_finite() {
                    self.rpm[i] = Some(Held {
                        time_s: t,
                        value: rpm,
                    });
                    used = true;
                }
            }
        }
        if let Some(v) = s.speed_mps {
            if v.is_finite() {
                self.speed = Some(Held {
                    time_s: t,
                    value: v,
                });
                used = true;
            }
        }
        used
    }

    fn fresh(&self, h: Option<Held>, t: f64) -> Option<f64> {
        h.filter(|h| h.time_s <= t && t - h.time_s <= self.config.max_age_s)
            .map(|h| h.value)
    }

    /// The estimate at time `t` from values no older than `max_age_s`; `None` when a motor
    /// has no fresh RPM or its thrust cannot be evaluated.
    pub fn point_at(&self, t: f64) -> Option<DragPoint> {
        let n = self.config.motors.min(MAX_MOTORS);
        let mut p = DragPoint {
            time_s: t,
            rpm: [0.0; MAX_MOTORS],
            thrust_n: [0.0; MAX_MOTORS],
            total_thrust_n: 0.0,
            drag_n: 0.0,
            drag_pi_n: Some(0.0),
            speed_mps: self.fresh(self.speed, t),
            flags: ThrustFlags::default(),
        };
        for i in 0..n {
            let rpm = self.fresh(self.rpm[i], t)?;
            let est = self.calibration.thrust(rpm)?;
            p.rpm[i] = rpm;
            p.thrust_n[i] = est.thrust_n;
            p.total_thrust_n += est.thrust_n;
            p.flags.extrapolated |= est.flags.extrapolated;
            p.flags.clamped_to_zero |= est.flags.clamped_to_zero;
            p.drag_pi_n = match (p.drag_pi_n, est.pi_half_width_n) {
                (Some(a), Some(b)) => Some(a + b),
                _ => None,
            };
        }
        p.drag_n = drag_from_thrust(p.total_thrust_n, self.config.mfactor)?;
        p.drag_pi_n = p.drag_pi_n.map(|u| u / self.config.mfactor);
        Some(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::Protocol;
    use crate::units::n_to_kgf;

    fn rpm_sample(t: f64, ch: u8, rpm: f64) -> Sample {
        let mut s = Sample::new(Protocol::Kiss, ch);
        s.time_s = Some(t);
        s.rpm = Some(rpm);
        s
    }

    #[test]
    fn thesis_row_from_two_motors() {
        // free_running_telemetry.csv, 28 kn row: 6979 RPM -> drag 3.59122449 kgf
        // (thesis line, two motors, Mfactor 0.98).
        let cfg = DragConfig::sequential(2, 0.98, 0.5).unwrap();
        let mut e = DragEstimator::new(cfg, Calibration::thesis_line());
        assert!(e.update(&rpm_sample(10.00, 0, 6979.0)));
        assert!(e.point_at(10.01).is_none(), "motor 1 has no RPM yet");
        e.update(&rpm_sample(10.02, 1, 6979.0));
        let p = e.point_at(10.03).unwrap();
        assert!((n_to_kgf(p.drag_n) - 3.59122449).abs() < 5e-9);
        assert!(p.speed_mps.is_none());
        // Max age: 0.5 s after motor 0's last value the point is gone.
        assert!(e.point_at(10.51).is_none());
        // Unknown channels are ignored.
        assert!(!e.update(&rpm_sample(11.0, 7, 1000.0)));
        // No look-ahead: a value newer than t is not used.
        assert!(e.point_at(9.99).is_none());
    }
}
