//! On-the-fly checks: is the measurement making sense, sample by sample?
//!
//! The [`Checker`] runs on the model's microcontroller exactly as on the host: no heap,
//! fixed-size tables, bounded time per sample (a table lookup is a binary search over at most
//! [`TABLE_LEN`] points; everything else is O(motors)). The tables are built once, on the
//! host or at start-up, from the physics cores (Savitsky hydro drag and validity, aerodynamic
//! drag and lift at the nominal height, stability margin and mode level vs h/c) and are
//! interpolated linearly per sample.
//!
//! Checks and their thresholds ([`Thresholds`], set in `vehicle.toml` `[checks]`):
//!
//! | flag | raised when |
//! | --- | --- |
//! | `DRAG_OUT_OF_BAND` | `|D_meas − D_pred| > k·sqrt(u_meas² + (r·D_pred)²)` (k = `drag_band_k`, r = `prediction_rel_u`) |
//! | `SPEED_OUT_OF_RANGE` | the Savitsky prediction is not valid at this speed (reason bits kept) |
//! | `TAKE_OFF` | aerodynamic lift ≥ `takeoff_lift_fraction` × weight: the hull model no longer applies |
//! | `THRUST_EXTRAPOLATED` | a motor's RPM is outside the calibration's RPM range |
//! | `OVER_TEMPERATURE` | an ESC temperature ≥ `max_temperature_c` |
//! | `VOLTAGE_SAG` | voltage below `min_voltage_v`, or below (1 − `max_sag_fraction`) × the first voltage seen |
//! | `RPM_STALE` | a motor has sent no RPM for more than `stale_rpm_s` |
//! | `RPM_FROZEN` | a motor's non-zero RPM has not changed at all for `frozen_rpm_s` (e.g. AM32 repeating the last period after a stop) |
//! | `CHECKSUM_RATE` | checksum failures / (failures + frames) over the last counters ≥ `max_checksum_rate` |
//! | `STABILITY_NEGATIVE` | interpolated static stability margin at the current h/c < 0 |
//! | `MODE_BELOW_LEVEL3` | the worst mode level at the current h/c is worse than Level 3 |
//!
//! No panics: non-finite inputs are ignored, tables reject bad data when built.

mod tables;

pub use tables::{
    Prediction, PredictionTable, REASON_OUTSIDE_TABLE, STAB_LEN, StabilityPoint, StabilityTable,
    TABLE_LEN, TableError,
};

use crate::drag::{DragPoint, MAX_MOTORS};
use crate::sample::Sample;
use crate::stream::FramerStats;

/// A set of check flags (bit set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Flags(pub u32);

impl Flags {
    /// Measured drag outside the predicted band.
    pub const DRAG_OUT_OF_BAND: Flags = Flags(1 << 0);
    /// Speed outside the Savitsky validity range.
    pub const SPEED_OUT_OF_RANGE: Flags = Flags(1 << 1);
    /// Aerodynamic lift reached the take-off fraction of the weight.
    pub const TAKE_OFF: Flags = Flags(1 << 2);
    /// Thrust extrapolated outside the calibrated RPM range.
    pub const THRUST_EXTRAPOLATED: Flags = Flags(1 << 3);
    /// ESC over temperature.
    pub const OVER_TEMPERATURE: Flags = Flags(1 << 4);
    /// Supply voltage sag.
    pub const VOLTAGE_SAG: Flags = Flags(1 << 5);
    /// No RPM from a motor for too long.
    pub const RPM_STALE: Flags = Flags(1 << 6);
    /// A motor's RPM frozen at one non-zero value.
    pub const RPM_FROZEN: Flags = Flags(1 << 7);
    /// Too many checksum failures.
    pub const CHECKSUM_RATE: Flags = Flags(1 << 8);
    /// Negative static stability margin.
    pub const STABILITY_NEGATIVE: Flags = Flags(1 << 9);
    /// A mode below Level 3.
    pub const MODE_BELOW_LEVEL3: Flags = Flags(1 << 10);

    /// Every flag with its stable name, in bit order.
    pub const NAMES: [(Flags, &'static str); 11] = [
        (Flags::DRAG_OUT_OF_BAND, "drag_out_of_band"),
        (Flags::SPEED_OUT_OF_RANGE, "speed_out_of_range"),
        (Flags::TAKE_OFF, "take_off"),
        (Flags::THRUST_EXTRAPOLATED, "thrust_extrapolated"),
        (Flags::OVER_TEMPERATURE, "over_temperature"),
        (Flags::VOLTAGE_SAG, "voltage_sag"),
        (Flags::RPM_STALE, "rpm_stale"),
        (Flags::RPM_FROZEN, "rpm_frozen"),
        (Flags::CHECKSUM_RATE, "checksum_rate"),
        (Flags::STABILITY_NEGATIVE, "stability_negative"),
        (Flags::MODE_BELOW_LEVEL3, "mode_below_level3"),
    ];

    /// No flag.
    pub const NONE: Flags = Flags(0);

    /// Whether every flag of `other` is set.
    pub const fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }
    /// Whether no flag is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// Union.
    pub const fn union(self, other: Flags) -> Flags {
        Flags(self.0 | other.0)
    }
    /// Set or clear `flag`.
    pub fn set(&mut self, flag: Flags, on: bool) {
        if on {
            self.0 |= flag.0;
        } else {
            self.0 &= !flag.0;
        }
    }
    /// Names of the set flags, in bit order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Flags::NAMES
            .into_iter()
            .filter(move |(f, _)| self.contains(*f))
            .map(|(_, n)| n)
    }
}

/// Thresholds of every check (documented defaults; `vehicle.toml` `[checks]` overrides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Coverage factor k of the drag band (2 ≈ 95 %).
    pub drag_band_k: f64,
    /// Relative standard uncertainty of the drag prediction (model error), fraction.
    pub prediction_rel_u: f64,
    /// Take-off when aerodynamic lift ≥ this fraction of the weight.
    pub takeoff_lift_fraction: f64,
    /// Over-temperature limit, °C.
    pub max_temperature_c: f64,
    /// Absolute minimum supply voltage, V (`None`: only the relative sag test).
    pub min_voltage_v: Option<f64>,
    /// Maximum relative drop from the first voltage seen, fraction.
    pub max_sag_fraction: f64,
    /// A motor is stale after this long without RPM, s.
    pub stale_rpm_s: f64,
    /// A non-zero RPM unchanged for this long is frozen, s.
    pub frozen_rpm_s: f64,
    /// Checksum failure rate limit, fraction.
    pub max_checksum_rate: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            drag_band_k: 2.0,
            prediction_rel_u: 0.15,
            takeoff_lift_fraction: 1.0,
            max_temperature_c: 90.0,
            min_voltage_v: None,
            max_sag_fraction: 0.2,
            stale_rpm_s: 0.5,
            frozen_rpm_s: 2.0,
            max_checksum_rate: 0.05,
        }
    }
}

/// What the checker needs to know about the craft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckerConfig {
    /// Thresholds.
    pub thresholds: Thresholds,
    /// Weight of the craft, N.
    pub weight_n: f64,
    /// Number of motors (≤ [`MAX_MOTORS`]) and their telemetry channels.
    pub motors: usize,
    /// Telemetry channel of each motor.
    pub channels: [u8; MAX_MOTORS],
    /// Height used for the stability lookup, h/c, until [`Checker::set_height`] is called.
    pub nominal_h_over_c: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct MotorState {
    last_rpm_time_s: Option<f64>,
    frozen_value: f64,
    frozen_since_s: f64,
    first_voltage_v: Option<f64>,
    over_temperature: bool,
    sag: bool,
    frozen: bool,
    checksum_bad: bool,
}

/// The checker (see the module docs).
#[derive(Debug, Clone)]
pub struct Checker {
    config: CheckerConfig,
    prediction: PredictionTable,
    stability: StabilityTable,
    motors: [MotorState; MAX_MOTORS],
    h_over_c: f64,
    active: Flags,
    speed_reason: u16,
}

impl Checker {
    /// A checker over prebuilt tables.
    pub fn new(
        config: CheckerConfig,
        prediction: PredictionTable,
        stability: StabilityTable,
    ) -> Checker {
        Checker {
            h_over_c: config.nominal_h_over_c,
            config,
            prediction,
            stability,
            motors: [MotorState::default(); MAX_MOTORS],
            active: Flags::NONE,
            speed_reason: 0,
        }
    }

    /// Flags active now.
    pub fn active(&self) -> Flags {
        self.active
    }

    /// Why the speed is out of range (the prediction table's reason bits), 0 when in range.
    pub fn speed_reason(&self) -> u16 {
        self.speed_reason
    }

    /// Set the current height (h/c) used by the stability checks (e.g. from an altimeter).
    pub fn set_height(&mut self, h_over_c: f64) {
        if h_over_c.is_finite() {
            self.h_over_c = h_over_c;
        }
    }

    fn motor_index(&self, channel: u8) -> Option<usize> {
        let n = self.config.motors.min(MAX_MOTORS);
        self.config.channels[..n].iter().position(|&c| c == channel)
    }

    /// ESC-level checks on one decoded sample (temperature, voltage, frozen RPM) and the
    /// staleness of every motor at this sample's time.
    pub fn on_sample(&mut self, s: &Sample) -> Flags {
        let th = self.config.thresholds;
        if let Some(i) = self.motor_index(s.channel) {
            let m = &mut self.motors[i];
            if let Some(t) = s.temperature_c.filter(|t| t.is_finite()) {
                m.over_temperature = t >= th.max_temperature_c;
            }
            if let Some(v) = s.voltage_v.filter(|v| v.is_finite() && *v > 0.0) {
                let first = *m.first_voltage_v.get_or_insert(v);
                let abs = th.min_voltage_v.is_some_and(|min| v < min);
                m.sag = abs || v < (1.0 - th.max_sag_fraction) * first;
            }
            if let (Some(rpm), Some(t)) = (s.rpm.filter(|r| r.is_finite()), s.time_s) {
                if m.last_rpm_time_s.is_none() || rpm != m.frozen_value {
                    m.frozen_value = rpm;
                    m.frozen_since_s = t;
                }
                m.frozen = rpm > 0.0 && t - m.frozen_since_s >= th.frozen_rpm_s;
                m.last_rpm_time_s = Some(t);
            }
        }
        let n = self.config.motors.min(MAX_MOTORS);
        let motors = &self.motors[..n];
        self.active.set(
            Flags::OVER_TEMPERATURE,
            motors.iter().any(|m| m.over_temperature),
        );
        self.active
            .set(Flags::VOLTAGE_SAG, motors.iter().any(|m| m.sag));
        self.active
            .set(Flags::RPM_FROZEN, motors.iter().any(|m| m.frozen));
        if let Some(t) = s.time_s {
            let stale = motors.iter().any(|m| match m.last_rpm_time_s {
                Some(last) => t - last > th.stale_rpm_s,
                None => false,
            });
            self.active.set(Flags::RPM_STALE, stale);
        }
        self.active
    }

    /// Framer counters of a motor's channel: the checksum failure rate.
    pub fn on_stats(&mut self, channel: u8, stats: &FramerStats) -> Flags {
        if let Some(i) = self.motor_index(channel) {
            let total = stats.checksum_errors.saturating_add(stats.frames_accepted);
            self.motors[i].checksum_bad = total > 0
                && stats.checksum_errors as f64 / total as f64
                    >= self.config.thresholds.max_checksum_rate;
        }
        let n = self.config.motors.min(MAX_MOTORS);
        let bad = self.motors[..n].iter().any(|m| m.checksum_bad);
        self.active.set(Flags::CHECKSUM_RATE, bad);
        self.active
    }

    /// Checks on a drag point: band, speed range, take-off, extrapolation, stability.
    /// `drag_u_n` is the standard uncertainty of the measured drag, N.
    pub fn on_drag(&mut self, p: &DragPoint, drag_u_n: f64) -> Flags {
        let th = self.config.thresholds;
        self.active
            .set(Flags::THRUST_EXTRAPOLATED, p.flags.extrapolated);
        let (mut out_of_band, mut out_of_range, mut takeoff) = (false, false, false);
        self.speed_reason = 0;
        if let Some(v) = p.speed_mps {
            if let Some(pred) = self.prediction.at(v) {
                self.speed_reason = pred.invalid_reason;
                out_of_range = pred.invalid_reason != 0;
                takeoff = pred.aero_lift_n >= th.takeoff_lift_fraction * self.config.weight_n;
                if !out_of_range && !takeoff {
                    let d_pred = pred.hydro_drag_n + pred.aero_drag_n;
                    let u_meas = if drag_u_n.is_finite() { drag_u_n } else { 0.0 };
                    let u = libm::sqrt(
                        u_meas * u_meas
                            + (th.prediction_rel_u * d_pred) * (th.prediction_rel_u * d_pred),
                    );
                    out_of_band = libm::fabs(p.drag_n - d_pred) > th.drag_band_k * u;
                }
            } else {
                // Outside the table's speed span: no prediction exists there.
                out_of_range = true;
                self.speed_reason = tables::REASON_OUTSIDE_TABLE;
            }
        }
        self.active.set(Flags::DRAG_OUT_OF_BAND, out_of_band);
        self.active.set(Flags::SPEED_OUT_OF_RANGE, out_of_range);
        self.active.set(Flags::TAKE_OFF, takeoff);
        if let Some(st) = self.stability.at(self.h_over_c) {
            self.active.set(Flags::STABILITY_NEGATIVE, st.ssm < 0.0);
            self.active
                .set(Flags::MODE_BELOW_LEVEL3, st.worst_level > 3);
        }
        self.active
    }
}

#[cfg(test)]
mod tests;
