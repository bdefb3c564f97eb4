//! Unit conversions: the single home for every factor used at the edges.
//!
//! Inside wigbench everything is SI (N, m, m/s, kg, rad, s, Pa, K). Values arrive in the units
//! of the instruments (kgf, knots, ft, lb, °F ...) and are converted here, once, at the edge.
//! All factors are exact by definition unless noted.

/// Standard gravity, m/s² (CGPM 1901, exact). 1 kgf = 9.80665 N.
pub const G0: f64 = 9.80665;
/// Newtons per kilogram-force (exact).
pub const N_PER_KGF: f64 = G0;
/// Newtons per gram-force (exact).
pub const N_PER_GF: f64 = G0 / 1000.0;
/// Kilograms per avoirdupois pound (exact, 1959 international agreement).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Newtons per pound-force (exact: 0.45359237 kg × 9.80665 m/s²).
pub const N_PER_LBF: f64 = KG_PER_LB * G0;
/// Metres per international foot (exact).
pub const M_PER_FT: f64 = 0.3048;
/// Metres per second per knot (exact: 1852 m per hour).
pub const MPS_PER_KNOT: f64 = 1852.0 / 3600.0;
/// Metres per second per km/h (exact).
pub const MPS_PER_KMH: f64 = 1000.0 / 3600.0;
/// Kilograms per slug (derived: 1 lbf·s²/ft).
pub const KG_PER_SLUG: f64 = N_PER_LBF / M_PER_FT;
/// Radians per second per rev/min.
pub const RADPS_PER_RPM: f64 = core::f64::consts::PI / 30.0;
/// Absolute zero in °C.
pub const ZERO_CELSIUS_K: f64 = 273.15;
/// Specific gas constant of dry air, J/(kg·K).
pub const R_DRY_AIR: f64 = 287.05;

/// Degrees to radians.
#[inline]
pub fn deg_to_rad(deg: f64) -> f64 {
    deg * (core::f64::consts::PI / 180.0)
}

/// Radians to degrees.
#[inline]
pub fn rad_to_deg(rad: f64) -> f64 {
    rad * (180.0 / core::f64::consts::PI)
}

/// kgf to N.
#[inline]
pub fn kgf_to_n(kgf: f64) -> f64 {
    kgf * N_PER_KGF
}

/// N to kgf.
#[inline]
pub fn n_to_kgf(n: f64) -> f64 {
    n / N_PER_KGF
}

/// Knots to m/s.
#[inline]
pub fn knots_to_mps(kn: f64) -> f64 {
    kn * MPS_PER_KNOT
}

/// m/s to knots.
#[inline]
pub fn mps_to_knots(mps: f64) -> f64 {
    mps / MPS_PER_KNOT
}

/// °F to °C.
#[inline]
pub fn fahrenheit_to_celsius(f: f64) -> f64 {
    (f - 32.0) * (5.0 / 9.0)
}

/// Air density from pressure (Pa) and temperature (K), ideal gas with R = 287.05 J/(kg·K)
/// (equations.md §1).
#[inline]
pub fn air_density(pressure_pa: f64, temperature_k: f64) -> f64 {
    pressure_pa / (R_DRY_AIR * temperature_k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_factors() {
        // kgf = 9.80665 N exactly (DEVELOPERS.md); 1 lbf = 4.4482216152605 N (NIST SP 811).
        assert_eq!(kgf_to_n(1.0), 9.80665);
        assert!((N_PER_LBF - 4.448_221_615_260_5).abs() < 1e-12);
        // 1 kn = 0.514444... m/s (1852/3600).
        assert!((knots_to_mps(1.0) - 0.514_444_444_444_444_4).abs() < 1e-15);
        // 1 slug = 14.593902937 kg (NIST SP 811).
        assert!((KG_PER_SLUG - 14.593_902_937).abs() < 1e-8);
        assert!((fahrenheit_to_celsius(-459.67) + 273.15).abs() < 1e-12);
        // ISA sea level: 101325 Pa, 288.15 K -> 1.2250 kg/m³.
        assert!((air_density(101_325.0, 288.15) - 1.2250).abs() < 1e-4);
    }
}
