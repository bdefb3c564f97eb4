//! User settings of the `.FDR` decoder: the things the file does not say (temperature unit,
//! speed column and unit, throttle scale) and an RPM correction factor.

use crate::units;
use crate::wire::fdr::TempUnit;

/// Metres per second per mile per hour (exact: 5280 ft of 0.3048 m per hour).
pub const MPS_PER_MPH: f64 = units::M_PER_FT * 5280.0 / 3600.0;

/// Full-scale raw `Throttle` value used by default: telemetry-formats.md §1.3 gives
/// "0..≈210 when calibrated" (eLogger V3 owner's manual p.7).
pub const DEFAULT_THROTTLE_FULL_SCALE: f64 = 210.0;

/// How the temperature unit of the file is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TempUnitSetting {
    /// Detect it from the first "no sensor" sentinel in any probe (-4596 ⇒ °F, -2731 ⇒ °C);
    /// until one is seen (or if none ever is), use `default`.
    Auto {
        /// Unit assumed while no sentinel has been seen.
        default: TempUnit,
    },
    /// The user knows the software setting: always this unit (sentinels still mean "no sensor").
    Fixed(TempUnit),
    /// Report temperatures only once a sentinel has told the unit (rows before that, and
    /// files without any sentinel, give `temperature_c = None`).
    DetectOnly,
}

/// Which column feeds `Sample::speed_mps`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedSource {
    /// Pitot `Airspeed` (the speed a WIG model uses).
    Airspeed,
    /// GPS ground speed `GPSSpeed`.
    GpsSpeed,
    /// No speed in the samples.
    Off,
}

/// Unit the PC software exported the speed column in (a display setting, not in the file).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedUnit {
    /// Miles per hour.
    Mph,
    /// Kilometres per hour.
    Kmh,
    /// Knots.
    Knots,
    /// Metres per second.
    Mps,
}

impl SpeedUnit {
    /// m/s from a value in this unit.
    pub fn to_mps(self, v: f64) -> f64 {
        match self {
            SpeedUnit::Mph => v * MPS_PER_MPH,
            SpeedUnit::Kmh => v * units::MPS_PER_KMH,
            SpeedUnit::Knots => units::knots_to_mps(v),
            SpeedUnit::Mps => v,
        }
    }
}

/// Settings of [`super::FdrDecoder`]. [`Default`] gives the documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdrOptions {
    /// Temperature unit. Default: [`TempUnitSetting::DetectOnly`]: the unit is not in the file
    /// (§1.5 pitfall 4), so temperatures are reported only once a "no sensor" sentinel has
    /// told it (real files with a free probe input carry one from row 0). Set `Fixed` when you
    /// know the software setting, or `Auto { default }` to guess a unit until a sentinel shows.
    pub temp_unit: TempUnitSetting,
    /// Probe (1..=3) that feeds `Sample::temperature_c`. Default 1 (`Temp1*10`).
    pub temperature_probe: u8,
    /// Speed column. Default [`SpeedSource::Airspeed`].
    pub speed_source: SpeedSource,
    /// Unit of the speed column. Default [`SpeedUnit::Mph`] (an assumption; it is a display
    /// setting of the PC software and is not in the file).
    pub speed_unit: SpeedUnit,
    /// `Sample::throttle = Throttle / full_scale` (not clamped; uncalibrated inputs may be
    /// inverted or exceed 1). `None` leaves throttle out. Default
    /// `Some(DEFAULT_THROTTLE_FULL_SCALE)`.
    pub throttle_full_scale: Option<f64>,
    /// User correction factor applied to `RPM` and `RPM2` (the export is already mechanical RPM
    /// as configured in the software; if that used the wrong pole count or gear, set this, e.g.
    /// with [`FdrOptions::with_pole_correction`]). Default 1.0.
    pub rpm_scale: f64,
    /// Emit a second sample on `channel + 1` with `RPM2`. Default `true` (when the column exists).
    pub rpm2: bool,
    /// Emit samples for event rows too. Default `false`: the manual says "ignore the non-event
    /// fields when IsEvent is set to 1" (§1.3). Event rows still count as rows and sessions.
    pub samples_from_event_rows: bool,
}

impl Default for FdrOptions {
    fn default() -> Self {
        FdrOptions {
            temp_unit: TempUnitSetting::DetectOnly,
            temperature_probe: 1,
            speed_source: SpeedSource::Airspeed,
            speed_unit: SpeedUnit::Mph,
            throttle_full_scale: Some(DEFAULT_THROTTLE_FULL_SCALE),
            rpm_scale: 1.0,
            rpm2: true,
            samples_from_event_rows: false,
        }
    }
}

impl FdrOptions {
    /// Correct an export made with the wrong pole count: the software divided electrical RPM
    /// by `configured_poles / 2`, the motor really has `actual_poles`, so the true mechanical
    /// RPM is `RPM × configured / actual`. Invalid (zero) counts leave the factor unchanged.
    pub fn with_pole_correction(mut self, configured_poles: u16, actual_poles: u16) -> Self {
        if configured_poles > 0 && actual_poles > 0 {
            self.rpm_scale = f64::from(configured_poles) / f64::from(actual_poles);
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_units() {
        // 1 mph = 0.44704 m/s exactly (5280 ft × 0.3048 m / 3600 s).
        assert!((SpeedUnit::Mph.to_mps(1.0) - 0.44704).abs() < 1e-15);
        assert!((SpeedUnit::Kmh.to_mps(36.0) - 10.0).abs() < 1e-12);
        assert!((SpeedUnit::Knots.to_mps(1.0) - 1852.0 / 3600.0).abs() < 1e-15);
        assert_eq!(SpeedUnit::Mps.to_mps(3.5), 3.5);
        // Logged with 14 poles, motor really has 12: RPM × 14/12.
        let o = FdrOptions::default().with_pole_correction(14, 12);
        assert!((o.rpm_scale - 14.0 / 12.0).abs() < 1e-15);
        assert_eq!(
            FdrOptions::default().with_pole_correction(0, 12).rpm_scale,
            1.0
        );
    }
}
