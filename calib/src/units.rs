//! Units of rig columns: parsing their spellings (from a header or a flag) and converting to
//! SI at the edge. Factors come from `firmware_core::units` (the one home for them); inside the
//! crate speed is mechanical rev/min (the telemetry quantity) and force is N.

use firmware_core::units::{N_PER_GF, N_PER_KGF, N_PER_LBF, RADPS_PER_RPM};
use serde::{Deserialize, Serialize};

/// Rotational speed units accepted for the RPM column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpeedUnit {
    /// Revolutions per minute.
    #[serde(rename = "rev/min")]
    Rpm,
    /// Revolutions per second.
    #[serde(rename = "rev/s")]
    RevPerSec,
    /// Radians per second.
    #[serde(rename = "rad/s")]
    RadPerSec,
}

/// Accepted speed-unit spellings (for error messages).
pub const SPEED_UNITS_KNOWN: &str = "rpm, rev/min, r/min, rev/s, rps, rad/s";
/// Accepted force-unit spellings (for error messages).
pub const FORCE_UNITS_KNOWN: &str = "N, kgf, kg (= kgf), gf, g (= gf), lbf, lb (= lbf)";

impl SpeedUnit {
    /// Parses a spelling (case-insensitive; `_` may stand for `/`).
    pub fn parse(s: &str) -> Option<SpeedUnit> {
        let t = s.trim().to_ascii_lowercase().replace('_', "/");
        match t.as_str() {
            "rpm" | "rev/min" | "r/min" | "1/min" => Some(SpeedUnit::Rpm),
            "rev/s" | "rps" | "r/s" | "1/s" => Some(SpeedUnit::RevPerSec),
            "rad/s" | "rads" => Some(SpeedUnit::RadPerSec),
            _ => None,
        }
    }

    /// rev/min per one of this unit.
    pub fn to_rpm_factor(self) -> f64 {
        match self {
            SpeedUnit::Rpm => 1.0,
            SpeedUnit::RevPerSec => 60.0,
            SpeedUnit::RadPerSec => 1.0 / RADPS_PER_RPM,
        }
    }

    /// Canonical label.
    pub fn label(self) -> &'static str {
        match self {
            SpeedUnit::Rpm => "rev/min",
            SpeedUnit::RevPerSec => "rev/s",
            SpeedUnit::RadPerSec => "rad/s",
        }
    }
}

/// Force units accepted for the thrust column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ForceUnit {
    /// Newton.
    #[serde(rename = "N")]
    Newton,
    /// Kilogram-force (a rig "kg" reading is kgf).
    #[serde(rename = "kgf")]
    Kgf,
    /// Gram-force.
    #[serde(rename = "gf")]
    Gf,
    /// Pound-force.
    #[serde(rename = "lbf")]
    Lbf,
}

impl ForceUnit {
    /// Parses a spelling (case-insensitive except that `N` is accepted in either case).
    pub fn parse(s: &str) -> Option<ForceUnit> {
        match s.trim().to_ascii_lowercase().as_str() {
            "n" | "newton" | "newtons" => Some(ForceUnit::Newton),
            "kgf" | "kg" | "kp" => Some(ForceUnit::Kgf),
            "gf" | "g" | "gram" | "grams" => Some(ForceUnit::Gf),
            "lbf" | "lb" | "lbs" => Some(ForceUnit::Lbf),
            _ => None,
        }
    }

    /// Newtons per one of this unit (exact factors).
    pub fn to_n_factor(self) -> f64 {
        match self {
            ForceUnit::Newton => 1.0,
            ForceUnit::Kgf => N_PER_KGF,
            ForceUnit::Gf => N_PER_GF,
            ForceUnit::Lbf => N_PER_LBF,
        }
    }

    /// Canonical label.
    pub fn label(self) -> &'static str {
        match self {
            ForceUnit::Newton => "N",
            ForceUnit::Kgf => "kgf",
            ForceUnit::Gf => "gf",
            ForceUnit::Lbf => "lbf",
        }
    }
}

/// Splits a column name into (base, unit text): `Thrust (kgf)` -> (`Thrust`, `kgf`),
/// `thrust_kg` -> (`thrust`, `kg`), `rpm` -> (`rpm`, `rpm`), `omega_rad_s` -> (`omega`, `rad_s`).
pub fn split_unit(name: &str) -> (String, Option<String>) {
    let name = name.trim();
    if let (Some(open), true) = (name.rfind('('), name.ends_with(')')) {
        let base = name[..open].trim().to_string();
        let unit = name[open + 1..name.len() - 1].trim().to_string();
        return (base, Some(unit));
    }
    let lower = name.to_ascii_lowercase();
    for suffix in ["_rev_min", "_rev_s", "_rad_s", "_r_min"] {
        if let Some(base) = lower.strip_suffix(suffix) {
            return (base.to_string(), Some(suffix[1..].to_string()));
        }
    }
    if lower == "rpm" || lower == "rps" {
        return (lower.clone(), Some(lower));
    }
    match lower.rsplit_once('_') {
        Some((base, unit)) => (base.to_string(), Some(unit.to_string())),
        None => (lower, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_and_factors() {
        assert_eq!(SpeedUnit::parse("RPM"), Some(SpeedUnit::Rpm));
        assert_eq!(SpeedUnit::parse("rev_s"), Some(SpeedUnit::RevPerSec));
        assert_eq!(SpeedUnit::parse("furlongs"), None);
        // 1 rad/s = 60/(2π) rev/min = 9.549296585513721 rev/min.
        assert!((SpeedUnit::RadPerSec.to_rpm_factor() - 9.549_296_585_513_721).abs() < 1e-12);
        assert_eq!(ForceUnit::parse("kg"), Some(ForceUnit::Kgf));
        assert_eq!(ForceUnit::Kgf.to_n_factor(), 9.80665);
        // 1 lbf = 4.4482216152605 N (NIST SP 811).
        assert!((ForceUnit::Lbf.to_n_factor() - 4.448_221_615_260_5).abs() < 1e-12);
        assert!((ForceUnit::Gf.to_n_factor() - 0.009_806_65).abs() < 1e-15);
    }

    #[test]
    fn split_names() {
        assert_eq!(
            split_unit("Thrust (kgf)"),
            ("Thrust".into(), Some("kgf".into()))
        );
        assert_eq!(
            split_unit("thrust_kg"),
            ("thrust".into(), Some("kg".into()))
        );
        assert_eq!(split_unit("rpm"), ("rpm".into(), Some("rpm".into())));
        assert_eq!(
            split_unit("omega_rad_s"),
            ("omega".into(), Some("rad_s".into()))
        );
        assert_eq!(split_unit("Torque (N·m)").1.as_deref(), Some("N·m"));
    }
}
